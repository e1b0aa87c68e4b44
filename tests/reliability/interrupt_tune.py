#!/usr/bin/env python3
"""Interruption (README.md "Reliability"): SIGINT, SIGTERM and SIGKILL sent to uchosma-tune at
random (seeded) moments. After every interruption the checkpoint and gains files that exist are
complete JSON and the gains are loadable (uchosma-verify --gains --conditions-only does not answer
"bad input"), SIGINT/SIGTERM end with exit 130 (or a normal exit if the run finished first), and
`--resume` (or a fresh run, when SIGKILL came before the first checkpoint) finishes with the same
gains.json and exit code as an uninterrupted run.

usage: interrupt_tune.py TUNE VERIFY PROBLEM WORKDIR [TRIALS_PER_SIGNAL]"""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

tune, verify, problem, work = sys.argv[1:5]
trials = int(sys.argv[5]) if len(sys.argv) > 5 else 2
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
ARGS = ["--budget", "200", "--seed", "3", "--threads", "2", "--verify", "conditions", "--quiet"]


def cmd(out, resume=False):
    return [tune, problem, "--out", out] + ARGS + (["--resume"] if resume else [])


def loadable(out, failures, label):
    for name in ("checkpoint.json", "gains.json", "summary.json"):
        path = os.path.join(out, name)
        if not os.path.exists(path):
            continue
        try:
            with open(path, encoding="utf-8") as fh:
                json.load(fh)
        except ValueError as e:
            failures.append(f"{label}: {name} is not complete JSON: {e}")
    gains = os.path.join(out, "gains.json")
    if os.path.exists(gains):
        p = subprocess.run([verify, problem, "--gains", gains, "--conditions-only", "--quiet"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=120)
        if p.returncode not in (0, 1):
            failures.append(f"{label}: gains.json not loadable (exit {p.returncode}): "
                            f"{p.stderr.decode()[:300]}")


ref = os.path.join(work, "reference")
t0 = time.monotonic()
ref_rc = subprocess.run(cmd(ref), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                        timeout=1200).returncode
ref_time = time.monotonic() - t0
ref_gains = open(os.path.join(ref, "gains.json"), "rb").read()
print(f"reference: exit {ref_rc} in {ref_time:.1f} s")

# A signal before the program has loaded its libraries and installed its handlers gets the
# system's default action (killed by SIGINT), which no program can change: the moments are drawn
# after twice the slowest of three start-ups (`--help`: the same loading and static set-up).
startup = 0.0
for _ in range(3):
    t1 = time.monotonic()
    subprocess.run([tune, "--help"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)
    startup = max(startup, time.monotonic() - t1)
print(f"start-up (--help): {startup:.2f} s at most")

rng = random.Random(20261213)
failures = []
for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
    for k in range(trials):
        label = f"{sig.name}#{k}"
        out = os.path.join(work, label)
        delay = 2.0 * startup + rng.uniform(0.05, 0.9) * ref_time
        p = subprocess.Popen(cmd(out), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(delay)
        finished_first = p.poll() is not None
        if not finished_first:
            p.send_signal(sig)
        _, err = p.communicate(timeout=600)
        rc = p.returncode
        if finished_first:
            note = f"finished before the signal (exit {rc})"
        elif sig == signal.SIGKILL:
            note = f"killed (exit {rc})"
            if rc != -signal.SIGKILL and rc not in (0, 1, 3):
                failures.append(f"{label}: exit {rc} after SIGKILL")
        else:
            note = f"exit {rc}"
            if rc not in (130, 0, 1, 3):
                failures.append(f"{label}: exit {rc} after {sig.name}, expected 130: {err.decode()[:300]}")
        loadable(out, failures, label)
        has_cp = os.path.exists(os.path.join(out, "checkpoint.json"))
        again = subprocess.run(cmd(out, resume=has_cp), stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, timeout=1200)
        if again.returncode != ref_rc:
            failures.append(f"{label}: {'--resume' if has_cp else 'rerun'} exit {again.returncode}, "
                            f"uninterrupted {ref_rc}: {again.stderr.decode()[:300]}")
        gains = os.path.join(out, "gains.json")
        if not os.path.exists(gains) or open(gains, "rb").read() != ref_gains:
            failures.append(f"{label}: gains.json after {'--resume' if has_cp else 'rerun'} differs "
                            "from the uninterrupted run's")
        loadable(out, failures, label + " resumed")
        print(f"{label}: signal after {delay:.2f} s: {note}; checkpoint {'yes' if has_cp else 'no'}; "
              f"{'--resume' if has_cp else 'rerun'} exit {again.returncode}")
for f in failures:
    print("FAIL: " + f)
sys.exit(1 if failures else 0)
