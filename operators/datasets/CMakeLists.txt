# Readers of the recorded datasets: HuPBA/hr2i (Kinect v2), UTKinect-Action3D and MSR Action3D
# (Kinect v1), the labelled sequences that training and evaluation walk, and a live tracker's
# stream resampled as the readers resample theirs (body_resampler).
add_library(deixis_datasets STATIC hr2i_reader.cc kinect_v1_readers.cc datasets.cc body_resampler.cc)
target_include_directories(deixis_datasets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_datasets PUBLIC deixis_body fmt::fmt)
