#!/usr/bin/env python3
"""The radial dam break of `wbsph run radial-dam-break` (issue 24) with Clawpack's PyClaw:
h = 2 m for r < 0.5 m and 1 m beyond, at rest, flat, walls on [-2, 2]^2, t = 0.2 s, the
classic unsplit solver with `shallow_roe_with_efix_2D`, CFL 0.5, order 1 (donor cell, no
transverse waves) and order 2 (MC limiter, transverse corrections), on N x N cells.

    apt-get install gfortran; pip install clawpack==5.14.0
    wbsph reproduce twod                  # writes results/twod/radial_reference.csv
    python3 radial_dam_break.py [REFERENCE] [N ...]   # default the file above, 50 100 200 400

For every run it prints the wall time of the solve (claw.run(), the set-up apart), the
steps, and the depth error against wbsph's fine 1D radial reference (4000 cells, read from
REFERENCE, linear between cell centres), sum over cells of dx dy |h - h_ref(r)| in m^3:
the same error as wbsph's `depth_l1` of the same case. `radial_dam_break.txt` beside this
file is its output on the project's 2-core machine.
"""
import csv
import sys
import time

import numpy as np
from clawpack import pyclaw, riemann

G, T_END, R0 = 9.81, 0.2, 0.5


def reference(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    r = np.array([float(row["r"]) for row in rows])
    h = np.array([float(row["h"]) for row in rows])
    return r, h


def run(n, order, ref):
    solver = pyclaw.ClawSolver2D(riemann.shallow_roe_with_efix_2D)
    solver.dimensional_split = False
    solver.order = order
    if order == 1:
        solver.transverse_waves = 0
    else:
        solver.transverse_waves = 2
        solver.limiters = pyclaw.limiters.tvd.MC
    solver.cfl_desired = 0.5
    solver.cfl_max = 0.55
    solver.num_waves = 3
    solver.num_eqn = 3
    for side in ("bc_lower", "bc_upper"):
        getattr(solver, side)[0] = pyclaw.BC.wall
        getattr(solver, side)[1] = pyclaw.BC.wall
    x = pyclaw.Dimension(-2.0, 2.0, n, name="x")
    y = pyclaw.Dimension(-2.0, 2.0, n, name="y")
    domain = pyclaw.Domain([x, y])
    state = pyclaw.State(domain, 3)
    state.problem_data["grav"] = G
    state.problem_data["dry_tolerance"] = 1e-3
    state.problem_data["sea_level"] = 0.0
    xc, yc = state.grid.p_centers
    rc = np.sqrt(xc**2 + yc**2)
    state.q[0, :, :] = np.where(rc < R0, 2.0, 1.0)
    state.q[1, :, :] = 0.0
    state.q[2, :, :] = 0.0
    claw = pyclaw.Controller()
    claw.tfinal = T_END
    claw.num_output_times = 1
    claw.solution = pyclaw.Solution(state, domain)
    claw.solver = solver
    claw.output_format = None
    claw.keep_copy = True
    claw.verbosity = 0
    clock = time.perf_counter()
    claw.run()
    seconds = time.perf_counter() - clock
    h = claw.frames[-1].q[0, :, :]
    h_ref = np.interp(rc, ref[0], ref[1])
    error = float(np.sum(np.abs(h - h_ref)) * (4.0 / n) ** 2)
    return seconds, solver.status["numsteps"], error


def main():
    args = sys.argv[1:]
    path = "results/twod/radial_reference.csv"
    if args and not args[0].isdigit():
        path = args.pop(0)
    counts = [int(a) for a in args] or [50, 100, 200, 400]
    ref = reference(path)
    print(f"reference: {path}")
    print("order  N    steps  solve_seconds  depth_l1")
    for order in (1, 2):
        for n in counts:
            seconds, steps, error = run(n, order, ref)
            print(f"{order:5d}  {n:<4d} {steps:5d}  {seconds:13.3f}  {error:.4e}")


if __name__ == "__main__":
    main()
