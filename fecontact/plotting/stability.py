"""Figures of the stability formulations: GH force magnitude against the in vivo force
(Hasan et al. 2025 Fig. 3), its errors (Fig. 3d), its direction on the glenoid plane with the
perimeters (Fig. 4), the sensitivity runs (Fig. 6, Fig. 10), and one recruitment run."""

from __future__ import annotations

import numpy as np

from ..core.muscles import MUSCLES
from ..stability.formulations import CARTILAGE, CARTILAGE_ONE_WAY, Stability
from ..stability.registry import FORMULATIONS, PERIMETERS, REGISTRY, perimeter
from .shoulder import _save, muscles_and_joint, plt

SHOWN = (*FORMULATIONS, CARTILAGE, CARTILAGE_ONE_WAY)
"""What the figures draw: the eight formulations, then the cartilage's two rows."""
COLORS = dict(zip(SHOWN, plt.get_cmap("tab10")(np.arange(10))))


def draw_perimeters(ax, distance_mm: float, names=PERIMETERS, scale: float = 1.0) -> None:
    """Draw stability perimeters on the glenoid plane (mm; x anterior, y superior).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes to draw on.
    distance_mm : float
        The head-centre-to-glenoid distance, in mm, that scales each perimeter's limit ratio
        to a distance on the plane.
    names : sequence of str, optional
        The perimeters (default: every one of ``PERIMETERS``), drawn dotted, dashed, then
        dash-dotted.
    scale : float, optional
        The perimeters' scale (``Stability.scale``, default 1).
    """
    beta = np.radians(np.arange(0, 361.0))
    v = np.column_stack([np.cos(beta), np.sin(beta)])        # (superior, anterior)
    st = Stability(scale=scale)
    for name, ls in zip(names, (":", "--", "-.")):
        r = perimeter(name).limit(v, st) * distance_mm
        ax.plot(r * v[:, 1], r * v[:, 0], ls, color="0.4", lw=0.8, label=f"{name} perimeter")


def body_weights(table: dict) -> np.ndarray:
    """The glenohumeral force of a run of any model, in body weights.

    Parameters
    ----------
    table : dict of str to ndarray
        The run's columns, with ``F_GH_BW``.

    Returns
    -------
    ndarray
        ``table["F_GH_BW"]``.
    """
    return table["F_GH_BW"]


