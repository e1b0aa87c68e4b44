#!/usr/bin/env bash
# The default tune against a larger budget (tuner/README.md, "The default pipeline"): runs
# uchosma-tune on robot_arm, car, helicopter_pitch and mass_spring_friction with --optimizer OPT
# at --budget B and (unless SCALES says otherwise) at 10 B, at nice 19, and writes a Markdown
# table: worst case over the full grid at the problem's step, evaluations, why the search
# stopped, wall and CPU time (user + system), the load average before each run.
# Usage: bench/default_vs_10x.sh [BUILD_DIR = build] [OUT_DIR = default_vs_10x_out]
#   env: OPT (default 'default'), BUDGET (1000), SCALES ("1 10"), SEED (1), PROBLEMS (the four),
#   EXTRA (further uchosma-tune options, e.g. "--global-stages 2").
# Deterministic for a seed (the result does not depend on --threads); only the times vary.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
out=${2:-default_vs_10x_out}
tune="$build/tuner/uchosma-tune"
opt=${OPT:-default}
budget=${BUDGET:-1000}
scales=${SCALES:-1 10}
seed=${SEED:-1}
problems=${PROBLEMS:-robot_arm car helicopter_pitch mass_spring_friction}
read -r -a extra <<<"${EXTRA:-}"
mkdir -p "$out"
table="$out/table.md"
echo "| problem | optimizer | budget | worst case | evaluations | termination | last stage | wall | CPU | load before |" >"$table"
echo "|---|---|---:|---:|---:|---|---|---:|---:|---|" >>"$table"
for p in $problems; do
  for s in $scales; do
    b=$((budget * s))
    dir="$out/${p}_${opt//[:+]/_}_$b"
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    rc=0
    /usr/bin/time -f '%e %U %S' -o "$dir.time" nice -n 19 "$tune" "$here/problems/$p.toml" --optimizer "$opt" \
        --budget "$b" --seed "$seed" --threads 2 --verify conditions --quiet --out "$dir" ${extra[@]+"${extra[@]}"} || rc=$?
    python3 - "$dir/summary.json" "$dir.time" "$p" "$opt" "$b" "$load" "$rc" >>"$table" <<'PY'
import json, sys
summary, timef, p, opt, b, load, rc = sys.argv[1:]
wall, user, system = (float(x) for x in open(timef).read().split()[-3:])
try:
    s = json.load(open(summary))
except OSError:
    print(f"| {p} | {opt} | {b} | exit {rc}, no summary | | | | {wall:.0f} s | {user + system:.0f} s | {load} |")
    sys.exit(0)
t = s["tuned_full"]
worst = t.get("worst_settling_time")
stages = s.get("stages", [])
last = next((x for x in reversed(stages) if x.startswith("round")), "")
print(f"| {p} | {opt} | {b} | {worst:.4g} s | {s['evaluations']} | {s['termination']} | {last} | "
      f"{wall:.0f} s | {user + system:.0f} s | {load} |")
PY
  done
done
cat "$table"
