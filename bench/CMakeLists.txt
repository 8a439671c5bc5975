add_executable(hop_bench hop_bench.cc)
target_link_libraries(hop_bench PRIVATE deixis_graph)
target_include_directories(hop_bench PRIVATE ${PROJECT_SOURCE_DIR})

add_executable(recognition_bench recognition_bench.cc)
target_link_libraries(recognition_bench PRIVATE deixis_gestures benchmark::benchmark)
target_include_directories(recognition_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(recognition_bench PRIVATE DEIXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# PCL's segmentation headers stay in this one translation unit.
add_executable(segmentation_bench segmentation_bench.cc)
target_link_libraries(segmentation_bench PRIVATE deixis_segmentation deixis_simulator deixis_cloud_io
  pcl_segmentation pcl_surface pcl_filters pcl_search pcl_kdtree pcl_sample_consensus pcl_common)
target_include_directories(segmentation_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(segmentation_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

add_executable(transport_bench transport_bench.cc)
target_link_libraries(transport_bench PRIVATE deixis_dds fmt::fmt)
target_include_directories(transport_bench PRIVATE ${PROJECT_SOURCE_DIR})
