add_library(deixis_ingest STATIC hr2i_reader.cc datasets.cc kinect_v1_readers.cc)
target_include_directories(deixis_ingest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_ingest PUBLIC deixis_features fmt::fmt)

deixis_operator(NAME depth_ingest SRCS depth_ingest.cc DEPS deixis_ingest)
