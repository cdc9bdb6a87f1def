"""``fecontact recruit --model thoracoscapular``: recruitment with a stability formulation on
an OpenSim model, a shipped Orthoload task (``--task``) or any model and motion (``--osim``,
``--motion``). The OpenSim maps of a motion are cached (see ``fecontact.io.maps_cache``)."""

from __future__ import annotations

import platform
import sys
import time
from pathlib import Path

import numpy as np

from .._version import __version__
from ..core import checks
from ..errors import InputError
from ..stability.formulations import CARTILAGE, Stability
from . import interrupts, options
from .applies import Applies

FILES = ("recruit.csv", "recruit.json", "activations.sto", "reserves.sto", "activations.png", "force_magnitude.png",
         "force_direction.png")
CONTACT_FILES = ("centroid_path.png", "pressure.gif", "fields.pvd", "fields")
"""What ``--contact`` adds (``fields``: with ``--fields``)."""


def add_arguments(rc) -> None:
    from ..osim.recruitment import RESERVE_RULES
    from ..osim.tasks import RESERVE_RULE
    from ..shoulder3d.orthoload import BODY_WEIGHT_N

    rc.add_argument("--osim", default=None, metavar="MODEL.osim", help="thoracoscapular: any OpenSim model (with "
                    "--motion); it needs the joint GlenoHumeral, the markers Glenoid_Center, HumHead_Center, "
                    "Glenoid_Edge and Millard2012EquilibriumMuscle muscles")
    rc.add_argument("--body-weight", type=float, default=None, metavar="N",
                    help=f"thoracoscapular: body weight for %%BW (default {BODY_WEIGHT_N:g} N with --task; required "
                    "with --osim)")
    rc.add_argument("--reserve-rule", default=None, choices=RESERVE_RULES,
                    help="thoracoscapular: which reserves take --reserve-weight: those of the glenohumeral and "
                    f"scapulothoracic coordinates (joint; default with --osim) or the published solver's "
                    f"({RESERVE_RULE}; default with --task)")
    rc.add_argument("--cache", default=None, metavar="DIR", help="thoracoscapular: folder of the cached OpenSim maps "
                    "(default $FECONTACT_CACHE or ~/.cache/fecontact)")
    rc.add_argument("--rebuild-cache", action="store_true", help="thoracoscapular: recompute the maps")
    rc.add_argument("--contact", action="store_true", help="thoracoscapular: also what the cartilage sees (one-way): "
                    "the 3D glenoid cap under each frame's GH force, its head of the model's radius; adds the head's "
                    "translation, contact area, peak pressure and centroid per frame, centroid_path.png and "
                    "pressure.gif")
    rc.add_argument("--fields", action="store_true", help="thoracoscapular with --contact or --stability contact: "
                    "also ParaView files "
                    "(OUT/fields.pvd, OUT/fields/*.vtu: the deformed cap per frame)")


_OSIM = Applies(lambda a: a.model == "thoracoscapular", "--model thoracoscapular")
APPLIES = {"osim": _OSIM, "body_weight": _OSIM, "reserve_rule": _OSIM, "cache": _OSIM, "rebuild_cache": _OSIM,
           "contact": _OSIM, "fields": Applies(lambda a: _OSIM.when(a) and a.contact,
                                               "--model thoracoscapular with --contact (the cartilage's fields)")}
"""What the options of ``add_arguments`` are for (``applies``; ``recruit`` refuses them elsewhere)."""
U_RANGE = (0.0, 1e6)
"""The cartilage's weight on the squared translation (per mm^2)."""


def applies_to_cartilage() -> dict[str, Applies]:
    """What ``recruit``'s options are for with ``--stability contact`` (over the others' rules).

    Returns
    -------
    dict of str to Applies
        ``--u`` applies (the weight on the head's translation); ``--scale``, ``--path`` and
        ``--contact`` do not (no perimeter, one solution path, the cap always solved);
        ``--fields`` does.
    """
    return {"u": _OSIM, "scale": Applies(lambda a: False, "the formulations with a perimeter"),
            "path": Applies(lambda a: False, "Hasan et al. 2025's formulations (the cartilage's has one path)"),
            "contact": Applies(lambda a: False, "the other formulations (--stability contact always solves the cap)"),
            "fields": _OSIM}


def _progress(label: str):
    bar = None

    def on_frame(k: int, n: int) -> None:
        nonlocal bar
        if bar is None:
            bar = _bar(n, f"OpenSim maps of {label}")
        bar.update(1)
        if k == n:
            bar.close()
    return on_frame


