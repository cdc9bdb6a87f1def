"""How far the muscle paths would move if they followed the head's translation (the two-way
coupling keeps the OpenSim paths of the recorded pose). With the humerus translated by |d|
on the scapula, each muscle's segment from its last point on the humerus to its first point
off it (length l) turns by at most |d| / l; a wrap on the head moves with the humerus and the
contact force passes through the translated centre. This script measures l for every muscle
crossing the humerus of the shipped thoracoscapular model at the first, middle and last
frame of each raise, and gives the bound with the largest translation of the two-way study
(validation/out/stability_thoracoscapular/stability_summary.csv, if present).

Run: python validation/muscle_path_bound.py  (needs the extra opensim)
"""

import csv
from pathlib import Path

import numpy as np

from fecontact.osim.tasks import TASKS, model_path, motion_path

SUMMARY = Path("validation/out/stability_thoracoscapular/stability_summary.csv")
OUT = Path("validation/out/muscle_path_bound.md")


def crossing_lengths_mm(task: str) -> dict[str, float]:
    """The shortest segment between the humerus and another body, per muscle, over three frames."""
    import opensim as osim

    osim.Logger.setLevelString("off")
    model = osim.Model(str(model_path(task)))
    state = model.initSystem()
    motion = osim.TimeSeriesTable(str(motion_path(task)))
    labels = list(motion.getColumnLabels())
    coords = {model.getCoordinateSet().get(i).getName(): model.getCoordinateSet().get(i)
              for i in range(model.getCoordinateSet().getSize())}
    lengths: dict[str, float] = {}
    for row in (0, motion.getNumRows() // 2, motion.getNumRows() - 1):
        values = motion.getRowAtIndex(row)
        for j, label in enumerate(labels):
            c = coords.get(label)
            if c is not None and not c.getLocked(state):
                c.setValue(state, np.radians(values[j]) if c.getMotionType() == 1 else values[j], False)
        model.assemble(state)
        model.realizePosition(state)
        for i in range(model.getMuscles().getSize()):
            muscle = model.getMuscles().get(i)
            path = muscle.getGeometryPath().getCurrentPath(state)
            points = [path.get(k) for k in range(path.getSize())]
            bodies = [p.getParentFrame().findBaseFrame().getName() for p in points]
            where = [np.array(p.getLocationInGround(state).to_numpy()) for p in points]
            for k in range(len(points) - 1):
                if (bodies[k] == "humerus") != (bodies[k + 1] == "humerus"):
                    length = 1e3 * float(np.linalg.norm(where[k + 1] - where[k]))
                    lengths[muscle.getName()] = min(lengths.get(muscle.getName(), np.inf), length)
    return lengths


def main() -> None:
    largest = None
    if SUMMARY.exists():
        with SUMMARY.open() as f:
            rows = list(csv.DictReader(f))
        largest = {r["task"]: float(r["translation_max_mm"]) for r in rows if r["formulation"] == "contact"}
    lines = ["| raise | shortest segments off the humerus (mm) | largest translation, two-way (mm) | "
             "bound on the turn of a line of action |", "| --- | --- | --- | --- |"]
    for task in TASKS:
        lengths = crossing_lengths_mm(task)
        short = sorted((v, k) for k, v in lengths.items())[:3]
        d = None if largest is None else largest.get(task)
        bound = "-" if d is None else f"{d / short[0][0]:.1%} ({short[0][1]}), {d / short[1][0]:.1%} (next)"
        lines.append(f"| {task} | " + ", ".join(f"{k} {v:.1f}" for v, k in short)
                     + f" | {'-' if d is None else f'{d:.2f}'} | {bound} |")
    text = "\n".join(lines) + "\n"
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
