"""Abduction sweeps: the requested angles, the model run over them, and the files a sweep
writes (table, metadata, figures)."""

from __future__ import annotations

import math
import platform
import time
from pathlib import Path

import numpy as np

from . import __version__
from .config import parameters_to_mapping
from .errors import InputError
from .io import ensure_dir, prepare_output, write_json, write_table
from .models.algebraic import ANGLE_RANGE_DEG, solve_algebraic
from .muscle_lines import wrap_switch_angle
from .parameters import ShoulderParameters
from .results import RIM_ANGLE_DEG, columns_for

MODELS = ("algebraic", "bs", "ac")
SWEEP_FILES = ("sweep.csv", "sweep.json", "summary.txt", "forces.png", "contact_angle.png")


def sweep_angles(start: float, stop: float, step: float) -> np.ndarray:
    """start, start + step, ... up to stop (inclusive within 1e-9 of a step), in degrees."""
    lo, hi = ANGLE_RANGE_DEG
    for name, v in (("--from", start), ("--to", stop)):
        if not math.isfinite(v) or not lo <= v <= hi:
            raise InputError(name, f"{v:g} deg is outside the allowed range [{lo:g}, {hi:g}] deg")
    if not math.isfinite(step) or step <= 0.0:
        raise InputError("--step", f"{step:g} deg not allowed: the step must be > 0 deg")
    if start > stop:
        raise InputError("--from", f"{start:g} deg is above --to ({stop:g} deg): the sweep must go upwards")
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    return start + step * np.arange(n)


def run_sweep(model: str, params: ShoulderParameters, angles) -> tuple[dict, dict]:
    """Run ``model`` at ``angles`` (deg): returns the table (SPEC section 6 columns) and
    metadata (model, every parameter, version, timings)."""
    if model not in MODELS:
        raise InputError("--model", f"{model!r} is not one of {', '.join(MODELS)}")
    if model != "algebraic":
        raise InputError("--model", f"the finite-element model {model!r} is not available in "
                         f"fecontact {__version__} yet; allowed now: algebraic")
    t0 = time.perf_counter()
    result = solve_algebraic(params, angles)
    table = result.table()
    wall = time.perf_counter() - t0
    meta = {
        "model": model,
        "package": "fecontact",
        "version": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "angles": {"count": len(table["alpha_deg"]), "first_deg": float(table["alpha_deg"][0]),
                   "last_deg": float(table["alpha_deg"][-1])},
        "parameters": parameters_to_mapping(params),
        "wrap_switch_alpha_gh_deg": {m: wrap_switch_angle(params, m) for m in params.muscles
                                     if params.muscles[m].wrap_radius_mm is not None},
        "columns": columns_for(model),
        "timings_s": {"solve": wall},
    }
    return table, meta


def summary(model: str, table: dict) -> str:
    """A few lines on what a sweep found: peak forces, contact-angle range, edge loading."""
    a = table["alpha_deg"]
    i = int(np.nanargmax(table["F_GH_BW"]))
    beta = table["contact_angle_deg"]
    edge = a[np.abs(beta) > RIM_ANGLE_DEG]
    lines = [
        f"model {model}: {len(a)} angles from {a[0]:g} to {a[-1]:g} deg",
        f"peak F_GH {table['F_GH_N'][i]:.1f} N ({100 * table['F_GH_BW'][i]:.1f} %BW) at {a[i]:g} deg",
        f"peak F_MD {np.nanmax(table['F_MD_N']):.1f} N at {a[int(np.nanargmax(table['F_MD_N']))]:g} deg",
        f"contact angle {np.nanmin(beta):.1f} to {np.nanmax(beta):.1f} deg (rims at +-{RIM_ANGLE_DEG:g})",
        ("edge loading (|beta| > 33 deg) at " + f"{edge.size} angles, {edge.min():g} to {edge.max():g} deg"
         if edge.size else "no edge loading: the contact stays inside the rims"),
    ]
    if "translation_mm" in table:
        t = table["translation_mm"]
        lines.append(f"head translation {np.nanmin(t):.2f} to {np.nanmax(t):.2f} mm (+ superior)")
    return "\n".join(lines) + "\n"


def write_sweep(out_dir, model: str, table: dict, meta: dict, figures: bool = True,
                force: bool = False) -> Path:
    """Write sweep.csv, sweep.json and (optionally) the figures into ``out_dir``."""
    from .plotting import plot_contact_angle, plot_forces  # matplotlib only when drawing

    out = ensure_dir(prepare_output(out_dir, SWEEP_FILES, force))
    t0 = time.perf_counter()
    write_table(out / "sweep.csv", table, columns_for(model))
    (out / "summary.txt").write_text(summary(model, table))
    if figures:
        plot_forces(table, out / "forces.png", title=f"{model} model")
        plot_contact_angle(table, out / "contact_angle.png", title=f"{model} model")
    meta = dict(meta, timings_s=dict(meta["timings_s"], write=time.perf_counter() - t0))
    write_json(out / "sweep.json", meta)
    return out
