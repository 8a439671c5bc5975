# The simulator: people (bodies, gestures, voices) and the scenes they point into, rendered as a
# Kinect v2 would see them.
add_library(deixis_simulator STATIC sim_body.cc sim_user.cc sim_render.cc scenario.cc synthetic_scene.cc)
target_include_directories(deixis_simulator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_simulator PUBLIC deixis_body deixis_datasets deixis_geometry fmt::fmt PRIVATE yaml-cpp)
