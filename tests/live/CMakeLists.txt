# The live path with real processes standing in for the hardware (ctest -R live_).

# A body tracker outside deixis: C, linked with the tracker bridge alone.
add_executable(replay_tracker replay_tracker.c)
target_link_libraries(replay_tracker PRIVATE deixis_tracker)
foreach(rec
    "hupba;${DEIXIS_DATA_DIR}/hr2i_hupba/HuPBA_seqs10.csv;61"
    "utkinect;${DEIXIS_DATA_DIR}/utkinect_action3d/joints_s04_e01.txt;62")
  list(GET rec 0 format)
  list(GET rec 1 file)
  list(GET rec 2 domain)
  add_test(NAME live_bridge_${format}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_bridge_test.sh $<TARGET_FILE:deixis>
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:replay_tracker> ${format} ${file} ${domain})
  set_tests_properties(live_bridge_${format} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
endforeach()

# A wheeled base driven the ROS 2 way: the stand-in speaks ROS 2's types on the wire.
add_executable(ros2_base ros2_base.cc)
target_link_libraries(ros2_base PRIVATE deixis_ros2)
foreach(mode drive dropout)
  if(mode STREQUAL drive)
    set(domain 71)
  else()
    set(domain 72)
  endif()
  add_test(NAME live_ros2_${mode}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_ros2_test.sh $<TARGET_FILE:deixis>
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:ros2_base> ${mode} ${domain})
  set_tests_properties(live_ros2_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
endforeach()

# profiles/robot.yaml with both stand-ins: the tracker and the ROS 2 base.
add_test(NAME live_robot_profile
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_robot_test.sh $<TARGET_FILE:deixis>
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:replay_tracker> $<TARGET_FILE:ros2_base> 75)
set_tests_properties(live_robot_profile PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
# The live tests time real processes against each other: one at a time, never beside the suite.
set_tests_properties(live_bridge_hupba live_bridge_utkinect live_ros2_drive live_ros2_dropout
                     live_robot_profile PROPERTIES RUN_SERIAL TRUE)

# The microphone through a real sound server (PulseAudio, started by the test).
add_test(NAME live_microphone
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_microphone_test.sh $<TARGET_FILE:deixis>
                 ${PROJECT_SOURCE_DIR} 77)
set_tests_properties(live_microphone PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE)
