#!/usr/bin/python3
"""Density deviation of the water in a porous body (docs/validation.md §6.6).

    scripts/density_deviation.py RUN_DIR --box X0 X1 Y0 Y1 [--phi 0.41] [--lattice-sum 1.0180] [--last 3]

For the fluid particles of the last snapshots whose centre lies in the box and whose fluid fraction
is the body's (|φ − phi| < 2e-3), the kernel sum Γ_i = Σ_j V_j W_ij over fluid, wall, dummy and buffer
particles (formulation §8.4) against its lattice value Γ_lat(φ) (formulation §6.4: 1.0180 at
φ = 0.41 and h/d = 1.2): ε = Γ/Γ_lat − 1, > 0 when the pore water is compressed. The smoothing
length is read from RUN_DIR/summary.json.
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np
from scipy.spatial import cKDTree


def wendland(r, h):
    q = r / h
    return np.where(q < 2.0, 7.0 / (4.0 * np.pi * h * h) * (1.0 - q / 2.0) ** 4 * (2.0 * q + 1.0), 0.0)


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("run")
    a.add_argument("--box", nargs=4, type=float, required=True, metavar=("X0", "X1", "Y0", "Y1"))
    a.add_argument("--phi", type=float, default=0.41)
    a.add_argument("--lattice-sum", type=float, default=1.0180)
    a.add_argument("--last", type=int, default=3)
    o = a.parse_args()
    h = json.load(open(os.path.join(o.run, "summary.json")))["smoothing_length"]
    directory = os.path.join(o.run, "snapshots")
    names = sorted(n for n in os.listdir(directory) if n.endswith(".h5"))[-o.last:]
    x0, x1, y0, y1 = o.box
    means = []
    for name in names:
        with h5py.File(os.path.join(directory, name), "r") as f:
            kind, pos = f["kind"][:], f["position"][:, :2]
            vol, phi = f["volume"][:], f["volume_fraction"][:]
        others = np.where(kind != 3)[0]  # everything but the skeleton
        tree = cKDTree(pos[others])
        inside = np.where((kind == 0) & (np.abs(phi - o.phi) < 2e-3) & (pos[:, 0] >= x0) & (pos[:, 0] <= x1)
                          & (pos[:, 1] >= y0) & (pos[:, 1] <= y1))[0]
        eps = []
        for i in inside:
            j = others[tree.query_ball_point(pos[i], 2.0 * h)]
            eps.append(np.sum(vol[j] * wendland(np.linalg.norm(pos[j] - pos[i], axis=1), h)) / o.lattice_sum - 1.0)
        if not eps:
            sys.exit(f"density_deviation.py: {name}: no fluid particle of φ = {o.phi} in the box")
        means.append(np.mean(eps))
        print(f"{name}: {len(eps)} particles, mean eps {np.mean(eps):+.4f}")
    print(f"mean eps over the last {len(means)} snapshots: {np.mean(means):+.4f}")


if __name__ == "__main__":
    main()
