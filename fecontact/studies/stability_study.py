"""`fecontact study stability`: every stability formulation on the three Orthoload S8R
raises, compared with the in vivo force (magnitude RMSE and extreme errors in %BW, as Hasan
et al. 2025 Fig. 3d; direction on the glenoid plane, Fig. 4), and the sensitivity runs (penalty
weight u = 1, 3, 10 for the planar and curve penalties; perimeter scale 0.5, 1, 2 for the
polynomial, as Hasan et al. 2025 Fig. 6 and Fig. 10)."""

from __future__ import annotations

import time

import numpy as np

from ..core.columns import OUTPUTS
from ..result import StudyResult
from ..shoulder3d.orthoload import (
    BODY_WEIGHT_N,
    DUMBBELL_KG,
    LOWPASS_HZ,
    TASKS,
    measured,
    subject_parameters,
    task_motion,
)
from ..stability.formulations import Stability
from ..stability.registry import FORMULATIONS, formulation, perimeter
from .stability3d import run_stability_3d

SENSITIVITY = [("planar", "u", 1.0), ("planar", "u", 10.0), ("curve", "u", 1.0), ("curve", "u", 10.0),
               ("polynomial", "scale", 0.5), ("polynomial", "scale", 2.0)]
SUMMARY_COLUMNS = list(OUTPUTS["stability-summary"].columns)


def magnitude_errors(pred_pct, ref_pct, ok) -> dict:
    """The GH force magnitude against the measured one.

    Parameters
    ----------
    pred_pct : numpy.ndarray
        The predicted magnitude per frame (%BW).
    ref_pct : numpy.ndarray
        The measured magnitude per frame (%BW).
    ok : numpy.ndarray of bool
        The solved frames.

    Returns
    -------
    dict
        ``frames``, ``solved``, ``rmse_BW_pct`` and the largest over- and underestimation
        (``max_over_BW_pct``, ``max_under_BW_pct``) over the solved frames, and both peaks
        (``peak_BW_pct``, ``measured_peak_BW_pct``); NaN without a solved frame.
    """
    err = (pred_pct - ref_pct)[ok]
    return {"frames": len(pred_pct), "solved": int(ok.sum()),
            "rmse_BW_pct": float(np.sqrt(np.mean(err**2))) if err.size else np.nan,
            "max_over_BW_pct": float(err.max()) if err.size else np.nan,
            "max_under_BW_pct": float(err.min()) if err.size else np.nan,
            "peak_BW_pct": float(np.nanmax(pred_pct)) if np.isfinite(pred_pct).any() else np.nan,
            "measured_peak_BW_pct": float(ref_pct.max())}


def compare(table: dict, meas, stability: Stability, body_weight_N: float) -> dict:
    """Agreement of one run with the measured force (frames where both exist).

    Parameters
    ----------
    table : dict
        The run's per-frame table (``run_stability_3d``).
    meas : Measured
        The in vivo force at the same times (``shoulder3d.orthoload.measured``).
    stability : Stability
        The run's formulation (its perimeter, for ``on_perimeter``).
    body_weight_N : float
        The subject's body weight (N).

    Returns
    -------
    dict
        ``magnitude_errors``'s entries, the mean directions on the glenoid plane (predicted
        and measured), the direction RMSE, the shares of frames inside each limit and on the
        perimeter, the median r_sc, the share distracted, the rotator cuff share, the largest
        reserve (N m) and the solve time per frame (ms).
    """
    ok = table["success"] > 0
    pred = 100 * table["F_GH_BW"]
    ref = 100 * meas.magnitude / body_weight_N
    d_pred = np.column_stack([table["direction_si"], table["direction_ap"]])
    d_ref = meas.direction
    on = np.zeros(len(pred), dtype=bool)
    per = formulation(stability).perimeter
    if per is not None:
        lim = perimeter(per).limit(np.nan_to_num(d_pred), stability)
        on = np.abs(table["r_sc"] - lim) <= 0.01 * lim
    return {**magnitude_errors(pred, ref, ok),
            "mean_direction_si": float(np.nanmean(d_pred[ok, 0])),
            "mean_direction_ap": float(np.nanmean(d_pred[ok, 1])),
            "measured_mean_direction_si": float(d_ref[:, 0].mean()),
            "measured_mean_direction_ap": float(d_ref[:, 1].mean()),
            "direction_rmse": float(np.sqrt(np.nanmean(((d_pred - d_ref)[ok] ** 2).sum(1)))),
            "inside_circle": float(np.nanmean(table["inside_circle"][ok])),
            "inside_ellipse": float(np.nanmean(table["inside_ellipse"][ok])),
            "inside_polynomial": float(np.nanmean(table["inside_polynomial"][ok])),
            "on_perimeter": float(on[ok].mean()), "median_r_sc": float(np.nanmedian(table["r_sc"][ok])),
            "distracted": float(np.mean(table["F_GH_compression_N"][ok] <= 0)),
            "rotator_cuff_share": float(np.nanmean(table["rotator_cuff_share"][ok])),
            "max_reserve_Nm": float(np.nanmax(table["reserve_norm_Nm"])),
            "ms_per_frame": float(np.mean(table["solve_ms"]))}


