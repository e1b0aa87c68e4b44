#!/usr/bin/env python3
"""Runs `uchosma-verify ... --json FILE [--out DIR]` on a comparison run and checks its exit code,
the terminal summary, report.json / the --json file and report.md: one comparison row per
controller, in order, with its source and every metric (worst settling time, peak |u|,
chattering = total variation per second, max integral of u^2, disturbance-estimate error) and
its own uniformity study (the top-level "uniformity" object's fields; the verified row's is it).

usage: check_compare.py --exit CODE --rows LABEL=SOURCE,... --json FILE [--out DIR]
                        [--tuned-k K1,K2,...] -- COMMAND...
(--json/--out are appended to COMMAND.)"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("--exit", type=int, required=True)
ap.add_argument("--rows", required=True)
ap.add_argument("--json", required=True)
ap.add_argument("--out")
ap.add_argument("--tuned-k")
ap.add_argument("command", nargs=argparse.REMAINDER)
a = ap.parse_args()
cmd = a.command[1:] if a.command and a.command[0] == "--" else a.command
cmd = cmd + ["--json", a.json] + (["--out", a.out] if a.out else [])
if os.path.exists(a.json):
    os.remove(a.json)
if a.out and os.path.isdir(a.out):
    shutil.rmtree(a.out)
p = subprocess.run(cmd, capture_output=True, text=True)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


check(p.returncode == a.exit, f"exit code {p.returncode}, expected {a.exit}")
want = [tuple(x.split("=", 1)) for x in a.rows.split(",")]

documents = []
if os.path.exists(a.json):
    documents.append(("--json", json.load(open(a.json))))
else:
    failures.append(f"{a.json} not written")
if a.out:
    rj = os.path.join(a.out, "report.json")
    if os.path.exists(rj):
        documents.append(("report.json", json.load(open(rj))))
    else:
        failures.append(f"{rj} not written")

metrics = ["settling_time", "status", "peak_u", "max_total_variation_rate", "max_integral_u2",
           "disturbance_error_after_settling", "settled_fraction", "cases", "continuous"]
for name, j in documents:
    rows = j.get("comparison", {}).get("rows", [])
    got = [(r.get("label"), r.get("source")) for r in rows]
    check(got == want, f"{name}: rows {got}, expected {want}")
    for r in rows:
        lab = r.get("label")
        check("error" not in r, f"{name}: row {lab} could not run: {r.get('error')}")
        for k in metrics:
            check(k in r, f"{name}: row {lab} lacks {k}")
        for k in ["peak_u", "max_total_variation_rate", "max_integral_u2"]:
            v = r.get(k)
            check(isinstance(v, (int, float)) and math.isfinite(v) and v > 0, f"{name}: row {lab}: {k} = {v}")
        st = r.get("settling_time")
        if r.get("status") == "settled":
            check(isinstance(st, (int, float)) and 0 < st <= 8.0, f"{name}: row {lab}: settling_time {st}")
        else:
            check(st is None, f"{name}: row {lab}: settling_time {st} but status {r.get('status')}")
        de = r.get("disturbance_error_after_settling")
        if r.get("has_estimate") and r.get("status") == "settled":
            check(isinstance(de, (int, float)) and de >= 0, f"{name}: row {lab}: estimate error {de}")
        if not r.get("has_estimate"):
            check(de is None, f"{name}: row {lab}: estimate error {de} without an estimate")
        kind = (r.get("controllers") or [{}])[0].get("kind")
        check(r.get("continuous") is (kind not in ("twisting", "nested_hosm", "quasi_continuous")),
              f"{name}: row {lab} ({kind}): continuous = {r.get('continuous')}")
        # Every row's own uniformity study, the same object as the top-level one (README.md
        # "Comparing controllers"); the verified controllers' row carries the top-level study.
        us, top = r.get("uniformity"), j.get("uniformity")
        check(isinstance(us, dict) and us.get("verdict") in ("uniform", "grows", "inconclusive"),
              f"{name}: row {lab}: uniformity {us}")
        if isinstance(us, dict) and isinstance(top, dict):
            check(set(us) == set(top), f"{name}: row {lab}: uniformity keys {sorted(us)} != {sorted(top)}")
            check(us.get("radii") == top.get("radii")[:len(us.get("radii") or [])] or
                  top.get("radii") == us.get("radii")[:len(top.get("radii") or [])],
                  f"{name}: row {lab}: radii {us.get('radii')} are not the study's {top.get('radii')}")
            verified = r.get("source") == ("tuned" if a.tuned_k else "problem")
            check(not verified or us == top, f"{name}: row {lab} (the verified controllers) has another study")
    # The problem's own row: UCHOSMA on this problem settles everywhere and estimates d.
    if rows:
        u = rows[0]
        check(u.get("status") == "settled" and u.get("settled_fraction") == 1.0,
              f"{name}: problem row status {u.get('status')} / {u.get('settled_fraction')}")
        check(u.get("has_estimate") is True, f"{name}: problem row has no estimate")
    if a.tuned_k:
        k = [float(x) for x in a.tuned_k.split(",")]
        tuned = [r for r in rows if r.get("source") == "tuned"]
        check(len(tuned) == 1 and tuned[0]["controllers"][0].get("k") == k,
              f"{name}: tuned row {tuned[:1]} should have k = {k}")
        check(rows[0]["controllers"][0].get("k") != k, f"{name}: the problem row has the tuned k")

# The terminal summary: one line per row, after the "comparison" heading.
out = p.stdout
if "--quiet" not in cmd:
    check("comparison (grid + ics" in out, "summary lacks the comparison heading")
    lines = out[out.find("comparison (grid + ics"):].splitlines()[1:1 + len(want)]
    for (label, source), line in zip(want, lines):
        check(line.strip().startswith(label), f"summary line {line!r} is not row {label}")
        check("peak |u|" in line and "TV/s" in line, f"summary line {line!r} lacks the metrics")
        check((source == "registry example") == ("registry example gains" in line), f"summary line {line!r}: source")

# report.md: the Comparison table with one line per row.
if a.out:
    md = open(os.path.join(a.out, "report.md")).read() if os.path.exists(os.path.join(a.out, "report.md")) else ""
    check("## Comparison" in md, "report.md lacks the Comparison section")
    table = [l for l in md[md.find("## Comparison"):].splitlines() if l.startswith("| ")][1:]
    check([l.split("|")[1].strip() for l in table[:len(want)]] == [w[0] for w in want],
          f"report.md table rows {[l.split('|')[1].strip() for l in table]}")
    check(os.path.exists(os.path.join(a.out, "comparison.svg")), "comparison.svg not written")

if failures:
    print("check_compare.py: " + "\n  ".join(failures), file=sys.stderr)
    print("--- command: " + " ".join(cmd) + "\n--- stdout:\n" + p.stdout + "--- stderr:\n" + p.stderr, file=sys.stderr)
    sys.exit(1)
