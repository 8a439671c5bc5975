# Gesture recognition's logic: the paper's features (eq. 1, 2, 8), streaming DTW, the swing
# recognisers of waves and head gestures, the static pointing detector, and the trained parameter
# file that skeleton_features, dtw_bank and pointing_estimator all read.
add_library(deixis_gestures STATIC features.cc streaming_dtw.cc head_swings.cc wave_swings.cc gesture_bank.cc
            point_detector.cc frame_input.cc gesture_params.cc)
target_include_directories(deixis_gestures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_gestures PUBLIC deixis_body deixis_datasets Eigen3::Eigen fmt::fmt PRIVATE yaml-cpp)
