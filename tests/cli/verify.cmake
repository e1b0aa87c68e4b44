# uchosma-verify on the shipped problems: exit codes (0 verified, 1 violated, 2 bad input),
# JSON against closed forms, nothing written on bad input.
set(_v $<TARGET_FILE:uchosma-verify>)
set(_expect ${UCHOSMA_CLI_TEST_DIR}/expect_exit.sh)
set(_p ${PROJECT_SOURCE_DIR}/problems)
set(_w ${CMAKE_CURRENT_BINARY_DIR}/verify_work)
file(MAKE_DIRECTORY ${_w})

# Verdict of --conditions-only on every shipped problem (docs/theory.md §9.5: the paper's robot-arm
# and helicopter gains violate Theorem 1 for the declared Delta, in helicopter_pitch the pitch loop;
# the others satisfy it).
foreach(pair robot_arm:1 helicopter:1 helicopter_pitch:1 car:0 chain3:0 double_integrator:0 uniform_sta:0
             robot_arm_fixed_time:0 pendulum_motor:0)
  string(REPLACE ":" ";" pv ${pair})
  list(GET pv 0 name)
  list(GET pv 1 code)
  add_test(NAME cli.verify.conditions.${name}
           COMMAND ${_expect} ${code} --present ${_w}/${name}.json -- ${_v} ${_p}/${name}.toml
                   --conditions-only --quiet --json ${_w}/${name}.json)
endforeach()
set_tests_properties(cli.verify.conditions.robot_arm PROPERTIES FIXTURES_SETUP robot_arm_json)
add_test(NAME cli.verify.conditions.robot_arm_json
         COMMAND python3 ${UCHOSMA_CLI_TEST_DIR}/check_conditions_json.py ${_w}/robot_arm.json)
set_tests_properties(cli.verify.conditions.robot_arm_json PROPERTIES FIXTURES_REQUIRED robot_arm_json)
# The fixed-time variant (docs/theory.md §13): its own condition ids, covered for n = 2.
set_tests_properties(cli.verify.conditions.robot_arm_fixed_time PROPERTIES FIXTURES_SETUP robot_arm_fixed_time_json)
add_test(NAME cli.verify.conditions.robot_arm_fixed_time_json
         COMMAND python3 ${UCHOSMA_CLI_TEST_DIR}/check_fixed_time_json.py ${_w}/robot_arm_fixed_time.json)
set_tests_properties(cli.verify.conditions.robot_arm_fixed_time_json PROPERTIES FIXTURES_REQUIRED robot_arm_fixed_time_json)
# A gains file of the variant round-trips through --gains: the same verdict, and an out-of-range
# beta is bad input naming the key.
file(WRITE ${_w}/fixed_time_gains.json
  "{\"kind\": \"uchosma\", \"variant\": \"fixed_time\", \"n\": 2, \"alpha\": [0.3333333333333333, 0.5], \"k\": [5, 6], \"eta\": [1, 1], \"lambda\": [6, 17], \"mu\": [2, 4], \"k_inf\": [1, 1], \"beta\": [2, 1.3333333333333333]}")
add_test(NAME cli.verify.fixed_time_gains
         COMMAND ${_expect} 0 -- ${_v} ${_p}/robot_arm.toml --gains ${_w}/fixed_time_gains.json --conditions-only --quiet)
add_test(NAME cli.verify.uniformity_max_bad
         COMMAND ${_expect} 2 -- ${_v} ${_p}/robot_arm.toml --uniformity-max 40)

# A state_space plant whose input gain changes sign over the scenario's box: the conditions
# check says so (the relative degree is not constant there) instead of guessing.
add_test(NAME cli.verify.state_space_relative_degree_not_constant
         COMMAND ${_expect} 0 --stderr "changes sign over the scenario"
                 --stderr "the relative degree is not constant on the scenario's box"
                 -- ${_v} ${UCHOSMA_CLI_TEST_DIR}/state_space_singular.toml --conditions-only)

# Bad input: exit 2, the message names file and key, nothing written.
add_test(NAME cli.verify.bad_problem
         COMMAND ${_expect} 2 --absent ${_w}/bad.json --stderr "controller.lamda"
                 -- ${_v} ${UCHOSMA_TESTS_DIR}/problem/bad/unknown_key_controller.toml --conditions-only --json ${_w}/bad.json)
add_test(NAME cli.verify.missing_file
         COMMAND ${_expect} 2 --absent ${_w}/missing.json -- ${_v} ${_w}/no_such.toml --conditions-only --json ${_w}/missing.json)
add_test(NAME cli.verify.unknown_option
         COMMAND ${_expect} 2 -- ${_v} ${_p}/robot_arm.toml --conditions-only --no-such-option)
file(WRITE ${_w}/bad_gains.json "{\"kind\": \"uchosma\", \"n\": 2, \"k\": [5, 6, 7]}")
add_test(NAME cli.verify.bad_gains
         COMMAND ${_expect} 2 --absent ${_w}/bad_gains_out.json --stderr "bad_gains.json"
                 -- ${_v} ${_p}/robot_arm.toml --gains ${_w}/bad_gains.json --conditions-only --json ${_w}/bad_gains_out.json)
# --gains replaces the controller: the paper's structure with lambda = (6, 17) > (2 sqrt 8, 16) and
# Delta0 = 0.5 satisfies every condition, so the verdict turns to 0.
file(WRITE ${_w}/good_gains.json
  "{\"kind\": \"uchosma\", \"variant\": \"theorem\", \"n\": 2, \"alpha\": [0.3333333333333333, 0.5], \"k\": [5, 6], \"eta\": [1, 1], \"lambda\": [6, 17], \"mu\": [2, 4], \"delta0\": 0.5}")
