"""``fecontact study``: rotator-cuff deficiency, handheld load, the stability formulations
against the in vivo forces, and the 2D formulations coupled with articular contact."""

from __future__ import annotations

from ..errors import InputError
from ..stability.formulations import CARTILAGE
from ..stability.registry import FORMULATIONS
from . import options, outputs, uncertainty
from .applies import Applies, for_values, refuse_inapplicable, remember_defaults

STUDIES = ("deficiency", "load", "stability", "coupling", "uncertainty")
MAX_EVERY = 1000
"""--every: the Orthoload motions have a few thousand frames; more would leave none."""


def add(sub) -> None:
    from ..shoulder3d.orthoload import TASKS
    from ..studies.sweep import STUDY_ANGLES_DEG

    first, last, step = STUDY_ANGLES_DEG
    st = sub.add_parser("study", help="studies: rotator cuff deficiency, handheld load, stability formulations, "
                        "2D stability coupled with articular contact",
                        description="deficiency: healthy, SS, SS+IS and SS+SC+IS deficient shoulders "
                        "(translation, contact angle); load: handheld mass 0 to 10 kg (maximal "
                        "translation, F_GH, F_MD); each writes one table and one figure into OUT. "
                        "stability: every stability formulation of Hasan et al. 2025 on the three "
                        "Orthoload S8R raises against the in vivo force (summary table, per-frame tables, "
                        "figures). coupling: each formulation's 2D recruitment turned into angle-dependent "
                        "muscle ratios for the articular-contact model (contact angle and translation). "
                        "uncertainty: Sobol, Morris or Monte Carlo over the ranges of any parameters "
                        "(--ranges), one sample per Dask task (--workers or --scheduler), the results "
                        "streamed into a Parquet data set in OUT/samples (--resume continues), then "
                        "summary.json, report.md, indices.csv and figures.")
    st.add_argument("name", choices=STUDIES, help="which study")
    st.add_argument("--from", dest="start", type=float, default=first, metavar="DEG",
                    help=f"first angle (default {first:g})")
    st.add_argument("--to", dest="stop", type=float, default=last, metavar="DEG", help=f"last angle (default {last:g})")
    st.add_argument("--step", type=float, default=step, metavar="DEG", help=f"angle step (default {step:g})")
    st.add_argument("--config", metavar="FILE.toml", help="parameters (see `fecontact config`); stability: "
                    "its [shoulder3d] table, scaled to the Orthoload subject")
    st.add_argument("--tasks", default=",".join(TASKS), metavar="T1,T2",
                    help="stability: Orthoload tasks (default all three)")
    st.add_argument("--no-sensitivity", action="store_true", help="stability: skip the u and scale runs")
    st.add_argument("--cache", default=None, metavar="DIR", help="stability, thoracoscapular: folder of the cached "
                    "OpenSim maps (default $FECONTACT_CACHE or ~/.cache/fecontact)")
    st.add_argument("--every", type=options.whole_number(1, MAX_EVERY), default=1, metavar="N",
                    help=f"stability: every N-th frame, 1 to {MAX_EVERY} (default 1)")
    st.add_argument("--formulations", default=None, metavar="A,B",
                    help="coupling: formulations (default all); stability --model thoracoscapular: also "
                    f"{CARTILAGE} (two-way: the 3D glenoid cap holds the joint force) and {CARTILAGE}-one-way (the "
                    "None formulation's force under the cap), both run by default")
    uncertainty.add_arguments(st)
    options.add_output(st, required=False)
    st.set_defaults(run=run)
    remember_defaults(st)


def _uncertainty_2d(args) -> bool:
    from ..studies.uncertainty.adapters import MODELS_2D

    return args.name == "uncertainty" and (args.model or "ac") in MODELS_2D


def _studies(*names) -> Applies:
    return for_values("name", *names, label="study")


_UNCERTAINTY_ONLY = ("ranges", "method", "samples", "seed", "workers", "scheduler", "resume", "example_ranges")
_ANGLES = Applies(lambda a: a.name in ("deficiency", "load", "coupling") or _uncertainty_2d(a),
                  "study deficiency, load, coupling and uncertainty on a 2D model")
_FORMULATION = Applies(lambda a: a.name == "uncertainty" and a.model in ("stability", "thoracoscapular"),
                       "study uncertainty --model stability or thoracoscapular")
APPLIES = {
    "start": _ANGLES, "stop": _ANGLES, "step": _ANGLES,
    "config": Applies(lambda a: _ANGLES.when(a) or (a.name == "stability" and a.model != "thoracoscapular"),
                      "study deficiency, load, coupling, uncertainty on a 2D model and stability --model 3d"),
    "tasks": _studies("stability"), "no_sensitivity": _studies("stability"),
    "every": Applies(lambda a: a.name == "stability" and a.model != "thoracoscapular", "study stability --model 3d"),
    "cache": Applies(lambda a: a.name in ("stability", "uncertainty") and a.model == "thoracoscapular",
                     "study stability and uncertainty with --model thoracoscapular"),
    "formulations": Applies(lambda a: a.name == "coupling" or (a.name == "stability" and a.model == "thoracoscapular"),
                            "study coupling and study stability --model thoracoscapular"),
    "model": _studies("stability", "uncertainty"),
    "formulation": _FORMULATION, "task": _FORMULATION,
    **{k: _studies("uncertainty") for k in _UNCERTAINTY_ONLY},
}
"""Which study (and model) each option is for (``applies``)."""


