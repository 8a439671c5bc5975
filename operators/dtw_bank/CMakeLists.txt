add_library(deixis_dtw STATIC streaming_dtw.cc)
target_include_directories(deixis_dtw PUBLIC ${PROJECT_SOURCE_DIR})
