# Reliability checks of the programs (README.md "Reliability"): determinism across thread counts,
# and a 256 x 256 grid verification with its progress output (load_progress.sh prints its peak RSS).
set(_rel ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME reliability.determinism
         COMMAND python3 ${_rel}/determinism.py $<TARGET_FILE:uchosma-verify>
                 $<TARGET_FILE:uchosma-sim> ${_rel}/small_chain.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/determinism ${UCHOSMA_TEST_VERIFY_LIGHT})
add_test(NAME reliability.load_grid256
         COMMAND ${_rel}/load_progress.sh $<TARGET_FILE:uchosma-verify> ${_rel}/grid256.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/load)
set_tests_properties(reliability.determinism PROPERTIES LABELS "reliability" TIMEOUT 900)
# heavy: 2 x 65536 simulations; excluded from the sanitizer run (scripts/test, -LE heavy).
set_tests_properties(reliability.load_grid256 PROPERTIES LABELS "reliability;heavy" TIMEOUT 1200
                     RUN_SERIAL TRUE)
# Interruption of uchosma-tune (SIGINT, SIGTERM, SIGKILL at seeded random moments, then --resume).
if(TARGET uchosma-tune)
  add_test(NAME reliability.interrupt_tune
           COMMAND python3 ${_rel}/interrupt_tune.py $<TARGET_FILE:uchosma-tune>
                   $<TARGET_FILE:uchosma-verify> ${UCHOSMA_TESTS_DIR}/tuner/tiny.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/interrupt 2)
  # heavy: 13 tuning runs; excluded from the sanitizer run.
  set_tests_properties(reliability.interrupt_tune PROPERTIES LABELS "reliability;heavy" TIMEOUT 1800)
endif()

# one cache of compiled expressions for the whole test run (expr/codegen.hpp)
get_property(_uchosma_tests DIRECTORY PROPERTY TESTS)
if(_uchosma_tests)
  set_property(TEST ${_uchosma_tests} APPEND PROPERTY ENVIRONMENT "UCHOSMA_CACHE_DIR=${PROJECT_BINARY_DIR}/expr-cache")
endif()
