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

# Binary schemas (.bfbs), one per message type with its root type, embedded for captures.
set(DEIXIS_TYPE_SCHEMAS
  BodyFrame:body DepthFrame:depth FeatureFrame:features GestureEvent:gesture PointingTarget:pointing
  FloorPlane:floor ObjectCandidates:objects Question:dialogue Answer:dialogue Decision:dialogue
  RobotCommand:robot RobotStatus:robot DeadlineMiss:health HealthEvent:health AudioFrame:audio
  TruthEvent:truth)
set(bfbs_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/bfbs)
file(MAKE_DIRECTORY ${bfbs_dir})
set(bfbs_files)
set(type_names)
foreach(pair ${DEIXIS_TYPE_SCHEMAS})
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 t)
  list(GET pair 1 f)
  file(WRITE ${bfbs_dir}/${t}.fbs.in "include \"${f}.fbs\";\nroot_type deixis.msg.${t};\n")
  configure_file(${bfbs_dir}/${t}.fbs.in ${bfbs_dir}/${t}.fbs COPYONLY)
  list(APPEND bfbs_files ${bfbs_dir}/${t}.bfbs)
  list(APPEND type_names ${t})
  add_custom_command(
    OUTPUT ${bfbs_dir}/${t}.bfbs
    COMMAND flatbuffers::flatc --binary --schema -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${bfbs_dir} ${bfbs_dir}/${t}.fbs
    DEPENDS ${schema_files} ${bfbs_dir}/${t}.fbs flatbuffers::flatc
    VERBATIM)
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/gen/message_schemas.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/gen/message_schemas.cc -DDIR=${bfbs_dir}
          "-DTYPES=${type_names}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedBfbs.cmake
  DEPENDS ${bfbs_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedBfbs.cmake
  COMMENT "embedding the binary message schemas"
  VERBATIM)
target_sources(deixis_messages PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen/message_schemas.cc)
