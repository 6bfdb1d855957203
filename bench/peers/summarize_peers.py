#!/usr/bin/python3
"""The peers' table from bench/peers/run_peers.sh's CSV: per size and thread count, the median
fluid particle-steps/s (and ms per step) of each code over the repeats, and ours divided by each
peer's, as a ratio of the medians and as the range of the per-repeat ratios.

    /usr/bin/python3 bench/peers/summarize_peers.py CSV
"""
import csv
import statistics
import sys
from collections import defaultdict


def main(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    # A peer's lattice has its own count (9 870 against our 10 011): pair rows by their order of size.
    codes = sorted({r["code"] for r in rows}, key=lambda c: (c != "isph", c))
    peers = [c for c in codes if c != "isph"]
    by_size = defaultdict(lambda: defaultdict(dict))  # (size rank, threads) -> code -> repeat -> row
    for code in codes:
        counts = sorted({int(r["fluid_particles"]) for r in rows if r["code"] == code})
        for r in rows:
            if r["code"] == code:
                rank = counts.index(int(r["fluid_particles"]))
                by_size[(rank, int(r["threads"]))][code][r.get("repeat") or "1"] = r
    header = "| fluid (ours / peers) | threads | repeats | ours |" + "".join(f" {p} |" for p in peers)
    header += "".join(f" ours ÷ {p} |" for p in peers)
    print(header)
    print("|" + "---|" * (4 + 2 * len(peers)))
    for (rank, threads) in sorted(by_size):
        group = by_size[(rank, threads)]
        ours = group.get("isph", {})
        if not ours:
            continue

        def median(code, field):
            return statistics.median(float(r[field]) for r in group[code].values())

        fluid = [next(iter(group[c].values()))["fluid_particles"] for c in codes if c in group]
        line = f"| {' / '.join(dict.fromkeys(fluid))} | {threads} | {len(ours)} |"
        for code in codes:
            if code not in group:
                line += " — |"
                continue
            line += f" {median(code, 'fluid_particle_steps_per_s') / 1e6:.3f} M ({median(code, 'ms_per_step'):.1f} ms) |"
        for p in peers:
            if p not in group:
                line += " — |"
                continue
            ratio = median("isph", "fluid_particle_steps_per_s") / median(p, "fluid_particle_steps_per_s")
            each = [float(ours[k]["fluid_particle_steps_per_s"]) / float(group[p][k]["fluid_particle_steps_per_s"])
                    for k in ours if k in group[p]]
            spread = f" ({min(each):.2f}–{max(each):.2f})" if each else ""
            line += f" {ratio:.2f}{spread} |"
        print(line)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
