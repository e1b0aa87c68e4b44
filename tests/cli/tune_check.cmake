# cmake -DTUNE=... -DVERIFY=... -DPROBLEM=... -DOUT=... -P tune_check.cmake
# Runs uchosma-tune with a small budget and checks: exit code 0 (tuned and verified by the
# Theorem 1 conditions), gains.json loadable by `uchosma-verify --gains ... --conditions-only`
# (exit 0), history.csv's header, checkpoint.json present.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${TUNE} ${PROBLEM} --budget 20 --threads 1 --seed 3 --out ${OUT} --verify conditions --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "uchosma-tune exit ${rc}, expected 0:\n${err}")
endif()
foreach(f gains.json history.csv checkpoint.json summary.json report/conditions.json)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "${OUT}/${f} was not written")
  endif()
endforeach()
file(STRINGS ${OUT}/history.csv lines)
list(GET lines 0 header)
if(NOT header STREQUAL "evaluation,round,objective,best_so_far,constraint_violation,feasible,simulations")
  message(FATAL_ERROR "history.csv header: ${header}")
endif()
list(LENGTH lines n)
if(n LESS 2)
  message(FATAL_ERROR "history.csv has no evaluations")
endif()
execute_process(COMMAND ${VERIFY} ${PROBLEM} --gains ${OUT}/gains.json --conditions-only --quiet
                RESULT_VARIABLE vrc ERROR_VARIABLE verr)
if(NOT vrc EQUAL 0)
  message(FATAL_ERROR "uchosma-verify --gains gains.json --conditions-only: exit ${vrc}, expected 0:\n${verr}")
endif()
# summary.json says what binds (a list, maybe empty), the worst initial condition, and the
# minimum-time bound of the tiny double integrator (a chain with f, g, d in t alone: computed,
# positive, below the tuned worst case).
file(READ ${OUT}/summary.json summary)
string(JSON binding_type TYPE "${summary}" binding)
if(NOT binding_type STREQUAL "ARRAY")
  message(FATAL_ERROR "summary.json: binding is ${binding_type}, expected an array")
endif()
string(JSON worst_len LENGTH "${summary}" worst_ic)
string(JSON computed GET "${summary}" minimum_time computed)
string(JSON at_worst GET "${summary}" minimum_time at_worst_ic)
string(JSON tuned_worst GET "${summary}" tuned_full worst_settling_time)
if(NOT worst_len EQUAL 2 OR NOT computed STREQUAL "ON" OR NOT at_worst GREATER 0 OR NOT at_worst LESS tuned_worst)
  message(FATAL_ERROR "summary.json: worst_ic length ${worst_len}, minimum_time computed ${computed}, "
                      "at_worst_ic ${at_worst} vs tuned worst ${tuned_worst}")
endif()
