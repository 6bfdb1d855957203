#!/bin/sh
# The throughput tables of docs/performance.md: every run of bench/cases.list (or those whose label
# matches PATTERN) on 1 and 2 threads, one CSV row per run. Run on a quiet machine (OpenMP timings
# under CPU oversubscription are meaningless).
#
#   bench/run_isph_bench.sh [BUILD_DIR] [CSV] [PATTERN]   (defaults: build, bench/results/cases.csv, all)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
csv=${2:-bench/results/cases.csv}
pattern=${3:-.}
mkdir -p "$(dirname "$csv")"
rm -f "$csv"
grep -v '^#' "$here/cases.list" | grep -E "^[^ ]*$pattern" | while read -r label steps warmup args; do
  for threads in 1 2; do
    # shellcheck disable=SC2086 # the arguments are words
    "$build/bin/isph_bench" $args --label "$label" --threads "$threads" --steps "$steps" --warmup "$warmup" --csv "$csv" </dev/null
  done
done
echo "wrote $csv"
