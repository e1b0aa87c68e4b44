# The bad-input catalogue (README.md "Reliability"): one CTest per MANIFEST.tsv row and tool, run
# through the real programs by run_bad_input.py (exit code, message, no crash, no hang, no partial
# output).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_bad_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_bad_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_bad_dir}/MANIFEST.tsv)
# Brackets in the messages would stop CMake's list splitting (a ";" inside [...] does not
# separate), and ";" would split a line: neutralise them before making a list of lines.
file(READ ${_bad_dir}/MANIFEST.tsv _bad_text)
string(REGEX REPLACE "[][;]" "_" _bad_text "${_bad_text}")
string(REPLACE "\n" ";" _bad_lines "${_bad_text}")
set(_row 0)
set(_names "")
foreach(line IN LISTS _bad_lines)
  if(line MATCHES "^#" OR line MATCHES "^[ \t]*$")
    continue()
  endif()
  math(EXPR _row "${_row} + 1")
  string(REPLACE "\t" ";" cols "${line}")
  list(GET cols 0 file)
  list(GET cols 1 tool)
  if(tool STREQUAL "all")
    set(tools verify-cond verify-full sim)
  else()
    set(tools ${tool})
  endif()
  string(REGEX REPLACE "\\.[a-z]+$" "" stem "${file}")
  foreach(t IN LISTS tools)
    set(name bad_input.${stem}.${t})
    if(name IN_LIST _names)
      set(name ${name}.${_row})
    endif()
    list(APPEND _names ${name})
    add_test(NAME ${name}
             COMMAND ${Python3_EXECUTABLE} ${_bad_dir}/run_bad_input.py
                     --verify $<TARGET_FILE:uchosma-verify> --sim $<TARGET_FILE:uchosma-sim>
                     --problems ${PROJECT_SOURCE_DIR}/problems --work ${_bad_work}
                     "--verify-full-args=${UCHOSMA_TEST_VERIFY_LIGHT}" ${_row}:${t})
    # verify-full on a valid file runs the whole verification (about 20 s on 2 cores)
    set_tests_properties(${name} PROPERTIES LABELS "bad_inputs" TIMEOUT 300)
  endforeach()
endforeach()

# one cache of compiled expressions for the whole test run (expr/codegen.hpp)
get_property(_uchosma_tests DIRECTORY PROPERTY TESTS)
if(_uchosma_tests)
  set_property(TEST ${_uchosma_tests} APPEND PROPERTY ENVIRONMENT "UCHOSMA_CACHE_DIR=${PROJECT_BINARY_DIR}/expr-cache")
endif()
