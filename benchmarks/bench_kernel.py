"""Wall time per Newton iteration (assembly plus sparse solve) of verification case 5 (the
rigid head pressed into the cartilage layer, 1000 N) on meshes 0.7, 0.35, 0.175 and
0.0875 mm, and the growth exponent fitted on log-log data against the number of unknowns.

Run: python benchmarks/bench_kernel.py
"""

import time

import numpy as np

from fecontact.fe.solver import LoadPath, NewtonOptions, march, newton_step
from fecontact.studies.verification import cartilage_indentation, touching_start

rows = []
for h in (0.7, 0.35, 0.175, 0.0875):
    ind = cartilage_indentation(h, 1000.0)
    res = march(ind.system, LoadPath(np.geomspace(0.0125, 1.0, 6)), touching_start(ind), NewtonOptions(atol=1e-6))
    u = res.steps[-1].x
    S = ind.system
    f = S.free
    reps = 5
    t_asm = t_sol = 0.0
    for _ in range(reps):
        t0 = time.perf_counter()
        r, k = S.assemble(u, 1.0)
        t1 = time.perf_counter()
        newton_step(k, r, f)
        t2 = time.perf_counter()
        t_asm += t1 - t0
        t_sol += t2 - t1
    rows.append((h, S.n, t_asm / reps, t_sol / reps))
    print(f"mesh {h:6.4f} mm: {S.n:7d} unknowns, assembly {1e3 * t_asm / reps:8.2f} ms, "
          f"solve {1e3 * t_sol / reps:8.2f} ms, per iteration {1e3 * (t_asm + t_sol) / reps:8.2f} ms")
n = np.array([r[1] for r in rows], dtype=float)
total = np.array([r[2] + r[3] for r in rows])
print(f"fitted growth: time per iteration ~ n^{np.polyfit(np.log(n), np.log(total), 1)[0]:.2f} "
      f"(assembly ^{np.polyfit(np.log(n), np.log([r[2] for r in rows]), 1)[0]:.2f}, "
      f"solve ^{np.polyfit(np.log(n), np.log([r[3] for r in rows]), 1)[0]:.2f})")
