#!/usr/bin/env python3
"""Thacker's planar surface in a parabolic bowl (SWASHES 4.2.1) with Clawpack's PyClaw and
GeoClaw's augmented Riemann solver `sw_aug_1D` (George 2008), first order, walls, dry
tolerance 1e-6: the reference code of issue 13, rerun to read its shorelines the way
`wbsph reproduce wetdry` reads ours.

    pip install clawpack==5.14.0      # needs gfortran (apt-get install gfortran)
    python3 thacker_sw_aug.py [N] [CFL]   # default 200 0.9

Prints the depth L1 error Σ Δx |h − h_exact| after one period (issue 13 quotes 6.9e-3 for
200 cells), the mass drift, and the worst distance over every time step between the
outermost cell with h above a dry tolerance τ (1e-6, 1e-3, 1e-2) and the exact shoreline
x± = 2 ± 1 − ½ cos ωt, in cell widths; then the same against the exact extent of the water
deeper than τ, x± = 2 − ½ cos ωt ± √(1 − τ/h₀). The shorelines are read before every step (PyClaw's
`before_step` hook), so reading them does not change the steps: only t = 0 and t = T are
output times. `thacker_sw_aug.txt` beside this file is its output.
"""
import math
import sys

import numpy as np
from clawpack import pyclaw, riemann

N = int(sys.argv[1]) if len(sys.argv) > 1 else 200
CFL = float(sys.argv[2]) if len(sys.argv) > 2 else 0.9
G, H0, A, C, ETA = 9.81, 0.5, 1.0, 2.0, 0.5
OMEGA = math.sqrt(2 * G * H0) / A
PERIOD = 2 * math.pi / OMEGA
TOLERANCES = (1e-6, 1e-3, 1e-2)


def exact_depth(x, t):
    return H0 * np.maximum(0.0, 1 - ((x - C + ETA * math.cos(OMEGA * t)) / A) ** 2)


solver = pyclaw.ClawSolver1D(riemann.sw_aug_1D)
solver.fwave = True
solver.num_waves = 3
solver.num_eqn = 2
solver.order = 1
solver.cfl_desired = CFL
solver.cfl_max = max(1.0, 1.1 * CFL)
solver.bc_lower[0] = pyclaw.BC.wall
solver.bc_upper[0] = pyclaw.BC.wall
solver.aux_bc_lower[0] = pyclaw.BC.extrap
solver.aux_bc_upper[0] = pyclaw.BC.extrap

domain = pyclaw.Domain(pyclaw.Dimension(0.0, 4.0, N, name="x"))
state = pyclaw.State(domain, 2, 1)
state.problem_data["grav"] = G
state.problem_data["dry_tolerance"] = 1e-6
state.problem_data["sea_level"] = 0.0
xc = state.grid.x.centers
state.aux[0, :] = H0 * (((xc - C) / A) ** 2 - 1)
state.q[0, :] = exact_depth(xc, 0.0)
state.q[1, :] = 0.0

dx = 4.0 / N
worst = {tol: (0.0, 0.0) for tol in TOLERANCES}
worst_extent = {tol: (0.0, 0.0) for tol in TOLERANCES}


def read_shorelines(solver, state):
    t = state.t
    left, right = C - A - ETA * math.cos(OMEGA * t), C + A - ETA * math.cos(OMEGA * t)
    for tol in TOLERANCES:
        wet = np.nonzero(state.q[0, :] > tol)[0]
        distance = max(abs(xc[wet[0]] - left), abs(xc[wet[-1]] - right)) / dx
        if distance > worst[tol][0]:
            worst[tol] = (distance, t)
        inset = A * (1 - math.sqrt(1 - tol / H0))
        distance = max(abs(xc[wet[0]] - left - inset), abs(xc[wet[-1]] - right + inset)) / dx
        if distance > worst_extent[tol][0]:
            worst_extent[tol] = (distance, t)


solver.before_step = read_shorelines
claw = pyclaw.Controller()
claw.keep_copy = True
claw.output_format = None
claw.tfinal = PERIOD
claw.num_output_times = 1
claw.solution = pyclaw.Solution(state, domain)
claw.solver = solver
claw.verbosity = 0
claw.run()

h0, h = claw.frames[0].q[0, :], claw.frames[-1].q[0, :]
print(f"Clawpack sw_aug_1D, first order, N = {N}, CFL {CFL}, t = {claw.frames[-1].t:.6f}")
print(f"depth L1 {np.sum(dx * np.abs(h - exact_depth(xc, PERIOD))):.3e}, "
      f"mass drift {abs(h.sum() - h0.sum()) / h0.sum():.1e}")
for tol in TOLERANCES:
    distance, t = worst[tol]
    print(f"shoreline at h > {tol:g}: worst {distance:.2f} cell widths (t = {t:.3f} s)")
for tol in TOLERANCES:
    distance, t = worst_extent[tol]
    print(f"exact extent at h > {tol:g}: worst {distance:.2f} cell widths (t = {t:.3f} s)")
