# What the robot is told to do: the command types the dialogue issues and actuation executes, and
# their one mapping from and to the RobotCommand message.
add_library(deixis_robot STATIC robot_command.cc)
target_include_directories(deixis_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_robot PUBLIC Eigen3::Eigen deixis_messages)
