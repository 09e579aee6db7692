# pcisph_add_test(NAME name SOURCES a.cpp ... [LIBS lib ...] [LABELS unit cpu ...] [ARGS ...])
# A Boost.Test executable registered with CTest. The working directory is the build tree;
# PCISPH_SOURCE_DIR in the environment points at the project root (tutorials, etc/).
function(pcisph_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Boost::unit_test_framework pcisph_warnings)
  target_compile_definitions(${T_NAME} PRIVATE BOOST_TEST_DYN_LINK
    PCISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PCISPH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCISPH_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")
endfunction()
