# Regression tests of the programs run on problem files: exit codes, messages, output files.
# Each tool has its own file here.
set(UCHOSMA_CLI_TEST_DIR ${CMAKE_CURRENT_SOURCE_DIR})
foreach(part verify sim tune mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
