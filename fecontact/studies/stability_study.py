"""`fecontact study stability`: every stability formulation on the three Orthoload S8R
raises, compared with the in vivo force (magnitude RMSE and extreme errors in %BW, as seed
002 Fig. 3d; direction on the glenoid plane, Fig. 4), and the sensitivity runs (penalty
weight u = 1, 3, 10 for the planar and curve penalties; perimeter scale 0.5, 1, 2 for the
polynomial, as seed 002 Fig. 6 and Fig. 10)."""

from __future__ import annotations

import time

import numpy as np

from ..shoulder3d.orthoload import TASKS, measured, subject_parameters, task_motion
from ..stability.formulations import FORMULATIONS, Stability, perimeter_limit
from .stability3d import run_stability_3d

SENSITIVITY = [("planar", "u", 1.0), ("planar", "u", 10.0), ("curve", "u", 1.0), ("curve", "u", 10.0),
               ("polynomial", "scale", 0.5), ("polynomial", "scale", 2.0)]
SUMMARY_COLUMNS = ["task", "formulation", "u", "scale", "frames", "solved", "rmse_BW_pct", "max_over_BW_pct",
                   "max_under_BW_pct", "peak_BW_pct", "measured_peak_BW_pct", "mean_si", "mean_ap",
                   "measured_mean_si", "measured_mean_ap", "direction_rmse", "inside_circle", "inside_ellipse",
                   "inside_polynomial", "on_perimeter", "median_r_sc", "distracted", "rotator_cuff_share", "max_reserve_Nm",
                   "ms_per_frame", "task_s"]


def compare(table: dict, meas, stability: Stability, body_weight_N: float) -> dict:
    """Agreement of one run with the measured force (frames where both exist)."""
    ok = table["success"] > 0
    pred = 100 * table["R_BW"]
    ref = 100 * meas.magnitude / body_weight_N
    err = (pred - ref)[ok]
    d_pred = np.column_stack([table["direction_si"], table["direction_ap"]])
    d_ref = meas.direction
    on = np.zeros(len(pred), dtype=bool)
    if stability.name in ("circle", "ellipse", "polynomial", "conditional"):
        per = "circle" if stability.name == "conditional" else stability.name
        lim = perimeter_limit(per, np.nan_to_num(d_pred), stability)
        on = np.abs(table["r_sc"] - lim) <= 0.01 * lim
    return {"frames": len(pred), "solved": int(ok.sum()),
            "rmse_BW_pct": float(np.sqrt(np.mean(err**2))) if err.size else np.nan,
            "max_over_BW_pct": float(err.max()) if err.size else np.nan,
            "max_under_BW_pct": float(err.min()) if err.size else np.nan,
            "peak_BW_pct": float(np.nanmax(pred)), "measured_peak_BW_pct": float(ref.max()),
            "mean_si": float(np.nanmean(d_pred[ok, 0])), "mean_ap": float(np.nanmean(d_pred[ok, 1])),
            "measured_mean_si": float(d_ref[:, 0].mean()), "measured_mean_ap": float(d_ref[:, 1].mean()),
            "direction_rmse": float(np.sqrt(np.nanmean(((d_pred - d_ref)[ok] ** 2).sum(1)))),
            "inside_circle": float(np.nanmean(table["inside_circle"][ok])),
            "inside_ellipse": float(np.nanmean(table["inside_ellipse"][ok])),
            "inside_polynomial": float(np.nanmean(table["inside_polynomial"][ok])),
            "on_perimeter": float(on[ok].mean()), "median_r_sc": float(np.nanmedian(table["r_sc"][ok])),
            "distracted": float(np.mean(table["R_compression_N"][ok] <= 0)),
            "rotator_cuff_share": float(np.nanmean(table["rotator_cuff_share"][ok])),
            "max_reserve_Nm": float(np.nanmax(table["reserve_Nm"])),
            "ms_per_frame": float(np.mean(table["solve_ms"]))}


def variants(sensitivity: bool = True, formulations=FORMULATIONS):
    out = [Stability(name) for name in formulations]
    if sensitivity:
        out += [Stability(name).replace(**{field: value}) for name, field, value in SENSITIVITY]
    return out


def run_study(tasks=tuple(TASKS), sensitivity: bool = True, on_run=None, every: int = 1, params=None,
              formulations=FORMULATIONS):
    """(summary rows, {task: {label: table}}, {task: Measured}); ``every``: use every n-th
    kinematic frame (quick looks; the published comparison uses every frame); ``params``:
    the subject's 3D parameters (default: seed 000 scaled to S8R)."""
    p = params or subject_parameters()
    rows, tables, meas_all = [], {}, {}
    for task in tasks:
        motion = task_motion(task, every)
        meas = measured(task, motion.t)
        meas_all[task], tables[task] = meas, {}
        for st in variants(sensitivity, formulations):
            t0 = time.perf_counter()
            table, _ = run_stability_3d(p, motion, st)
            wall = time.perf_counter() - t0
            label = label_of(st)
            tables[task][label] = table
            row = {"task": task, "formulation": st.name, "u": st.u, "scale": st.scale}
            row.update(compare(table, meas, st, p.body_weight_N))
            row["task_s"] = wall
            rows.append(row)
            if on_run:
                on_run(task, label, row)
    return rows, tables, meas_all


