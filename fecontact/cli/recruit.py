"""``fecontact recruit``: muscle recruitment with a stability formulation of Hasan et al.
2025, on the 2D model (an abduction sweep) or the 3D model (a movement, a motion file or an
Orthoload task)."""

from __future__ import annotations

import numpy as np

from .._version import __version__
from ..errors import InputError
from ..stability.formulations import CARTILAGE, Stability
from ..stability.registry import FORMULATIONS
from . import flags, options, recruit_osim
from .applies import Applies, for_values, refuse_inapplicable, remember_defaults
from .recruit3d import APPLIES as APPLIES_3D
from .recruit3d import is_motion_file, movement

FILES = ("recruit.csv", "recruit.json", "recruit.png")


MODELS = ("2d", "3d", "thoracoscapular")
"""The models the command recruits on: the 2D model's geometry, the six-muscle 3D model of
Terrier et al. 2010, an OpenSim model."""


def add(sub) -> None:
    from ..shoulder2d.algebraic import ANGLE_RANGE_DEG
    from ..shoulder3d.movements import DEFAULT_STEP_S, MOVEMENTS
    from ..shoulder3d.orthoload import TASKS
    from ..stability.frame import PATHS
    from ..studies.sweep import DEFAULT_STEP_DEG

    first, last = ANGLE_RANGE_DEG
    st = Stability()
    rc = sub.add_parser("recruit", help="muscle recruitment with a stability formulation (Hasan et al. 2025), "
                        "2D or 3D",
                        description="Static optimisation, min sum (F/Fmax)^2 (+ penalty) under equilibrium, "
                        "0 <= F <= Fmax and the chosen stability formulation. 2D: the algebraic model's "
                        "geometry over an abduction sweep; 3D: Terrier et al. 2010's model over a movement, a "
                        "motion file or an Orthoload task; thoracoscapular: the OpenSim model of Hasan et al. 2025 "
                        "on an Orthoload task, or any OpenSim model and motion (--osim, --motion), min sum a^2 + "
                        "w c^2 with the measured accelerations matched. Writes OUT/recruit.csv, recruit.json and "
                        "figures.")
    rc.add_argument("--model", default="3d", choices=MODELS,
                    help="2d, 3d (default) or thoracoscapular (an OpenSim model; needs the extra opensim)")
    rc.add_argument("--stability", default=None, metavar="NAME",
                    help=f"{', '.join(FORMULATIONS)} (default: the config's [stability] table, else {st.name}); "
                    f"thoracoscapular also {CARTILAGE}: the 3D glenoid cap holds the joint force (two-way)")
    rc.add_argument("--u", type=float, default=None, help=f"penalty weight (default {st.u:g}); with --stability "
                    f"{CARTILAGE}: the weight on the head's squared translation across the glenoid face, per mm^2 "
                    "(default 0)")
    rc.add_argument("--scale", type=float, default=None, help=f"perimeter scale (default {st.scale:g})")
    rc.add_argument("--reserve-weight", default=None, metavar="V|none",
                    help=f"weight of the squared reserve moments (default {st.reserve_weight:g}; none: no reserves)")
    rc.add_argument("--path", default=PATHS[0], choices=PATHS,
                    help="solution path (default auto: convex where the formulation has one)")
    rc.add_argument("--movement", default=None, metavar="NAME|FILE",
                    help=f"3d: {', '.join(MOVEMENTS)}, or a file")
    rc.add_argument("--motion", default=None, metavar="FILE.mot", help="3d: an OpenSim .mot (or CSV) motion")
    rc.add_argument("--task", default=None, metavar="NAME", help=f"3d, thoracoscapular: Orthoload task "
                    f"{', '.join(TASKS)} (its kinematics, 2.4 kg dumbbell, 830 N subject)")
    options.add_hand_mass(rc)
    options.add_columns(rc)
    rc.add_argument("--step", type=float, default=None, metavar="S|DEG", help=f"3d: time step of the paper's "
                    f"movements (s, default {DEFAULT_STEP_S:g}); 2d: angle step (deg, default {DEFAULT_STEP_DEG:g})")
    rc.add_argument("--from", dest="start", type=float, default=first, metavar="DEG", help="2d: first angle")
    rc.add_argument("--to", dest="stop", type=float, default=last, metavar="DEG", help="2d: last angle")
    rc.add_argument("--config", metavar="FILE.toml", help="2d: parameters; 3d: its [shoulder3d] table; every "
                    "model: its [stability] table (a formulation's geometry)")
    recruit_osim.add_arguments(rc)
    options.add_output(rc)
    rc.set_defaults(run=run)
    remember_defaults(rc)


def stability(args) -> Stability:
    """The formulation and its parameters: the config's [stability] table (the defaults
    without one), then --stability, --u, --scale and --reserve-weight where given."""
    name = None if args.stability == CARTILAGE else args.stability   # the cartilage's: a recruitment without one
    u = None if args.stability == CARTILAGE else args.u                # the cartilage's u is its own (recruit_osim)
    changes: dict = {k: v for k, v in (("name", name), ("u", u), ("scale", args.scale)) if v is not None}
    if args.reserve_weight is not None:
        text = str(args.reserve_weight).strip().lower()
        try:
            changes["reserve_weight"] = None if text == "none" else float(text)
        except ValueError:
            raise InputError("--reserve-weight", f"{args.reserve_weight!r} is not a number or 'none'") from None
    base = options.config(args).stability
    with flags.scope("stability"):
        return base.replace(**changes)


def _penalised(formulation, st: Stability) -> bool:
    return any(branch.penalty is not None for branch in formulation.branches(st))


def _bounded(formulation, st: Stability) -> bool:
    return formulation.perimeter is not None