def variants(sensitivity: bool = True, formulations=FORMULATIONS):
    """The formulations the study runs.

    Parameters
    ----------
    sensitivity : bool
        Add the sensitivity runs (``SENSITIVITY``).
    formulations : sequence of str
        The formulations' names (default: every one).

    Returns
    -------
    list of Stability
        Each formulation with its defaults, then the sensitivity variants.
    """
    out = [Stability(name) for name in formulations]
    if sensitivity:
        out += [Stability(name).replace(**{field: value}) for name, field, value in SENSITIVITY]
    return out


def run_study(tasks=tuple(TASKS), sensitivity: bool = True, on_run=None, every: int = 1, params=None,
              formulations=FORMULATIONS):
    """Every formulation on the Orthoload S8R raises, against the in vivo force.

    Parameters
    ----------
    tasks : sequence of str
        The tasks (default: every task of ``shoulder3d.orthoload.TASKS``).
    sensitivity : bool
        Add the sensitivity runs.
    on_run : callable, optional
        ``on_run(task, label, row)`` after each run (a progress line).
    every : int
        Use every n-th kinematic frame (quick looks; the published comparison uses every
        frame).
    params : Shoulder3DParameters, optional
        The subject's 3D parameters (default: Terrier et al. 2010 scaled to S8R).
    formulations : sequence of str
        The formulations' names (default: every one).

    Returns
    -------
    StudyResult
        ``table()``: one row per task and variant (``SUMMARY_COLUMNS``); ``parts``: ``rows``
        (the same as dicts), ``tables`` (task -> label -> per-frame table) and ``measured``
        (task -> Measured).
    """
    p = params or subject_parameters()
    t_start = time.perf_counter()
    rows: list[dict] = []
    tables: dict[str, dict] = {}
    meas_all: dict = {}
    for task in tasks:
        motion = task_motion(task, every)
        meas = measured(task, motion.t)
        meas_all[task], tables[task] = meas, {}
        for st in variants(sensitivity, formulations):
            t0 = time.perf_counter()
            table = run_stability_3d(p, motion, st).table()
            wall = time.perf_counter() - t0
            label = label_of(st)
            tables[task][label] = table
            row = {"task": task, "formulation": st.name, "u": st.u, "scale": st.scale}
            row.update(compare(table, meas, st, p.body_weight_N))
            row["task_s"] = wall
            rows.append(row)
            if on_run:
                on_run(task, label, row)
    meta = {"tasks": list(tasks), "body_weight_N": BODY_WEIGHT_N, "dumbbell_kg": DUMBBELL_KG,
            "lowpass_hz": LOWPASS_HZ, "sensitivity": sensitivity, "every": every}
    solved = all(r["solved"] == r["frames"] for r in rows)
    return StudyResult(success=solved, message="every frame solved" if solved else "some frames unsolved",
                       timings={"solve": time.perf_counter() - t_start}, name="stability",
                       columns=summary_table(rows), parts={"rows": rows, "tables": tables, "measured": meas_all},
                       meta=meta)


def label_of(st: Stability) -> str:
    """A formulation's label: its name, with ``u`` and ``scale`` where they differ from its
    defaults.

    Parameters
    ----------
    st : Stability
        The formulation.

    Returns
    -------
    str
        E.g. ``"planar (u=10)"``.
    """
    default, extra = Stability(st.name), []
    if st.u != default.u:
        extra.append(f"u={st.u:g}")
    if st.scale != default.scale:
        extra.append(f"scale={st.scale:g}")
    return st.name + (f" ({', '.join(extra)})" if extra else "")


def summary_table(rows) -> dict:
    """The summary rows as columns.

    Parameters
    ----------
    rows : sequence of dict
        One dict per task and variant.

    Returns
    -------
    dict
        ``SUMMARY_COLUMNS`` -> arrays.
    """
    return {c: np.array([r[c] for r in rows]) for c in SUMMARY_COLUMNS}
