#!/usr/bin/env python3
"""Determinism (README.md "Reliability"): the same problem and seed give byte-identical results for
any thread count. uchosma-verify (full verification) --json with --threads 1 and 2 must agree
everywhere but the "timing" key; uchosma-sim's --json and --csv over the problem's ics must be
byte-identical.

usage: determinism.py VERIFY SIM PROBLEM WORKDIR [VERIFY_OPTION...]
(the options are added to both uchosma-verify runs: lighter searches under the sanitizers)"""
import json
import os
import shutil
import subprocess
import sys

verify, sim, problem, work = sys.argv[1:5]
verify_options = sys.argv[5:]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def strip_timing(v):
    if isinstance(v, dict):
        return {k: strip_timing(x) for k, x in v.items() if k != "timing"}
    if isinstance(v, list):
        return [strip_timing(x) for x in v]
    return v


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=600)
    if p.returncode not in (0, 1, 3):
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr.decode()}")
    return p.returncode


failures = []
texts = {}
codes = {}
for threads in (1, 2):
    out = os.path.join(work, f"verify_{threads}.json")
    codes[threads] = run([verify, problem, "--quiet", "--seed", "7", "--threads", str(threads),
                          "--json", out] + verify_options)
    with open(out, encoding="utf-8") as fh:
        j = json.load(fh)
    if "timing" not in json.dumps(j):
        print("note: no timing key in the verifier's JSON")
    texts[threads] = json.dumps(strip_timing(j), indent=1)
if codes[1] != codes[2]:
    failures.append(f"uchosma-verify exit codes differ: {codes}")
if texts[1] != texts[2]:
    a, b = texts[1].splitlines(), texts[2].splitlines()
    diff = [f"  {x!r} vs {y!r}" for x, y in zip(a, b) if x != y][:10]
    failures.append("uchosma-verify JSON differs between --threads 1 and 2:\n" + "\n".join(diff))
else:
    print(f"uchosma-verify: --threads 1 and 2 agree ({len(texts[1])} bytes without timing)")

raw = {}
for threads in (1, 2):
    js, csv = (os.path.join(work, f"sim_{threads}.{e}") for e in ("json", "csv"))
    run([sim, problem, "--quiet", "--threads", str(threads), "--json", js, "--csv", csv,
         "--rate", "100"])
    raw[threads] = (open(js, "rb").read(), open(csv, "rb").read())
for i, what in enumerate(("--json", "--csv")):
    if raw[1][i] != raw[2][i]:
        failures.append(f"uchosma-sim {what} differs between --threads 1 and 2")
    else:
        print(f"uchosma-sim {what}: --threads 1 and 2 byte-identical ({len(raw[1][i])} bytes)")
if len(json.loads(raw[1][0])) < 2:
    failures.append("uchosma-sim ran fewer than 2 initial conditions: nothing to compare")

for f in failures:
    print("FAIL: " + f)
sys.exit(1 if failures else 0)
