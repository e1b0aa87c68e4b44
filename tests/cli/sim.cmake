# uchosma-sim on the shipped problems (reduced horizons): exit codes (0 success, 2 bad input with
# nothing written), the JSON metrics' fields, the CSV header, the SVG plot. tests/cli/sim_check.py
# runs the tool and checks its outputs.
set(_sim $<TARGET_FILE:uchosma-sim>)
set(_check python3 ${UCHOSMA_CLI_TEST_DIR}/sim_check.py)
set(_p ${PROJECT_SOURCE_DIR}/problems)
set(_w ${CMAKE_CURRENT_BINARY_DIR}/sim_work)
file(MAKE_DIRECTORY ${_w})

# One IC: an object; 0.5 s at h = 1e-3 is 500 steps, too short to settle from (-100, -30).
add_test(NAME cli.sim.json_one_ic
         COMMAND ${_check} --exit 0 --json ${_w}/arm.json --status not_settled --steps 500
                 -- ${_sim} ${_p}/robot_arm.toml --ic -100,-30 --horizon 0.5 --step 1e-3
                    --json ${_w}/arm.json --quiet)
# The problem's two ics: a list of two objects.
add_test(NAME cli.sim.json_problem_ics
         COMMAND ${_check} --exit 0 --json ${_w}/arm_ics.json --runs 2 --steps 500
                 -- ${_sim} ${_p}/robot_arm.toml --horizon 0.5 --step 1e-3 --method euler
                    --json ${_w}/arm_ics.json --quiet)
# A run that settles: the uniform STA from (0, 5) settles well inside 10 s.
add_test(NAME cli.sim.json_settled
         COMMAND ${_check} --exit 0 --json ${_w}/sta.json --status settled --steps 10000
                 --settled-before 10
                 -- ${_sim} ${_p}/uniform_sta.toml --step 1e-3 --json ${_w}/sta.json --quiet)
# The car (order 3) through JSON and CSV at once.
add_test(NAME cli.sim.car_outputs
         COMMAND ${_check} --exit 0 --json ${_w}/car.json --steps 200
                 --csv ${_w}/car.csv --header "ic,t,e1,e2,e3,x1,x2,x3,x4,u1,sigma_x,disturbance_x,estimate_x"
                 -- ${_sim} ${_p}/car.toml --horizon 0.2 --step 1e-3 --json ${_w}/car.json
                    --csv ${_w}/car.csv --quiet)
add_test(NAME cli.sim.csv_header
         COMMAND ${_check} --exit 0 --csv ${_w}/arm.csv
                 --header "ic,t,e1,e2,x1,x2,u1,sigma_x,disturbance_x,estimate_x"
                 -- ${_sim} ${_p}/robot_arm.toml --ic -100,-30 --horizon 0.2 --step 1e-3 --rate 100
                    --csv ${_w}/arm.csv --quiet)
# A state_space plant: initial conditions over its states, the CSV shows the chain coordinates
# (e1..e3, the relative degree) and the physical state under the file's state names.
add_test(NAME cli.sim.state_space_csv
         COMMAND ${_check} --exit 0 --csv ${_w}/pendulum.csv
                 --header "ic,t,e1,e2,e3,theta,omega,i,u1,sigma_x,disturbance_x,estimate_x"
                 -- ${_sim} ${_p}/pendulum_motor.toml --ic 0.2,0,0 --horizon 0.2 --step 1e-3 --rate 100
                    --csv ${_w}/pendulum.csv --quiet)
add_test(NAME cli.sim.plot_svg
         COMMAND ${_check} --exit 0 --svg ${_w}/arm.svg
                 -- ${_sim} ${_p}/robot_arm.toml --horizon 0.2 --step 1e-3 --rate 100
                    --plot ${_w}/arm.svg --quiet)

# Bad input: exit 2, a message, nothing written (not even the outputs that could have been).
add_test(NAME cli.sim.bad_problem_file
         COMMAND ${_check} --exit 2 --stderr "controller.lamda"
                 --absent ${_w}/bad.json --absent ${_w}/bad.csv
                 -- ${_sim} ${UCHOSMA_TESTS_DIR}/problem/bad/unknown_key_controller.toml
                    --json ${_w}/bad.json --csv ${_w}/bad.csv)
add_test(NAME cli.sim.missing_problem_file
         COMMAND ${_check} --exit 2 --absent ${_w}/missing.json
                 -- ${_sim} ${_w}/no_such_problem.toml --json ${_w}/missing.json)
add_test(NAME cli.sim.bad_ic_length
         COMMAND ${_check} --exit 2 --stderr "initial condition has 3 entries"
                 --absent ${_w}/ic3.json --absent ${_w}/ic3.svg
                 -- ${_sim} ${_p}/robot_arm.toml --ic 1,2,3 --horizon 0.2 --json ${_w}/ic3.json
                    --plot ${_w}/ic3.svg)
add_test(NAME cli.sim.bad_ic_number
         COMMAND ${_check} --exit 2 "--stderr=--ic:" --absent ${_w}/icx.json
                 -- ${_sim} ${_p}/robot_arm.toml --ic 1,abc --horizon 0.2 --json ${_w}/icx.json)
add_test(NAME cli.sim.unreachable_ic
         COMMAND ${_check} --exit 2 --stderr "not reachable" --absent ${_w}/car_bad.json
                 -- ${_sim} ${_p}/car.toml --ic 0,20,0 --horizon 0.2 --json ${_w}/car_bad.json)
add_test(NAME cli.sim.unknown_option
         COMMAND ${_check} --exit 2 --absent ${_w}/opt.json
                 -- ${_sim} ${_p}/robot_arm.toml --frobnicate --json ${_w}/opt.json)
add_test(NAME cli.sim.bad_method
         COMMAND ${_check} --exit 2 "--stderr=--method:" --absent ${_w}/method.json
                 -- ${_sim} ${_p}/robot_arm.toml --method rk4 --json ${_w}/method.json)
add_test(NAME cli.sim.bad_plot_extension
         COMMAND ${_check} --exit 2 "--stderr=--plot:" --absent ${_w}/plot.pdf
                 -- ${_sim} ${_p}/robot_arm.toml --horizon 0.2 --plot ${_w}/plot.pdf)

# A run that enters the ball too late to be confirmed (the paper's car start enters it at 19.4 s of
# the 20 s horizon, inside the 1 s dwell): not_settled with its entry time in the JSON.
add_test(NAME cli.sim.entered_too_late
         COMMAND ${_check} --exit 0 --json ${_w}/car_late.json --entered-late
                 -- ${_sim} ${_p}/car.toml --step 2e-4 --json ${_w}/car_late.json --quiet)

get_property(_sim_tests DIRECTORY PROPERTY TESTS)
list(FILTER _sim_tests INCLUDE REGEX "^cli\\.sim\\.")
set_tests_properties(${_sim_tests} PROPERTIES LABELS cli TIMEOUT 120)