def _inputs(args):
    """(model file, motion file, task or None, body weight, reserve rule)."""
    from ..osim.recruitment import RESERVE_RULES
    from ..osim.tasks import RESERVE_RULE
    from ..shoulder3d.orthoload import BODY_WEIGHT_N

    if args.task is not None:
        if args.osim is not None or args.motion is not None:
            raise InputError("--task", "give either --task or --osim with --motion, not both")
        from ..osim.tasks import model_path, motion_path

        bw = BODY_WEIGHT_N if args.body_weight is None else args.body_weight
        return model_path(args.task), motion_path(args.task), args.task, bw, args.reserve_rule or RESERVE_RULE
    if args.osim is None or args.motion is None:
        raise InputError("--task", "give --task lateral|anterior|posterior, or --osim MODEL.osim with --motion IK.mot")
    if args.body_weight is None:
        raise InputError("--body-weight", "required with --osim: the subject's body weight in N (for %BW)")
    return Path(args.osim), Path(args.motion), None, args.body_weight, args.reserve_rule or RESERVE_RULES[0]


def motion_maps(model, motion, cache, rebuild: bool):
    """The maps of a motion, from the cache or built; (maps, cache file, build seconds or None).
    A SIGINT or SIGTERM stops the build between two frames, never inside OpenSim
    (``interrupts.deferred``): nothing is cached then."""
    from ..io.maps_cache import cached_maps
    from ..osim.linear_maps import build_maps
    from ..osim.model import opensim_package

    opensim_package()
    progress = _progress(Path(motion).stem)
    with interrupts.deferred() as check:
        def on_frame(k: int, n: int) -> None:
            progress(k, n)
            check()
        return cached_maps(model, motion, lambda: build_maps(model, motion, on_frame=on_frame), cache_dir=cache,
                           rebuild=rebuild, on_note=lambda text: print(f"note: {text}", file=sys.stderr))


def versions() -> dict:
    import clarabel
    import scipy

    from ..osim.model import opensim_package

    return {"fecontact": __version__, "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "clarabel": clarabel.__version__,
            "opensim": str(opensim_package().__version__)}


def run(args, st: Stability, cartilage: bool = False) -> int:
    from ..io.files import write_json, write_table
    from ..io.result_folder import ResultFolder
    from ..osim.glenoid import head_to_glenoid_m
    from ..stability.registry import REGISTRY
    from ..studies.osim_recruit import check_inputs, recruit
    from ..studies.osim_stability import solve_path, thoracoscapular_stability

    model, motion, task, bw, rule = _inputs(args)
    if args.path == "convex" and not REGISTRY[st.name].has_convex(two_d=False):
        raise InputError("--path", f"{st.name} has no convex path on a 3D model; use auto or nonlinear")
    check_inputs(st, bw)
    u = checks.number("--u", 0.0 if args.u is None else args.u, low=U_RANGE[0], high=U_RANGE[1]) if cartilage else 0.0
    name = CARTILAGE if cartilage else st.name
    if task is not None:
        st = thoracoscapular_stability(st)
    options.require_plotting()
    t0 = time.perf_counter()
    maps, cache_file, built = motion_maps(model, motion, args.cache, args.rebuild_cache)
    maps_s = time.perf_counter() - t0
    if cartilage:
        res, contact = _two_way(maps, st, bw, rule, model, u)
        table = res.table()
    else:
        res = recruit(maps, st, bw, rule, path=solve_path(st) if args.path == "auto" else args.path)
        table = res.table()
        contact = _contact(table, model) if args.contact else None
    meas = None
    if task is not None:
        from ..shoulder3d.orthoload import measured

        meas = measured(task, maps.t)
    with ResultFolder(args.out, FILES + CONTACT_FILES, args.force) as staging:
        write_table(staging / "recruit.csv", table, list(table))
        _opensim_files(staging, table, maps)
        meta = dict(res.meta, model_file=str(model), motion_file=str(motion), task=task, maps_cache=str(cache_file),
                    maps_from_cache=built is None, timings_s={"maps": maps_s, **res.timings},
                    stability_parameters=st.__dict__, versions=versions())
        if contact is not None:
            meta.update(contact=dict(_contact_meta(contact, table), coupling="two-way" if cartilage else "one-way"))
            _contact_outputs(staging, contact, args.fields, "two-way" if cartilage else "one-way")
        write_json(staging / "recruit.json", meta)
        _figures(staging, table, maps, st, meas, bw, float(1e3 * np.mean(head_to_glenoid_m(maps.markers))), name)
    failed = len(res.meta["failed_frames"])
    solved = np.isfinite(table["F_GH_BW"])
    peak = f"{100 * np.max(table['F_GH_BW'][solved]):.1f} %BW" if solved.any() else "none (no frame solved)"
    print(f"thoracoscapular recruitment ({name}, {maps.motion}): {maps.frames} frames, peak GH force "
          f"{peak}, {failed} frames without a solution; maps "
          f"{'from the cache' if built is None else f'built in {built:.1f} s'}, solved in {res.timings['solve']:.2f} s;"
          f" written to {args.out}")
    if contact is not None:
        _report_contact(contact, table, "two-way" if cartilage else "one-way")
    ok = failed == 0 and (contact is None or contact.success)
    return options.EXIT_OK if ok else options.EXIT_SOLVER


