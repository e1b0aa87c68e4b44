"""A tune stopped by KeyboardInterrupt (raised by the callback, or SIGINT from a timer thread)
or by its callback's True ends "interrupted" with its best gains so far, as SIGINT ends
uchosma-tune; the callback sees the progress; the GIL is released while the library runs."""
import os
import signal
import threading
import time

import pytest

import uchosma
from conftest import SOURCE

BUDGET = 400  # far more than the tests let run


def problem():
    return uchosma.load_problem(SOURCE / "tests" / "tuner" / "tiny.toml")


def check_interrupted(result, at_least):
    assert result["termination"] == "interrupted"
    assert at_least <= result["evaluations"] < BUDGET
    assert result["gains"] is not None and result["gains"]["kind"] == "uchosma"
    assert len(result["theta"]) > 0


def test_the_callback_sees_every_evaluation_and_raising_stops():
    seen = []

    def callback(p):
        seen.append(p["evaluations"])
        if p["evaluations"] == 5:
            raise KeyboardInterrupt

    result = uchosma.tune(problem(), budget=BUDGET, threads=1, callback=callback)
    check_interrupted(result, 5)
    assert seen == list(range(1, 6))
    assert result["evaluations"] == 5


def test_returning_true_stops():
    result = uchosma.tune(problem(), budget=BUDGET, threads=1, callback=lambda p: p["evaluations"] >= 3)
    check_interrupted(result, 3)


def test_sigint_from_a_timer_thread_stops(tmp_path):
    # the default SIGINT handler raises KeyboardInterrupt; the module checks for it between
    # evaluations (PyErr_CheckSignals) and the tune returns instead of raising
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        result = uchosma.tune(problem(), budget=BUDGET, threads=1, out_dir=tmp_path)
    finally:
        timer.cancel()
    check_interrupted(result, 1)
    # the folder as uchosma-tune leaves it after SIGINT: best gains, checkpoint, summary
    for name in ["gains.json", "checkpoint.json", "summary.json", "history.csv"]:
        assert (tmp_path / name).stat().st_size > 0, name
    resumed = uchosma.tune(problem(), budget=BUDGET, threads=1, resume=tmp_path / "checkpoint.json",
                           callback=lambda p: p["evaluations"] >= result["evaluations"] + 2)
    assert resumed["evaluations"] == result["evaluations"] + 2  # it went on from the checkpoint


def test_another_exception_is_raised_again():
    def callback(p):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        uchosma.tune(problem(), budget=BUDGET, threads=1, callback=callback)


def test_verify_stops_and_says_interrupted():
    calls = []

    def callback(p):
        calls.append(p["stage"])
        return p["stage"] != "conditions"

    report = uchosma.verify(problem(), threads=1, callback=callback)
    assert report["interrupted"] is True and report["verdict"] == "inconclusive"
    assert calls[0] == "conditions"


def test_the_gil_is_released_while_simulating():
    # a ticker thread gets the GIL only while the library runs without it: with the GIL held
    # through the whole simulation it could not tick during the call
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.002)

    arm = uchosma.load_problem(SOURCE / "problems" / "robot_arm.toml")
    thread = threading.Thread(target=ticker)
    thread.start()
    try:
        t0 = time.monotonic()
        uchosma.simulate(arm, [0.7, -0.4], horizon=20.0, output_rate=10.0)
        t1 = time.monotonic()
    finally:
        stop.set()
        thread.join()
    assert t1 - t0 > 0.05, "the simulation is too short to tell"
    assert len([t for t in ticks if t0 < t < t1]) >= 5
