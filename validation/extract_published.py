"""Provenance of fecontact/data/thoracoscapular_s8r/published_solutions.npz: the per-frame
solutions Hasan et al. 2025 published for the formulations and sensitivity variants beyond
None and Circle (which ship unmodified as text), from their repository
(github.com/imihasan/customized-rmr-solver, Apache-2.0), folder
``Personal_Results/S8R/With Scaling/<variant>/muscle_activations_Orthoload_transformed_<task>.txt``.

Kept per task and variant: time, the 50 unknowns (33 activations, 17 reserve controls in
actuator order) and Fx, Fy, Fz: columns 0-53 of the published files, unchanged. Left out:
"Curve w=10" of the posterior raise, whose file has 201 frames where the motion has 171
(it is not the posterior raise's solution).

    git clone https://github.com/imihasan/customized-rmr-solver
    python validation/extract_published.py customized-rmr-solver
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from fecontact.osim.tasks import PUBLISHED_VARIANTS, TASKS, data_dir

EXPECTED_FRAMES = {"MSabdkg1": 201, "MSffkg1": 226, "MSbfkg1": 171}


def main(repo: str) -> None:
    root = Path(repo) / "Personal_Results" / "S8R" / "With Scaling"
    out = {}
    for key, folder in PUBLISHED_VARIANTS.items():
        for task, stem in TASKS.items():
            data = np.loadtxt(root / folder / f"muscle_activations_Orthoload_transformed_{stem}.txt", delimiter=",",
                              skiprows=1)
            if len(data) != EXPECTED_FRAMES[stem]:
                print(f"left out {folder} / {task}: {len(data)} frames, the motion has {EXPECTED_FRAMES[stem]}")
                continue
            out[f"{key}__{task}"] = data[:, :54]
    np.savez_compressed(data_dir() / "published_solutions.npz", **out)
    print(f"{len(out)} solutions written to {data_dir() / 'published_solutions.npz'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "customized-rmr-solver")
