# uchosma-tune: a small tune of tests/tuner/tiny.toml (exit 0, gains.json read by uchosma-verify,
# history.csv header), --start, and bad input (exit 2).
set(_t $<TARGET_FILE:uchosma-tune>)
set(_tw ${CMAKE_CURRENT_BINARY_DIR}/tune_work)
file(MAKE_DIRECTORY ${_tw})
add_test(NAME cli.tune.tiny
         COMMAND ${CMAKE_COMMAND} -DTUNE=${_t} -DVERIFY=$<TARGET_FILE:uchosma-verify>
                 -DPROBLEM=${UCHOSMA_TESTS_DIR}/tuner/tiny.toml -DOUT=${_tw}/tiny
                 -P ${UCHOSMA_CLI_TEST_DIR}/tune_check.cmake)
file(WRITE ${_tw}/bad_tuning.toml
  "name = \"bad\"\n[plant]\nkind = \"chain\"\norder = 2\n[disturbance]\nDelta = 0.5\n"
  "[controller]\nkind = \"uchosma\"\nalpha = 0.5\nk = [2.0, 3.0]\neta = [0.5, 0.5]\nlambda = [2.0, 2.0]\nmu = [1.0, 1.0]\n"
  "[scenario]\nics = [[1.0, 0.0]]\nhorizon = 2.0\n[simulation]\nstep = 1e-3\n"
  "[tuning]\nfree = [\"alphas\"]\n")
set(_x ${UCHOSMA_CLI_TEST_DIR}/tune_expect.cmake)
add_test(NAME cli.tune.bad_tuning
         COMMAND ${CMAKE_COMMAND} -DCODE=2 "-DMATCH=tuning.free: 'alphas' cannot be free"
                 "-DCMD=${_t}|${_tw}/bad_tuning.toml|--out|${_tw}/bad|--quiet" -P ${_x})
add_test(NAME cli.tune.missing_file
         COMMAND ${CMAKE_COMMAND} -DCODE=2 "-DCMD=${_t}|${_tw}/no_such.toml|--out|${_tw}/missing|--quiet" -P ${_x})
add_test(NAME cli.tune.bad_option
         COMMAND ${CMAKE_COMMAND} -DCODE=2 -DMATCH=nlopt:NOPE
                 "-DCMD=${_t}|${UCHOSMA_TESTS_DIR}/tuner/tiny.toml|--optimizer|nlopt:NOPE|--quiet" -P ${_x})
# Theorem 1 impossible in the box (lambda's upper bound below 2 Delta): exit 3.
file(WRITE ${_tw}/infeasible.toml
  "name = \"infeasible\"\n[plant]\nkind = \"chain\"\norder = 2\n[disturbance]\nDelta = 5.0\n"
  "[controller]\nkind = \"uchosma\"\nalpha = 0.5\nk = [2.0, 3.0]\neta = [0.5, 0.5]\nlambda = [5.0, 12.0]\nmu = [1.0, 1.0]\n"
  "[scenario]\nics = [[1.0, 0.0]]\nhorizon = 2.0\n[simulation]\nstep = 1e-3\n"
  "[tuning]\nfree = [\"lambda\"]\nbounds = { lambda = [1.0, 8.0] }\n")
add_test(NAME cli.tune.infeasible
         COMMAND ${CMAKE_COMMAND} -DCODE=3 -DMATCH=sta_gain_2
                 "-DCMD=${_t}|${_tw}/infeasible.toml|--out|${_tw}/infeasible|--quiet" -P ${_x})
# The tiny problem under the printed Sec. 4.1 law: tuned, but Theorem 1 does not cover it, so
# never "verified" (exit 1), with a warning before the search and the reason after it.
file(READ ${UCHOSMA_TESTS_DIR}/tuner/tiny.toml _tiny_text)
string(REPLACE "kind = \"uchosma\"" "kind = \"uchosma\"\nvariant = \"printed_4_1\"" _tiny_text "${_tiny_text}")
file(WRITE ${_tw}/tiny_printed.toml "${_tiny_text}")
add_test(NAME cli.tune.not_covered
         COMMAND ${CMAKE_COMMAND} -DCODE=1 "-DMATCH=verification: no analytic result covers loop x (variant"
                 "-DCMD=${_t}|${_tw}/tiny_printed.toml|--budget|20|--threads|1|--seed|3|--out|${_tw}/not_covered|--verify|conditions|--quiet"
                 -P ${_x})
# --start: a run from an earlier run's gains.json starts where that one ended; --resume checks it.
add_test(NAME cli.tune.start
         COMMAND python3 ${UCHOSMA_CLI_TEST_DIR}/tune_start.py ${_t} ${UCHOSMA_TESTS_DIR}/tuner/tiny.toml
                 ${_tw}/start)
# Delta = "estimate" through uchosma-tune and uchosma-verify (delta_estimate_check.cmake says why 0.75).
file(READ ${UCHOSMA_TESTS_DIR}/tuner/tiny.toml _est_text)
string(REPLACE "Delta = 0.5" "Delta = \"estimate\"" _est_text "${_est_text}")
file(WRITE ${_tw}/tiny_estimate.toml "${_est_text}")
add_test(NAME cli.tune.delta_estimate
         COMMAND ${CMAKE_COMMAND} -DTUNE=${_t} -DVERIFY=$<TARGET_FILE:uchosma-verify>
                 -DPROBLEM=${_tw}/tiny_estimate.toml -DOUT=${_tw}/estimate
                 "-DVERIFY_ARGS=${UCHOSMA_TEST_VERIFY_LIGHT}"
                 -P ${UCHOSMA_CLI_TEST_DIR}/delta_estimate_check.cmake)
set_tests_properties(cli.tune.delta_estimate cli.tune.tiny cli.tune.start cli.tune.bad_tuning cli.tune.missing_file cli.tune.bad_option
                     cli.tune.infeasible cli.tune.not_covered PROPERTIES LABELS cli TIMEOUT 300)
