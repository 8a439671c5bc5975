# Actuation's own logic: the simulated robot backend and the safety guard every command passes.
add_library(deixis_actuation_logic STATIC sim_robot.cc command_guard.cc)
target_include_directories(deixis_actuation_logic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_actuation_logic PUBLIC deixis_robot fmt::fmt)

deixis_operator(NAME actuation SRCS actuation.cc DEPS deixis_actuation_logic deixis_speech)
