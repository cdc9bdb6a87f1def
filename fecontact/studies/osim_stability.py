"""The stability formulations on an OpenSim model (the thoracoscapular model of Hasan et al.
2025): every formulation and the paper's sensitivity variants on the three Orthoload S8R
raises, against the in vivo force (magnitude RMSE, extreme errors and peak in %BW, direction
on the glenoid plane; Hasan et al. 2025 Fig. 3 and 4) and, frame by frame, against the
paper's published solutions (force magnitude and direction, and which of the two solutions
is feasible and cheaper)."""

from __future__ import annotations

import time

import numpy as np

from ..core.columns import OUTPUTS
from ..core.joint_force import shear_ratio
from ..osim.glenoid import glenoid_axes, in_glenoid_frame
from ..osim.linear_maps import MotionMaps
from ..osim.recruitment import reserve_weights
from ..osim.tasks import CURVE_GEOMETRY, PUBLISHED_RMSE_BW_PCT, RESERVE_RULE, PublishedSolution, variant_key
from ..result import StudyResult
from ..shoulder3d.orthoload import BODY_WEIGHT_N, measured
from ..stability.formulations import CARTILAGE, CARTILAGE_ONE_WAY, Stability
from ..stability.registry import FORMULATIONS, formulation
from .osim_recruit import frame_stability, recruit
from .stability_study import label_of, magnitude_errors, variants

OSIM_COLUMNS = list(OUTPUTS["stability-summary-thoracoscapular"].columns)
ONE_WAY = CARTILAGE_ONE_WAY
"""The row of the None formulation's force under the cap (the one-way coupling)."""
CARTILAGE_ROWS = (CARTILAGE, ONE_WAY)
"""The cartilage's rows beside the eight formulations: two-way, then one-way."""
STUDY_FORMULATIONS = tuple(FORMULATIONS) + CARTILAGE_ROWS
"""What the thoracoscapular study runs by default."""
TRANSLATION_BANDS_MM = {"superior-inferior": 2.5, "anterior-posterior": 6.0}
"""The in vivo ranges of the head's translation during raises the cartilage's rows are read
against (Graichen et al. 2000, Giphart et al. 2013, Massimini et al. 2012)."""


def thoracoscapular_stability(st: Stability) -> Stability:
    """A formulation as the published thoracoscapular solutions were computed (their cavity
    sphere, where the formulation has one).

    Parameters
    ----------
    st : Stability
        The formulation.

    Returns
    -------
    Stability
        ``st`` with the cavity of ``osim.tasks.CURVE_GEOMETRY``.
    """
    return formulation(st).with_cavity(st, CURVE_GEOMETRY["cavity_radius_mm"], CURVE_GEOMETRY["cavity_centre_mm"])


def solve_path(st: Stability) -> str:
    """The solve path of a formulation on the thoracoscapular model.

    Formulations that warm-started SQP solves faster (the planar and conditional penalties:
    on the thoracoscapular raises it reaches the global scan's objective in every frame, to
    4e-8, at a tenth of its time) take it; the others the automatic path.

    Parameters
    ----------
    st : Stability
        The formulation.

    Returns
    -------
    str
        ``"nonlinear"`` or ``"auto"``.
    """
    return "nonlinear" if formulation(st).warm_sqp else "auto"


