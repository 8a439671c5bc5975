add_library(deixis_eval STATIC metrics.cc recognition_eval.cc gesture_stats.cc episode.cc)
target_include_directories(deixis_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_eval PUBLIC deixis_dtw deixis_ingest deixis_features Threads::Threads)
