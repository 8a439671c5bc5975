add_subdirectory(evaluation)

add_executable(deixis main.cc cli_support.cc describe_command.cc run_command.cc replay_command.cc listen_command.cc recognition_commands.cc segment_command.cc simulate_command.cc profile_command.cc deploy_command.cc keys_command.cc)
target_link_libraries(deixis PRIVATE deixis_graph deixis_operators deixis_eval deixis_seg_eval deixis_segmentation deixis_cloud_io deixis_dialogue deixis_speech CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(deixis PRIVATE DEIXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(DEIXIS_HAVE_FOXGLOVE)
  target_link_libraries(deixis PRIVATE deixis_viz)
  target_compile_definitions(deixis PRIVATE DEIXIS_HAVE_FOXGLOVE=1)
endif()