def in_vivo(table, meas, body_weight_N: float) -> dict:
    """Agreement with the measured force.

    Parameters
    ----------
    table : dict
        A recruitment's per-frame table.
    meas : Measured
        The in vivo force at the same times.
    body_weight_N : float
        The body weight (N).

    Returns
    -------
    dict
        ``stability_study.magnitude_errors``'s entries (%BW), ``direction_error_deg`` (the RMS
        angle between the predicted and measured forces in the glenoid frame) and the mean
        directions on the glenoid plane, predicted and measured.
    """
    ok = table["success"] > 0
    if not ok.any():                               # no frame solved (e.g. none the cap holds)
        nan = dict.fromkeys(("direction_error_deg", "mean_direction_si", "mean_direction_ap",
                             "measured_mean_direction_si", "measured_mean_direction_ap"), np.nan)
        return {**magnitude_errors(100 * table["F_GH_BW"], 100 * meas.magnitude / body_weight_N, ok), **nan}
    pred = np.column_stack([table["direction_si"], table["direction_ap"], np.ones(len(ok))])[ok]
    ref = np.column_stack([meas.direction, np.ones(len(ok))])[ok]
    cos = np.sum(pred * ref, 1) / np.linalg.norm(pred, axis=1) / np.linalg.norm(ref, axis=1)
    return {**magnitude_errors(100 * table["F_GH_BW"], 100 * meas.magnitude / body_weight_N, ok),
            "direction_error_deg": float(np.degrees(np.sqrt(np.mean(np.arccos(np.clip(cos, -1, 1)) ** 2)))),
            "mean_direction_si": float(np.mean(pred[:, 0])), "mean_direction_ap": float(np.mean(pred[:, 1])),
            "measured_mean_direction_si": float(np.mean(ref[:, 0])),
            "measured_mean_direction_ap": float(np.mean(ref[:, 1]))}


def glenoid_force_of(maps: MotionMaps, x) -> np.ndarray:
    """The GH force that unknowns give, in the glenoid frame.

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps.
    x : numpy.ndarray, shape (n, nx)
        The unknowns (activations, reserve controls) per frame.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        (compression, superior, anterior), in N.
    """
    return in_glenoid_frame(np.einsum("nij,nj->ni", maps.reaction, x) + maps.reaction0, glenoid_axes(maps.markers))


def objective_of(maps: MotionMaps, st: Stability, weights, x) -> np.ndarray:
    """The formulation's objective of unknowns, frame by frame: sum a^2 + sum w c^2 + its
    penalty at the r_sc of the force x gives.

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps.
    st : Stability
        The formulation.
    weights : numpy.ndarray
        The unknowns' weights (1 for activations, the reserve weights).
    x : numpy.ndarray, shape (n, nx)
        The unknowns per frame.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The objective per frame.
    """
    gl = glenoid_force_of(maps, x)
    r = shear_ratio(gl[:, 0], gl[:, 1:])
    pen = [formulation(st).penalty_of(frame_stability(st, maps.markers[k]), float(r[k])) for k in range(len(r))]
    return np.sum(weights * x**2, axis=1) + np.array(pen)


def published_infeasible(maps: MotionMaps, st: Stability, x) -> int:
    """Frames where the published solution leaves the formulation's perimeter (by more than
    1 %) or, for Point, the glenoid axis (by more than 0.01 deg).

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps.
    st : Stability
        The formulation.
    x : numpy.ndarray, shape (n, nx)
        The published unknowns per frame.

    Returns
    -------
    int
        The number of such frames.
    """
    gl = glenoid_force_of(maps, x)
    return int(np.sum(formulation(st).violated(gl[:, 1:], gl[:, 0], st, rtol=0.01)))


def agreement(table, maps: MotionMaps, st: Stability, pub: PublishedSolution | None) -> dict:
    """Frame-by-frame agreement with a published solution (NaN where there is none).

    Parameters
    ----------
    table : dict
        The recruitment's per-frame table.
    maps : MotionMaps
        The motion's maps.
    st : Stability
        The formulation.
    pub : PublishedSolution or None
        The published solution of the same variant.

    Returns
    -------
    dict
        ``agree_median_pct`` and ``agree_max_pct`` (force magnitude, %),
        ``agree_direction_max_deg``, ``objective_ratio_median`` (ours over the published one's)
        and ``published_infeasible_frames``.
    """
    keys = ("agree_median_pct", "agree_max_pct", "agree_direction_max_deg", "objective_ratio_median",
            "published_infeasible_frames")
    if pub is None or len(pub.t) != maps.frames:
        return dict.fromkeys(keys, np.nan)
    f = np.column_stack([table["F_GH_x_N"], table["F_GH_y_N"], table["F_GH_z_N"]])
    mag, ref = np.linalg.norm(f, axis=1), np.linalg.norm(pub.force, axis=1)
    diff = 100 * np.abs(mag - ref) / ref
    ang = np.degrees(np.arccos(np.clip(np.sum(f * pub.force, 1) / (mag * ref), -1, 1)))
    w = np.concatenate([np.ones(maps.n_muscles), reserve_weights(maps, st.reserve_weight or 10.0, RESERVE_RULE)])
    x_pub = np.column_stack([pub.activations, pub.reserves])
    ratio = table["objective"] / objective_of(maps, st, w, x_pub)
    return dict(zip(keys, (float(np.nanmedian(diff)), float(np.nanmax(diff)), float(np.nanmax(ang)),
                           float(np.nanmedian(ratio)), published_infeasible(maps, st, x_pub))))


