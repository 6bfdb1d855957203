#!/bin/sh
# Peers side by side (issue 13 item 5; not in CI): the dam break of cases/dam_break at 10^4 and 10^5
# fluid particles through isph_bench and through PySPH's SISPH and IISPH (Debian's python3-pysph,
# OpenMP), on 1 and 2 threads, back to back, each code at the time step isph_bench took (its mean
# dt over the measured steps, printed on stderr). PySPH compiles its kernels on a first run; the
# script runs each scheme once untimed first. Run on a quiet machine.
#
#   bench/peers/run_peers.sh [BUILD_DIR] [CSV] [SIZES] [STEPS] [WARMUP] [IISPH_TOLERANCE] [REPEATS]
#       (defaults: build, bench/results/peers.csv, "10000 100000", 40, 10, its own 1e-2, 1)
# With REPEATS > 1 the whole table is run that many times over (a `repeat` column tells them
# apart; our runs are deterministic, so every repeat of a row has the same time step):
# bench/peers/summarize_peers.py then gives the medians and the ratios of the medians, which a
# slow spell of the host in one repeat does not decide. An empty IISPH_TOLERANCE is the default.
# With IISPH_TOLERANCE only IISPH runs, at that relative density error (its --tolerance), e.g.
# 1e-4, the 0.01 % DFSPH ran at in issue 13's survey; `ours` runs it at the density error our run
# before it measured (isph_bench's density_error, the same measure), i.e. at equal accuracy.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
csv=${2:-bench/results/peers.csv}
sizes=${3:-10000 100000}
steps=${4:-40}
warmup=${5:-10}
tolerance=${6:-}
repeats=${7:-1}
schemes="sisph iisph"
extra=""
if [ -n "$tolerance" ]; then
  schemes=iisph
  [ "$tolerance" = ours ] || extra="--tolerance $tolerance"
fi
if ! /usr/bin/python3 -c 'import pysph' 2>/dev/null; then
  echo "run_peers.sh: PySPH is not installed (apt-get install python3-pysph)" >&2
  exit 2
fi
mkdir -p "$(dirname "$csv")"
rm -f "$csv"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for scheme in sisph iisph; do  # compile PySPH's generated code once, outside the timings
  /usr/bin/python3 "$here/pysph_dam_break.py" --scheme "$scheme" --fluid 2000 --dt 1e-4 --steps 2 --warmup 1 \
    --openmp --disable-output -d "$work/compile" -q >/dev/null 2>&1
done
# density_error: ours the measured mean compression of the interior fluid (isph_bench), IISPH's its
# tolerance, the bound it iterates to; the same measure, |<rho> - rho0|/rho0.
echo "code,fluid_particles,threads,dt,steps,ms_per_step,fluid_particle_steps_per_s,simulated_s_per_wall_s,density_error,repeat" >"$csv"
for repeat in $(seq "$repeats"); do
  for fluid in $sizes; do
    for threads in 1 2; do
      "$build/bin/isph_bench" --fluid "$fluid" --threads "$threads" --steps "$steps" --warmup "$warmup" \
        --csv "$work/isph.csv" </dev/null >"$work/isph.out" 2>"$work/isph.err"
      dt=$(sed -n 's/^measured steps: mean dt \([^ ]*\) s.*/\1/p' "$work/isph.err")
      tail -1 "$work/isph.csv" | awk -F, -v t="$threads" -v dt="$dt" -v s="$steps" -v r="$repeat" \
        '{ printf "isph,%s,%s,%s,%s,%s,%s,%.6g,%s,%s\n", $3, t, dt, s, $10, $8, dt * 1000 / $10, $20, r }' >>"$csv"
      if [ "$tolerance" = ours ]; then
        ours=$(tail -1 "$work/isph.csv" | cut -d, -f20)
        # IISPH would iterate for ever at 0: our run measured no interior fluid
        awk -v e="$ours" 'BEGIN { exit !(e + 0 > 0) }' || { echo "run_peers.sh: no density error measured at $fluid" >&2; exit 2; }
        extra="--tolerance $ours"
      fi
      for scheme in $schemes; do
        rm -f "$work/row.csv"
        # shellcheck disable=SC2086 # $extra is words
        OMP_NUM_THREADS=$threads /usr/bin/python3 "$here/pysph_dam_break.py" --scheme "$scheme" --fluid "$fluid" \
          --dt "$dt" --steps "$steps" --warmup "$warmup" --openmp --disable-output -d "$work/run" -q $extra \
          --bench-csv "$work/row.csv" >/dev/null 2>&1 || echo "pysph $scheme at $fluid failed" >&2
        [ -f "$work/row.csv" ] && printf '%s,%s\n' "$(tail -1 "$work/row.csv" | tr -d '\r')" "$repeat" >>"$csv"
      done
    done
  done
done
echo "wrote $csv"
