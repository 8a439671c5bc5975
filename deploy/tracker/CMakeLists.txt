# The tracker bridge: libdeixis_tracker.so, a C library that a body tracker links to feed a running
# deixis system (deixis_tracker.h, docs/tracker.md). It carries its own copy of the DDS transport,
# the messages and the joint layouts (built position-independent for it); only its C functions
# are exported (deixis_tracker.map), so it clashes with nothing in the program that loads it.
set_target_properties(deixis_dds deixis_messages deixis_body PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(deixis_tracker SHARED tracker.cc)
target_include_directories(deixis_tracker
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_tracker PRIVATE deixis_dds deixis_body deixis_messages fmt::fmt)
target_link_options(deixis_tracker PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/deixis_tracker.map")
set_target_properties(deixis_tracker PROPERTIES
  VERSION 1.0.0 SOVERSION 1
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deixis_tracker.map)
