add_library(deixis_dtw STATIC streaming_dtw.cc gesture_bank.cc head_swings.cc wave_swings.cc ../common/gesture_params.cc)
target_include_directories(deixis_dtw PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_dtw PUBLIC Eigen3::Eigen fmt::fmt deixis_ingest deixis_features PRIVATE yaml-cpp)

deixis_operator(NAME dtw_bank SRCS dtw_bank.cc DEPS deixis_dtw)
