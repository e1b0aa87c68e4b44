# cmake -DTUNE=... -DVERIFY=... -DPROBLEM=... -DOUT=... [-DVERIFY_ARGS=...] -P delta_estimate_check.cmake
# (VERIFY_ARGS: options added to the full verification, lighter searches under the sanitizers)
# Delta = "estimate" end to end on tests/tuner/tiny.toml's double integrator with d = 0.5 sin t:
# F = d, |dF/dt| = |0.5 cos t|, whose sup 0.5 is attained at t = 0 (every run's first step) at any
# gains, so the tuner's estimate is 1.5 x 0.5 = 0.75 and consistent after one round; then
# uchosma-verify (conditions only and full) on the tuned gains reports the same estimate.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${TUNE} ${PROBLEM} --budget 20 --threads 1 --seed 3 --out ${OUT} --verify conditions --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "uchosma-tune exit ${rc}, expected 0:\n${err}")
endif()
# CMake compares numbers as doubles in LESS / GREATER.
function(expect_between what value lo hi)
  if(value LESS lo OR value GREATER hi)
    message(FATAL_ERROR "${what} = ${value}, expected in [${lo}, ${hi}]")
  endif()
endfunction()
file(READ ${OUT}/summary.json s)
string(JSON consistent GET "${s}" Delta_estimate consistent)
if(NOT consistent)
  string(JSON msg GET "${s}" Delta_estimate message)
  message(FATAL_ERROR "summary.json: Delta_estimate not consistent: ${msg}")
endif()
string(JSON start GET "${s}" Delta_estimate start_observed)
expect_between("Delta_estimate.start_observed" ${start} 0.4999999999 0.5000000001)
string(JSON D GET "${s}" Delta_estimate Delta)
expect_between("Delta_estimate.Delta" ${D} 0.7499999999 0.7500000001)
string(JSON nrounds LENGTH "${s}" Delta_estimate rounds)
if(NOT nrounds EQUAL 1)
  message(FATAL_ERROR "summary.json: ${nrounds} rounds, expected 1 (the rate does not depend on the gains)")
endif()

execute_process(COMMAND ${VERIFY} ${PROBLEM} --gains ${OUT}/gains.json --conditions-only --json ${OUT}/cond.json --quiet
                RESULT_VARIABLE vrc ERROR_VARIABLE verr)
if(NOT vrc EQUAL 0)
  message(FATAL_ERROR "uchosma-verify --conditions-only: exit ${vrc}, expected 0:\n${verr}")
endif()
file(READ ${OUT}/cond.json c)
string(JSON declared GET "${c}" Delta declared)
expect_between("conditions Delta.declared" ${declared} 0.7499999999 0.7500000001)
string(JSON estimated GET "${c}" Delta scenario estimated)
if(NOT estimated)
  message(FATAL_ERROR "conditions json: Delta.scenario.estimated is ${estimated}")
endif()

execute_process(COMMAND ${VERIFY} ${PROBLEM} --gains ${OUT}/gains.json --json ${OUT}/full.json --quiet
                        --threads 1 --uniformity-max 0 ${VERIFY_ARGS}
                RESULT_VARIABLE frc OUTPUT_VARIABLE fout ERROR_VARIABLE ferr)
if(frc EQUAL 2 OR NOT EXISTS ${OUT}/full.json)
  message(FATAL_ERROR "uchosma-verify: exit ${frc}:\n${ferr}")
endif()
file(READ ${OUT}/full.json f)
string(JSON observed GET "${f}" Delta scenario observed)
expect_between("report.json Delta.scenario.observed" ${observed} 0.4999999999 0.5000000001)
string(JSON declared GET "${f}" Delta scenario declared)
expect_between("report.json Delta.scenario.declared" ${declared} 0.7499999999 0.7500000001)
