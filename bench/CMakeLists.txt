add_executable(hop_bench hop_bench.cc)
target_link_libraries(hop_bench PRIVATE deixis_graph)
target_include_directories(hop_bench PRIVATE ${PROJECT_SOURCE_DIR})
