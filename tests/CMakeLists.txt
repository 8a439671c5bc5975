add_library(deixis_test_operators OBJECT graph/test_operators.cc)
target_link_libraries(deixis_test_operators PUBLIC deixis_graph deixis_segmentation deixis_simulator deixis_speech)
target_include_directories(deixis_test_operators PUBLIC ${PROJECT_SOURCE_DIR})

deixis_test(NAME graph_test
  SRCS graph/executor_test.cc graph/deadline_test.cc graph/profile_test.cc graph/histogram_test.cc
       graph/message_test.cc graph/pipeline_test.cc graph/invocation_log_test.cc graph/segmenter_test.cc graph/mcap_test.cc
       graph/actuation_test.cc graph/options_test.cc
       $<TARGET_OBJECTS:deixis_test_operators>
  DEPS deixis_graph deixis_operators deixis_segmentation deixis_simulator Eigen3::Eigen)

deixis_test(NAME operators_test
  SRCS operators/gestures/features_test.cc operators/datasets/hr2i_reader_test.cc
       operators/gestures/streaming_dtw_test.cc operators/gestures/recognition_test.cc
       operators/cluster_segmenter/segmentation_test.cc operators/dialogue/dialogue_test.cc
       operators/robot/robot_test.cc operators/simulator/sim_body_test.cc
       operators/simulator/sim_world_test.cc operators/cluster_segmenter/organized_test.cc
       operators/gestures/wave_swings_test.cc operators/body/joint_layouts_test.cc
       operators/datasets/body_resampler_test.cc operators/actuation/ros2_robot_test.cc
  DEPS deixis_gestures deixis_datasets deixis_simulator deixis_segmentation deixis_eval deixis_pointing deixis_dialogue deixis_actuation_logic)

deixis_test(NAME clouds_test
  SRCS operators/cluster_segmenter/real_clouds_test.cc
  DEPS deixis_segmentation deixis_cloud_io deixis_seg_eval)

deixis_test(NAME speech_test SRCS operators/speech/speech_test.cc operators/speech/voice_activity_test.cc
            DEPS deixis_speech)

# The house's layout rule (operators never include each other; libraries never the runtime).
add_test(NAME layout_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout/layout_test.sh ${PROJECT_SOURCE_DIR})
# Every C++ source as clang-format writes it (skipped where clang-format is missing).
add_test(NAME format_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_test PROPERTIES SKIP_RETURN_CODE 77)

# The operators' reference is written from their contracts and kept so.
add_test(NAME operators_doc_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/operators_doc_test.sh
         $<TARGET_FILE:deixis> ${PROJECT_SOURCE_DIR})

add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:deixis>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_test PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME replayable_operators_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/graph/replayable_operators_test.sh
         ${PROJECT_SOURCE_DIR})

add_test(NAME replay_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay_test.sh $<TARGET_FILE:deixis>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(replay_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

add_test(NAME mcap_core_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/capture/mcap_core_test.sh $<TARGET_FILE:deixis>
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/node)
set_tests_properties(mcap_core_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The DDS transport, with a second process.
add_executable(dds_peer graph/dds_peer.cc)
target_link_libraries(dds_peer PRIVATE deixis_dds)
target_include_directories(dds_peer PRIVATE ${PROJECT_SOURCE_DIR})
# A process of the runtime over DDS (the executor with the test operators).
add_executable(graph_dds_peer graph/graph_dds_peer.cc $<TARGET_OBJECTS:deixis_test_operators>)
target_link_libraries(graph_dds_peer PRIVATE deixis_graph deixis_segmentation deixis_simulator deixis_speech)
target_include_directories(graph_dds_peer PRIVATE ${PROJECT_SOURCE_DIR})
deixis_test(NAME dds_test SRCS graph/dds_test.cc DEPS deixis_dds LOCK iceoryx_roudi)
target_compile_definitions(dds_test PRIVATE DEIXIS_DDS_PEER="$<TARGET_FILE:dds_peer>"
                                            DEIXIS_GRAPH_DDS_PEER="$<TARGET_FILE:graph_dds_peer>")
add_dependencies(dds_test dds_peer graph_dds_peer)

add_test(NAME two_processes_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/transport/two_processes_test.sh $<TARGET_FILE:deixis>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(two_processes_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

# DDS Security: a stranger on the domain cannot drive the robot (ctest -R security).
add_executable(intruder transport/intruder.cc)
target_link_libraries(intruder PRIVATE deixis_dds deixis_messages)
target_include_directories(intruder PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME security_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/transport/security_test.sh $<TARGET_FILE:deixis>
         ${PROJECT_SOURCE_DIR} $<TARGET_FILE:intruder>)
set_tests_properties(security_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

add_test(NAME two_hosts_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/transport/two_hosts_test.sh $<TARGET_FILE:deixis>
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(two_hosts_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

if(DEIXIS_FUZZ)
  add_subdirectory(fuzz)
endif()

# One adapter test per operator, through the operator runner (graph/testing): its contract alone.
# Tests mirror the source tree: an operator's or a library's tests are in tests/operators/<name>/.
deixis_test(NAME adapters_test
  SRCS operators/skeleton_features/adapter_test.cc operators/dtw_bank/adapter_test.cc
       operators/pointing_estimator/adapter_test.cc operators/cluster_segmenter/adapter_test.cc
       operators/dialogue/adapter_test.cc operators/actuation/adapter_test.cc
       operators/depth_ingest/adapter_test.cc operators/speech_input/adapter_test.cc
  DEPS deixis_graph_testing deixis_operators deixis_simulator deixis_segmentation deixis_speech Eigen3::Eigen)
add_subdirectory(live)