def cartilage_row(table: dict, response) -> dict:
    """What the cartilage says of a raise: the head's translation ranges, the peak pressure,
    the contact area and the frames in contact.

    Parameters
    ----------
    table : dict
        A recruitment's per-frame table with the cap's columns (``OSIM_CONTACT``).
    response : CartilageResponse or None
        The cap's response (None: the formulation was not seen by the cap; every entry NaN).

    Returns
    -------
    dict
        ``translation_si_range_mm``, ``translation_ap_range_mm`` (max - min over the frames
        in contact, against the in vivo bands ``TRANSLATION_BANDS_MM``),
        ``translation_max_mm`` (the largest across the glenoid face), ``peak_pressure_MPa``,
        ``max_contact_area_mm2`` and ``contact_frames``.
    """
    keys = ("translation_si_range_mm", "translation_ap_range_mm", "translation_max_mm", "peak_pressure_MPa",
            "max_contact_area_mm2", "contact_frames")
    if response is None:
        return dict.fromkeys(keys, np.nan)
    held = table["contact_converged"] > 0
    if not held.any():
        return dict(dict.fromkeys(keys, np.nan), contact_frames=0)
    si, ap = table["translation_si_mm"][held], table["translation_ap_mm"][held]
    return dict(zip(keys, (float(np.ptp(si)), float(np.ptp(ap)), float(np.max(np.hypot(si, ap))),
                           float(np.max(table["max_pressure_MPa"][held])),
                           float(np.max(table["contact_area_mm2"][held])), int(held.sum()))))


def one_way(table: dict, head_radius_mm: float, on_frame=None):
    """A formulation's solution as the cartilage sees it (one-way): its table with the cap's
    columns, the frames the cap cannot hold marked unsolved. The cap is the two-way
    coupling's (meshed at ``osim_contact_two_way.MESH_MM``), so that the two rows compare.

    Parameters
    ----------
    table : dict
        The recruitment's per-frame table.
    head_radius_mm : float
        The subject's head radius (mm).
    on_frame : callable, optional
        ``on_frame(row)`` after each solved frame.

    Returns
    -------
    table : dict
        A copy with the cap's columns; ``success`` 0 and the force NaN where the cap holds
        no solution.
    response : CartilageResponse
        The cap's response.
    """
    from .osim_contact import cartilage_response
    from .osim_contact_two_way import two_way_cap

    response = cartilage_response(table, head_radius_mm, two_way_cap(), on_frame=on_frame)
    out = {k: np.array(v, dtype=float, copy=True) for k, v in table.items()}
    out.update(response.columns)
    lost = out["contact_converged"] == 0
    out["success"] = np.where(lost, 0.0, out["success"])
    for k in out:
        if k.startswith("F_GH") or k.startswith("direction") or k == "r_sc":
            out[k] = np.where(lost, np.nan, out[k])
    return out, response


def _cartilage_runs(maps, head_radius_mm, names, none_table):
    """(label, u, table, response) of the cartilage's rows: two-way (u the coupling's weight)
    and one-way (under None, no weight)."""
    from .osim_contact_two_way import CouplingSettings, recruit_with_cartilage

    if CARTILAGE in names:
        settings = CouplingSettings()
        res = recruit_with_cartilage(maps, Stability("none"), BODY_WEIGHT_N, head_radius_mm, RESERVE_RULE,
                                     settings=settings)
        yield CARTILAGE, settings.u, res.table(), res.parts["cartilage"]
    if ONE_WAY in names:
        table = none_table()
        yield (ONE_WAY, np.nan, *one_way(table, head_radius_mm))


