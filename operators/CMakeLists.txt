# Libraries of logic that several operators share (plain code, no runtime types), then one folder
# per operator, each adding itself with deixis_operator(); deixis_operators links them all.
# No operator includes another operator's files (tests/layout/check_layout.sh enforces it).
add_subdirectory(body)
add_subdirectory(geometry)
add_subdirectory(datasets)
add_subdirectory(gestures)
add_subdirectory(simulator)
add_subdirectory(cloud_io)
add_subdirectory(speech)
add_subdirectory(robot)
add_subdirectory(ros2)

add_subdirectory(depth_ingest)
add_subdirectory(skeleton_features)
add_subdirectory(dtw_bank)
add_subdirectory(cluster_segmenter)
add_subdirectory(pointing_estimator)
add_subdirectory(dialogue)
add_subdirectory(actuation)
add_subdirectory(speech_input)

get_property(op_targets GLOBAL PROPERTY DEIXIS_OPERATOR_TARGETS)
add_library(deixis_operators INTERFACE)
foreach(t ${op_targets})
  target_link_libraries(deixis_operators INTERFACE ${t} $<TARGET_OBJECTS:${t}>)
endforeach()
