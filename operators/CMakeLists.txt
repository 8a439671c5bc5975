# Each operator folder adds itself with deixis_operator(); deixis_operators links them all.
add_subdirectory(depth_ingest)
add_subdirectory(skeleton_features)
add_subdirectory(dtw_bank)
add_subdirectory(cluster_segmenter)
add_subdirectory(pointing_estimator)
add_subdirectory(dialogue)
add_subdirectory(actuation)

get_property(op_targets GLOBAL PROPERTY DEIXIS_OPERATOR_TARGETS)
add_library(deixis_operators INTERFACE)
foreach(t ${op_targets})
  target_link_libraries(deixis_operators INTERFACE ${t} $<TARGET_OBJECTS:${t}>)
endforeach()
