"""The files of each command and study: tables and reports through ``fecontact.io``,
figures through ``fecontact.plotting`` (imported only when drawing). Each ``save_*`` writes
into a fresh folder (the staging folder of ``fecontact.io.result_folder.ResultFolder``)."""

from __future__ import annotations

import time
from pathlib import Path

from .._version import __version__
from ..core.joint_force import columns_for
from ..io.files import ordered, write_json, write_table
from ..result import StudyResult

SWEEP_FILES = ("sweep.csv", "sweep.json", "summary.txt", "forces.png", "contact_angle.png", "translation.png",
               "centroid_path.png", "pressure_maps.png", "contact_area.png", "fields.pvd", "fields")
DEFICIENCY_FILES = ("deficiency.csv", "deficiency.png")
LOAD_FILES = ("load.csv", "load.png")
VALIDATION_FILES = ("validate.csv", "validate.md", "validate.json", "validate_forces.png", "validate_refinement.png")
COUPLING_FILES = ("coupling.csv", "coupling_summary.csv", "coupling.png")
def stability_files() -> tuple[str, ...]:
    """The files of the stability study (per task: a direction figure and a frame table)."""
    from ..shoulder3d.orthoload import TASKS

    return (("stability_summary.csv", "stability_summary.md", "stability.json", "magnitude.png", "errors.png",
             "sensitivity.png") + tuple(f"direction_{t}.png" for t in TASKS) + tuple(f"frames_{t}.csv" for t in TASKS))


def save_sweep(out: Path, res: StudyResult, figures: bool = True) -> None:
    """sweep.csv, sweep.json, summary.txt and (optionally) the figures."""
    from ..io.reports import sweep_summary

    model, table, meta = res.name, res.table() if res.columns else {}, res.meta
    t0 = time.perf_counter()
    if table:
        write_table(out / "sweep.csv", table, ordered(table, columns_for(model)))
    text = sweep_summary(model, table) + ("" if res.success else f"stopped: {res.message}\n")
    (out / "summary.txt").write_text(text)
    if figures and table and model == "ac3d":
        _sweep_figures_3d(out, res, table)
    elif figures and table:
        from ..plotting.shoulder import plot_contact_angle, plot_forces, plot_translation

        plot_forces(table, out / "forces.png", title=f"{model} model")
        plot_contact_angle(table, out / "contact_angle.png", title=f"{model} model")
        if model == "ac":
            plot_translation(table, out / "translation.png", title="articular contact")
    write_json(out / "sweep.json", dict(meta, timings_s=dict(res.timings, write=time.perf_counter() - t0)))


def _sweep_figures_3d(out: Path, res: StudyResult, table: dict) -> None:
    """The 3D articular-contact model's figures: forces, translation, the contact centroid's
    path on the glenoid face, face-on pressure maps and the contact area."""
    from ..plotting.contact3d import plot_centroid_path, plot_contact_area, plot_pressure_maps, plot_translation_3d
    from ..plotting.shoulder import plot_forces

    model, sweep = res.parts["model"], res.parts["sweep"]
    title = f"3D articular contact ({res.meta['drive']} drive)"
    plot_forces(table, out / "forces.png", title=title)
    plot_translation_3d(table, out / "translation.png", title=title)
    plot_centroid_path(table, model.surface, out / "centroid_path.png")
    plot_pressure_maps(model, sweep, out / "pressure_maps.png")
    plot_contact_area(table, out / "contact_area.png", title=title)


def save_fields(out: Path, res: StudyResult) -> list[Path]:
    """ParaView files of a finite-element sweep (fields.pvd, fields/*.vtu)."""
    from ..io.fields import write_fields

    return write_fields(res.parts["model"], res.parts["sweep"], out)


def save_deficiency(out: Path, res: StudyResult) -> None:
    from ..plotting.shoulder import plot_study

    write_table(out / "deficiency.csv", res.columns, list(res.columns))
    plot_study(res.parts["tables"], out / "deficiency.png", "rotator cuff deficiency (case: deficient muscles)")


def save_load(out: Path, res: StudyResult) -> None:
    from ..plotting.shoulder import plot_load_study

    write_table(out / "load.csv", res.columns, list(res.columns))
    plot_load_study(res.columns, res.parts["curves"], out / "load.png")


def save_validation(out: Path, res: StudyResult) -> None:
    from ..io.reports import validation_markdown
    from ..plotting.shoulder import plot_refinement, plot_validation

    write_table(out / "validate.csv", res.columns, list(res.columns))
    (out / "validate.md").write_text(validation_markdown(res))
    write_json(out / "validate.json", res.meta)
    plot_validation(res.parts["cases"], out / "validate_forces.png")
    plot_refinement(res.parts["refinement"], out / "validate_refinement.png")


def save_coupling(out: Path, res: StudyResult) -> None:
    from ..plotting.stability import plot_coupling

    write_table(out / "coupling.csv", res.columns, list(res.columns))
    summary = res.parts["summary"]
    write_table(out / "coupling_summary.csv", summary, list(summary))
    plot_coupling(res.parts["curves"], out / "coupling.png")


