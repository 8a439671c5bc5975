add_subdirectory(evaluation)

add_executable(deixis main.cc recognition_commands.cc segment_command.cc)
target_link_libraries(deixis PRIVATE deixis_graph deixis_operators deixis_eval deixis_segmentation deixis_cloud_io CLI11::CLI11)
