add_executable(hop_bench hop_bench.cc)
target_link_libraries(hop_bench PRIVATE deixis_graph)
target_include_directories(hop_bench PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(recognition_bench recognition_bench.cc)
target_link_libraries(recognition_bench PRIVATE deixis_dtw deixis_features benchmark::benchmark)
target_include_directories(recognition_bench PRIVATE ${PROJECT_SOURCE_DIR})
