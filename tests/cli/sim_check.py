#!/usr/bin/env python3
"""sim_check.py: runs uchosma-sim and checks what it did (tests/cli/sim.cmake).

  sim_check.py --exit CODE [--absent F]... [--stderr TEXT]... [--json F] [--runs N]
               [--status S] [--steps K] [--settled-before T] [--entered-late] [--csv F --header H]
               [--svg F]
               -- COMMAND...

Output files named by --absent/--json/--csv/--svg are removed first. Then: the exit code is CODE;
--absent files were not written; --json is an object (--runs 1) or a list of N objects with
exactly the documented fields (status, settling_time, entered_at, peak_u, total_variation,
integral_u2, itae, steps), settling_time a number iff status is "settled", entered_at null unless
the status is "not_settled" (then a time no later than the run's end), the metrics finite and >= 0;
--status / --steps / --settled-before / --entered-late (not_settled with an entry time)
check every run; --csv starts with the header line H and
has rows with as many cells; --svg is a non-empty SVG document.
"""
import argparse
import json
import math
import os
import subprocess
import sys

FIELDS = {"status", "settling_time", "entered_at", "peak_u", "total_variation", "integral_u2", "itae", "steps"}
STATUSES = {"settled", "not_settled", "diverged", "work_limit"}


def fail(msg):
    print("sim_check: " + msg, file=sys.stderr)
    sys.exit(1)


def check_run(i, r, a):
    if not isinstance(r, dict):
        fail(f"run {i}: not an object: {r!r}")
    if set(r) != FIELDS:
        fail(f"run {i}: fields {sorted(r)} != {sorted(FIELDS)}")
    if r["status"] not in STATUSES:
        fail(f"run {i}: status {r['status']!r}")
    ts = r["settling_time"]
    if (r["status"] == "settled") != (ts is not None):
        fail(f"run {i}: settling_time {ts!r} with status {r['status']}")
    entered = r["entered_at"]
    if entered is not None and (r["status"] != "not_settled" or not isinstance(entered, (int, float)) or entered < 0):
        fail(f"run {i}: entered_at {entered!r} with status {r['status']}")
    for k in ("peak_u", "total_variation", "integral_u2", "itae"):
        v = r[k]
        if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            fail(f"run {i}: {k} = {v!r} is not a finite number >= 0")
    if not isinstance(r["steps"], int) or r["steps"] < 1:
        fail(f"run {i}: steps = {r['steps']!r}")
    if a.status and r["status"] != a.status:
        fail(f"run {i}: status {r['status']}, expected {a.status}")
    if a.steps is not None and r["steps"] != a.steps:
        fail(f"run {i}: steps {r['steps']}, expected {a.steps}")
    if a.entered_late and not (r["status"] == "not_settled" and entered is not None):
        fail(f"run {i}: status {r['status']}, entered_at {entered!r}: expected a late entry")
    if a.settled_before is not None and not (ts is not None and 0 < ts < a.settled_before):
        fail(f"run {i}: settling_time {ts!r} not in (0, {a.settled_before})")


def main():
    argv = sys.argv[1:]
    if "--" not in argv:
        fail("usage: sim_check.py OPTIONS -- COMMAND...")
    cut = argv.index("--")
    p = argparse.ArgumentParser()
    p.add_argument("--exit", type=int, required=True)
    p.add_argument("--absent", action="append", default=[])
    p.add_argument("--stderr", action="append", default=[])
    p.add_argument("--json")
    p.add_argument("--runs", type=int, default=1)
    p.add_argument("--status")
    p.add_argument("--steps", type=int)
    p.add_argument("--settled-before", type=float)
    p.add_argument("--entered-late", action="store_true")
    p.add_argument("--csv")
    p.add_argument("--header")
    p.add_argument("--svg")
    a = p.parse_args(argv[:cut])
    cmd = argv[cut + 1:]
    for f in a.absent + [x for x in (a.json, a.csv, a.svg) if x]:
        if os.path.exists(f):
            os.remove(f)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    where = f"\n--- command: {' '.join(cmd)}\n--- stderr:\n{proc.stderr}"
    if proc.returncode != a.exit:
        fail(f"exit code {proc.returncode}, expected {a.exit}{where}")
    for t in a.stderr:
        if t not in proc.stderr:
            fail(f"stderr lacks {t!r}{where}")
    for f in a.absent:
        if os.path.exists(f):
            fail(f"{f} was written{where}")
    if a.exit == 2 and proc.stdout.strip():
        fail(f"bad input printed results on stdout: {proc.stdout!r}")
    if a.json:
        with open(a.json) as fh:
            doc = json.load(fh)
        runs = [doc] if a.runs == 1 else doc
        if a.runs == 1 and not isinstance(doc, dict):
            fail(f"{a.json}: one initial condition must give one object")
        if a.runs > 1 and (not isinstance(doc, list) or len(doc) != a.runs):
            fail(f"{a.json}: expected a list of {a.runs} objects")
        for i, r in enumerate(runs):
            check_run(i, r, a)
    if a.csv:
        with open(a.csv) as fh:
            lines = fh.read().splitlines()
        if not lines or lines[0] != a.header:
            fail(f"{a.csv}: header {lines[:1]!r}, expected {a.header!r}")
        if len(lines) < 2:
            fail(f"{a.csv}: no rows")
        n = len(a.header.split(","))
        for k, line in enumerate(lines[1:], 2):
            if len(line.split(",")) != n:
                fail(f"{a.csv}:{k}: {len(line.split(','))} cells, expected {n}")
    if a.svg:
        with open(a.svg, errors="replace") as fh:
            text = fh.read()
        if "<svg" not in text or "</svg>" not in text:
            fail(f"{a.svg}: not an SVG document ({len(text)} characters)")


if __name__ == "__main__":
    main()
