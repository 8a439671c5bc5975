# The body model: Kinect v1/v2 joints, the skeleton and face angles the features use, and its
# conversion from and to the BodyFrame message.
add_library(deixis_body STATIC kinect.cc joint_layouts.cc)
target_include_directories(deixis_body PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_body PUBLIC Eigen3::Eigen fmt::fmt)
target_link_libraries(deixis_body INTERFACE deixis_messages)  # body_convert.h: the BodyFrame message
