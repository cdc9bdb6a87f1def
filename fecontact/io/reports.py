"""Text reports of the studies: markdown tables and summaries, from their results."""

from __future__ import annotations

import numpy as np

from ..core.joint_force import RIM_ANGLE_DEG
from ..result import StudyResult


def validation_markdown(res: StudyResult) -> str:
    """The BS-against-algebraic table and the refinement study.

    Parameters
    ----------
    res : StudyResult
        The result of ``studies.validate_bs.run_validation``: its parts ``cases`` and
        ``refinement``.

    Returns
    -------
    str
        Markdown: one row per case (relative differences in %, contact angle in degrees,
        iterations, wall time in s), then the refinement table and its observed order.
    """
    md = ["# BS (finite element) against the algebraic model, 3 to 180 degrees", "",
          "Relative differences in percent (floor: 0.1 % of the peak where a force vanishes).", "",
          "| case | F_MD (%) | F_GH (%) | worst muscle or F_GH (%) | contact angle (deg) | Newton iterations "
          "| wall (s) | converged |",
          "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, c in res.parts["cases"].items():
        worst = max(c["max_rel"].values())
        md.append(f"| {name} | {100 * c['max_rel']['F_MD_N']:.2e} | {100 * c['max_rel']['F_GH_N']:.2e} | "
                  f"{100 * worst:.2e} | {c['max_contact_angle_diff_deg']:.2e} | {c['iterations']} | "
                  f"{c['wall_s']:.1f} | {'yes' if c['success'] else 'no: ' + c['message']} |")
    ref = res.parts["refinement"]
    md += ["", "Refinement of the cable chains (unloaded, 2 degree steps):", "",
           "| element (mm) | F_MD (%) | F_GH (%) | iterations | wall (s) |", "| --- | --- | --- | --- | --- |"]
    md += [f"| {h:g} | {100 * a:.5f} | {100 * b:.5f} | {it} | {w:.1f} |" for h, a, b, it, w in ref["rows"]]
    md += ["", f"Observed order of convergence: F_MD {ref['order']['F_MD_N']:.2f}, "
           f"F_GH {ref['order']['F_GH_N']:.2f}."]
    return "\n".join(md) + "\n"


def stability_markdown(rows) -> str:
    """One line per task and formulation of the stability study against the in vivo force.

    Parameters
    ----------
    rows : iterable of dict
        The summary rows of ``studies.stability_study.summary_table`` (errors in %BW,
        reserves in N m, times in ms).

    Returns
    -------
    str
        A markdown table.
    """
    from ..stability.formulations import Stability  # the stability family only where reported
    from ..studies.stability_study import label_of

    lines = ["| task | formulation | RMSE (%BW) | max over / under (%BW) | peak / measured (%BW) | mean direction "
             "(si, ap) / measured | inside circle | on perimeter | rotator cuff share | max reserve (N m) | "
             "ms per frame |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        label = label_of(Stability(r["formulation"], u=r["u"], scale=r["scale"]))
        lines.append(f"| {r['task']} | {label} | {r['rmse_BW_pct']:.1f} | {r['max_over_BW_pct']:+.1f} / "
                     f"{r['max_under_BW_pct']:+.1f} | {r['peak_BW_pct']:.0f} / {r['measured_peak_BW_pct']:.0f} | "
                     f"({r['mean_direction_si']:+.2f}, {r['mean_direction_ap']:+.2f}) / "
                     f"({r['measured_mean_direction_si']:+.2f}, {r['measured_mean_direction_ap']:+.2f}) | "
                     f"{100 * r['inside_circle']:.0f} % | "
                     f"{100 * r['on_perimeter']:.0f} % | {r['rotator_cuff_share']:.2f} | {r['max_reserve_Nm']:.2f} | "
                     f"{r['ms_per_frame']:.1f} |")
    return "\n".join(lines) + "\n"


def solved_rows(table: dict) -> np.ndarray:
    """Which rows of a sweep table hold a solution.

    Parameters
    ----------
    table : dict
        A sweep's columns.

    Returns
    -------
    numpy.ndarray of bool
        Converged (``converged`` > 0), or, for the algebraic model without that column, a
        finite ``F_MD_N``.
    """
    return np.asarray(table["converged"]) > 0 if "converged" in table else np.isfinite(table["F_MD_N"])


def sweep_summary(model: str, table: dict) -> str:
    """A few lines on what a sweep found: peak forces, contact-angle range, edge loading.

    Parameters
    ----------
    model : str
        The model's name (``"ac"`` and ``"ac3d"`` add the head's translation and the pressure).
    table : dict
        The sweep's columns (forces in N and %BW, angles in degrees).

    Returns
    -------
    str
        The summary, one fact per line.
    """
    if not table:
        return f"model {model}: no angle converged\n"
    ok = solved_rows(table)
    table = {k: np.asarray(v)[ok] for k, v in table.items()}
    if not ok.any():
        return f"model {model}: no angle converged\n"
    if model == "ac3d":
        return _summary_ac3d(table, int((~ok).sum()))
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
    if "translation_si_mm" in table and model == "ac":
        t = table["translation_si_mm"]
        lines.append(f"head translation {np.nanmin(t):.2f} mm (at {a[np.nanargmin(t)]:g} deg) to "
                     f"{np.nanmax(t):.2f} mm (at {a[np.nanargmax(t)]:g} deg), + superior; peak pressure "
                     f"{np.nanmax(table['max_pressure_MPa']):.2f} MPa")
    if (~ok).any():
        lines.append(f"{int((~ok).sum())} requested angles without a converged equilibrium (converged = 0)")
    return "\n".join(lines) + "\n"


def _summary_ac3d(table: dict, unsolved: int) -> str:
    """The 3D articular-contact sweep's lines: peaks, translations, pressure, area, rim."""
    a = table["alpha_deg"]
    i = int(np.nanargmax(table["F_GH_BW"]))

    def extent(name: str, unit: str, fmt: str = ".2f") -> str:
        v = table[name]
        return (f"{np.nanmin(v):{fmt}} {unit} (at {a[np.nanargmin(v)]:g} deg) to {np.nanmax(v):{fmt}} {unit} "
                f"(at {a[np.nanargmax(v)]:g} deg)")

    rim = a[table["rim_contact"] != 0]
    lines = [f"model ac3d: {len(a)} angles from {a[0]:g} to {a[-1]:g} deg",
             f"peak F_GH {table['F_GH_N'][i]:.1f} N ({100 * table['F_GH_BW'][i]:.1f} %BW) at {a[i]:g} deg",
             f"peak F_MD {np.nanmax(table['F_MD_N']):.1f} N at {a[int(np.nanargmax(table['F_MD_N']))]:g} deg",
             f"head translation superior-inferior {extent('translation_si_mm', 'mm')}, + superior",
             f"head translation anterior-posterior {extent('translation_ap_mm', 'mm')}, + anterior",
             f"peak pressure {np.nanmax(table['max_pressure_MPa']):.2f} MPa at "
             f"{a[int(np.nanargmax(table['max_pressure_MPa']))]:g} deg; contact area "
             f"{extent('contact_area_mm2', 'mm^2', '.0f')}",
             ("the loaded zone reaches the rim at " + f"{rim.size} angles, {rim.min():g} to {rim.max():g} deg"
              if rim.size else "the loaded zone stays inside the rim"),
             f"largest residual moment {np.nanmax(table['residual_moment_Nmm']):.3g} N mm (carried by the "
             "prescribed rotation)",
             f"Newton iterations {int(table['iterations'].sum())} ({table['iterations'].mean():.1f} per angle)"]
    if unsolved:
        lines.append(f"{unsolved} requested angles without a converged equilibrium (converged = 0)")
    return "\n".join(lines) + "\n"


def uncertainty_markdown(summary: dict) -> str:
    """The report of an uncertainty study: what was run, each output's spread and its
    sensitivity to each input.

    Parameters
    ----------
    summary : dict
        The study's summary (``model``, ``method``, the runs stored and failed, ``ranges``,
        and per output its percentiles and indices).

    Returns
    -------
    str
        Markdown: the run, the inputs, then one section per output with a table of indices.
    """
    md = [f"# Uncertainty study: {summary['model']}, {summary['method']}", "",
          f"{summary['stored']} of {summary['runs']} runs stored ({summary['computed_now']} computed in this run, "
          f"{summary['wall_s']:.1f} s, workers: {summary['workers']}; {summary.get('total_wall_s', 0.0):.1f} s over "
          f"{len(summary.get('run_log', []))} run(s)); {summary['failed_samples']} failed "
          "(kept in the data set with their reason).", "", "Inputs:", ""]
    md += [f"- `{path}`: {spec}" for path, spec in summary["ranges"].items()]
    for name, entry in summary["outputs"].items():
        md += ["", f"## {name}", ""]
        if "median" in entry:
            md.append(f"median {entry['median']:.4g}, 5-95 %: {entry['p5']:.4g} to {entry['p95']:.4g} "
                      f"({entry['finite']} of {entry['samples']} samples with a value)")
        if "note" in entry:
            md.append(entry["note"])
        if not entry["indices"]:
            md.append("indices not computed")
            continue
        keys = list(next(iter(entry["indices"].values())))
        md += ["", "| input | " + " | ".join(keys) + " |", "| --- |" + " --- |" * len(keys)]
        md += [f"| `{g}` | " + " | ".join(f"{v[k]:.3f}" for k in keys) + " |" for g, v in entry["indices"].items()]
    return "\n".join(md) + "\n"


def osim_stability_markdown(rows) -> str:
    """One line per task and variant of the thoracoscapular stability study.

    Parameters
    ----------
    rows : iterable of dict
        The summary rows of ``studies.osim_stability.run_osim_study``: against the in vivo
        force (%BW, degrees) and against the published solution of the same variant.

    Returns
    -------
    str
        A markdown table.
    """
    from ..stability.formulations import Stability  # the stability family only where reported
    from ..stability.registry import FORMULATIONS
    from ..studies.stability_study import label_of

    lines = ["| task | formulation | RMSE (%BW) | published RMSE | max over / under (%BW) | peak / measured (%BW) | "
             "direction error (deg) | vs published: median / max (%) | direction (deg) | objective ratio | "
             "published infeasible frames | s |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    rows = list(rows)
    for r in rows:
        label = (r["formulation"] if r["formulation"] not in FORMULATIONS
                 else label_of(Stability(r["formulation"], u=r["u"], scale=r["scale"])))
        lines.append(f"| {r['task']} | {label} | {r['rmse_BW_pct']:.1f} | "
                     f"{_maybe(r['published_rmse_BW_pct'], '.1f')} | {r['max_over_BW_pct']:+.1f} / "
                     f"{r['max_under_BW_pct']:+.1f} | {r['peak_BW_pct']:.0f} / "
                     f"{r['measured_peak_BW_pct']:.0f} | {r['direction_error_deg']:.1f} | "
                     f"{_maybe(r['agree_median_pct'], '.2f')} / {_maybe(r['agree_max_pct'], '.2f')} | "
                     f"{_maybe(r['agree_direction_max_deg'], '.2f')} | {_maybe(r['objective_ratio_median'], '.5f')} | "
                     f"{_maybe(r['published_infeasible_frames'], '.0f')} | {r['task_s']:.2f} |")
    return "\n".join(lines) + "\n" + _cartilage_markdown(rows)


def _cartilage_markdown(rows) -> str:
    """What the cartilage says of the rows it saw: frames in contact, the head's translation
    ranges (in vivo: 2.5 mm superior-inferior, 6.0 mm anterior-posterior), peak pressure and
    contact area."""
    seen = [r for r in rows if np.isfinite(r.get("contact_frames", np.nan))]
    if not seen:
        return ""
    lines = ["", "| task | formulation | frames in contact | SI range (mm) | AP range (mm) | largest translation "
             "(mm) | peak pressure (MPa) | largest contact area (mm^2) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in seen:
        lines.append(f"| {r['task']} | {r['formulation']} | {r['contact_frames']:.0f} of {r['frames']:.0f} | "
                     f"{_maybe(r['translation_si_range_mm'], '.2f')} | {_maybe(r['translation_ap_range_mm'], '.2f')} | "
                     f"{_maybe(r['translation_max_mm'], '.2f')} | {_maybe(r['peak_pressure_MPa'], '.1f')} | "
                     f"{_maybe(r['max_contact_area_mm2'], '.0f')} |")
    return "\n".join(lines) + "\n"


def _maybe(value, fmt: str) -> str:
    return "-" if value is None or not np.isfinite(value) else format(value, fmt)