def _draw_magnitudes(axes, tables: dict, meas_all: dict, body_weight_N: float) -> None:
    for ax, (task, runs) in zip(axes, tables.items()):
        meas = meas_all[task]
        ax.plot(meas.t, 100 * meas.magnitude / body_weight_N, "k-", lw=2.5, label="in vivo (S8R)")
        for name in SHOWN:
            if name in runs:
                ax.plot(runs[name]["time_s"], 100 * body_weights(runs[name]), color=COLORS[name], lw=1, label=name)
        ax.set(title=f"{task} raise", xlabel="time (s)", ylabel="GH force (%BW)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)


def plot_magnitudes(tables: dict, meas_all: dict, path, body_weight_N: float) -> None:
    """The GH force (%BW) of each formulation against the in vivo force, one panel per task
    (Hasan et al. 2025 Fig. 3a-c).

    Parameters
    ----------
    tables : dict
        Per task, per formulation, the run's columns (``time_s``, ``F_GH_BW``).
    meas_all : dict of str to Measured
        Per task, the force measured in vivo.
    path : str or pathlib.Path
        The figure file (PNG).
    body_weight_N : float
        The subject's body weight, in N.
    """
    fig, axes = plt.subplots(1, len(tables), figsize=(5 * len(tables), 4), constrained_layout=True, squeeze=False)
    _draw_magnitudes(axes[0], tables, meas_all, body_weight_N)
    _save(fig, path)


def plot_figure3(tables: dict, meas_all: dict, rows, path, body_weight_N: float, title: str) -> None:
    """Hasan et al. 2025 Fig. 3: (a-c) the GH force against in vivo per task, (d) the largest
    errors (bars) and the RMSE (dots).

    Parameters
    ----------
    tables : dict
        Per task, per formulation, the run's columns (``time_s``, ``F_GH_BW``).
    meas_all : dict of str to Measured
        Per task, the force measured in vivo.
    rows : list of dict
        The agreement rows (``task``, ``formulation``, ``u``, ``scale``, ``rmse_BW_pct``,
        ``max_over_BW_pct``, ``max_under_BW_pct``); those at u = 3, scale = 1 are drawn.
    path : str or pathlib.Path
        The figure file (PNG).
    body_weight_N : float
        The subject's body weight, in N.
    title : str
        The figure's title.
    """
    fig = plt.figure(figsize=(15, 8), constrained_layout=True)
    grid = fig.add_gridspec(2, len(tables))
    _draw_magnitudes([fig.add_subplot(grid[0, j]) for j in range(len(tables))], tables, meas_all, body_weight_N)
    _draw_errors(fig.add_subplot(grid[1, :]), rows)
    fig.suptitle(title)
    _save(fig, path)


def plot_errors(rows, path) -> None:
    """Bars: largest over- and underestimation; dots: RMSE (Hasan et al. 2025 Fig. 3d).

    Parameters
    ----------
    rows : list of dict
        The agreement rows (``task``, ``formulation``, ``u``, ``scale``, ``rmse_BW_pct``,
        ``max_over_BW_pct``, ``max_under_BW_pct``), in %BW; those at u = 3, scale = 1 are
        drawn.
    path : str or pathlib.Path
        The figure file (PNG).
    """
    fig, ax = plt.subplots(figsize=(11, 4), constrained_layout=True)
    _draw_errors(ax, rows)
    _save(fig, path)


def _draw_errors(ax, rows) -> None:
    tasks = list(dict.fromkeys(r["task"] for r in rows))
    cartilage = (CARTILAGE, CARTILAGE_ONE_WAY)              # their u is the coupling's, not the penalty's
    base = [r for r in rows if r["scale"] == 1.0 and (r["u"] == 3.0 or r["formulation"] in cartilage)]
    width = 0.8 / len(SHOWN)
    for j, name in enumerate(SHOWN):
        sel = [next((r for r in base if r["task"] == t and r["formulation"] == name), None) for t in tasks]
        x = np.arange(len(tasks)) + (j - len(SHOWN) / 2 + 0.5) * width
        over = [r["max_over_BW_pct"] if r else np.nan for r in sel]
        under = [r["max_under_BW_pct"] if r else np.nan for r in sel]
        ax.bar(x, over, width, color=COLORS[name], alpha=0.5)
        ax.bar(x, under, width, color=COLORS[name], alpha=0.5)
        ax.plot(x, [r["rmse_BW_pct"] if r else np.nan for r in sel], "o", color=COLORS[name], mec="k", label=name)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(np.arange(len(tasks)), [f"{t} raise" for t in tasks])
    ax.set(ylabel="error in GH force (%BW)")
    ax.legend(fontsize=8, ncol=4)
    ax.grid(alpha=0.3, axis="y")


def plot_directions(runs: dict, meas, path, title: str, distance_mm: float) -> None:
    """The force direction on the glenoid plane, one panel per formulation, against in vivo
    (Hasan et al. 2025 Fig. 4).

    Parameters
    ----------
    runs : dict
        Per formulation, the run's columns (``success``, ``direction_si``, ``direction_ap``).
    meas : Measured
        The force measured in vivo on the task.
    path : str or pathlib.Path
        The figure file (PNG).
    title : str
        The figure's title.
    distance_mm : float
        The head-centre-to-glenoid distance, in mm, that turns directions into points.
    """
    names = [n for n in SHOWN if n in runs]
    columns = max(4, (len(names) + 1) // 2)
    fig, axes = plt.subplots(2, columns, figsize=(4 * columns, 8), constrained_layout=True)
    d_ref = meas.direction * distance_mm
    for ax, name in zip(axes.flat, names):
        t = runs[name]
        ok = t["success"] > 0
        x, y = distance_mm * t["direction_ap"][ok], distance_mm * t["direction_si"][ok]
        ax.scatter(d_ref[:, 1], d_ref[:, 0], s=8, color="0.6", alpha=0.4, label="in vivo")
        ax.plot(d_ref[:, 1].mean(), d_ref[:, 0].mean(), "o", color="0.4", mec="k", ms=9)
        ax.plot(x, y, "-", color=COLORS[name], lw=1, alpha=0.7)
        ax.plot(np.nanmean(x), np.nanmean(y), "o", color=COLORS[name], mec="k", ms=9, label=name)
        draw_perimeters(ax, distance_mm)
        ax.set(title=name, xlabel="anterior (mm)", ylabel="superior (mm)", xlim=(-40, 40), ylim=(-40, 40))
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(title)
    _save(fig, path)


def plot_sensitivity(runs: dict, meas, path, title: str, body_weight_N: float, distance_mm: float) -> None:
    """The sensitivity runs: GH force and direction for the planar and curve penalties' weight u
    and the polynomial's scale (Hasan et al. 2025 Fig. 6 and 10).

    Parameters
    ----------
    runs : dict
        Per run label (the formulation's name first, e.g. ``"planar u=1"``), the run's columns
        (``time_s``, ``F_GH_BW``, ``direction_si``, ``direction_ap``).
    meas : Measured
        The force measured in vivo on the task.
    path : str or pathlib.Path
        The figure file (PNG).
    title : str
        The figure's title.
    body_weight_N : float
        The subject's body weight, in N.
    distance_mm : float
        The head-centre-to-glenoid distance, in mm.
    """
    groups = [("planar", "u"), ("curve", "u"), ("polynomial", "scale")]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8), constrained_layout=True)
    for j, (name, field) in enumerate(groups):
        labels = [k for k in runs if k.split(" ")[0] == name]
        ax, ax2 = axes[0, j], axes[1, j]
        ax.plot(meas.t, 100 * meas.magnitude / body_weight_N, "k-", lw=2, label="in vivo")
        for lab in labels:
            t = runs[lab]
            ax.plot(t["time_s"], 100 * body_weights(t), lw=1, label=lab)
            ax2.plot(distance_mm * t["direction_ap"], distance_mm * t["direction_si"], lw=1, label=lab)
        draw_perimeters(ax2, distance_mm, names=(REGISTRY[name].perimeter or "circle",))
        ax.set(title=f"{name}: {field}", xlabel="time (s)", ylabel="GH force (%BW)")
        ax2.set(xlabel="anterior (mm)", ylabel="superior (mm)", xlim=(-40, 40), ylim=(-40, 40))
        ax2.set_aspect("equal")
        for a in (ax, ax2):
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
    fig.suptitle(title)
    _save(fig, path)


