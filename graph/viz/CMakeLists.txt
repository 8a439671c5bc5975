# Foxglove's visualization schemas (flatbuffers), generated from the npm package
# @foxglove/schemas (installed into build/node by deploy/install-deps.sh) at configure time and
# compiled by flatc: never committed. Without the package, captures have no visualization
# channels and `deixis record --visualize` says why.
set(node_dir ${PROJECT_BINARY_DIR}/node)
set(fox_fbs ${CMAKE_CURRENT_BINARY_DIR}/fbs)
set(fox_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
find_program(NODE_EXECUTABLE node)
set(DEIXIS_HAVE_FOXGLOVE OFF PARENT_SCOPE)
if(NOT NODE_EXECUTABLE OR NOT EXISTS ${node_dir}/node_modules/@foxglove/schemas/package.json)
  message(STATUS "deixis: no @foxglove/schemas in ${node_dir}: captures get no visualization channels")
  return()
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env DEIXIS_NODE_DIR=${node_dir} ${NODE_EXECUTABLE}
          ${PROJECT_SOURCE_DIR}/deploy/foxglove_fbs.mjs ${fox_fbs}
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(STATUS "deixis: generating Foxglove's schemas failed: captures get no visualization channels")
  return()
endif()
file(GLOB fbs_files ${fox_fbs}/*.fbs)
set(headers)
foreach(f ${fbs_files})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND headers ${fox_gen}/foxglove/${n}_generated.h)
endforeach()
set(roots SceneUpdate PointCloud FrameTransform)
set(bfbs)
foreach(r ${roots})
  list(APPEND bfbs ${fox_gen}/bfbs/${r}.bfbs)
endforeach()
add_custom_command(
  OUTPUT ${headers} ${bfbs}
  COMMAND flatbuffers::flatc --cpp --scoped-enums --cpp-std c++17 -o ${fox_gen}/foxglove -I ${fox_fbs} ${fbs_files}
  COMMAND flatbuffers::flatc --binary --schema -o ${fox_gen}/bfbs -I ${fox_fbs} ${fox_fbs}/SceneUpdate.fbs
          ${fox_fbs}/PointCloud.fbs ${fox_fbs}/FrameTransform.fbs
  DEPENDS ${fbs_files} flatbuffers::flatc
  COMMENT "flatc: Foxglove's schemas"
  VERBATIM)
add_custom_target(deixis_foxglove_gen DEPENDS ${headers} ${bfbs})
add_custom_command(
  OUTPUT ${fox_gen}/foxglove_schemas.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${fox_gen}/foxglove_schemas.cc -DDIR=${fox_gen}/bfbs "-DTYPES=${roots}"
          -DHEADER=graph/viz/visualize.h -DNS=deixis::viz -DFUNC=FoxgloveSchema -P ${PROJECT_SOURCE_DIR}/cmake/EmbedBfbs.cmake
  DEPENDS ${bfbs} ${PROJECT_SOURCE_DIR}/cmake/EmbedBfbs.cmake
  VERBATIM)
add_library(deixis_viz STATIC visualize.cc ${fox_gen}/foxglove_schemas.cc)
add_dependencies(deixis_viz deixis_foxglove_gen)
target_include_directories(deixis_viz PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${fox_gen})
target_link_libraries(deixis_viz PUBLIC deixis_graph fmt::fmt)
set(DEIXIS_HAVE_FOXGLOVE ON PARENT_SCOPE)
