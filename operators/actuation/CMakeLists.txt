# Actuation's own logic: the simulated robot backend, the ROS 2 one (a base on cmd_vel / odom) and
# the safety guard every command passes.
add_library(deixis_actuation_logic STATIC sim_robot.cc command_guard.cc ros2_robot.cc)
target_include_directories(deixis_actuation_logic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_actuation_logic PUBLIC deixis_robot deixis_ros2 fmt::fmt)

deixis_operator(NAME actuation SRCS actuation.cc DEPS deixis_actuation_logic deixis_speech)
