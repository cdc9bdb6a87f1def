"""The result table of every sweep: column names, their order, and the
glenohumeral-force quantities every model derives the same way."""

from __future__ import annotations

import numpy as np

from .muscles import MUSCLES

RIM_ANGLE_DEG = 33.0
"""The glenoid rims seen from the head centre (66 degree arc): |beta| > 33 is edge loading."""

BASE_COLUMNS = (
    ["alpha_deg", "alpha_gh_deg", "alpha_st_deg"]
    + [f"F_{m}_N" for m in MUSCLES]
    + ["F_GH_N", "F_GH_x_N", "F_GH_y_N", "F_GH_BW", "contact_angle_deg", "stability_ratio"]
)
FE_COLUMNS = ["head_x_mm", "head_y_mm", "translation_mm", "iterations", "converged"]
AC_COLUMNS = ["max_pressure_MPa", "contact_width_mm"]


def columns_for(model: str) -> list[str]:
    """The table columns of a model: 'algebraic', 'bs' or 'ac'."""
    cols = list(BASE_COLUMNS)
    if model in ("bs", "ac"):
        cols += FE_COLUMNS
    if model == "ac":
        cols += AC_COLUMNS
    return cols


def contact_angle_deg(f_gh):
    """beta = atan2(-F_y, F_x) in degrees: where the line of action of the force of the
    glenoid on the humerus meets the articular surfaces, positive superior."""
    f = np.asarray(f_gh, dtype=float)
    return np.degrees(np.arctan2(-f[..., 1], f[..., 0]))


def shear_ratio(compression, shear):
    """|shear| / compression, shear (..., d); inf where the joint is not compressed."""
    c = np.asarray(compression, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.linalg.norm(np.asarray(shear, dtype=float), axis=-1) / c
    return np.where(c > 0.0, r, np.inf)


def stability_ratio(f_gh):
    """Shear over compression, |F_y| / F_x (inf where the joint is not compressed)."""
    f = np.asarray(f_gh, dtype=float)
    return shear_ratio(f[..., 0], f[..., 1:2])


def gh_columns(f_gh, body_weight_N: float) -> dict[str, np.ndarray]:
    """The F_GH columns from the force vectors (..., 2)."""
    f = np.asarray(f_gh, dtype=float)
    mag = np.linalg.norm(f, axis=-1)
    return {
        "F_GH_N": mag,
        "F_GH_x_N": f[..., 0],
        "F_GH_y_N": f[..., 1],
        "F_GH_BW": mag / body_weight_N,
        "contact_angle_deg": contact_angle_deg(f),
        "stability_ratio": stability_ratio(f),
    }


def glenoid_split(force_on_humerus, glenoid):
    """(compression c, shear v) of the force the humerus applies to the glenoid, from the
    force on the humerus (..., k) and the glenoid frame (..., d + 1, k; rows: the shear axes,
    then the outward normal). Broadcasts; c (...), v (..., d)."""
    f, g = np.asarray(force_on_humerus, dtype=float), np.asarray(glenoid, dtype=float)
    return np.einsum("...i,...i->...", f, g[..., -1, :]), -np.einsum("...ij,...j->...i", g[..., :-1, :], f)
