"""Studies on the articular-contact model (seed 001, Results): rotator-cuff deficiency and
handheld load. Each writes one table and one figure."""

from __future__ import annotations

import numpy as np

from ..shoulder2d.fe_parameters import FEParameters
from ..io.files import write_table
from ..shoulder2d.fe_model import ShoulderFE
from ..shoulder2d.parameters import ShoulderParameters

DEFICIENCY_CASES = {"healthy": [], "SS": ["SS"], "SS+IS": ["SS", "IS"], "SS+SC+IS": ["SS", "SC", "IS"]}


def ac_sweep(params: ShoulderParameters, angles, fe: FEParameters | None = None, ratio_schedule=None):
    model = ShoulderFE(params, fe, head="free", ratio_schedule=ratio_schedule)
    sweep = model.sweep(np.asarray(angles, dtype=float))
    return sweep.table(params.body_weight_N, angles), sweep


def deficiency_study(out, angles, params=None, fe=None, echo=print) -> dict:
    """Translation and contact angle for healthy, SS, SS+IS, SS+SC+IS deficient shoulders."""
    from ..plotting.shoulder import plot_study

    params = params or ShoulderParameters()
    results, rows = {}, {"case": [], "alpha_deg": [], "translation_mm": [], "head_x_mm": [],
                         "contact_angle_deg": [], "F_GH_N": [], "F_MD_N": [], "max_pressure_MPa": [],
                         "converged": []}
    for k, (name, deficient) in enumerate(DEFICIENCY_CASES.items()):
        t, sweep = ac_sweep(params.with_deficient(deficient) if deficient else params, angles, fe)
        results[name] = t
        for col in rows:
            rows[col] += [k] * len(angles) if col == "case" else list(t[col])
        ok = t["converged"] > 0
        echo(f"{name:10s} translation {np.nanmin(t['translation_mm'][ok]):6.2f} to {np.nanmax(t['translation_mm'][ok]):6.2f} mm, "
             f"contact angle up to {np.nanmax(t['contact_angle_deg'][ok]):5.1f} deg"
             + ("" if sweep.success else f" ({sweep.message[:120]})"))
    write_table(out / "deficiency.csv", rows, list(rows))
    plot_study(results, out / "deficiency.png", "rotator cuff deficiency (case: deficient muscles)")
    return results


def load_study(out, angles, masses=(0.0, 2.0, 4.0, 6.0, 8.0, 10.0), params=None, fe=None, echo=print) -> dict:
    """Maximal superior translation, F_GH and F_MD against the handheld mass."""
    from ..plotting.shoulder import plot_load_study

    params = params or ShoulderParameters()
    rows = {"hand_mass_kg": [], "max_translation_mm": [], "max_F_GH_N": [], "max_F_MD_N": [],
            "contact_angle_min_deg": [], "contact_angle_max_deg": [], "max_pressure_MPa": []}
    curves = {}
    for m in masses:
        t, sweep = ac_sweep(params.replace(hand_mass_kg=m), angles, fe)
        ok = t["converged"] > 0
        curves[f"{m:g} kg"] = t
        for col, val in (("hand_mass_kg", m), ("max_translation_mm", np.nanmax(t["translation_mm"][ok])),
                         ("max_F_GH_N", np.nanmax(t["F_GH_N"][ok])), ("max_F_MD_N", np.nanmax(t["F_MD_N"][ok])),
                         ("contact_angle_min_deg", np.nanmin(t["contact_angle_deg"][ok])),
                         ("contact_angle_max_deg", np.nanmax(t["contact_angle_deg"][ok])),
                         ("max_pressure_MPa", np.nanmax(t["max_pressure_MPa"][ok]))):
            rows[col].append(val)
        echo(f"{m:4g} kg: max translation {rows['max_translation_mm'][-1]:.2f} mm, F_GH {rows['max_F_GH_N'][-1]:.0f} N, "
             f"F_MD {rows['max_F_MD_N'][-1]:.0f} N")
    write_table(out / "load.csv", rows, list(rows))
    plot_load_study(rows, curves, out / "load.png")
    return rows
