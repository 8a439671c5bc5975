# Readers of the recorded datasets: HuPBA/hr2i (Kinect v2), UTKinect-Action3D and MSR Action3D
# (Kinect v1), and the labelled sequences that training and evaluation walk.
add_library(deixis_datasets STATIC hr2i_reader.cc kinect_v1_readers.cc datasets.cc)
target_include_directories(deixis_datasets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_datasets PUBLIC deixis_body fmt::fmt)