def _opensim_files(out: Path, table: dict, maps) -> None:
    """activations.sto (``/forceset/<muscle>/activation``) and reserves.sto (the reserve
    actuators' controls, ``/forceset/<actuator>``), which OpenSim reads."""
    from ..io.sto import write_sto

    write_sto(out / "activations.sto", table["time_s"],
              {f"/forceset/{m}/activation": table[f"a_{m}"] for m in maps.muscles}, "activations")
    write_sto(out / "reserves.sto", table["time_s"],
              {f"/forceset/{r}": table[f"reserve_{c}"] for r, c in zip(maps.reserves, maps.reserve_coordinates)},
              "reserves")


def _contact(table: dict, model_file):
    """The one-way contact solution of the recruitment's frames, its columns added to ``table``."""
    from ..osim.glenoid import head_radius_mm
    from ..studies.osim_contact import cartilage_response

    radius = head_radius_mm(model_file)
    bar = _bar(len(table["time_s"]), "cartilage under the GH force")
    response = cartilage_response(table, radius, on_frame=lambda row: bar.update(1))
    bar.close()
    table.update(response.columns)
    return response


def _two_way(maps, st: Stability, bw: float, rule: str, model_file, u: float):
    """The recruitment with the cartilage as its formulation, and the cap's response."""
    from ..osim.glenoid import head_radius_mm
    from ..studies.osim_contact_two_way import CouplingSettings, recruit_with_cartilage

    bar = _bar(maps.frames, "recruitment with the cartilage")
    res = recruit_with_cartilage(maps, st, bw, head_radius_mm(model_file), rule, settings=CouplingSettings(u=u),
                                 on_frame=lambda frame: bar.update(1))
    bar.close()
    return res, res.parts["cartilage"]


def _bar(n: int, label: str):
    from tqdm import tqdm

    return tqdm(total=n, unit="frame", desc=label, file=sys.stderr, disable=None, leave=False)


def _contact_meta(contact, table: dict) -> dict:
    """What recruit.json records of the contact solution: the cap, the head, every frame
    without a solution and why, the timings."""
    model = contact.model
    return {"head_radius_mm": contact.head_radius_mm, "head_radius_from": "the model's wrap sphere "
            "(fecontact.osim.glenoid.head_radius_mm)",
            "cap": None if model is None else model.params.cap.__dict__,
            "c10_MPa": None if model is None else model.params.c10_MPa,
            "bulk_modulus_MPa": None if model is None else model.params.bulk_modulus_MPa,
            "frames_without_contact": [{"frame": k, "time_s": float(table["time_s"][k]), "reason": why}
                                       for k, why in contact.failures.items()],
            "newton_iterations": None if contact.sweep is None else contact.sweep.nit,
            "solve_s": None if contact.sweep is None else contact.sweep.timings["solve"]}


def _contact_outputs(out: Path, contact, fields: bool, coupling: str) -> None:
    from ..plotting.contact3d import animate_pressure, plot_centroid_path

    if contact.sweep is None or not contact.sweep.rows:
        return
    plot_centroid_path(contact.sweep.table(), contact.model.surface, out / "centroid_path.png",
                       f"contact centroid on the glenoid face ({coupling})", key="time_s", key_label="time (s)")
    animate_pressure(contact.model, contact.sweep, out / "pressure.gif")
    if fields:
        from ..io.fields import write_fields

        write_fields(contact.model, contact.sweep, out)


def _report_contact(contact, table: dict, coupling: str) -> None:
    n = len(table["time_s"])
    solved = int(np.nansum(table["contact_converged"]))
    line = (f"cartilage ({coupling}, head radius {contact.head_radius_mm:.1f} mm): {solved} of {n} frames in contact; "
            f"peak pressure {np.nanmax(table['max_pressure_MPa']):.2f} MPa, superior-inferior translation "
            f"{np.nanmin(table['translation_si_mm']):.2f} to {np.nanmax(table['translation_si_mm']):.2f} mm")
    print(line if solved else f"cartilage ({coupling}): no frame in contact")
    for k, why in contact.failures.items():
        print(f"  no contact solution at {table['time_s'][k]:.4g} s: {why}", file=sys.stderr)


def _figures(out: Path, table, maps, st: Stability, meas, bw: float, distance_mm: float, label: str) -> None:
    from ..plotting.osim import plot_activations, plot_force_direction, plot_force_magnitude

    name = f"{maps.motion}, {label}"
    plot_activations(table, maps.muscles, out / "activations.png", f"muscle activations ({name})")
    plot_force_magnitude(table, out / "force_magnitude.png", f"GH force ({name})", meas, bw)
    plot_force_direction(table, out / "force_direction.png", f"GH force direction ({name})", st, distance_mm, meas)
