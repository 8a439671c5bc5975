# Point clouds and depth images from files (PCD, depth TIFF). PCL's headers are slow: they stay in
# this one translation unit.
add_library(deixis_cloud_io STATIC cloud_io.cc)
target_include_directories(deixis_cloud_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_cloud_io PUBLIC Eigen3::Eigen fmt::fmt PRIVATE pcl_io pcl_common TIFF::TIFF)
target_include_directories(deixis_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
