add_library(deixis_segmentation STATIC depth_average.cc organized.cc segment.cc)
target_include_directories(deixis_segmentation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_segmentation PUBLIC deixis_geometry Eigen3::Eigen fmt::fmt)

deixis_operator(NAME cluster_segmenter SRCS cluster_segmenter.cc DEPS deixis_segmentation)
