add_library(deixis_features STATIC features.cc ../common/kinect.cc)
target_include_directories(deixis_features PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_features PUBLIC Eigen3::Eigen)

deixis_operator(NAME skeleton_features SRCS skeleton_features.cc DEPS deixis_features deixis_dtw)
