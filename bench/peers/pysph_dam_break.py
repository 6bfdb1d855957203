#!/usr/bin/python3
"""The dam break of cases/dam_break in PySPH (Debian's python3-pysph), for bench/peers/run_peers.sh.

The Koshizuka & Oka column (0.146 m x 0.292 m in a 0.584 m tank) on the fluid lattice isph_bench
uses for --fluid N (d0 = sqrt(0.146 * 0.292 / N)), h = 1.3 d0, a fixed time step (isph_bench prints
its mean dt over the measured steps), PySPH's SISPH or IISPH scheme at its default tolerances.
After --warmup steps it times --steps steps and appends one CSV row: fluid particle-steps/s and
simulated seconds per wall second. Not in CI.

    /usr/bin/python3 bench/peers/pysph_dam_break.py --scheme sisph --fluid 10000 --dt 1e-3 \
        --steps 50 --warmup 10 --bench-csv bench/results/peers.csv --openmp --disable-output
"""
import csv
import os
import time

import numpy as np

from pysph.base.kernels import QuinticSpline, WendlandQuintic
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.sph.iisph import IISPHScheme
from pysph.sph.isph.sisph import SISPHScheme
from pysph.sph.scheme import SchemeChooser
from pysph.tools.geometry import get_2d_block, get_2d_tank

L, H, TANK = 0.146, 0.292, 0.584
RHO, NU, G = 1000.0, 1.0e-6, 9.81
HDX = 1.3
VREF = np.sqrt(2 * G * H)


class DamBreakPeer(Application):
    def add_user_options(self, group):
        group.add_argument("--fluid", type=int, default=10000, help="fluid particles the lattice is chosen for")
        group.add_argument("--dt", type=float, required=True, help="the fixed time step [s]")
        group.add_argument("--steps", type=int, default=50, help="measured steps")
        group.add_argument("--warmup", type=int, default=10, help="steps before measuring")
        group.add_argument("--bench-csv", default="", help="append the result row here")

    def consume_user_options(self):
        self.dx = np.sqrt(L * H / self.options.fluid)
        self.h = HDX * self.dx
        self.step_count = 0
        self.t0 = None

    def create_scheme(self):
        c0 = 10 * VREF
        sisph = SISPHScheme(fluids=["fluid"], solids=["boundary"], dim=2, nu=NU, c0=c0, rho0=RHO, alpha=0.05,
                            gy=-G, pref=RHO * c0 ** 2, internal_flow=False, hg_correction=True, gtvf=True,
                            symmetric=True)
        iisph = IISPHScheme(fluids=["fluid"], solids=["boundary"], dim=2, nu=NU, rho0=RHO, gy=-G)
        return SchemeChooser(default="sisph", sisph=sisph, iisph=iisph)

    def configure_scheme(self):
        kernel = QuinticSpline(dim=2) if self.options.scheme == "sisph" else WendlandQuintic(dim=2)
        total = self.options.warmup + self.options.steps
        self.scheme.configure_solver(kernel=kernel, dt=self.options.dt, tf=total * self.options.dt * (1 + 1e-9),
                                     adaptive_timestep=False, pfreq=10 ** 9)

    def create_particles(self):
        xt, yt = get_2d_tank(dx=self.dx, length=TANK, height=2.2 * H, base_center=[TANK / 2, 0], num_layers=4)
        xf, yf = get_2d_block(dx=self.dx, length=L - self.dx, height=H - self.dx, center=[L / 2, H / 2])
        m = self.dx ** 2 * RHO
        fluid = get_particle_array(name="fluid", x=xf, y=yf, h=self.h, m=m, rho=RHO)
        boundary = get_particle_array(name="boundary", x=xt, y=yt, h=self.h, m=m, rho=RHO)
        self.scheme.setup_properties([fluid, boundary])
        self.fluid_count = fluid.get_number_of_particles()
        return [fluid, boundary]

    def post_step(self, solver):
        self.step_count += 1
        if self.step_count == self.options.warmup:
            self.t0 = time.perf_counter()
        if self.step_count == self.options.warmup + self.options.steps:
            wall = time.perf_counter() - self.t0
            steps = self.options.steps
            code = "pysph " + self.options.scheme
            if getattr(self.options, "tolerance", None) is not None:  # IISPH's --tolerance
                code += " tolerance %g" % self.options.tolerance
            row = {"code": code, "fluid_particles": self.fluid_count,
                   "threads": os.environ.get("OMP_NUM_THREADS", ""), "dt": self.options.dt, "steps": steps,
                   "ms_per_step": 1e3 * wall / steps, "fluid_particle_steps_per_s": self.fluid_count * steps / wall,
                   "simulated_s_per_wall_s": steps * self.options.dt / wall,
                   # IISPH iterates until its mean compression |<rho> - rho0|/rho0 is below its
                   # tolerance: the bound of its density error (SISPH's tolerance is a residual's).
                   "density_error": self.scheme.scheme.tolerance if self.options.scheme == "iisph" else ""}
            print(row)
            if self.options.bench_csv:
                fresh = not os.path.exists(self.options.bench_csv)
                with open(self.options.bench_csv, "a", newline="") as out:
                    writer = csv.DictWriter(out, fieldnames=list(row))
                    if fresh:
                        writer.writeheader()
                    writer.writerow(row)


if __name__ == "__main__":
    DamBreakPeer().run()
