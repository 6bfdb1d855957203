#!/usr/bin/env bash
# Behaviour-unchanged check of the particle solver (issue 9): runs the regression driver
# (tests/regression/state_driver.cpp) built from this tree and from an older commit on the same
# cases, step counts and thread counts, and compares the full particle states field by field
# (tests/regression/compare_states.py). Writes a CSV of the differences.
#
#   scripts/regression-check.sh OLD_COMMIT [BUILD_DIR] [CSV]
#       (defaults: build, bench/results/regression.csv)
#
# The old commit is checked out into a git worktree next to this checkout's build directory
# (BUILD_DIR/regression-old), the driver source is dropped into it and only the solver libraries
# and the driver are built there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
old_commit=${1:?usage: scripts/regression-check.sh OLD_COMMIT [BUILD_DIR] [CSV]}
build=$(realpath -m "${2:-$root/build}")
csv=$(realpath -m "${3:-$root/bench/results/regression.csv}")
old_tree=${ISPH_REGRESSION_OLD_TREE:-$build/regression-old}

cmake --build "$build" -j "$(nproc)" --target isph_state_driver >/dev/null
if [ ! -d "$old_tree" ]; then
  git -C "$root" worktree add --detach "$old_tree" "$old_commit" >/dev/null
else
  git -C "$old_tree" checkout --quiet --detach "$old_commit"
fi
mkdir -p "$old_tree/tests/regression"
cp "$root/tests/regression/state_driver.cpp" "$old_tree/tests/regression/"
if ! grep -rq --include=CMakeLists.txt isph_state_driver "$old_tree"; then  # older commits lack the driver
  cat >>"$old_tree/CMakeLists.txt" <<'CMAKE'
add_executable(isph_state_driver tests/regression/state_driver.cpp)
target_link_libraries(isph_state_driver PRIVATE isph_solver isph_setup isph_io)
CMAKE
fi
cmake -S "$old_tree" -B "$old_tree/build" -DCMAKE_BUILD_TYPE=Release --log-level=WARNING >/dev/null
cmake --build "$old_tree/build" -j "$(nproc)" --target isph_state_driver >/dev/null

# case file, steps, particle spacing (- : the case's): past several re-sorts (every 20 steps) and,
# for the dam break, the surge. The shipped spacings keep every particle loop below the size at
# which it runs in parallel (isph/neighbours/cell_index.hpp, 4096), so each case also runs at a
# spacing above it, where 1 and 2 threads take different paths.
runs=(
  "cases/dam_break/case.yaml 300 -"
  "cases/dam_break/case.yaml 60 0.0025"
  "cases/hydrostatic_porous_layer/case.yaml 200 -"
  "cases/hydrostatic_porous_layer/case.yaml 60 0.008"
  "cases/hydrostatic_two_layer/case.yaml 200 -"
  "cases/hydrostatic_two_layer/case.yaml 60 0.008"
  "tests/regression/cases/forchheimer_column.yaml 200 -"
  "tests/regression/cases/forchheimer_column.yaml 40 0.0025"
)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rm -f "$csv"
mkdir -p "$(dirname "$csv")"
status=0
for run in "${runs[@]}"; do
  read -r case_file steps spacing <<<"$run"
  name=$(basename "$(dirname "$case_file")")
  [ "$name" = cases ] && name=$(basename "$case_file" .yaml)
  set_spacing=()
  if [ "$spacing" != - ]; then
    set_spacing=(--set "isph.particle_spacing=$spacing")
    name="$name@d0=$spacing"
  fi
  for threads in 1 2; do
    "$old_tree/build/bin/isph_state_driver" "$root/$case_file" "$steps" "$work/old.h5" --threads "$threads" "${set_spacing[@]}" >/dev/null
    "$build/bin/isph_state_driver" "$root/$case_file" "$steps" "$work/new.h5" --threads "$threads" "${set_spacing[@]}" >/dev/null
    echo "$name, $steps steps, $threads thread(s):"
    /usr/bin/python3 "$root/tests/regression/compare_states.py" "$work/old.h5" "$work/new.h5" \
      --csv "$csv" --label "$name/${steps}steps/${threads}threads" || status=1
  done
done
echo "wrote $csv"
exit $status
