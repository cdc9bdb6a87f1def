"""Recruitment with a stability formulation of Hasan et al. 2025 over a motion on an OpenSim
model, from the motion's maps: frame by frame, each warm-started from and bounded by the
previous one (the problem of each frame: ``fecontact.osim.recruitment``)."""

from __future__ import annotations

import time

import numpy as np

from ..core import checks
from ..core.joint_force import reaction_columns
from ..errors import InputError
from ..osim.glenoid import glenoid_axes, head_to_glenoid_m, in_glenoid_frame
from ..osim.linear_maps import MotionMaps
from ..osim.recruitment import activation_bounds, reachable_equality, reserve_weights
from ..result import StudyResult, per_frame_result
from ..stability.formulations import Stability
from ..stability.frame import FrameProblem, solve_frame

BODY_WEIGHT_RANGE_N = (10.0, 1e4)
"""A body weight for %BW: a newborn's to ten times an adult's (a denormal weight would make
every force infinite in %BW)."""


def frame_problem(maps: MotionMaps, k: int, scales, lower, upper):
    """Frame k as a ``FrameProblem`` whose unknowns are all of x (activations, reserve
    controls).

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps (SI units).
    k : int
        The frame's index.
    scales : numpy.ndarray
        The unknowns' scales: the cost is sum (x / scales)^2.
    lower : numpy.ndarray
        The activations' lower bounds (the reserves are unbounded).
    upper : numpy.ndarray
        The activations' upper bounds.

    Returns
    -------
    problem : FrameProblem
        The frame's recruitment problem.
    rank : int
        The rank of the reachable acceleration equality.
    """
    W, Q, r = reachable_equality(maps.acceleration[k], maps.acceleration0[k], maps.qddot[k])
    G, g = maps.reaction[k], maps.reaction0[k]
    nm = maps.n_muscles
    prob = FrameProblem.from_reaction(W, Q, scales, -g, G.T, glenoid_axes(maps.markers[k]))
    prob.lower = np.concatenate([lower, np.full(len(scales) - nm, -np.inf)])
    prob.upper = np.concatenate([upper, np.full(len(scales) - nm, np.inf)])
    prob.force_scale = float(np.abs(G[:, :nm]).sum())
    return prob, r


def frame_stability(s: Stability, markers) -> Stability:
    """The formulation with this frame's head-to-glenoid distance (the curve penalty's).

    Parameters
    ----------
    s : Stability
        The formulation.
    markers : dict
        The frame's marker positions (m).

    Returns
    -------
    Stability
        ``s`` with ``glenoid_distance_mm`` of this frame and no reserve weight (the reserves
        are in the unknowns).
    """
    return s.replace(glenoid_distance_mm=1e3 * float(head_to_glenoid_m(markers)), reserve_weight=None)


def _solve_motion(maps: MotionMaps, solve_one, scales):
    """Frame by frame, each warm-started from and bounded by the previous one:
    ``solve_one(prob, k, previous)`` solves frame k."""
    nm = maps.n_muscles
    dt = float(np.median(np.diff(maps.t))) if maps.frames > 1 else 0.0
    lower, upper = np.zeros(nm), np.ones(nm)
    frames, ranks, previous = [], [], None
    for k in range(maps.frames):
        prob, r = frame_problem(maps, k, scales, lower, upper)
        fr = solve_one(prob, k, previous)
        frames.append(fr)
        ranks.append(r)
        if fr.success:
            previous = fr.x
            lower, upper = activation_bounds(fr.x[:nm] / scales[:nm], dt)
        else:                                      # no solution to chain from: the full range
            previous, lower, upper = None, np.zeros(nm), np.ones(nm)
    return frames, np.array(ranks)


def formulation_solver(maps: MotionMaps, s: Stability, path: str):
    """The per-frame solver of a formulation of Hasan et al. 2025 (``stability.frame``).

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps (the markers of each frame).
    s : Stability
        The formulation.
    path : {"auto", "convex", "nonlinear"}
        How each frame is solved.

    Returns
    -------
    callable
        ``solve_one(prob, k, previous)`` -> the frame's ``StabilityFrame``.
    """
    return lambda prob, k, previous: solve_frame(prob, frame_stability(s, maps.markers[k]), previous=previous,
                                                 path=path)


def check_inputs(stability: Stability, body_weight_N: float) -> float:
    """What ``recruit`` refuses, checked before any map is built or solved.

    Parameters
    ----------
    stability : Stability
        The formulation; it must have a reserve weight (the closed chain cannot follow the
        measured accelerations without reserves).
    body_weight_N : float
        The body weight for %BW (N), within ``BODY_WEIGHT_RANGE_N``.

    Returns
    -------
    float
        The reserve weight.

    Raises
    ------
    InputError
        Without reserves, or for a body weight out of range.
    """
    if stability.reserve_weight is None:
        raise InputError("stability.reserve_weight", "an OpenSim model needs its reserves (the closed chain "
                         "cannot follow the measured accelerations without them): give a weight > 0")
    checks.number("body_weight_N", body_weight_N, low=BODY_WEIGHT_RANGE_N[0], high=BODY_WEIGHT_RANGE_N[1])
    return stability.reserve_weight


