#!/usr/bin/env bash
# The warm-started tune of problems/helicopter_pitch.toml (tuner/README.md):
# start from the disturbance-free loop's best gains (bench/helicopter_pitch_ideal.toml, found by
# bench/pitch_law_limit), then alternate COBYLA and SBPLX, each run starting where the last ended
# (uchosma-tune --start), until a run no longer improves. Deterministic (seeded; the result does
# not depend on --threads). 12-15 min on 2 cores.
# Usage: bench/helicopter_pitch_warm_start.sh [BUILD_DIR = build] [OUT_DIR = warm_start_out]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
out=${2:-warm_start_out}
tune="$build/tuner/uchosma-tune"
verify="$build/verify/uchosma-verify"
problem="$here/problems/helicopter_pitch.toml"
mkdir -p "$out"
# The start: the ideal loop's gains as a gains file (uchosma-verify --json writes one).
"$verify" "$here/bench/helicopter_pitch_ideal.toml" --conditions-only --quiet --json "$out/ideal.json"
start="$out/ideal.json"
step=0
for optimizer in nlopt:LN_COBYLA nlopt:LN_SBPLX nlopt:LN_COBYLA nlopt:LN_SBPLX; do
  step=$((step + 1))
  dir="$out/step$step"
  budget=800; [ "$optimizer" = nlopt:LN_SBPLX ] && budget=700
  rc=0
  "$tune" "$problem" --loops pitch --optimizer "$optimizer" --budget "$budget" --start "$start" \
      --out "$dir" --verify conditions --quiet || rc=$?
  python3 - "$dir/summary.json" "$step" "$optimizer" "$rc" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
a, b = s["start_full"], s["tuned_full"]
t = lambda x: "not settled" if x is None else f"{x:.4f} s"
print(f"step {sys.argv[2]} {sys.argv[3]} (exit {sys.argv[4]}): start {t(a['worst_settling_time'])} -> "
      f"{t(b['worst_settling_time'])}, peak |V_p| {b['peak_u']:.6g}, {s['evaluations']} evaluations, "
      f"{s['elapsed_seconds']:.0f} s")
PY
  [ "$rc" -eq 0 ] || exit "$rc"
  start="$dir/gains.json"
done
rc=0
"$verify" "$problem" --gains "$start" --quiet --json "$out/verify.json" --out "$out/report" || rc=$?
python3 - "$out/verify.json" <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))
w = v["worst_case"]
t = "not settled" if w.get("settling_time") is None else f"{w['settling_time']:.4f} s"
print(f"uchosma-verify (grid + adversarial search): {v['verdict']}, worst-case settling time {t}, "
      f"peak |V_p| {w['peak_u']:.6g}")
PY
exit "$rc"  # the verifier's exit code (0 verified, 1 violated, 3 inconclusive)
