add_library(deixis_ingest STATIC hr2i_reader.cc datasets.cc kinect_v1_readers.cc sim_body.cc sim_user.cc sim_render.cc scenario.cc)
target_include_directories(deixis_ingest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_ingest PUBLIC deixis_features deixis_segmentation fmt::fmt PRIVATE yaml-cpp)

deixis_operator(NAME depth_ingest SRCS depth_ingest.cc DEPS deixis_ingest deixis_speech nlohmann_json::nlohmann_json)

# PCL's headers are slow: they stay in this one translation unit.
add_library(deixis_cloud_io STATIC cloud_io.cc)
target_include_directories(deixis_cloud_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_cloud_io PUBLIC Eigen3::Eigen fmt::fmt PRIVATE pcl_io pcl_common TIFF::TIFF)
target_include_directories(deixis_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
