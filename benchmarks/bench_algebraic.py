"""Throughput of the vectorised algebraic model (angles per second) and the end-to-end
wall time of `fecontact sweep --model algebraic --from 1 --to 180 --step 1`.

Run: python benchmarks/bench_algebraic.py
"""

import subprocess
import sys
import tempfile
import time

import numpy as np
from timing import best_of

from fecontact import ShoulderParameters, solve_algebraic

p = ShoulderParameters()
print("angles      best time (s)   angles per second")
for n in (181, 10_000, 100_000, 1_000_000):
    alpha = np.linspace(0.0, 180.0, n)
    t = best_of(lambda alpha=alpha: solve_algebraic(p, alpha), 5 if n < 1_000_000 else 2)
    print(f"{n:9d} {t:15.5f} {n / t:19.3e}")

walls = []
for _k in range(3):
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "fecontact", "sweep", "--model", "algebraic", "--from", "1",
                        "--to", "180", "--step", "1", "--out", d, "--force"], check=True, capture_output=True)
        walls.append(time.perf_counter() - t0)
print(f"CLI end to end (181-angle sweep, table + JSON + 2 figures): best {min(walls):.2f} s, "
      f"mean {np.mean(walls):.2f} s over {len(walls)} runs")
