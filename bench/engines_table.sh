#!/usr/bin/env bash
# Every shipped problem per method on the vector and the scalar engine (bench/engines_table.cpp),
# one thread, at nice 19: one Markdown table with the load average before and after.
# Usage: bench/engines_table.sh [BUILD_DIR = build] [METHODS = euler,implicit,sampled] > table.md
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
methods=${2:-euler,implicit,sampled}
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); $(date -u '+%Y-%m-%d %H:%M UTC'); commit $(git -C "$here" rev-parse --short HEAD)"
echo
nice -n 19 "$build/bench/engines_table" --threads 1 --methods "$methods" "$here"/problems/*.toml
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg); $(date -u '+%Y-%m-%d %H:%M UTC')"