def plot_recruit(table: dict, path, title: str, x_key: str, x_label: str, distance_mm: float = 25.0) -> None:
    """One recruitment run: muscle forces, GH force (%BW) and direction on the glenoid plane.

    Parameters
    ----------
    table : dict of str to ndarray
        The run's columns: ``x_key``, ``F_<muscle>_N``, ``F_GH_BW`` and ``direction_si``
        (``direction_ap``; for the 2D model, ``contact_angle_deg`` stands for the direction).
    path : str or pathlib.Path
        The figure file (PNG).
    title : str
        The figure's title.
    x_key : str
        The column on the horizontal axis (``alpha_deg``, ``theta_deg``, ``time_s``).
    x_label : str
        Its axis label.
    distance_mm : float, optional
        The head-centre-to-glenoid distance, in mm (default 25).
    """
    fig, axes = plt.subplots(1, 3, figsize=(15, 4), constrained_layout=True)
    x = table[x_key]
    bw = body_weights(table)
    muscles_and_joint(axes[0], axes[1], x, {m: table[f"F_{m}_N"] for m in MUSCLES}, 100 * bw, x_label,
                      "muscle force (N)", "GH force (%BW)")
    ap = table.get("direction_ap", np.zeros_like(x))
    si = table["direction_si"] if "direction_si" in table else np.tan(np.radians(table["contact_angle_deg"]))   # 2D
    axes[2].plot(distance_mm * ap, distance_mm * si, "-o", ms=2)
    draw_perimeters(axes[2], distance_mm)
    axes[2].set(xlabel="anterior (mm)", ylabel="superior (mm)", xlim=(-40, 40), ylim=(-40, 40))
    axes[2].set_aspect("equal")
    axes[2].legend(fontsize=7)
    axes[2].grid(alpha=0.3)
    fig.suptitle(title)
    _save(fig, path)


def plot_coupling(curves: dict, path) -> None:
    """The contact angle of the rigid 2D recruitment and of the AC model it drives, and the AC
    head translation, formulation by formulation.

    Parameters
    ----------
    curves : dict
        Per formulation, (rigid table, AC table, indices): the rigid recruitment's columns
        (``alpha_deg``, ``contact_angle_deg``) and the AC sweep's (``converged``,
        ``alpha_deg``, ``contact_angle_deg``, ``translation_si_mm``).
    path : str or pathlib.Path
        The figure file (PNG).
    """
    from .shoulder import shade_rims

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    shade_rims(ax, "beyond the rims")
    for name, (rigid, table, _idx) in curves.items():
        c = COLORS.get(name, "k")
        ax.plot(rigid["alpha_deg"], rigid["contact_angle_deg"], "--", color=c, lw=1)
        ok = table["converged"] > 0
        ax.plot(table["alpha_deg"][ok], table["contact_angle_deg"][ok], "-", color=c, lw=1.5, label=f"{name} (FE)")
        ax2.plot(table["alpha_deg"][ok], table["translation_si_mm"][ok], "-", color=c, label=name)
    ax.set(xlabel="abduction (deg)", ylabel="contact angle (deg, + superior)", ylim=(-45, 45),
           title="dashed: rigid recruitment; solid: AC model with its ratios")
    ax2.set(xlabel="abduction (deg)", ylabel="head translation (mm, + superior)")
    for a in (ax, ax2):
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    _save(fig, path)