def recruit(maps: MotionMaps, stability: Stability, body_weight_N: float, reserve_rule: str = "joint",
            path: str = "auto", solve_one=None) -> StudyResult:
    """Recruitment over the motion of ``maps``. ``stability.reserve_weight``: the weight of
    the reserves of the glenohumeral and scapulothoracic coordinates (others 1; see
    ``reserve_weights``). ``table()``: the columns of ``recruit_columns``.

    Parameters
    ----------
    maps : MotionMaps
        The motion's linear maps from OpenSim (``osim.linear_maps.build_maps``, or the cache).
    stability : Stability
        The formulation of Hasan et al. 2025 and its parameters.
    body_weight_N : float
        Body weight (N, > 0), the unit of ``F_GH_BW`` (830 for the Orthoload subject S8R).
    reserve_rule : {"joint", "position"}
        How the reserve weight is applied: to the glenohumeral and scapulothoracic
        coordinates' reserves (``joint``), or by actuator position as the published solver
        does (``position``).
    path : {"auto", "convex", "nonlinear"}
        How each frame is solved.
    solve_one : callable, optional
        ``solve_one(prob, k, previous)`` -> frame k's ``StabilityFrame``, in place of the
        formulation's (``formulation_solver``): e.g. the cartilage's two-way coupling.

    Returns
    -------
    StudyResult
        ``table()``: one row per frame (``recruit.csv``'s columns: time, the GH force in N and
        body weights, its glenoid components, ``r_sc``, activations, reserves, ``success``);
        ``meta``: model, motion, formulation, reserve weights, timings.

    Examples
    --------
    >>> from fecontact.osim.linear_maps import build_maps
    >>> from fecontact.osim.tasks import RESERVE_RULE, model_path, motion_path
    >>> maps = build_maps(model_path("posterior"), motion_path("posterior"))  # doctest: +SKIP
    >>> tsm = recruit(maps, Stability("ellipse"), 830.0, RESERVE_RULE)  # doctest: +SKIP
    >>> round(float(tsm.table()["F_GH_BW"].max()), 2)  # doctest: +SKIP
    1.32
    """
    heavy = check_inputs(stability, body_weight_N)
    t0 = time.perf_counter()
    w = reserve_weights(maps, heavy, reserve_rule)
    scales = np.concatenate([np.ones(maps.n_muscles), 1.0 / np.sqrt(w)])
    frames, ranks = _solve_motion(maps, solve_one or formulation_solver(maps, stability, path), scales)
    table = recruit_columns(maps, frames, body_weight_N)
    table["rank"] = ranks.astype(float)
    meta = {"model": maps.model, "motion": maps.motion, "stability": stability.name, "u": stability.u,
            "scale": stability.scale, "reserve_weight": stability.reserve_weight, "reserve_rule": reserve_rule,
            "reserve_weights": dict(zip(maps.reserves, w.tolist())), "path": path,
            "body_weight_N": body_weight_N, "rank": sorted({int(r) for r in ranks})}
    return per_frame_result(stability.name, frames, maps.t, table, meta, time.perf_counter() - t0)


def recruit_columns(maps: MotionMaps, frames, body_weight_N: float) -> dict[str, np.ndarray]:
    """One row per frame of a recruitment on an OpenSim model.

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps.
    frames : sequence of StabilityFrame
        The frames' solutions.
    body_weight_N : float
        The body weight (N).

    Returns
    -------
    dict
        Time (s), the force on the scapula in ground (N) and its magnitude (N, BW), in the
        glenoid frame (compression, superior, anterior; N), r_sc, its direction on the
        glenoid plane (superior, anterior over compression), activations, reserve controls,
        the residual of the acceleration match and the solve time; NaN forces where a frame
        has no solution.
    """
    x = np.array([f.x for f in frames])
    force = np.einsum("nij,nj->ni", maps.reaction, np.nan_to_num(x)) + maps.reaction0
    force[~np.array([f.success for f in frames])] = np.nan
    gl = in_glenoid_frame(force, glenoid_axes(maps.markers))
    acc = np.einsum("nij,nj->ni", maps.acceleration, np.nan_to_num(x)) + maps.acceleration0 - maps.qddot
    mag = np.linalg.norm(force, axis=1)
    out = {"time_s": maps.t, **reaction_columns(force, gl[:, 0], gl[:, 1:], body_weight_N)}
    nm = maps.n_muscles
    out.update({f"a_{m}": x[:, i] for i, m in enumerate(maps.muscles)})
    out.update({f"reserve_{c}": x[:, nm + j] for j, c in enumerate(maps.reserve_coordinates)})
    out["acc_residual"] = np.where(np.isnan(mag), np.nan, np.linalg.norm(acc, axis=1))
    out["success"] = np.array([float(f.success) for f in frames])
    out["objective"] = np.array([f.objective for f in frames])
    out["solve_ms"] = np.array([1e3 * f.solve_s for f in frames])
    return out
