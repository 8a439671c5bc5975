# Generated flatbuffers headers are built once, into the build folder, and never committed.
set(DEIXIS_SCHEMAS header body depth features gesture pointing floor objects dialogue robot health audio truth)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/messages)
set(gen_headers)
set(schema_files)
foreach(s ${DEIXIS_SCHEMAS})
  list(APPEND schema_files ${CMAKE_CURRENT_SOURCE_DIR}/${s}.fbs)
  list(APPEND gen_headers ${gen_dir}/${s}_generated.h)
endforeach()
add_custom_command(
  OUTPUT ${gen_headers}
  COMMAND flatbuffers::flatc --cpp --cpp-std c++17 --scoped-enums --gen-name-strings
          -o ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${schema_files}
  DEPENDS ${schema_files} flatbuffers::flatc
  COMMENT "flatc: generating message headers"
  VERBATIM)
add_custom_target(deixis_messages_gen DEPENDS ${gen_headers})

add_library(deixis_messages STATIC message_types.cc)
add_dependencies(deixis_messages deixis_messages_gen)
target_include_directories(deixis_messages PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen ${PROJECT_SOURCE_DIR})
target_link_libraries(deixis_messages PUBLIC flatbuffers::flatbuffers)