def label_of(st: Stability) -> str:
    default, extra = Stability(st.name), []
    if st.u != default.u:
        extra.append(f"u={st.u:g}")
    if st.scale != default.scale:
        extra.append(f"scale={st.scale:g}")
    return st.name + (f" ({', '.join(extra)})" if extra else "")


def summary_table(rows) -> dict:
    return {c: np.array([r[c] for r in rows]) for c in SUMMARY_COLUMNS}


STUDY_FILES = ("stability_summary.csv", "stability_summary.md", "stability.json", "magnitude.png", "errors.png",
               "sensitivity.png") + tuple(f"direction_{t}.png" for t in TASKS) + tuple(f"frames_{t}.csv" for t in TASKS)


def write_study(out, tasks=tuple(TASKS), sensitivity: bool = True, on_run=None, every: int = 1) -> list[dict]:
    """Run the study and write its table, per-frame tables, summary and figures into out."""
    from .._version import __version__
    from ..io.files import write_json, write_table
    from ..shoulder3d.orthoload import BODY_WEIGHT_N, DUMBBELL_KG, LOWPASS_HZ
    from ..plotting.stability import plot_directions, plot_errors, plot_magnitudes, plot_sensitivity

    t0 = time.perf_counter()
    rows, tables, meas_all = run_study(tasks, sensitivity, on_run, every)
    write_table(out / "stability_summary.csv", summary_table(rows), SUMMARY_COLUMNS)
    d_mm = Stability().glenoid_distance_mm
    for task in tasks:
        meas = meas_all[task]
        frames = {"time_s": meas.t, "measured_BW_pct": 100 * meas.magnitude / BODY_WEIGHT_N,
                  "measured_si": meas.direction[:, 0], "measured_ap": meas.direction[:, 1]}
        for label, t in tables[task].items():
            key = label.replace(" ", "").replace("(", "_").replace(")", "").replace(",", "_").replace("=", "")
            frames[f"{key}_BW_pct"] = 100 * t["R_BW"]
            frames[f"{key}_si"], frames[f"{key}_ap"] = t["direction_si"], t["direction_ap"]
        write_table(out / f"frames_{task}.csv", frames, list(frames))
        plot_directions(tables[task], meas, out / f"direction_{task}.png",
                        f"{task} raise: GH force direction on the glenoid plane", d_mm)
    plot_magnitudes(tables, meas_all, out / "magnitude.png", BODY_WEIGHT_N)
    plot_errors(rows, out / "errors.png")
    if sensitivity:
        plot_sensitivity(tables[tasks[0]], meas_all[tasks[0]], out / "sensitivity.png",
                         f"sensitivity, {tasks[0]} raise", BODY_WEIGHT_N, d_mm)
    (out / "stability_summary.md").write_text(markdown(rows))
    write_json(out / "stability.json", {"version": __version__, "tasks": list(tasks), "body_weight_N": BODY_WEIGHT_N,
                                        "dumbbell_kg": DUMBBELL_KG, "lowpass_hz": LOWPASS_HZ,
                                        "wall_s": time.perf_counter() - t0, "sensitivity": sensitivity,
                                        "every": every})
    return rows


def markdown(rows) -> str:
    lines = ["| task | formulation | RMSE (%BW) | max over / under (%BW) | peak / measured (%BW) | mean direction "
             "(si, ap) / measured | inside circle | on perimeter | rotator cuff share | max reserve (N m) | "
             "ms per frame |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        label = label_of(Stability(r["formulation"], u=r["u"], scale=r["scale"]))
        lines.append(f"| {r['task']} | {label} | {r['rmse_BW_pct']:.1f} | {r['max_over_BW_pct']:+.1f} / "
                     f"{r['max_under_BW_pct']:+.1f} | {r['peak_BW_pct']:.0f} / {r['measured_peak_BW_pct']:.0f} | "
                     f"({r['mean_si']:+.2f}, {r['mean_ap']:+.2f}) / ({r['measured_mean_si']:+.2f}, "
                     f"{r['measured_mean_ap']:+.2f}) | {100 * r['inside_circle']:.0f} % | "
                     f"{100 * r['on_perimeter']:.0f} % | {r['rotator_cuff_share']:.2f} | {r['max_reserve_Nm']:.2f} | "
                     f"{r['ms_per_frame']:.1f} |")
    return "\n".join(lines) + "\n"