def _frame_key(label: str) -> str:
    return label.replace(" ", "").replace("(", "_").replace(")", "").replace(",", "_").replace("=", "")


def save_stability_study(out: Path, res: StudyResult) -> None:
    """Summary table and report, per-frame tables and figures of the stability study."""
    from ..io.reports import stability_markdown
    from ..plotting.stability import plot_errors, plot_magnitudes
    from ..stability.formulations import Stability
    from ..studies.stability_study import SUMMARY_COLUMNS

    t0 = time.perf_counter()
    rows, tables, meas_all = res.parts["rows"], res.parts["tables"], res.parts["measured"]
    bw = res.meta["body_weight_N"]
    write_table(out / "stability_summary.csv", res.columns, SUMMARY_COLUMNS)
    d_mm = Stability().glenoid_distance_mm
    _frames_and_directions(out, res, d_mm, "")
    plot_magnitudes(tables, meas_all, out / "magnitude.png", bw)
    plot_errors(rows, out / "errors.png")
    _sensitivity_report_meta(out, res, d_mm, stability_markdown(rows), t0)


def _frames_and_directions(out: Path, res: StudyResult, d_mm: float, model: str) -> None:
    """Per task: the frame table (measured and every run's %BW and direction on the glenoid
    plane) and the direction figure."""
    from ..plotting.stability import body_weights, plot_directions

    tables, meas_all, bw = res.parts["tables"], res.parts["measured"], res.meta["body_weight_N"]
    for task in res.meta["tasks"]:
        meas = meas_all[task]
        frames = {"time_s": meas.t, "measured_BW_pct": 100 * meas.magnitude / bw,
                  "measured_direction_si": meas.direction[:, 0], "measured_direction_ap": meas.direction[:, 1]}
        for label, t in tables[task].items():
            key = _frame_key(label)
            frames[f"{key}_BW_pct"] = 100 * body_weights(t)
            frames[f"{key}_direction_si"], frames[f"{key}_direction_ap"] = t["direction_si"], t["direction_ap"]
        write_table(out / f"frames_{task}.csv", frames, list(frames))
        plot_directions(tables[task], meas, out / f"direction_{task}.png",
                        f"{model}{task} raise: GH force direction on the glenoid plane", d_mm)


def _sensitivity_report_meta(out: Path, res: StudyResult, d_mm: float, markdown: str, t0: float) -> None:
    """The sensitivity figure (first task), the markdown report and the study's JSON."""
    from ..plotting.stability import plot_sensitivity

    tasks, bw = res.meta["tasks"], res.meta["body_weight_N"]
    if res.meta["sensitivity"]:
        plot_sensitivity(res.parts["tables"][tasks[0]], res.parts["measured"][tasks[0]], out / "sensitivity.png",
                         f"sensitivity, {tasks[0]} raise", bw, d_mm)
    (out / "stability_summary.md").write_text(markdown)
    write_json(out / "stability.json", dict(res.meta, version=__version__,
                                            wall_s=res.timings["solve"] + time.perf_counter() - t0))


def osim_stability_files() -> tuple[str, ...]:
    """The files of the thoracoscapular stability study."""
    from ..osim.tasks import TASKS

    return (("stability_summary.csv", "stability_summary.md", "stability.json", "figure3.png", "sensitivity.png")
            + tuple(f"direction_{t}.png" for t in TASKS) + tuple(f"frames_{t}.csv" for t in TASKS))


def save_osim_stability_study(out: Path, res: StudyResult, distance_mm: float) -> None:
    """Summary table and report, per-frame tables, Fig. 3 and the direction figures of the
    thoracoscapular stability study."""
    from ..io.reports import osim_stability_markdown
    from ..plotting.stability import plot_figure3
    from ..studies.osim_stability import OSIM_COLUMNS

    t0 = time.perf_counter()
    rows = res.parts["rows"]
    write_table(out / "stability_summary.csv", res.columns, OSIM_COLUMNS)
    _frames_and_directions(out, res, distance_mm, "thoracoscapular model, ")
    plot_figure3(res.parts["tables"], res.parts["measured"], rows, out / "figure3.png", res.meta["body_weight_N"],
                 "thoracoscapular model: GH force against in vivo (Hasan et al. 2025 Fig. 3)")
    _sensitivity_report_meta(out, res, distance_mm, osim_stability_markdown(rows), t0)


def best_rows(rows, tasks) -> dict:
    """The formulation with the lowest magnitude RMSE, per task, among the runs that solved
    every frame (an RMSE over fewer frames, such as the one-way cartilage's, does not compare)."""
    def whole(r):
        return r["solved"] == r["frames"] and r["rmse_BW_pct"] == r["rmse_BW_pct"]       # solved, not NaN
    return {t: min((r for r in rows if r["task"] == t and whole(r)), key=lambda r: r["rmse_BW_pct"],
                   default=min((r for r in rows if r["task"] == t), key=lambda r: r["rmse_BW_pct"]))
            for t in tasks}

