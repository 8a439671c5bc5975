add_library(deixis_graph STATIC
  capture.cc
  compare.cc
  executor.cc
  mcap.cc
  message_text.cc
  message.cc
  operator.cc
  profile.cc
  registry.cc
  replay.cc
  report.cc)
target_include_directories(deixis_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_graph
  PUBLIC deixis_messages fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE yaml-cpp)
add_subdirectory(viz)
set(DEIXIS_HAVE_FOXGLOVE ${DEIXIS_HAVE_FOXGLOVE} PARENT_SCOPE)
