"""Newton iterations and wall time of the finite-element sweeps, with the analytic wrapping
cables (the default) and with the paper's truss chains:
BS 0 to 180 degrees at 1 degree output; BS with automatic incrementation between outputs
every 30 degrees (the solver chooses its increments; every output is an exact
equilibrium, so the accuracy is the same); the default AC sweep (0 to 180, 1 degree).
Writes docs/figures/fe_sweeps.png.

Run: python benchmarks/bench_fe_sweeps.py
"""

import time
from pathlib import Path

import numpy as np

from fecontact import ShoulderParameters
from fecontact.shoulder2d.fe_model import ShoulderFE
from fecontact.shoulder2d.fe_parameters import FEParameters

P = ShoulderParameters()
CASES = (("BS, 1 deg output", "pinned", np.arange(0.0, 181.0, 1.0)),
         ("BS, 30 deg output", "pinned", np.arange(0.0, 181.0, 30.0)),
         ("AC, 1 deg output (main job)", "free", np.arange(0.0, 181.0, 1.0)))
FIGURE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "fe_sweeps.png"


def run(cable: str, head: str, angles):
    model = ShoulderFE(P, FEParameters(cable=cable), head=head)
    t0 = time.perf_counter()
    sweep = model.sweep(angles)
    return time.perf_counter() - t0, sweep, model.system.n


def main():
    results = {}
    for cable in ("analytic", "chain"):
        for label, head, angles in CASES:
            wall, sweep, n = run(cable, head, angles)
            its = [r["iterations"] for r in sweep.rows]
            results[(cable, label)] = (wall, sweep.nit, np.mean(its))
            print(f"{cable:8s} {label:28s}: {len(sweep.rows):3d}/{len(angles)} angles, {sweep.nit:5d} Newton "
                  f"iterations ({np.mean(its):.2f} per converged angle), {wall:6.2f} s, {n} unknowns")
    figure(results)


def figure(results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    x = np.arange(len(CASES))
    for k, cable in enumerate(("chain", "analytic")):
        walls = [results[(cable, c[0])][0] for c in CASES]
        its = [results[(cable, c[0])][1] for c in CASES]
        axes[0].bar(x + 0.38 * (k - 0.5), walls, 0.38, label=f"{cable} cables")
        axes[1].bar(x + 0.38 * (k - 0.5), its, 0.38, label=f"{cable} cables")
    axes[1].axhline(50, color="k", lw=0.8, ls="--")
    axes[1].text(1.45, 55, "Abaqus, BS 30 deg: 50", fontsize=8)
    for ax, title in zip(axes, ("wall time (s)", "Newton iterations, whole sweep")):
        ax.set_xticks(x, [c[0] for c in CASES], fontsize=8)
        ax.set_yscale("log")
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.tight_layout()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURE, dpi=110)
    print(f"figure: {FIGURE}")


if __name__ == "__main__":
    main()
