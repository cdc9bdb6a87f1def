"""Wall time per Newton iteration (assembly plus sparse solve) of verification case 5 (the
rigid head pressed into the cartilage layer, 1000 N) on meshes 0.7, 0.35, 0.175 and
0.0875 mm, and the growth exponent fitted on log-log data against the number of unknowns,
for each available sparse solver (the analysis of the pattern done once, as in Newton).
Writes docs/figures/kernel_scaling.png.

Run: python benchmarks/bench_kernel.py
"""

import time
from pathlib import Path

import numpy as np

from fecontact.fe.linear_solvers import linear_solver, pardiso_available
from fecontact.fe.solver import LoadPath, NewtonOptions, march, newton_step
from fecontact.studies.verification import cartilage_indentation, touching_start

REPS = 5
FIGURE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "kernel_scaling.png"


def converged_states():
    states = {}
    for h in (0.7, 0.35, 0.175, 0.0875):
        ind = cartilage_indentation(h, 1000.0)
        res = march(ind.system, LoadPath(np.geomspace(0.0125, 1.0, 6)), touching_start(ind),
                    NewtonOptions(atol=1e-6))
        states[h] = (ind.system, res.steps[-1].x)
    return states


def per_iteration(system, u):
    """(assembly s, solve s) per iteration, the solver's analysis done beforehand."""
    r, k = system.assemble_free(u, 1.0)
    newton_step(system, k, r)
    t_asm = t_sol = 0.0
    for _ in range(REPS):
        t0 = time.perf_counter()
        r, k = system.assemble_free(u, 1.0)
        t1 = time.perf_counter()
        newton_step(system, k, r)
        t_asm += t1 - t0
        t_sol += time.perf_counter() - t1
    return t_asm / REPS, t_sol / REPS


def main():
    states = converged_states()
    curves = {}
    for name in ["superlu"] + (["pardiso"] if pardiso_available() else []):
        rows = []
        for h, (system, u) in states.items():
            system._solver = linear_solver(name)
            t_asm, t_sol = per_iteration(system, u)
            rows.append((system.n, t_asm, t_sol))
            print(f"{name:8s} mesh {h:6.4f} mm: {system.n:7d} unknowns, assembly {1e3 * t_asm:8.2f} ms, "
                  f"solve {1e3 * t_sol:8.2f} ms, per iteration {1e3 * (t_asm + t_sol):8.2f} ms")
        n, asm, sol = (np.array(c, dtype=float) for c in zip(*rows))
        print(f"{name:8s} fitted growth: time per iteration ~ n^{growth(n, asm + sol):.2f} "
              f"(assembly ^{growth(n, asm):.2f}, solve ^{growth(n, sol):.2f})")
        curves[name] = (n, asm, sol)
    figure(curves)


def figure(curves):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for name, (n, asm, sol) in curves.items():
        ax.loglog(n, 1e3 * (asm + sol), "o-", label=f"{name}: per iteration, n^{growth(n, asm + sol):.2f}")
        ax.loglog(n, 1e3 * sol, "x--", label=f"{name}: solve, n^{growth(n, sol):.2f}")
    ax.set_xlabel("unknowns (meshes 0.7 to 0.0875 mm)")
    ax.set_ylabel("ms")
    ax.legend(fontsize=8)
    ax.set_title("cost of a Newton iteration")
    fig.tight_layout()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURE, dpi=110)
    print(f"figure: {FIGURE}")


def growth(n, t) -> float:
    """The exponent of a power law fitted on log-log data."""
    return float(np.polyfit(np.log(n), np.log(t), 1)[0])


if __name__ == "__main__":
    main()