def _study_task(task: str, maps: MotionMaps, meas, published_of, sensitivity: bool, names, head_radius_mm,
                on_run):
    """The rows and per-frame tables of one task: the formulations, then the cartilage's."""
    rows: list[dict] = []
    tables: dict[str, dict] = {}

    def record(label: str, st: Stability, table: dict, t0: float, response=None, published=True, u=None):
        row = {"task": task, "formulation": label if label in CARTILAGE_ROWS else st.name,
               "u": st.u if u is None else u, "scale": st.scale}
        row.update(in_vivo(table, meas, BODY_WEIGHT_N))
        row["published_rmse_BW_pct"] = (PUBLISHED_RMSE_BW_PCT[task].get(st.name, np.nan)
                                        if published and label == st.name else np.nan)
        pub = published_of(variant_key(st.name, st.u, st.scale), task) if published else None
        row.update(agreement(table, maps, st, pub))
        row.update(cartilage_row(table, response))
        row["task_s"] = time.perf_counter() - t0
        tables[label] = table
        rows.append(row)
        if on_run:
            on_run(task, label, row)

    for base in variants(sensitivity, tuple(n for n in names if n not in CARTILAGE_ROWS)):
        st = thoracoscapular_stability(base)
        t0 = time.perf_counter()
        record(label_of(base), st, recruit(maps, st, BODY_WEIGHT_N, RESERVE_RULE, path=solve_path(st)).table(), t0)

    def none_table():
        return tables.get("none") or recruit(maps, thoracoscapular_stability(Stability("none")), BODY_WEIGHT_N,
                                             RESERVE_RULE).table()
    t0 = time.perf_counter()
    for label, u, table, response in _cartilage_runs(maps, head_radius_mm, names, none_table):
        record(label, Stability("none"), table, t0, response, published=False, u=u)
        t0 = time.perf_counter()
    return rows, tables


def run_osim_study(maps_of, published_of, tasks, sensitivity: bool = True, formulations=FORMULATIONS,
                   on_run=None, head_radius_of=None) -> StudyResult:
    """Every formulation on the thoracoscapular model, against the in vivo force and the
    published solutions.

    Parameters
    ----------
    maps_of : callable
        ``maps_of(task)`` -> the task's maps.
    published_of : callable
        ``published_of(key, task)`` -> the published solution of a variant, or None.
    tasks : sequence of str
        The tasks.
    sensitivity : bool
        Add the sensitivity variants.
    formulations : sequence of str
        The formulations' names (default: every one).
    on_run : callable, optional
        ``on_run(task, label, row)`` after each run.
    head_radius_of : callable, optional
        ``head_radius_of(task)`` -> the subject's head radius (mm); needed where
        ``formulations`` holds the cartilage's: ``CARTILAGE`` (two-way, the cap holds the
        joint force) or ``ONE_WAY`` (the None formulation's force under the cap).

    Returns
    -------
    StudyResult
        ``table()``: one row per task and variant (``OSIM_COLUMNS``); ``parts``: ``rows``,
        ``tables`` (task -> label -> per-frame table) and ``measured``.
    """
    t_start = time.perf_counter()
    rows: list[dict] = []
    tables: dict[str, dict] = {}
    meas_all: dict = {}
    names = tuple(formulations)
    if any(n in CARTILAGE_ROWS for n in names) and head_radius_of is None:
        raise ValueError("the cartilage's rows need head_radius_of")
    for task in tasks:
        maps = maps_of(task)
        meas_all[task] = measured(task, maps.t)
        radius = head_radius_of(task) if head_radius_of else None
        task_rows, tables[task] = _study_task(task, maps, meas_all[task], published_of, sensitivity, names, radius,
                                              on_run)
        rows += task_rows
    solved = all(r["solved"] == r["frames"] for r in rows)
    meta = {"tasks": list(tasks), "body_weight_N": BODY_WEIGHT_N, "sensitivity": sensitivity,
            "reserve_rule": RESERVE_RULE, "curve_geometry": CURVE_GEOMETRY}
    return StudyResult(success=solved, message="every frame solved" if solved else "some frames unsolved",
                       timings={"solve": time.perf_counter() - t_start}, name="stability-thoracoscapular",
                       columns={c: np.array([r[c] for r in rows]) for c in OSIM_COLUMNS},
                       parts={"rows": rows, "tables": tables, "measured": meas_all}, meta=meta)
