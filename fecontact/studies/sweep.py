"""Abduction sweeps: the requested angles, the model run over them, and the files a sweep
writes (table, metadata, figures)."""

from __future__ import annotations

import dataclasses
import math
import platform
import time
from pathlib import Path

import numpy as np

from .._version import __version__
from ..io.config import parameters_to_mapping
from ..errors import InputError
from ..shoulder2d.fe_parameters import FEParameters
from ..io.files import ensure_dir, prepare_output, write_json, write_table
from ..shoulder2d.algebraic import ANGLE_RANGE_DEG, solve_algebraic
from ..shoulder2d.muscle_lines import wrap_switch_angle
from ..shoulder2d.parameters import ShoulderParameters
from ..core.joint_force import RIM_ANGLE_DEG, columns_for

MODELS = ("algebraic", "bs", "ac")
SWEEP_FILES = ("sweep.csv", "sweep.json", "summary.txt", "forces.png", "contact_angle.png", "translation.png",
               "fields.pvd")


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


def run_sweep(model: str, params: ShoulderParameters, angles, fe: FEParameters | None = None,
              progress: bool = False, fields_dir=None) -> tuple[dict, dict]:
    """Run ``model`` at ``angles`` (deg): returns the table (SPEC section 6 columns) and
    metadata (model, every parameter, version, timings; FE: iterations, solver message).
    A finite-element run that stops early returns the converged rows with
    ``meta["success"] = False`` and the reason in ``meta["message"]``."""
    if model not in MODELS:
        raise InputError("--model", f"{model!r} is not one of {', '.join(MODELS)}")
    t0 = time.perf_counter()
    extra = {}
    if model == "algebraic":
        table = solve_algebraic(params, angles).table()
    else:
        fe = fe or FEParameters()
        sweep, built = _fe_sweep(model, params, fe, angles, progress)
        table = sweep.table(params.body_weight_N, angles)
        if fields_dir is not None:
            from ..io.fields import write_fields

            write_fields(built, sweep, ensure_dir(fields_dir))
        below = getattr(built, "no_equilibrium_below", None)
        extra = {"success": sweep.success, "message": sweep.message, "failed_at_deg": sweep.failed_at,
                 "no_equilibrium_below_deg": below,
                 "unsolved_deg": [float(a) for a, c in zip(table["alpha_deg"], table["converged"]) if not c]
                 if table else [float(a) for a in angles],
                 "only_known_limits": _only_known_limits(table, below, params),
                 "total_newton_iterations": sweep.iterations,
                 "fe_parameters": dataclasses.asdict(fe),
                 "max_stabilization_force_N": float(max(table.get("stabilization_max_N", [0.0]).max(),
                                                        table.get("adaptive_stabilization_max_N", [0.0]).max()))
                 if table else 0.0}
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
        "success": True,
        "message": "solved",
    }
    meta.update(extra)
    return table, meta


SLACK_SIN = 0.01    # |sin alpha| below this: the load moment vanishes and every muscle is slack


def _only_known_limits(table, below, params) -> bool:
    """True when every unsolved angle is one of the model's known limits: below the angle
    under which the head has no equilibrium in the socket (SPEC section 3), or so close to
    180 degrees that the loads have no moment and all muscles (cables) are slack, where the
    cable model is singular."""
    if not table:
        return False
    a, ok = table["alpha_deg"], table["converged"] > 0
    low = a < below if below is not None else np.zeros(len(a), bool)
    slack = (np.abs(np.sin(np.radians(a))) < SLACK_SIN) & (a > 90.0)
    return bool(np.all(ok | low | slack))


def _fe_sweep(model, params, fe, angles, progress):
    from ..shoulder2d.fe_model import ShoulderFE

    built = ShoulderFE(params, fe, head="pinned" if model == "bs" else "free")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(angles), unit="angle", desc=f"{model} sweep", leave=False)

    def tick(row):
        if bar is not None:
            bar.set_postfix_str(f"alpha={row['alpha_deg']:g} it={row['iterations']}")
            bar.update(1)

    try:
        return built.sweep(np.asarray(angles, dtype=float), on_step=tick), built
    finally:
        if bar is not None:
            bar.close()


def summary(model: str, table: dict) -> str:
    """A few lines on what a sweep found: peak forces, contact-angle range, edge loading."""
    if not table:
        return f"model {model}: no angle converged\n"
    ok = table["converged"] > 0 if "converged" in table else np.ones(len(table["alpha_deg"]), bool)
    table = {k: np.asarray(v)[ok] for k, v in table.items()}
    if not ok.any():
        return f"model {model}: no angle converged\n"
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
    if "iterations" in table:
        lines.append(f"Newton iterations {int(table['iterations'].sum())} "
                     f"({table['iterations'].mean():.1f} per angle)")
    if "translation_mm" in table and model == "ac":
        t = table["translation_mm"]
        lines.append(f"head translation {np.nanmin(t):.2f} mm (at {a[np.nanargmin(t)]:g} deg) to "
                     f"{np.nanmax(t):.2f} mm (at {a[np.nanargmax(t)]:g} deg), + superior; peak pressure "
                     f"{np.nanmax(table['max_pressure_MPa']):.2f} MPa")
    if (~ok).any():
        lines.append(f"{int((~ok).sum())} requested angles without a converged equilibrium (converged = 0)")
    return "\n".join(lines) + "\n"


def write_sweep(out_dir, model: str, table: dict, meta: dict, figures: bool = True,
                force: bool = False) -> Path:
    """Write sweep.csv, sweep.json and (optionally) the figures into ``out_dir``."""
    from ..plotting.shoulder import plot_contact_angle, plot_forces  # matplotlib only when drawing

    # fields.pvd may just have been written by this run (the CLI checked the folder before)
    out = ensure_dir(prepare_output(out_dir, [f for f in SWEEP_FILES if f != "fields.pvd"], force))
    t0 = time.perf_counter()
    write_table(out / "sweep.csv", table, columns_for(model)) if table else None
    text = summary(model, table) + ("" if meta.get("success", True) else f"stopped: {meta['message']}\n")
    (out / "summary.txt").write_text(text)
    if figures and table:
        plot_forces(table, out / "forces.png", title=f"{model} model")
        plot_contact_angle(table, out / "contact_angle.png", title=f"{model} model")
        if model == "ac":
            from ..plotting.shoulder import plot_translation

            plot_translation(table, out / "translation.png", title="articular contact")
    meta = dict(meta, timings_s=dict(meta["timings_s"], write=time.perf_counter() - t0))
    write_json(out / "sweep.json", meta)
    return out
