# Points, planes and rays: what segmentation, pointing and the simulator's renderer share.
add_library(deixis_geometry STATIC geometry.cc)
target_include_directories(deixis_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_geometry PUBLIC Eigen3::Eigen)
