"""Newton iterations and wall time of the finite-element sweeps:
BS 0 to 180 degrees at 1 degree output; BS with automatic incrementation between outputs
every 30 degrees (the solver chooses its increments; every output is an exact
equilibrium, so the accuracy is the same); the default AC sweep (0 to 180, 1 degree).

Run: python benchmarks/bench_fe_sweeps.py
"""

import time

import numpy as np

from fecontact import ShoulderParameters
from fecontact.shoulder2d.fe_model import ShoulderFE

P = ShoulderParameters()
for label, head, angles in (("BS, 1 deg output", "pinned", np.arange(0.0, 181.0, 1.0)),
                            ("BS, automatic increments, 30 deg output", "pinned", np.arange(0.0, 181.0, 30.0)),
                            ("AC, 1 deg output (default job)", "free", np.arange(0.0, 181.0, 1.0))):
    model = ShoulderFE(P, head=head)
    t0 = time.perf_counter()
    sweep = model.sweep(angles)
    wall = time.perf_counter() - t0
    its = [r["iterations"] for r in sweep.rows]
    print(f"{label:42s}: {len(sweep.rows):3d}/{len(angles)} angles, {sweep.nit:5d} Newton iterations "
          f"({np.mean(its):.1f} per converged angle, median {np.median(its):.0f}), {wall:6.1f} s, "
          f"{1e3 * wall / max(sweep.nit, 1):.1f} ms per iteration, {model.system.n} unknowns")
