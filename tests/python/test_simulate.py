"""uchosma.simulate: numpy arrays of the right shape and dtype, and invariants of the trajectory
(the time grid is the step's, e at t = 0 is the initial condition passed, the settling time is
where max_i |e_i| stays within ε), the metrics agreeing with the trajectory they come from."""
import tomllib

import numpy as np
import pytest

import uchosma
from conftest import SOURCE


def test_robot_arm_arrays_and_invariants():
    problem = uchosma.load_problem(SOURCE / "problems" / "robot_arm.toml")
    ic = [0.7, -0.4]
    r = uchosma.simulate(problem, ic, horizon=2.0)
    n = len(r["t"])
    assert r["steps"] + 1 == n  # every step recorded, t = 0 included
    for key, width in [("e", 2), ("x", problem.state_dim), ("u", 1), ("sigma", 1), ("disturbance", 1),
                       ("disturbance_estimate", 1)]:
        assert r[key].dtype == np.float64 and r[key].shape == (n, width), key
    assert r["t"].dtype == np.float64 and r["t"].shape == (n,)
    h = problem.step
    assert r["t"][0] == 0.0
    assert np.all(np.diff(r["t"]) > 0)
    np.testing.assert_allclose(np.diff(r["t"]), h, rtol=1e-9)
    np.testing.assert_allclose(r["t"][-1], 2.0, rtol=1e-9)
    assert r["e"][0].tolist() == ic
    # peak |u| is the largest |u| of the (full-step) trajectory
    assert r["peak_u"] == pytest.approx(np.abs(r["u"]).max(), rel=1e-12)


def test_settling_time_is_where_the_trajectory_stays_in_the_ball():
    problem = uchosma.load_problem(SOURCE / "tests" / "tuner" / "tiny.toml")
    r = uchosma.simulate(problem, [1.5, -1.0])
    assert r["status"] == "settled"
    ts = r["settling_time"]
    dist = np.abs(r["e"]).max(axis=1)
    after = r["t"] >= ts - 1e-12
    assert np.all(dist[after] <= problem.eps)
    assert dist[~after][-1] > problem.eps  # the last sample before t_s is outside the ball


def test_output_rate_decimates():
    problem = uchosma.load_problem(SOURCE / "tests" / "tuner" / "tiny.toml")
    full = uchosma.simulate(problem, [1.0, 0.5], horizon=1.0)
    coarse = uchosma.simulate(problem, [1.0, 0.5], horizon=1.0, output_rate=100.0)
    assert len(coarse["t"]) < len(full["t"])
    np.testing.assert_allclose(np.diff(coarse["t"]), 0.01, rtol=1e-6)
    # the same run: the decimated samples are samples of the full trajectory
    index = np.searchsorted(full["t"], coarse["t"] - 1e-12)
    np.testing.assert_array_equal(full["e"][index], coarse["e"])
    assert full["peak_u"] == coarse["peak_u"]


def test_a_wrong_initial_condition_raises():
    problem = uchosma.load_problem(SOURCE / "tests" / "tuner" / "tiny.toml")
    with pytest.raises(ValueError):
        uchosma.simulate(problem, [1.0, 2.0, 3.0])


def test_a_state_space_plant_has_chain_and_physical_widths():
    # y = x1 of x1' = x2, x2' = -x1 + z + u, z' = -z: relative degree 2 < dim x = 3 (z is the
    # internal state), so e has r = 2 columns and x has 3.
    with open(SOURCE / "tests" / "tuner" / "tiny.toml", "rb") as f:
        values = tomllib.load(f)
    values["plant"] = {"kind": "state_space", "states": ["x1", "x2", "z"], "f": ["x2", "-x1 + z", "-z"],
                       "g": ["0", "1", "0"], "output": "x1"}
    values["scenario"]["ic_box"] = [[-1.0, 1.0], [-1.0, 1.0], [-0.5, 0.5]]
    values["scenario"]["grid"] = [2, 2, 2]
    problem = uchosma.problem_from_dict(values)
    r = uchosma.simulate(problem, [0.5, 0.0, 0.25], horizon=0.5)
    n = len(r["t"])
    assert r["e"].shape == (n, 2)
    assert r["x"].shape == (n, 3)
    assert r["e"][0].tolist() == [0.5, 0.0]  # e = (h, L_f h) = (x1, x2) with r = 0
    assert r["x"][0].tolist() == [0.5, 0.0, 0.25]
    # z' = -z whatever u does: the internal state decays as e^{-t}
    np.testing.assert_allclose(r["x"][-1][2], 0.25 * np.exp(-r["t"][-1]), rtol=1e-3)
