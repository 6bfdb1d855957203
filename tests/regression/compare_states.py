#!/usr/bin/python3
"""Compares two particle states written by isph_state_driver (tests/regression/state_driver.cpp).

Particles are matched by global id. For every field: whether the two states are bit-identical,
the largest absolute difference and that difference relative to the field's largest magnitude.
Exit code 0 if every field is bit-identical, or within --tolerance (relative) if one is given;
1 otherwise; 2 if the states are not comparable (different steps, ids or kinds).

    compare_states.py OLD.h5 NEW.h5 [--tolerance 1e-12] [--csv OUT.csv --label NAME]
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np

FIELDS = ["position", "velocity", "pressure", "volume", "mass", "volume_fraction", "free_surface", "resistance"]
# Compared at fluid particles only: before issue 9 the drag acceleration of other particles was
# never written (its memory was uninitialised).
FLUID_ONLY = {"resistance"}


def load(path):
    with h5py.File(path, "r") as f:
        order = np.argsort(f["id"][...])
        state = {name: f[name][...][order] for name in ["id", "kind"] + FIELDS if name in f}
        state["step"] = int(f.attrs["step"])
        state["time"] = float(f.attrs["time"])
    return state


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--tolerance", type=float, default=0.0, help="largest accepted relative difference")
    parser.add_argument("--csv", help="append one row per field to this CSV")
    parser.add_argument("--label", default="", help="run label for the CSV")
    args = parser.parse_args()
    old, new = load(args.old), load(args.new)
    if old["step"] != new["step"] or not np.array_equal(old["id"], new["id"]) or not np.array_equal(old["kind"], new["kind"]):
        print(f"not comparable: steps {old['step']} / {new['step']}, {len(old['id'])} / {len(new['id'])} particles")
        return 2
    rows, worst = [], 0.0
    fluid = old["kind"] == 0
    for name in FIELDS:
        if name not in old or name not in new:
            continue
        a_raw, b_raw = (old[name][fluid], new[name][fluid]) if name in FLUID_ONLY else (old[name], new[name])
        a, b = a_raw.astype(np.float64), b_raw.astype(np.float64)
        identical = np.array_equal(a_raw, b_raw)
        difference = float(np.max(np.abs(a - b))) if a.size else 0.0
        scale = float(np.max(np.abs(a))) if a.size else 0.0
        relative = difference / scale if scale > 0 else difference
        worst = max(worst, relative)
        rows.append((name, identical, difference, relative))
        print(f"  {name:16s} {'bit-identical' if identical else 'differs':14s} max |diff| {difference:.3e}  relative {relative:.3e}")
    print(f"  time {old['time']!r} / {new['time']!r}")
    if args.csv:
        fresh = not os.path.exists(args.csv)
        with open(args.csv, "a", newline="") as out:
            w = csv.writer(out)
            if fresh:
                w.writerow(["run", "field", "bit_identical", "max_abs_difference", "max_relative_difference"])
            for name, identical, difference, relative in rows:
                w.writerow([args.label, name, int(identical), f"{difference:.6e}", f"{relative:.6e}"])
    if all(r[1] for r in rows):
        return 0
    return 0 if worst <= args.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
