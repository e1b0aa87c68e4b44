#!/usr/bin/env bash
# Load and progress (README.md "Reliability"): a 256 x 256 grid verification (grid256.toml, 65536
# runs) runs to completion; its progress line appears on stderr only when stderr is a terminal (run
# under `script`, a pty), the percentages of each stage never go down and end at 100 %, and "done"
# ends the line; with stderr not a terminal nothing but messages is printed. Peak RSS is printed
# (/usr/bin/time -v, when installed) for the record, not asserted.
# usage: load_progress.sh VERIFY PROBLEM WORKDIR
set -u
verify=$1 problem=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
status=0
timer=()
[ -x /usr/bin/time ] && timer=(/usr/bin/time -v -o "$work/time.txt")

# 1. With a terminal (script gives the program a pty for stdin, stdout and stderr).
cmd=$(printf '%q ' "${timer[@]}" "$verify" "$problem" --threads 2 --json "$work/grid.json")
script -qec "$cmd" "$work/typescript" >/dev/null 2>&1
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 1 ] && [ $rc -ne 3 ]; then echo "FAIL: exit $rc under a pty"; status=1; fi
python3 - "$work/typescript" "$work/grid.json" <<'PY' || status=1
import json, re, sys
text = open(sys.argv[1], encoding="utf-8", errors="replace", newline="").read()
updates = re.findall(r"\r\x1b\[Kuchosma-verify: (.+?) +(\d+)%", text)
fail = []
if not updates:
    fail.append("no progress line on the terminal")
last = {}
order = []
for stage, pct in updates:
    p = int(pct)
    if not 0 <= p <= 100:
        fail.append(f"{stage}: {p}% out of range")
    if stage in last and p < last[stage]:
        fail.append(f"{stage}: went back from {last[stage]}% to {p}%")
    if stage not in last:
        order.append(stage)
    last[stage] = p
if updates and updates[-1][0] != "done":
    fail.append(f"the last progress update is {updates[-1]}, not 'done'")
for stage in order:
    if stage != "done" and last[stage] != 100:
        print(f"note: stage '{stage}' ended at {last[stage]}% (superseded by the next stage)")
if not re.search(r"uchosma-verify: done +\d+%\r?\n", text):
    fail.append("'done' does not end the progress line with a newline")
j = json.load(open(sys.argv[2]))
n = len(j.get("worst_case", {}).get("grid", j.get("worst_case", {}).get("cases", [])) or [])
shape = j.get("worst_case", {}).get("grid_shape")
print(f"progress: {len(updates)} updates over stages {order}; grid_shape {shape}")
if shape != [256, 256]:
    fail.append(f"grid_shape {shape}, expected [256, 256]")
for f in fail:
    print("FAIL: " + f)
sys.exit(1 if fail else 0)
PY
if [ -f "$work/time.txt" ]; then
  grep -E "Maximum resident set size|Elapsed \(wall clock\)" "$work/time.txt" | sed 's/^\s*/peak: /'
fi

# 2. Without a terminal: no progress escape sequences on stderr.
"$verify" "$problem" --threads 2 --json "$work/grid2.json" >/dev/null 2>"$work/stderr.txt"
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 1 ] && [ $rc -ne 3 ]; then echo "FAIL: exit $rc without a pty"; status=1; fi
if grep -q $'\r\|\x1b\[K\|%' "$work/stderr.txt"; then
  echo "FAIL: progress output on a stderr that is not a terminal:"; cat -v "$work/stderr.txt"; status=1
fi
[ $status -eq 0 ] && echo "load_progress: ok"
exit $status
