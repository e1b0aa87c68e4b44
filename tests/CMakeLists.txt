# One GoogleTest executable per folder under tests/ (unit, contract and regression tiers live in
# the folder of the part they test). Each folder lists the parts it links in LINKS below.
include(GoogleTest)

set(UCHOSMA_PROBLEMS_DIR ${PROJECT_SOURCE_DIR}/problems)
# Under AddressSanitizer (scripts/sanitize) the pattern searches of uchosma-verify run 30-50x
# slower; the tests that run the program for something else (bad input, determinism, comparison
# rows) then pass these options: the same stages and code paths with the Lemma 1 search left to
# its grid and a shorter adversarial search. The Release suite runs the defaults.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(UCHOSMA_TEST_VERIFY_LIGHT --lemma1-evaluations 0 --adversarial-evaluations 20)
else()
  set(UCHOSMA_TEST_VERIFY_LIGHT "")
endif()
set(UCHOSMA_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(uchosma_test_folder folder)
  cmake_parse_arguments(T "" "" "LINKS;EXCLUDE" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  foreach(x IN LISTS T_EXCLUDE)
    list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${x})
  endforeach()
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${folder} ${srcs})
  target_link_libraries(test_${folder} PRIVATE ${T_LINKS} GTest::gtest GTest::gmock GTest::gtest_main
                        uchosma_warnings)
  target_include_directories(test_${folder} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${folder} PRIVATE
    UCHOSMA_PROBLEMS_DIR="${UCHOSMA_PROBLEMS_DIR}"
    UCHOSMA_TESTS_DIR="${UCHOSMA_TESTS_DIR}"
    UCHOSMA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # one cache of compiled expressions for the whole test run (expr/codegen.hpp)
  gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder}
                       ENVIRONMENT "UCHOSMA_CACHE_DIR=${PROJECT_BINARY_DIR}/expr-cache")
endfunction()

uchosma_test_folder(theory      LINKS uchosma::control)
uchosma_test_folder(controllers LINKS uchosma::control)
uchosma_test_folder(plants      LINKS uchosma::plants uchosma::problem)
uchosma_test_folder(problem     LINKS uchosma::problem nlohmann_json::nlohmann_json)
# sim/lane_math_test.cpp tests lib/src/sim/vector/lane_math.hpp through lane_math_probe.cpp, the
# one file compiled with lane_kernels.cpp's SIMD flags (lib/CMakeLists.txt); both only in a build
# with the vector engine.
if(UCHOSMA_SIMD STREQUAL "OFF")
  uchosma_test_folder(sim       LINKS uchosma::sim uchosma::problem
                      EXCLUDE lane_math_test.cpp lane_math_probe.cpp)
else()
  uchosma_test_folder(sim       LINKS uchosma::sim uchosma::problem)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sim/lane_math_probe.cpp
    PROPERTIES COMPILE_OPTIONS
    "-march=${UCHOSMA_SIMD};-ffp-contract=off;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized;-Wno-maybe-uninitialized>")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sim/lane_math_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/vector_engine_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/expr_codegen_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/sigma_subsystem_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/state_space_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/state_bounds_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/stop_once_settled_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/sim/time_table_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/verify/test_lemma1.cpp
    PROPERTIES COMPILE_DEFINITIONS
    UCHOSMA_SIMD_LEVEL=$<IF:$<STREQUAL:${UCHOSMA_SIMD},x86-64-v4>,4,3>)
  target_include_directories(test_sim SYSTEM PRIVATE
    $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
  target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  target_include_directories(test_sim SYSTEM PRIVATE ${UCHOSMA_SLEEF_INCLUDE_DIR})
  target_link_libraries(test_sim PRIVATE ${UCHOSMA_SLEEF_LIBRARY})
endif()
uchosma_test_folder(verify      LINKS uchosma_verify_lib nlohmann_json::nlohmann_json)
if(TARGET uchosma_tuner_lib)
  uchosma_test_folder(tuner       LINKS uchosma_tuner_lib nlohmann_json::nlohmann_json)
  # The public API (uchosma/tune.hpp, uchosma/verify.hpp); some tests run the programs too.
  uchosma_test_folder(api         LINKS uchosma::tune uchosma::verify nlohmann_json::nlohmann_json)
  add_dependencies(test_api uchosma-tune uchosma-verify)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
# Reliability (README.md "Reliability"): the bad-input catalogue and the determinism / load /
# progress checks.
foreach(dir bad_inputs reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/consumer/CMakeLists.txt)
  # The downstream consumer test: install the tree, then configure and build a tiny project that
  # uses find_package(uchosma) against it.
  add_test(NAME install_and_consume
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 LABELS consumer)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/verify/html_check.cmake OPTIONAL)

# The Python module's tests (tests/python/, pytest) and its example (examples/python/), one ctest
# entry per file, labelled python: the build tree's package on PYTHONPATH, the programs to
# compare with in UCHOSMA_TUNE / UCHOSMA_VERIFY, matplotlib headless; test_install.py installs
# the tree into a temporary prefix.
if(TARGET uchosma_python)
  set(_python_env
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "UCHOSMA_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg"
      "UCHOSMA_TUNE=$<TARGET_FILE:uchosma-tune>" "UCHOSMA_VERIFY=$<TARGET_FILE:uchosma-verify>"
      "CMAKE_COMMAND=${CMAKE_COMMAND}" "UCHOSMA_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "UCHOSMA_PYTHON_INSTALL_DIR=${UCHOSMA_PYTHON_INSTALL_DIR}")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python_tmp)
  file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(f IN LISTS _python_tests)
    get_filename_component(name ${f} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python_tmp/${name} ${f})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${_python_env}")
  endforeach()
  add_test(NAME python.example
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_example.py
                   ${PROJECT_SOURCE_DIR}/examples/python/tune_a_pendulum.py ${CMAKE_CURRENT_BINARY_DIR}/python_example)
  set_tests_properties(python.example PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${_python_env}")
endif()
