add_subdirectory(evaluation)

add_executable(deixis main.cc recognition_commands.cc)
target_link_libraries(deixis PRIVATE deixis_graph deixis_operators deixis_eval CLI11::CLI11)
