#!/bin/sh
# Two builds of isph_bench back to back on one machine: the dam break at about 10^4 and 10^5 fluid
# particles on 1 and 2 threads, the two builds alternating run by run, REPEATS times, one CSV row per
# run with the build's label in the first column. Run on a quiet machine.
#
#   bench/compare_builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [CSV] [REPEATS]
#       (defaults: bench/results/compare_builds.csv, 3)
set -eu
old=${1:?usage: bench/compare_builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [CSV] [REPEATS]}
new=${2:?usage: bench/compare_builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [CSV] [REPEATS]}
csv=${3:-bench/results/compare_builds.csv}
repeats=${4:-3}
mkdir -p "$(dirname "$csv")"
rm -f "$csv"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for repeat in $(seq "$repeats"); do
  for fluid in 10000 100000; do
    steps=200
    [ "$fluid" -ge 100000 ] && steps=40
    for threads in 1 2; do
      for build in old new; do
        dir=$old
        [ "$build" = new ] && dir=$new
        rm -f "$work/row.csv"
        "$dir/bin/isph_bench" --fluid "$fluid" --threads "$threads" --steps "$steps" --warmup 10 --csv "$work/row.csv" >/dev/null
        [ -f "$csv" ] || { printf 'build,repeat,'; head -1 "$work/row.csv"; } >"$csv"
        printf '%s,%s,' "$build" "$repeat" >>"$csv"
        tail -1 "$work/row.csv" >>"$csv"
      done
    done
  done
done
echo "wrote $csv"
