#!/bin/sh
# The ISPH throughput table of docs/performance.md: the dam break at about 10^4 and 10^5 fluid
# particles on 1 and 2 threads, one CSV row per run. Run on a quiet machine (OpenMP timings
# under CPU oversubscription are meaningless).
#
#   bench/run_isph_bench.sh [BUILD_DIR] [CSV]      (defaults: build, bench/results/dam_break.csv)
set -eu
build=${1:-build}
csv=${2:-bench/results/dam_break.csv}
mkdir -p "$(dirname "$csv")"
rm -f "$csv"
for fluid in 10000 100000; do
  steps=200
  [ "$fluid" -ge 100000 ] && steps=40
  for threads in 1 2; do
    "$build/bin/isph_bench" --fluid "$fluid" --threads "$threads" --steps "$steps" --warmup 10 --csv "$csv"
  done
done
echo "wrote $csv"
