"""Solve time per frame and for a 2001-frame movement of the 3D recruitment (seed 000).

Run: python benchmarks/bench_recruitment3d.py
"""

import time

import numpy as np

from fecontact.movements import paper_movement
from fecontact.parameters3d import Shoulder3DParameters
from fecontact.studies.recruit3d_run import run_motion

p = Shoulder3DParameters()
m = paper_movement("slow", step=0.01)
idx = np.linspace(0, len(m.t) - 1, 2001).round().astype(int)
m.t, m.q, m.qdot, m.qddot = np.linspace(m.t[0], m.t[-1], 2001), m.q[idx], m.qdot[idx], m.qddot[idx]
t0 = time.perf_counter()
table, meta = run_motion(p, m)
wall = time.perf_counter() - t0
print(f"slow abduction, 2001 frames: {wall:.2f} s, {1e3 * wall / 2001:.2f} ms per frame "
      f"(median solve {np.median(table['solve_ms']):.2f} ms, {int((table['status_ok'] == 0).sum())} infeasible)")
