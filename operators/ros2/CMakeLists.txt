# The wire to a robot driven the ROS 2 way (ros2_link.h): ROS 2's message types from
# messages/ros2.idl (idlc), over Cyclone DDS. A library: no runtime types.
find_package(CycloneDDS REQUIRED)
set(ros2_idl_out ${CMAKE_CURRENT_BINARY_DIR}/idl)
add_custom_command(
  OUTPUT ${ros2_idl_out}/ros2.c ${ros2_idl_out}/ros2.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ros2_idl_out}
  COMMAND ${IDLC_EXECUTABLE} -l c -o ${ros2_idl_out} ${PROJECT_SOURCE_DIR}/messages/ros2.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/messages/ros2.idl
  COMMENT "idlc: ROS 2 message types"
  VERBATIM)
add_library(deixis_ros2 STATIC ros2_link.cc ${ros2_idl_out}/ros2.c)
target_include_directories(deixis_ros2 PUBLIC ${PROJECT_SOURCE_DIR} ${ros2_idl_out})
target_link_libraries(deixis_ros2 PUBLIC CycloneDDS::ddsc fmt::fmt)
