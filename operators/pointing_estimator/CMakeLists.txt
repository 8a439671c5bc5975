add_library(deixis_pointing STATIC pointing.cc)
target_include_directories(deixis_pointing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_pointing PUBLIC deixis_geometry)

deixis_operator(NAME pointing_estimator SRCS pointing_estimator.cc DEPS deixis_pointing deixis_gestures)
