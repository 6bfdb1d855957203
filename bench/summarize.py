#!/usr/bin/python3
"""Medians of a bench/compare_builds.sh CSV, old against new, per case and thread count.

    bench/summarize.py CSV [COLUMN ...]   (default columns: ms_per_step and the stage split)
"""
import csv
import statistics
import sys
from collections import defaultdict

DEFAULT = ["ms_per_step", "ms_neighbours", "ms_pair_loops", "ms_ppe_assembly", "ms_ppe_transfer",
           "ms_amg_setup", "ms_krylov", "ppe_iterations", "fluid_particle_steps_per_s"]


def main(path, columns):
    runs = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            runs[(row["label"], row["threads"], row["build"])].append(row)
    keys = sorted({(label, threads) for label, threads, _ in runs}, key=lambda k: (k[0], int(k[1])))
    print("| case | threads | " + " | ".join(f"{c} old → new" for c in columns) + " |")
    print("|---|---|" + "---|" * len(columns))
    for label, threads in keys:
        cells = []
        for c in columns:
            old = [float(r[c]) for r in runs.get((label, threads, "old"), [])]
            new = [float(r[c]) for r in runs.get((label, threads, "new"), [])]
            if not old or not new:
                cells.append("–")
                continue
            o, n = statistics.median(old), statistics.median(new)
            change = f" ({100.0 * (n - o) / o:+.1f} %)" if o else ""
            cells.append(f"{o:.4g} → {n:.4g}{change}")
        print(f"| {label} | {threads} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:] or DEFAULT)
