#!/usr/bin/env bash
# fuzz/run.sh [SECONDS_PER_TARGET]  (default 45)
# Runs the two libFuzzer targets side by side, each for SECONDS_PER_TARGET seconds
# (-max_total_time) on one core.
# Seeds: problems/*.toml, tests/problem/bad/*.toml, tests/bad_inputs/*.toml (problem target) and
# fuzz/corpus/expression/ (expression target); new inputs go to build-fuzz/corpus/<target>/,
# crashes to build-fuzz/artifacts/. Exit status non-zero if a target found a crash.
# Builds first (fuzz/build.sh) unless FUZZ_NO_BUILD=1.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
secs=${1:-45}
[ "${FUZZ_NO_BUILD:-0}" = 1 ] || "$root/fuzz/build.sh"
mkdir -p "$build/corpus/problem" "$build/corpus/expression" "$build/artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/scripts/lsan.supp:print_suppressions=0}  # scripts/lsan.supp
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
run() {  # target dict corpus...  (exit status: 0, or 1 if the target found a crash)
  local target=$1 dict=$2; shift 2
  local log="$build/fuzz_$target.log"
  echo "fuzz: $target for ${secs}s (log $log)"
  if "$build/fuzz/fuzz_$target" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
       -print_final_stats=1 -dict="$root/fuzz/$dict" -artifact_prefix="$build/artifacts/$target-" \
       "$build/corpus/$target" "$@" >"$log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^Done' "$log" | sed "s/^/  $target: /" || true
  else
    echo "fuzz: $target FAILED — see $log and $build/artifacts/" >&2
    tail -40 "$log" >&2
    return 1
  fi
}
run problem toml.dict "$root/problems" "$root/tests/problem/bad" \
    $( [ -d "$root/tests/bad_inputs" ] && echo "$root/tests/bad_inputs" ) &
problem=$!
run expression muparser.dict "$root/fuzz/corpus/expression" &
expression=$!
status=0
wait $problem || status=1
wait $expression || status=1
exit $status
