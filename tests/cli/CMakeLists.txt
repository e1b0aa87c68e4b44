# Regression tests of the programs run on problem files: exit codes, messages, output files.
# Each tool has its own file here.
set(UCHOSMA_CLI_TEST_DIR ${CMAKE_CURRENT_SOURCE_DIR})
foreach(part verify sim tune mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()

# one cache of compiled expressions for the whole test run (expr/codegen.hpp)
get_property(_uchosma_tests DIRECTORY PROPERTY TESTS)
if(_uchosma_tests)
  set_property(TEST ${_uchosma_tests} APPEND PROPERTY ENVIRONMENT "UCHOSMA_CACHE_DIR=${PROJECT_BINARY_DIR}/expr-cache")
endif()