def run(args) -> int:
    refuse_inapplicable(args, APPLIES, f"study {args.name}" + (f" --model {args.model}" if args.model else ""))
    if args.name == "uncertainty":
        return uncertainty.run(args)
    if not args.out:
        raise InputError("--out", "required: the output folder")
    if args.name == "stability":
        return _stability(args)
    from ..io.result_folder import ResultFolder
    from ..studies.sweep import sweep_angles

    angles = sweep_angles(args.start, args.stop, args.step)
    params = options.shoulder_parameters(args)
    fe = options.fe_parameters(args)
    options.require_plotting()
    if args.name == "coupling":
        return _coupling(args, angles, params, fe)
    from ..studies.ac_studies import deficiency_study, load_study

    files = outputs.DEFICIENCY_FILES if args.name == "deficiency" else outputs.LOAD_FILES
    with ResultFolder(args.out, files, args.force) as staging:
        if args.name == "deficiency":
            res = deficiency_study(angles, params, fe)
            outputs.save_deficiency(staging, res)
        else:
            res = load_study(angles, params=params, fe=fe)
            outputs.save_load(staging, res)
    print("\n".join(res.lines))
    print(f"written to {args.out}")
    return options.EXIT_OK


def _coupling(args, angles, params, fe) -> int:
    from ..io.result_folder import ResultFolder
    from ..studies.stability_coupling import coupling_study

    names = options.name_list("--formulations", args.formulations or ",".join(FORMULATIONS), FORMULATIONS)
    with ResultFolder(args.out, outputs.COUPLING_FILES, args.force) as staging:
        res = coupling_study(names, angles, params, fe)
        outputs.save_coupling(staging, res)
    print("\n".join(res.lines))
    print(f"{len(names)} formulations coupled with the AC model; written to {args.out}")
    return options.EXIT_OK


def _stability(args) -> int:
    if args.model not in (None, "3d", "thoracoscapular"):
        raise InputError("--model", f"{args.model!r}: the stability study runs on 3d (default) or thoracoscapular")
    if args.model == "thoracoscapular":
        return _stability_thoracoscapular(args)
    from ..io.result_folder import ResultFolder
    from ..shoulder3d.orthoload import TASKS, subject_parameters
    from ..studies.stability_study import run_study

    tasks = options.name_list("--tasks", args.tasks, TASKS)
    subject = subject_parameters(options.shoulder3d_parameters(args))
    options.require_plotting()

    def echo(task, label, row):
        print(f"  {task:9s} {label:26s} RMSE {row['rmse_BW_pct']:6.1f} %BW, {row['task_s']:5.2f} s", flush=True)
    with ResultFolder(args.out, outputs.stability_files(), args.force) as staging:
        res = run_study(tuple(tasks), not args.no_sensitivity, echo, args.every, params=subject)
        outputs.save_stability_study(staging, res)
    for t, r in outputs.best_rows(res.parts["rows"], tasks).items():
        print(f"{t}: lowest magnitude RMSE {r['rmse_BW_pct']:.1f} %BW ({r['formulation']})")
    print(f"written to {args.out}")
    return options.EXIT_OK


def _stability_thoracoscapular(args) -> int:
    import numpy as np

    from ..io.result_folder import ResultFolder
    from ..osim.glenoid import head_to_glenoid_m
    from ..osim.tasks import TASKS, model_path, motion_path, published
    from ..studies.osim_stability import run_osim_study
    from .recruit_osim import motion_maps

    tasks = options.name_list("--tasks", args.tasks, TASKS)        # --every, --config: refused by APPLIES
    options.require_plotting()
    from ..osim.glenoid import head_radius_mm
    from ..studies.osim_stability import STUDY_FORMULATIONS

    names = (STUDY_FORMULATIONS if args.formulations is None
             else options.name_list("--formulations", args.formulations, STUDY_FORMULATIONS))
    maps = {t: motion_maps(model_path(t), motion_path(t), args.cache, False)[0] for t in tasks}

    def echo(task, label, row):
        print(f"  {task:9s} {label:24s} RMSE {row['rmse_BW_pct']:6.1f} %BW, {row['task_s']:5.2f} s", flush=True)
    with ResultFolder(args.out, outputs.osim_stability_files(), args.force) as staging:
        res = run_osim_study(maps.get, published, tuple(tasks), not args.no_sensitivity, tuple(names), on_run=echo,
                             head_radius_of=lambda t: head_radius_mm(model_path(t)))
        d_mm = float(1e3 * np.mean([head_to_glenoid_m(m.markers).mean() for m in maps.values()]))
        outputs.save_osim_stability_study(staging, res, d_mm)
    for t, r in outputs.best_rows(res.parts["rows"], tasks).items():
        print(f"{t}: lowest magnitude RMSE {r['rmse_BW_pct']:.1f} %BW ({r['formulation']})")
    print(f"written to {args.out}")
    return options.EXIT_OK