add_test(NAME cli.verify.good_gains
         COMMAND ${_expect} 0 -- ${_v} ${_p}/robot_arm.toml --gains ${_w}/good_gains.json --conditions-only --quiet)
# The same gains under the printed Sec. 4.1 law: Theorem 1 does not cover it, so the conditions
# (which hold) are shown for reference and the verdict is 3, not 0.
file(WRITE ${_w}/printed_gains.json
  "{\"kind\": \"uchosma\", \"variant\": \"printed_4_1\", \"n\": 2, \"alpha\": [0.3333333333333333, 0.5], \"k\": [5, 6], \"eta\": [1, 1], \"lambda\": [6, 17], \"mu\": [2, 4], \"delta0\": 0.5}")
add_test(NAME cli.verify.not_covered
         COMMAND ${_expect} 3 --present ${_w}/printed.json --stderr "not covered: no analytic result covers loop x (variant"
                 -- ${_v} ${_p}/robot_arm.toml --gains ${_w}/printed_gains.json --conditions-only --quiet
                 --json ${_w}/printed.json)
add_test(NAME cli.verify.help COMMAND ${_expect} 0 -- ${_v} --help)
add_test(NAME cli.verify.negative_search_budget
         COMMAND ${_expect} 2 --absent ${_w}/negative_budget.json --stderr "--lemma1-evaluations: Value -1 not in range 0 to"
                 -- ${_v} ${UCHOSMA_CLI_TEST_DIR}/compare_tiny.toml --lemma1-evaluations -1 --json ${_w}/negative_budget.json)

# Comparison runs (README.md "Comparing controllers") on a tiny problem (compare_tiny.toml: 2 x 2
# grid, 8 s, a few seconds a run). check_compare.py runs the command and checks the exit code (1:
# Lemma 1's T_max is beaten), the summary lines, the --json file and report.json (one row per
# controller, in order, with its source and every metric: settling time, peak |u|, TV/s, max
# integral of u^2, estimate error, its own uniformity study with the top-level study's fields) and
# report.md's Comparison table.
set(_tiny ${UCHOSMA_CLI_TEST_DIR}/compare_tiny.toml)
set(_cmp ${UCHOSMA_CLI_TEST_DIR}/check_compare.py)
add_test(NAME cli.verify.compare.table_section
         COMMAND python3 ${_cmp} --exit 1 --rows "uchosma (problem)=problem,twisting=table,linear=registry example"
                 --json ${_w}/compare_table.json --out ${_w}/compare_table_report -- ${_v} ${_tiny} ${UCHOSMA_TEST_VERIFY_LIGHT})
add_test(NAME cli.verify.compare.option_replaces_kinds
         COMMAND python3 ${_cmp} --exit 1
                 --rows "uchosma (problem)=problem,nested_hosm=registry example,twisting=table,linear=registry example"
                 --json ${_w}/compare_option.json -- ${_v} ${_tiny} --compare nested_hosm,twisting,linear ${UCHOSMA_TEST_VERIFY_LIGHT})
file(WRITE ${_w}/compare_tuned.json
  "{\"kind\": \"uchosma\", \"variant\": \"theorem\", \"n\": 2, \"alpha\": [0.3333333333333333, 0.5], \"k\": [6, 7], \"eta\": [0.5, 0.5], \"lambda\": [4.4, 3], \"mu\": [1, 1], \"delta0\": 1}")
add_test(NAME cli.verify.compare.gains_adds_the_tuned_row
         COMMAND python3 ${_cmp} --exit 1 --tuned-k 6,7
                 --rows "uchosma (problem)=problem,uchosma (tuned)=tuned,linear=registry example"
                 --json ${_w}/compare_gains.json --out ${_w}/compare_gains_report
                 -- ${_v} ${_tiny} --compare linear --gains ${_w}/compare_tuned.json
                    ${UCHOSMA_TEST_VERIFY_LIGHT})
# Bad --compare lists: exit 2 before anything runs, the message names the entry, nothing written.
foreach(case
    "unknown_kind|linear,no_such_law|entry 2 ('no_such_law'): 'no_such_law' is neither a [compare.no_such_law] table"
    "no_example_for_order|uniform_sta|controller kind 'uniform_sta' has no example gains for a loop of order 2"
    "listed_twice|linear,twisting,linear|entry 3 ('linear'): listed twice"
    "empty_entry|linear,,twisting|entry 2 (''): empty name")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 list)
  list(GET parts 2 message)
  add_test(NAME cli.verify.compare.${name}
           COMMAND ${_expect} 2 --absent ${_w}/compare_${name}.json --absent ${_w}/compare_${name}_report
                   --stderr "--compare: " --stderr "${message}"
                   -- ${_v} ${_tiny} --compare ${list} --json ${_w}/compare_${name}.json --out ${_w}/compare_${name}_report)
endforeach()
add_test(NAME cli.verify.compare.conditions_only
         COMMAND ${_expect} 2 --absent ${_w}/compare_cond.json --stderr "--compare: needs the full verification"
                 -- ${_v} ${_tiny} --compare linear --conditions-only --json ${_w}/compare_cond.json)

get_property(_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS _tests)
  if(t MATCHES "^cli\\.verify")
    set_tests_properties(${t} PROPERTIES LABELS cli TIMEOUT 120)
  endif()
endforeach()
