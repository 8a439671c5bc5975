# One helper to add an operator and one to add a test (abseil's absl_cc_library/absl_cc_test).
#
# deixis_operator(NAME name SRCS ... [DEPS ...])
#   Operators register themselves from static initialisers, which a static library would drop at link
#   time; so each operator is an OBJECT library, and `deixis_operators` (an INTERFACE target linking
#   all of them) is what programs link.
function(deixis_operator)
  cmake_parse_arguments(OP "" "NAME" "SRCS;DEPS" ${ARGN})
  add_library(op_${OP_NAME} OBJECT ${OP_SRCS})
  target_link_libraries(op_${OP_NAME} PUBLIC deixis_graph ${OP_DEPS})
  target_include_directories(op_${OP_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  set_property(GLOBAL APPEND PROPERTY DEIXIS_OPERATOR_TARGETS op_${OP_NAME})
endfunction()

# deixis_test(NAME name SRCS ... [DEPS ...] [LABELS ...])
function(deixis_test)
  # LOCK: a resource the test cases hold one at a time (ctest RESOURCE_LOCK), e.g. iceoryx's
  # RouDi: one per host, and each DDS test case starts its own.
  cmake_parse_arguments(T "" "NAME;LOCK" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SRCS})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${T_NAME} PRIVATE
    DEIXIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEIXIS_DATA_DIR="${DEIXIS_DATA_DIR}")
  include(GoogleTest)
  # Every case is labelled gtest (the sanitizer leg of .ci/run runs them all: ctest -L gtest).
  set(props LABELS "gtest;${T_LABELS}")
  if(T_LOCK)
    list(APPEND props RESOURCE_LOCK ${T_LOCK})
  endif()
  gtest_discover_tests(${T_NAME} PROPERTIES ${props} DISCOVERY_TIMEOUT 30)
endfunction()
