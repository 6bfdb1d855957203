#!/usr/bin/python3
"""Plots of an `isph compare` output (called by the command; can be re-run by hand):

    scripts/plot_compare.py OUT [LABEL::]DIR [[LABEL::]DIR ...]

Each DIR holds one comparison (compare.csv, base_profile.csv, phreatic_lines.csv, comparison.json naming
the particle run). Writes, with every variant in each plot:
    OUT/base_profile.png        pressure head along the dam base, ISPH (mean ± std) and FE
    OUT/phreatic_line.png       ISPH free surface and FE phreatic line (ψ = 0)
    OUT/probes_time_series.png  the transducer heads against time, with the FE heads
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def col(rows, key):
    return [float(r[key]) if r[key] not in ("nan", "") else math.nan for r in rows]


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.tight_layout()
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, path)
    plt.close(fig)
    print(f"wrote {path}")


def main():
    out = sys.argv[1]
    variants = [tuple(a.split("::", 1)) if "::" in a else ("", a) for a in sys.argv[2:]]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (label, d) in enumerate(variants):
        rows = read(os.path.join(d, "base_profile.csv"))
        x, h, s, fe = col(rows, "x"), col(rows, "isph_head"), col(rows, "isph_std"), col(rows, "fe_head")
        c = colours[k % len(colours)]
        ax.plot(x, h, "o-", ms=3, color=c, label=f"ISPH {label}")
        ax.fill_between(x, [a - b for a, b in zip(h, s)], [a + b for a, b in zip(h, s)], color=c, alpha=0.2)
        ax.plot(x, fe, "--", color=c, label=f"FE {label}")
    for p in read(os.path.join(variants[0][1], "compare.csv")):
        ax.axvline(float(p["x"]), color="0.8", lw=0.8)
        ax.text(float(p["x"]), ax.get_ylim()[1], p["probe"], ha="center", va="bottom", fontsize=8)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("pressure head ψ along the base [m]")
    ax.legend(fontsize=8)
    save(fig, os.path.join(out, "base_profile.png"))

    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (label, d) in enumerate(variants):
        rows = read(os.path.join(d, "phreatic_lines.csv"))
        c = colours[k % len(colours)]
        ax.plot(col(rows, "x"), col(rows, "isph_surface"), "o-", ms=3, color=c, label=f"ISPH free surface {label}")
        ax.plot(col(rows, "x"), col(rows, "fe_surface"), "--", color=c, label=f"FE phreatic line {label}")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.legend(fontsize=8)
    save(fig, os.path.join(out, "phreatic_line.png"))

    probes = [p["probe"] for p in read(os.path.join(variants[0][1], "compare.csv"))]
    fig, axes = plt.subplots(len(probes), 1, figsize=(8, 1.8 * len(probes) + 0.6), sharex=True, squeeze=False)
    for k, (label, d) in enumerate(variants):
        with open(os.path.join(d, "comparison.json")) as f:
            run_dir = json.load(f)["run_directory"]
        rows = read(os.path.join(run_dir, "probes.csv"))
        fe = {p["probe"]: float(p["fe_head"]) for p in read(os.path.join(d, "compare.csv"))}
        c = colours[k % len(colours)]
        t = col(rows, "time")
        for ax, name in zip(axes[:, 0], probes):
            ax.plot(t, col(rows, name), color=c, lw=0.7, label=f"ISPH {label}")
            ax.axhline(fe[name], color=c, ls="--", lw=1, label=f"FE {label}")
            ax.set_ylabel(f"{name} ψ [m]")
    axes[0, 0].legend(fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    save(fig, os.path.join(out, "probes_time_series.png"))


if __name__ == "__main__":
    main()
