#!/usr/bin/env python3
"""uchosma-tune --start (tests/cli/tune.cmake): a run started from an earlier run's gains.json
starts where that run ended, and --resume refuses a checkpoint whose start gains differ.

Usage: tune_start.py TUNE PROBLEM WORKDIR

The problem's tuning step is forced to its own step (--tune-step), so the second run's start scan
and the first run's acceptance scan simulate the same gains with the same step on the same grid:
their worst-case settling times and peaks must agree (up to the JSON round trip of the gains and
the search space's clamp/log maps, far below one step).
"""
import json
import os
import shutil
import subprocess
import sys

tune, problem, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
step = "1e-3"  # tests/tuner/tiny.toml's [simulation] step
common = ["--threads", "1", "--seed", "3", "--verify", "conditions", "--quiet", "--tune-step", step]


def run(args, expect):
    p = subprocess.run([tune, problem] + args + common, capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p.stderr


def summary(d):
    with open(os.path.join(work, d, "summary.json")) as f:
        return json.load(f)


failures = []
run(["--budget", "25", "--out", os.path.join(work, "first")], 0)
first = summary("first")
gains = os.path.join(work, "first", "gains.json")
run(["--budget", "8", "--out", os.path.join(work, "second"), "--start", gains], 0)
second = summary("second")

a, b = first["tuned_full"], second["start_full"]
if first["check_step"] != second["tune_step"]:
    failures.append(f"steps differ: {first['check_step']} vs {second['tune_step']}")
if abs(a["worst_settling_time"] - b["worst_settling_time"]) > 1e-9:
    failures.append(f"second run's start worst {b['worst_settling_time']} != first run's result {a['worst_settling_time']}")
if abs(a["peak_u"] - b["peak_u"]) > 1e-9 * max(1.0, abs(a["peak_u"])):
    failures.append(f"second run's start peak {b['peak_u']} != first run's result {a['peak_u']}")
# The paper-gains start of the first run is a different point: the second run must not have
# started there (its start is the first run's result, which is better on this problem).
if not first["tuned_full"]["objective"] < first["start_full"]["objective"]:
    failures.append("the first run did not improve on its start; the test cannot tell the starts apart")
if abs(second["start_full"]["objective"] - first["start_full"]["objective"]) < 1e-12:
    failures.append("the second run started from the problem's [controller], not from --start")
# Never worse than the start.
if second["tuned_full"]["objective"] > second["start_full"]["objective"] + 1e-12:
    failures.append("the second run ended worse than its start")

# --resume with other start gains (the problem's [controller]) is refused, naming the reason.
err = run(["--budget", "8", "--out", os.path.join(work, "second"), "--resume"], 2)
if "start gains differ" not in err:
    failures.append(f"--resume with other start gains: stderr lacks 'start gains differ':\n{err}")
# ... and with the same --start it resumes (the run was complete: it ends where it ended).
run(["--budget", "8", "--out", os.path.join(work, "second"), "--resume", "--start", gains], 0)
if summary("second")["tuned_full"] != second["tuned_full"]:
    failures.append("resuming the complete run with the same --start changed its result")
# A --start file that is not a gains file: exit 2, the file named.
bad = os.path.join(work, "bad.json")
with open(bad, "w") as f:
    f.write('{"kind": "uchosma"}\n')
err = run(["--budget", "8", "--out", os.path.join(work, "bad"), "--start", bad], 2)
if "bad.json" not in err:
    failures.append(f"bad --start file: stderr does not name it:\n{err}")

if failures:
    sys.exit("\n".join(failures))
print("tune --start: ok")
