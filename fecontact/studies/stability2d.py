"""2D muscle recruitment on the algebraic model's geometry (Terrier et al. 2008): at each abduction
angle, minimise sum (F_i / Fmax_i)^2 (plus a stability formulation) subject to moment
equilibrium about the fixed head centre and 0 <= F <= Fmax, instead of prescribing the
ratios r_K.

The 2D model of Terrier et al. 2008 is the XZ plane of Terrier et al. 2010, so the strengths
come from Terrier et al. 2010
Table 1: Fmax = 40 N/cm^2 x PCSA. The glenoid face is the scapula frame's y axis (normal
+x, superior +y): the compression is F_GH,x and the superior shear of the force on the
glenoid is -F_GH,y (so v / c = tan of the contact angle beta, ``core.joint_force.contact_angle_deg``).
"""

from __future__ import annotations

import time

import numpy as np

from ..core.geometry import cross
from ..core.joint_force import gh_columns
from ..core.muscles import MUSCLES
from ..result import StudyResult, per_frame_result
from ..shoulder2d.algebraic import check_angles
from ..shoulder2d.loads import external_loads
from ..shoulder2d.muscle_lines import muscle_lines
from ..shoulder2d.parameters import ShoulderParameters
from ..shoulder3d.parameters import Shoulder3DParameters
from ..stability.formulations import Stability
from ..stability.frame import FrameProblem, frame_columns, solve_frame

GLENOID_2D = np.array([[0.0, 1.0], [1.0, 0.0]])      # rows: superior axis, outward normal


def fmax_2d(strength: Shoulder3DParameters | None = None) -> np.ndarray:
    """The 2D muscles' maximal forces: Fmax = 40 N/cm^2 x PCSA (Terrier et al. 2010, Table 1).

    Parameters
    ----------
    strength : Shoulder3DParameters, optional
        Where the strengths come from (default: the 3D model's defaults).

    Returns
    -------
    numpy.ndarray
        Fmax per muscle (N), in ``core.muscles.MUSCLES`` order.
    """
    return (strength or Shoulder3DParameters()).fmax


def problems_2d(params: ShoulderParameters, alpha_deg, fmax) -> tuple[list[FrameProblem], np.ndarray, np.ndarray]:
    """One FrameProblem per angle, and the glenohumeral and scapular angles.

    Parameters
    ----------
    params : ShoulderParameters
        The 2D model's geometry and loads.
    alpha_deg : array_like
        The abduction angles (degrees).
    fmax : array_like
        The muscles' maximal forces (N).

    Returns
    -------
    problems : list of FrameProblem
        The recruitment problem of each angle (moments in N m about the head centre).
    gh_deg : numpy.ndarray
        The glenohumeral angles (degrees).
    st_deg : numpy.ndarray
        The scapulothoracic angles (degrees).
    """
    alpha = check_angles(alpha_deg)
    gh_deg, st_deg = params.split_abduction(alpha)
    lines = muscle_lines(params, np.radians(gh_deg))
    loads = external_loads(params, np.radians(gh_deg), np.radians(st_deg))
    m_ext = np.sum([cross(x, f) for x, f in loads], axis=0) / 1000.0          # N m
    f_ext = np.sum([f for _, f in loads], axis=0)
    probs = [FrameProblem.from_reaction(lines.moment_arm[k][None, :] / 1000.0, np.array([-m_ext[k]]), fmax,
                                        -f_ext[k], lines.direction[k], GLENOID_2D)
             for k in range(len(alpha))]
    return probs, gh_deg, st_deg


def recruit_2d(params: ShoulderParameters, alpha_deg, stability: Stability, strength=None,
               path="auto") -> StudyResult:
    """Recruitment with ``stability`` over the angles, each warm-started from the previous one.

    Parameters
    ----------
    params : ShoulderParameters
        The 2D model's geometry and loads.
    alpha_deg : array_like
        The abduction angles (degrees).
    stability : Stability
        The stability formulation (Hasan et al. 2025).
    strength : Shoulder3DParameters, optional
        Where the strengths come from (``fmax_2d``).
    path : {"auto", "convex", "nonlinear"}
        How each angle is solved (``stability.frame.solve_frame``).

    Returns
    -------
    StudyResult
        ``table()``: the result-table columns plus the recruitment outputs, per angle;
        ``parts["frames"]``: the per-angle results.
    """
    t0 = time.perf_counter()
    fmax = fmax_2d(strength)
    probs, gh_deg, st_deg = problems_2d(params, alpha_deg, fmax)
    frames, prev = [], None
    for prob in probs:
        fr = solve_frame(prob, stability, previous=prev, path=path, two_d=True)
        frames.append(fr)
        prev = fr.x if fr.success else prev
    alpha = np.asarray(alpha_deg, dtype=float)
    forces = np.array([f.forces for f in frames])
    # the force of the glenoid on the humerus, from the compression and shear on the glenoid
    f_gh = np.array([[f.compression, -f.shear[0]] for f in frames])
    table = {"alpha_deg": alpha, "alpha_gh_deg": gh_deg, "alpha_st_deg": st_deg}
    table.update({f"F_{m}_N": forces[:, j] for j, m in enumerate(MUSCLES)})
    table.update(gh_columns(f_gh, params.body_weight_N))
    table.update(frame_columns(frames, forces))
    meta = {"stability": stability.name, "u": stability.u, "scale": stability.scale,
            "reserve_weight": stability.reserve_weight, "path": path}
    return per_frame_result(stability.name, frames, alpha, table, meta, time.perf_counter() - t0, "angle")
