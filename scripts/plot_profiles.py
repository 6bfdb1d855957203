#!/usr/bin/python3
"""Plots of an `isph compare` against measured profiles (called by the command; can be re-run by hand):

    scripts/plot_profiles.py OUT [LABEL::]DIR [[LABEL::]DIR ...]

Each DIR holds one scored run (profile_points.csv, surface.csv, particles.csv, comparison.json); OUT
holds gauge.csv. Writes, with every run in each panel:
    OUT/profiles.png  one panel per data time: the measured points, each run's free surface η(x), the
                      first run's fluid particles dimmed (coloured by the fluid fraction φ), the porous
                      body shaded and the scoring exclusion at its faces hatched
    OUT/gauge.png     η at the gauge station against time, with the profiles' values at its x
"""
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from plot_compare import col, read, save  # noqa: E402


def by_time(rows, *keys):
    groups = defaultdict(lambda: {k: [] for k in keys})
    for r in rows:
        g = groups[float(r["time"])]
        for k in keys:
            g[k].append(float(r[k]) if r[k] not in ("nan", "") else math.nan)
    return groups


def main():
    out = sys.argv[1]
    variants = [tuple(a.split("::", 1)) if "::" in a else ("", a) for a in sys.argv[2:]]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    meta = []
    for label, d in variants:
        with open(os.path.join(d, "comparison.json")) as f:
            meta.append(json.load(f))
    rms_at = [{t["time"]: t["rms"] for t in m["times"]} for m in meta]
    points = by_time(read(os.path.join(variants[0][1], "profile_points.csv")), "x", "measured", "scored")
    surfaces = [by_time(read(os.path.join(d, "surface.csv")), "x", "eta") for _, d in variants]
    cloud = by_time(read(os.path.join(variants[0][1], "particles.csv")), "x", "y", "phi")

    times = sorted(points)
    ncol = 3 if len(times) > 4 else len(times)
    nrow = math.ceil(len(times) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 2.4 * nrow), sharex=True, sharey=True, squeeze=False)
    top = max(max(p["measured"]) for p in points.values()) * 1.25
    scatter = None
    for ax, t in zip(axes.flat, times):
        for poly in meta[0]["porous_polygons"]:
            ax.add_patch(Polygon(poly, closed=True, fc="0.9", ec="0.6", lw=0.6, zorder=0))
        for face in meta[0]["faces"]:
            e = meta[0]["exclusion"]
            ax.axvspan(face - e, face + e, fc="none", ec="0.75", hatch="///", lw=0, zorder=0)
        if t in cloud:
            c = cloud[t]
            scatter = ax.scatter(c["x"], c["y"], c=c["phi"], s=1.5, cmap="viridis", vmin=0.4, vmax=1.0, alpha=0.35,
                                 lw=0, zorder=1)
        for k, s in enumerate(surfaces):
            if t in s:
                rms = rms_at[k].get(t)
                tag = (variants[k][0] or "ISPH") + ("" if rms is None else f" ({1e3 * rms:.1f} mm)")
                ax.plot(s[t]["x"], s[t]["eta"], color=colours[k % len(colours)], lw=1.2, label=tag, zorder=3)
        p = points[t]
        scored = [s > 0.5 for s in p["scored"]]
        ax.plot([x for x, s in zip(p["x"], scored) if s], [y for y, s in zip(p["measured"], scored) if s], "ko", ms=2.5,
                label="measured", zorder=4)
        ax.plot([x for x, s in zip(p["x"], scored) if not s], [y for y, s in zip(p["measured"], scored) if not s], "o",
                mfc="none", mec="k", ms=2.5, zorder=4)
        ax.set_title(f"t = {t:g} s", fontsize=9)
        ax.set_ylim(0, top)
        ax.legend(fontsize=6, loc="upper right")
    for ax in axes.flat[len(times):]:
        ax.axis("off")
    for ax in axes[-1, :]:
        ax.set_xlabel("x [m]")
    for ax in axes[:, 0]:
        ax.set_ylabel("η [m]")
    if scatter is not None:
        fig.colorbar(scatter, ax=axes, shrink=0.6, label="φ of the particles of " + (variants[0][0] or "the run"))
    fig.set_layout_engine("constrained")
    tmp = os.path.join(out, "profiles.png.tmp.png")
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, os.path.join(out, "profiles.png"))
    plt.close(fig)
    print(f"wrote {os.path.join(out, 'profiles.png')}")

    gauge = os.path.join(out, "gauge.csv")
    if not os.path.exists(gauge):
        return
    series = defaultdict(lambda: ([], []))
    for r in read(gauge):
        series[r["source"]][0].append(float(r["time"]))
        series[r["source"]][1].append(float(r["eta"]) if r["eta"] != "nan" else math.nan)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    k = 0
    for source, (t, eta) in series.items():
        if source == "measured":
            ax.plot(t, eta, "ks", ms=4, label="measured profiles at the gauge (benchmarks.md §3.5)")
        else:
            ax.plot(t, eta, color=colours[k % len(colours)], lw=1, label=source)
            k += 1
    ax.set_xlabel("t [s]")
    ax.set_ylabel("η at the gauge [m]")
    ax.legend(fontsize=8)
    save(fig, os.path.join(out, "gauge.png"))


if __name__ == "__main__":
    main()