def _formulations_with(st: Stability, uses, what: str) -> Applies:
    """Where the formulation in force is one for which ``uses(formulation, st)`` holds (read
    from the registry; a formulation the registry does not hold is not judged)."""
    from ..stability.registry import REGISTRY

    names = tuple(name for name in FORMULATIONS if name in REGISTRY and uses(REGISTRY[name], st))
    judged = st.name in REGISTRY
    return Applies(lambda a: not judged or st.name in names, f"the formulations with {what} ({', '.join(names)})")


def applies(st: Stability, cartilage: bool = False) -> dict[str, Applies]:
    """What each option of ``recruit`` is for (``applies``), given the formulation in force.

    Parameters
    ----------
    st : Stability
        The formulation and its parameters (``stability(args)``).
    cartilage : bool, optional
        Whether the formulation is the cartilage's (``--stability contact``): its ``--u``
        weighs the head's translation; it has no perimeter, one solution path, and always
        solves the cap (default False).

    Returns
    -------
    dict of str to Applies
        Option dest -> its rule: the penalty weight where the formulation has a penalty, the
        perimeter scale where it has a perimeter, the 2D sweep's angles, the 3D model's motion
        options (``recruit3d.APPLIES``), the OpenSim model's (``recruit_osim.APPLIES``).
    """
    two_d = for_values("model", "2d")
    if cartilage:
        return {**applies(st), **recruit_osim.applies_to_cartilage()}
    return {
        "u": _formulations_with(st, _penalised, "a penalty"),
        "scale": _formulations_with(st, _bounded, "a perimeter"),
        "start": two_d, "stop": two_d, "hand_mass": for_values("model", "2d", "3d"),
        "movement": for_values("model", "3d"), "motion": for_values("model", "3d", "thoracoscapular"),
        "task": for_values("model", "3d", "thoracoscapular"),
        "columns": Applies(lambda a: a.model == "3d" and APPLIES_3D["columns"].when(a),
                           f"--model 3d with {APPLIES_3D['columns'].to}"),
        "step": Applies(lambda a: a.model == "2d" or (a.model == "3d" and APPLIES_3D["step"].when(a)),
                        f"--model 2d and {APPLIES_3D['step'].to}"),
        **recruit_osim.APPLIES,
    }


def _recruit_2d(args, st: Stability):
    from ..studies.stability2d import recruit_2d
    from ..studies.sweep import sweep_angles

    params = options.shoulder_parameters(args)
    angles = sweep_angles(args.start, args.stop, 1.0 if args.step is None else args.step)
    return (lambda: recruit_2d(params, angles, st, path=args.path)), ("alpha_deg", "abduction (deg)", "F_GH_BW")


def _recruit_3d(args, st: Stability):
    from ..studies.stability3d import run_stability_3d

    cols = options.columns(args)
    if sum(a is not None for a in (args.movement, args.motion, args.task)) > 1:
        raise InputError("--movement", "give one of --movement, --motion, --task")
    base = options.shoulder3d_parameters(args)
    if args.task is not None:
        from ..shoulder3d.orthoload import subject_parameters, task_motion

        motion, p = task_motion(args.task), subject_parameters(base)
    else:
        if args.motion is not None and not is_motion_file(args.motion):
            raise InputError("--motion", f"{args.motion!r}: expected an OpenSim .mot or a .csv motion file")
        name = args.motion or args.movement or "slow"
        motion, p = movement(name, args.step, cols, "motion_path" if args.motion else "movement"), base
    p = options.with_hand_mass(p, args.hand_mass)
    return (lambda: run_stability_3d(p, motion, st, args.path)), ("time_s", "time (s)", "F_GH_BW")


def run(args) -> int:
    from ..io.files import write_json, write_table
    from ..io.result_folder import ResultFolder
    from ..stability.registry import REGISTRY

    cartilage = args.stability == CARTILAGE
    if cartilage and args.model != "thoracoscapular":
        raise InputError("--stability", f"{CARTILAGE} (the cartilage holds the joint force) is only for --model "
                         f"thoracoscapular; allowed here: {', '.join(FORMULATIONS)}")
    st = stability(args)
    refuse_inapplicable(args, applies(st, cartilage), f"--model {args.model} --stability "
                        f"{CARTILAGE if cartilage else st.name}")
    if args.model == "thoracoscapular":
        return recruit_osim.run(args, st, cartilage)
    if args.path == "convex" and not REGISTRY[st.name].has_convex(two_d=args.model == "2d"):
        raise InputError("--path", f"{st.name} has no convex path in {args.model.upper()}; use auto or nonlinear")
    solve, (x_key, x_label, peak_key) = _recruit_2d(args, st) if args.model == "2d" else _recruit_3d(args, st)
    options.require_plotting()
    with ResultFolder(args.out, FILES, args.force) as staging:
        from ..plotting.stability import plot_recruit

        res = solve()
        table, meta = res.table(), dict(res.meta, model=args.model)
        write_table(staging / "recruit.csv", table, list(table))
        write_json(staging / "recruit.json", dict(meta, version=__version__, timings_s=res.timings))
        plot_recruit(table, staging / "recruit.png", f"{args.model} recruitment, stability {st.name}", x_key,
                     x_label, st.glenoid_distance_mm)
    failed = len(meta["failed_frames"])
    print(f"{args.model} recruitment ({st.name}): {meta['frames']} frames, peak GH force "
          f"{100 * np.nanmax(table[peak_key]):.1f} %BW, {failed} frames without a solution, "
          f"{res.timings['solve']:.2f} s; written to {args.out}")
    return options.EXIT_OK if failed == 0 else options.EXIT_SOLVER
