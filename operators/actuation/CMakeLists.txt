add_library(deixis_robot STATIC sim_robot.cc command_guard.cc)
target_include_directories(deixis_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_robot PUBLIC deixis_dialogue fmt::fmt)

deixis_operator(NAME actuation SRCS actuation.cc DEPS deixis_robot deixis_speech)
