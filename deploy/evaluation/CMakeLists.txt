add_library(deixis_eval STATIC metrics.cc recognition_eval.cc gesture_stats.cc episode.cc)
target_include_directories(deixis_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_eval PUBLIC deixis_gestures deixis_datasets deixis_simulator Threads::Threads)

# Segmentation scored against labelled clouds (mOSD).
# lccp_baseline.cc is the one unit with PCL's supervoxels and LCCP (a baseline to score beside).
add_library(deixis_seg_eval STATIC segmentation_eval.cc lccp_baseline.cc)
target_include_directories(deixis_seg_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(deixis_seg_eval SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(deixis_seg_eval PUBLIC deixis_segmentation deixis_cloud_io fmt::fmt
                      PRIVATE pcl_segmentation pcl_common)
