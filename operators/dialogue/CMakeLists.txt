add_library(deixis_dialogue STATIC dialogue_logic.cc)
target_include_directories(deixis_dialogue PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_dialogue PUBLIC deixis_robot Eigen3::Eigen)

deixis_operator(NAME dialogue SRCS dialogue.cc DEPS deixis_dialogue)
