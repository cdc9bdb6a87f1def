"""Figures of a sweep table: muscle forces and F_GH against abduction, and the contact
angle with the glenoid rims. Uses matplotlib's file-only Agg backend."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .parameters import MUSCLES  # noqa: E402
from .results import RIM_ANGLE_DEG  # noqa: E402


def _save(fig, path) -> None:
    path = Path(path)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)


def plot_forces(table: dict, path, title: str = "") -> None:
    """Muscle forces (N, left) and F_GH (%BW, right) against abduction."""
    fig, (ax, ax_gh) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    a = table["alpha_deg"]
    styles = ["-", "-", "-", "--", ":", "-."]  # SS, SC, IS share a ratio by default
    for m, ls in zip(MUSCLES, styles):
        ax.plot(a, table[f"F_{m}_N"], ls, label=m)
    ax.set(xlabel="abduction alpha (deg)", ylabel="muscle force (N)", xlim=(a.min(), a.max()))
    ax.legend(ncol=2, fontsize=8)
    ax_gh.plot(a, 100.0 * table["F_GH_BW"], color="k")
    ax_gh.set(xlabel="abduction alpha (deg)", ylabel="F_GH (%BW)", xlim=(a.min(), a.max()))
    for axis in (ax, ax_gh):
        axis.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    _save(fig, path)


def plot_contact_angle(table: dict, path, title: str = "") -> None:
    """Contact angle against abduction, beyond the +-33 degree rims shaded."""
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    a = table["alpha_deg"]
    ax.axhspan(RIM_ANGLE_DEG, 90, color="0.85", label="beyond the rims (edge loading)")
    ax.axhspan(-90, -RIM_ANGLE_DEG, color="0.85")
    ax.plot(a, table["contact_angle_deg"], color="k")
    ax.set(xlabel="abduction alpha (deg)", ylabel="contact angle beta (deg, + superior)",
           xlim=(a.min(), a.max()), ylim=(-90, 90))
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    if title:
        ax.set_title(title)
    _save(fig, path)
