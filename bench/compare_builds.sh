#!/bin/sh
# Two builds of isph_bench back to back on one machine: every run of bench/cases.list (or those whose
# label matches PATTERN) on 1 and 2 threads, the two builds alternating run by run, REPEATS times,
# one CSV row per run with the build's label in the first column. Run on a quiet machine.
#
#   bench/compare_builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [CSV] [REPEATS] [PATTERN]
#       (defaults: bench/results/compare_builds.csv, 3, all)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
old=${1:?usage: bench/compare_builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [CSV] [REPEATS] [PATTERN]}
new=${2:?usage: bench/compare_builds.sh OLD_BUILD_DIR NEW_BUILD_DIR [CSV] [REPEATS] [PATTERN]}
csv=${3:-bench/results/compare_builds.csv}
repeats=${4:-3}
pattern=${5:-.}
mkdir -p "$(dirname "$csv")"
rm -f "$csv"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for repeat in $(seq "$repeats"); do
  grep -v '^#' "$here/cases.list" | grep -E "^[^ ]*$pattern" | while read -r label steps warmup args; do
    for threads in 1 2; do
      for build in old new; do
        dir=$old
        [ "$build" = new ] && dir=$new
        rm -f "$work/row.csv"
        # shellcheck disable=SC2086 # the arguments are words
        "$dir/bin/isph_bench" $args --label "$label" --threads "$threads" --steps "$steps" --warmup "$warmup" \
          --csv "$work/row.csv" </dev/null >/dev/null
        [ -f "$csv" ] || { printf 'build,repeat,'; head -1 "$work/row.csv"; } >"$csv"
        printf '%s,%s,' "$build" "$repeat" >>"$csv"
        tail -1 "$work/row.csv" >>"$csv"
      done
    done
  done
done
echo "wrote $csv"
