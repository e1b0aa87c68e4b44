#!/usr/bin/env bash
# Strong scaling of uchosma-verify and uchosma-tune over MPI ranks on one machine (bench/README.md,
# "MPI"): the same command alone, under the previous build (BASE, optional), and under
# mpirun -n 1, 2, 3 with --threads 1 per rank; wall time, user CPU, and the ranks' statistics
# (UCHOSMA_CLUSTER_STATS). Checks that every run's JSON agrees with the one-process run.
# usage: bench/mpi_scaling.sh BUILD [BASE_BUILD] [OUT]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$1
base=${2:-}
out=${3:-/tmp/uchosma-mpi-scaling}
rm -rf "$out" && mkdir -p "$out"
mpirun_flags=(--oversubscribe)
[ "$(id -u)" -eq 0 ] && mpirun_flags+=(--allow-run-as-root)
verify_args=("$root/problems/chain3.toml" --quiet --threads 1 --uniformity-max 3)
tune_args=("$root/problems/chain3.toml" --quiet --threads 1 --budget 60 --seed 1 --verify conditions)

strip() { python3 -c 'import json,sys
def s(v):
    if isinstance(v, dict): return {k: s(x) for k, x in v.items() if k not in ("timing", "elapsed_seconds")}
    if isinstance(v, list): return [s(x) for x in v]
    return v
print(json.dumps(s(json.load(open(sys.argv[1])))))' "$1"; }

run() {  # label, then the command
  local label=$1; shift
  echo "== $label: $* ($(uptime | sed 's/.*load/load/'))"
  UCHOSMA_CLUSTER_STATS=1 /usr/bin/time -f "$label: %e s wall, %U s user" "$@" 2> "$out/$label.err" >/dev/null || true
  grep -E "s wall|imbalance|rank [0-9]+:|cluster stats" "$out/$label.err" || true
}

for what in verify tune; do
  if [ "$what" = verify ]; then prog=$build/verify/uchosma-verify; args=("${verify_args[@]}");
  else prog=$build/tuner/uchosma-tune; args=("${tune_args[@]}"); fi
  out_of() { if [ "$what" = verify ]; then echo --json "$out/$1.json"; else echo --out "$out/$1"; fi; }
  result_of() { if [ "$what" = verify ]; then echo "$out/$1.json"; else echo "$out/$1/summary.json"; fi; }
  if [ -n "$base" ]; then
    bprog=$base/${prog#"$build"/}
    run "$what-base" "$bprog" "${args[@]}" $(out_of "$what-base")
  fi
  run "$what-alone" "$prog" "${args[@]}" $(out_of "$what-alone")
  ref=$(strip "$(result_of "$what-alone")")
  for n in 1 2 3; do
    run "$what-n$n" mpirun -n $n "${mpirun_flags[@]}" "$prog" "${args[@]}" $(out_of "$what-n$n")
    [ "$(strip "$(result_of "$what-n$n")")" = "$ref" ] && echo "$what-n$n: same result as alone" ||
      echo "$what-n$n: RESULT DIFFERS from the one-process run"
  done
done
