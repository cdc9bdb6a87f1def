"""The ``fecontact`` command line.

Exit codes: 0 success, 2 bad input (one line naming the field and what is allowed;
nothing written), 3 the model could not be solved (one line saying where and why).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from .._version import __version__
from ..core.muscles import MUSCLES, REFERENCE_MUSCLE
from ..errors import InputError, SolverError
from ..io.config import load_parameters, save_parameters
from ..shoulder2d.fe_parameters import FEParameters
from ..shoulder2d.parameters import ShoulderParameters
from ..stability.formulations import FORMULATIONS, Stability

EXIT_OK, EXIT_INPUT, EXIT_SOLVER = 0, 2, 3


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors reduced to one line (and exit code 2)."""

    def error(self, message):
        raise InputError(self.prog, message)


def _ratio(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep:
        raise InputError("--ratio", f"{text!r}: expected NAME=VALUE, e.g. SS=0.4")
    if name not in MUSCLES:
        raise InputError("--ratio", f"unknown muscle {name!r}; allowed: {', '.join(MUSCLES)}")
    try:
        return name, float(value)
    except ValueError:
        raise InputError("--ratio", f"{text!r}: {value!r} is not a number") from None


def _muscle_list(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    for n in names:
        if n not in MUSCLES:
            allowed = ", ".join(m for m in MUSCLES if m != REFERENCE_MUSCLE)
            raise InputError("--deficient", f"unknown muscle {n!r}; allowed: {allowed}")
    return names


def _add_output(p: argparse.ArgumentParser, required: bool = True, default=None,
                help_text: str = "output folder", metavar: str = "DIR") -> None:
    p.add_argument("--out", required=required, default=default, metavar=metavar, help=help_text)
    p.add_argument("--force", action="store_true", help="overwrite results already there")


def _add_parameter_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", metavar="FILE.toml",
                   help="parameters overriding Terrier et al. 2008 Table A1 (see `fecontact config`)")
    p.add_argument("--hand-mass", type=float, metavar="KG",
                   help="handheld mass in kg at the hand distance (default 0)")
    p.add_argument("--deficient", default="", metavar="SS,SC,IS",
                   help="comma-separated deficient muscles: their ratios are set to zero")
    p.add_argument("--ratio", action="append", default=[], metavar="NAME=VALUE",
                   help="override a muscle ratio r_K = F_K / F_MD (repeatable), e.g. --ratio SS=0.4")


def _add_columns(p: argparse.ArgumentParser) -> None:
    p.add_argument("--columns", default="plane_elv,shoulder_elv,axial_rot", metavar="PLANE,ELEV,ROT",
                   help="a motion file's columns (degrees) for the plane of elevation, the elevation "
                   "(positive up) and the axial rotation (default: OpenSim's plane_elv,shoulder_elv,axial_rot)")


def _columns(args) -> tuple[str, str, str]:
    cols = tuple(c.strip() for c in args.columns.split(","))
    if len(cols) != 3 or not all(cols):
        raise InputError("--columns", f"{args.columns!r}: give three column names separated by commas")
    return cols


def _fe_parameters(args):
    """The [fe] table of the config file (defaults: fe_parameters.FEParameters)."""
    from ..io.config import load_fe_parameters

    return load_fe_parameters(args.config) if args.config else None


def _parameters(args) -> ShoulderParameters:
    params = load_parameters(args.config) if args.config else ShoulderParameters()
    if args.hand_mass is not None:
        try:
            params = params.replace(hand_mass_kg=args.hand_mass)
        except InputError as err:
            raise InputError("--hand-mass", err.problem) from None
    if args.ratio:
        params = params.with_ratios(**dict(_ratio(r) for r in args.ratio))
    if args.deficient:
        params = params.with_deficient(_muscle_list(args.deficient))
    return params


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="fecontact", description=(
        "Glenohumeral biomechanics (Terrier et al. 2008 and 2010): 2D shoulder abduction with "
        "the algebraic ball-socket model, the finite-element ball-socket model and the "
        "finite-element articular-contact model (deformable cartilage: humeral translation, "
        "contact pressure); the 3D recruitment model. Units: mm, N, MPa, s; angles in degrees."))
    parser.add_argument("--version", action="version", version=f"fecontact {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    sw = sub.add_parser("sweep", help="run an abduction sweep and write table, metadata, figures",
                        description="Run a model over total abduction angles FROM, FROM+STEP, ... "
                        "TO (degrees, within [0, 180]) and write OUT/sweep.csv (the result-table "
                        "columns), OUT/sweep.json (model, parameters, version, timings) and "
                        "figures OUT/forces.png and OUT/contact_angle.png.")
    sw.add_argument("--model", default="ac", choices=["algebraic", "bs", "ac"],
                    help="algebraic: closed-form ball-socket; bs: finite-element "
                    "ball-socket; ac: finite-element articular contact with the deformable "
                    "cartilage: humeral translation, contact pressure")
    sw.add_argument("--from", dest="start", type=float, default=0.0, metavar="DEG",
                    help="first abduction angle (default 0)")
    sw.add_argument("--to", dest="stop", type=float, default=180.0, metavar="DEG",
                    help="last abduction angle (default 180)")
    sw.add_argument("--step", type=float, default=1.0, metavar="DEG", help="angle step (default 1)")
    sw.add_argument("--reverse", action="store_true", help="walk the same angles downwards, from TO to "
                    "FROM (finite-element models: the path is marched backwards; rows in that order)")
    _add_parameter_options(sw)
    _add_output(sw)
    sw.add_argument("--no-figures", action="store_true", help="write the table and metadata only")
    sw.add_argument("--fields", action="store_true", help="finite-element models: also write ParaView "
                    "files (OUT/fields.pvd, OUT/fields/*.vtu: deformed cartilage with displacement, "
                    "contact pressure, von Mises and hydrostatic stress; head and muscle paths)")

    cf = sub.add_parser("config", help="write the parameters (defaults or FILE plus options) as TOML",
                        description="Write every parameter as a TOML file to start a config from.")
    _add_parameter_options(cf)
    _add_output(cf, help_text="file to write", metavar="FILE.toml")
    va = sub.add_parser("validate", help="BS finite-element model against the algebraic model",
                        description="Run the ball-socket finite-element model (BS) and the "
                        "algebraic model over 0 to 180 degrees (unloaded, 2, 5, 10 kg, SS+SC+IS "
                        "deficient) and refine the cable chains; write OUT/validate.csv, "
                        "validate.md, validate.json and figures, and print the largest relative "
                        "differences (3 to 180 degrees).")
    va.add_argument("--step", type=float, default=1.0, metavar="DEG", help="angle step (default 1)")
    _add_output(va, required=False, default="validation-results")
    ve = sub.add_parser("verify", help="verify the finite-element kernel against analytical solutions",
                        description="Run the kernel's verification cases (homogeneous deformations, "
                        "patch test and Jacobians, Cook's membrane at nu = 0.4999, Hertz contact, "
                        "the head pressed into the cartilage layer on three meshes, a cable over a "
                        "pulley, Newton convergence); print a table and write OUT/verify.json. "
                        "Exit 0 only if every check passes.")
    _add_output(ve, required=False, help_text="folder for verify.json (default: none)")
    st = sub.add_parser("study", help="studies: rotator cuff deficiency, handheld load, stability formulations, "
                        "2D stability coupled with articular contact",
                        description="deficiency: healthy, SS, SS+IS and SS+SC+IS deficient shoulders "
                        "(translation, contact angle); load: handheld mass 0 to 10 kg (maximal "
                        "translation, F_GH, F_MD); each writes one table and one figure into OUT. "
                        "stability: every stability formulation of Hasan et al. 2025 on the three Orthoload S8R "
                        "raises against the in vivo force (summary table, per-frame tables, figures). "
                        "coupling: each formulation's 2D recruitment turned into angle-dependent muscle "
                        "ratios for the articular-contact model (contact angle and translation).")
    st.add_argument("name", choices=["deficiency", "load", "stability", "coupling"], help="which study")
    st.add_argument("--from", dest="start", type=float, default=10.0, metavar="DEG", help="first angle (default 10)")
    st.add_argument("--to", dest="stop", type=float, default=170.0, metavar="DEG", help="last angle (default 170)")
    st.add_argument("--step", type=float, default=10.0, metavar="DEG", help="angle step (default 10)")
    st.add_argument("--config", metavar="FILE.toml", help="parameters (see `fecontact config`)")
    st.add_argument("--tasks", default="lateral,anterior,posterior", metavar="T1,T2",
                    help="stability: Orthoload tasks (default all three)")
    st.add_argument("--no-sensitivity", action="store_true", help="stability: skip the u and scale runs")
    st.add_argument("--every", type=int, default=1, metavar="N", help="stability: every N-th frame (default 1)")
    st.add_argument("--formulations", default=",".join(FORMULATIONS), metavar="A,B",
                    help="coupling: formulations (default all)")
    _add_output(st)
    rc = sub.add_parser("recruit", help="muscle recruitment with a stability formulation (Hasan et al. 2025), 2D or 3D",
                        description="Static optimisation, min sum (F/Fmax)^2 (+ penalty) under equilibrium, "
                        "0 <= F <= Fmax and the chosen stability formulation. 2D: the algebraic model's "
                        "geometry over an abduction sweep; 3D: Terrier et al. 2010's model over a movement, a motion "
                        "file or an Orthoload task. Writes OUT/recruit.csv, recruit.json, recruit.png.")
    rc.add_argument("--model", default="3d", choices=["2d", "3d"], help="2d or 3d (default 3d)")
    rc.add_argument("--stability", default="none", metavar="NAME", help=", ".join(FORMULATIONS))
    rc.add_argument("--u", type=float, default=3.0, help="penalty weight (default 3)")
    rc.add_argument("--scale", type=float, default=1.0, help="perimeter scale (default 1)")
    rc.add_argument("--reserve-weight", default="10", metavar="V|none",
                    help="weight of the squared reserve moments (default 10; none: no reserves)")
    rc.add_argument("--path", default="auto", choices=["auto", "convex", "nonlinear"],
                    help="solution path (default auto: convex where the formulation has one)")
    rc.add_argument("--movement", default=None, metavar="NAME|FILE", help="3d: slow, rotation, fast, invivo, or a file")
    rc.add_argument("--motion", default=None, metavar="FILE.mot", help="3d: an OpenSim .mot (or CSV) motion")
    rc.add_argument("--task", default=None, metavar="NAME", help="3d: Orthoload task lateral, anterior or posterior "
                    "(its kinematics, 2.4 kg dumbbell, 830 N subject)")
    rc.add_argument("--hand-mass", type=float, default=None, metavar="KG", help="handheld mass")
    _add_columns(rc)
    rc.add_argument("--step", type=float, default=None, metavar="S|DEG", help="3d: time step of the paper's "
                    "movements (s, default 0.01); 2d: angle step (deg, default 1)")
    rc.add_argument("--from", dest="start", type=float, default=0.0, metavar="DEG", help="2d: first angle")
    rc.add_argument("--to", dest="stop", type=float, default=180.0, metavar="DEG", help="2d: last angle")
    rc.add_argument("--config", metavar="FILE.toml", help="2d: parameters; 3d: its [shoulder3d] table")
    _add_output(rc)
    r3 = sub.add_parser("recruit3d", help="3D recruitment (Terrier et al. 2010): pseudo-inverse and null-space QP",
                        description="Drive the 3D rigid shoulder of Terrier et al. 2010 through a movement (slow, "
                        "rotation, fast, invivo, or a .mot/.csv file with plane_elv, shoulder_elv, "
                        "axial_rot in degrees) and write OUT/recruit3d.csv (per frame: angles, Q, "
                        "forces and % Fmax, reaction in thorax and glenoid frames, %BW, glenoid-plane "
                        "direction, stability ratio, solve time), recruit3d.json and recruit3d.png.")
    r3.add_argument("--movement", default="slow", metavar="NAME|FILE", help="slow, rotation, fast, invivo or a file")
    r3.add_argument("--hand-mass", type=float, default=0.0, metavar="KG", help="handheld mass at 0.64 m")
    _add_columns(r3)
    r3.add_argument("--step", type=float, default=0.01, metavar="S", help="time step of the paper's movements (s)")
    r3.add_argument("--config", metavar="FILE.toml", help="its [shoulder3d] table overrides "
                    "Terrier et al. 2010 Table 1 "
                    "(scalars of Shoulder3DParameters and [shoulder3d.muscles.NAME] tables)")
    _add_output(r3)
    return parser


def _cmd_recruit3d(args) -> int:
    from pathlib import Path

    from ..io.config import load_3d_parameters
    from ..io.files import ensure_dir, prepare_output, write_json, write_table
    from ..plotting.shoulder import plot_recruit3d
    from ..shoulder3d.motion_run import run_motion
    from ..shoulder3d.movements import paper_movement, read_motion
    from ..shoulder3d.parameters import Shoulder3DParameters

    base = load_3d_parameters(args.config) if args.config else Shoulder3DParameters()
    try:
        p = base.replace(hand_mass_kg=args.hand_mass) if args.hand_mass else base
    except InputError as err:
        raise InputError("--hand-mass", err.problem) from None
    if not (args.step > 0):
        raise InputError("--step", f"{args.step:g} s not allowed: the step must be > 0 s")
    cols = _columns(args)
    if Path(args.movement).suffix.lower() in (".mot", ".csv"):
        motion = read_motion(args.movement, columns=cols)
    else:
        motion = paper_movement(args.movement, args.step)
    out = ensure_dir(prepare_output(args.out, ("recruit3d.csv", "recruit3d.json", "recruit3d.png"), args.force))
    table, meta = run_motion(p, motion)
    write_table(out / "recruit3d.csv", table, list(table))
    write_json(out / "recruit3d.json", dict(meta, hand_mass_kg=args.hand_mass, version=__version__))
    plot_recruit3d(table, out / "recruit3d.png", motion.name)
    ok = table["status_ok"] > 0
    print(f"{motion.name}: {len(ok)} frames, peak reaction {100 * np.nanmax(table['R_BW']):.1f} %BW, "
          f"{int((~ok).sum())} infeasible frames, {meta['wall_s']:.2f} s; written to {out}")
    return EXIT_OK if ok.all() else EXIT_SOLVER


def _cmd_study(args) -> int:
    from ..io.config import load_fe_parameters
    from ..io.files import ensure_dir, prepare_output
    from ..studies.sweep import sweep_angles
    from . import outputs

    if args.name == "stability":
        return _study_stability(args)
    angles = sweep_angles(args.start, args.stop, args.step)
    params = load_parameters(args.config) if args.config else ShoulderParameters()
    fe = load_fe_parameters(args.config) if args.config else None
    if args.name == "coupling":
        from ..studies.stability_coupling import coupling_study

        names = [n for n in args.formulations.split(",") if n]
        bad = [n for n in names if n not in FORMULATIONS]
        if bad or not names:
            raise InputError("--formulations", f"{bad[0] if bad else args.formulations!r} is not one of "
                             f"{', '.join(FORMULATIONS)}")
        out = prepare_output(args.out, outputs.COUPLING_FILES, args.force)
        res = coupling_study(names, angles, params, fe)
        outputs.save_coupling(ensure_dir(out), res)
        print("\n".join(res.lines))
        print(f"{len(names)} formulations coupled with the AC model; written to {out}")
        return EXIT_OK
    from ..studies.ac_studies import deficiency_study, load_study

    files = outputs.DEFICIENCY_FILES if args.name == "deficiency" else outputs.LOAD_FILES
    out = prepare_output(args.out, files, args.force)
    if args.name == "deficiency":
        res = deficiency_study(angles, params, fe)
        outputs.save_deficiency(ensure_dir(out), res)
    else:
        res = load_study(angles, params=params, fe=fe)
        outputs.save_load(ensure_dir(out), res)
    print("\n".join(res.lines))
    print(f"written to {out}")
    return EXIT_OK


def _study_stability(args) -> int:
    from ..io.files import ensure_dir, prepare_output
    from ..shoulder3d.orthoload import TASKS
    from ..studies.stability_study import run_study
    from . import outputs

    tasks = [t for t in args.tasks.split(",") if t]
    bad = [t for t in tasks if t not in TASKS]
    if bad or not tasks:
        raise InputError("--tasks", f"{bad[0] if bad else args.tasks!r} is not one of {', '.join(TASKS)}")
    if args.every < 1:
        raise InputError("--every", f"{args.every} not allowed: use 1 or more")
    out = prepare_output(args.out, outputs.STABILITY_FILES, args.force)

    def echo(task, label, row):
        print(f"  {task:9s} {label:26s} RMSE {row['rmse_BW_pct']:6.1f} %BW, {row['task_s']:5.2f} s", flush=True)
    res = run_study(tuple(tasks), not args.no_sensitivity, echo, args.every)
    outputs.save_stability_study(ensure_dir(out), res)
    for t, r in outputs.best_rows(res.parts["rows"], tasks).items():
        print(f"{t}: lowest magnitude RMSE {r['rmse_BW_pct']:.1f} %BW ({r['formulation']})")
    print(f"written to {out}")
    return EXIT_OK


def _stability(args) -> Stability:
    text = str(args.reserve_weight).strip().lower()
    if text == "none":
        reserve = None
    else:
        try:
            reserve = float(text)
        except ValueError:
            raise InputError("--reserve-weight", f"{args.reserve_weight!r} is not a number or 'none'") from None
    try:
        return Stability(args.stability, u=args.u, scale=args.scale, reserve_weight=reserve)
    except InputError as err:
        field = {"u": "--u", "scale": "--scale", "reserve_weight": "--reserve-weight"}.get(err.field, err.field)
        raise InputError(field, err.problem) from None


def _cmd_recruit(args) -> int:
    from pathlib import Path

    from ..io.files import ensure_dir, prepare_output, write_json, write_table
    from ..plotting.stability import plot_recruit

    st = _stability(args)
    files = ("recruit.csv", "recruit.json", "recruit.png")
    if args.model == "2d":
        from ..studies.stability2d import recruit_2d
        from ..studies.sweep import sweep_angles

        params = load_parameters(args.config) if args.config else ShoulderParameters()
        if args.hand_mass is not None:
            params = params.replace(hand_mass_kg=args.hand_mass)
        for flag, value in (("--movement", args.movement), ("--motion", args.motion), ("--task", args.task)):
            if value is not None:
                raise InputError(flag, "only for --model 3d (the 2D model sweeps abduction: --from, --to, --step)")
        angles = sweep_angles(args.start, args.stop, 1.0 if args.step is None else args.step)
        out = ensure_dir(prepare_output(args.out, files, args.force))
        t0 = time.perf_counter()
        table, frames = recruit_2d(params, angles, st, path=args.path)
        meta = {"model": "2d", "stability": st.name, "u": st.u, "scale": st.scale, "reserve_weight": st.reserve_weight,
                "path": args.path, "frames": len(angles), "wall_s": time.perf_counter() - t0,
                "failed_frames": [(float(a), f.message) for a, f in zip(angles, frames) if not f.success]}
        x_key, x_label, peak = "alpha_deg", "abduction (deg)", np.nanmax(table["F_GH_BW"])
    else:
        from ..io.config import load_3d_parameters
        from ..shoulder3d.movements import paper_movement, read_motion
        from ..shoulder3d.parameters import Shoulder3DParameters
        from ..studies.stability3d import run_stability_3d

        cols = _columns(args)
        given = [a for a in (args.movement, args.motion, args.task) if a is not None]
        if len(given) > 1:
            raise InputError("--movement", "give one of --movement, --motion, --task")
        base = load_3d_parameters(args.config) if args.config else Shoulder3DParameters()
        if args.task is not None:
            from ..shoulder3d.orthoload import subject_parameters, task_motion

            motion, p = task_motion(args.task), subject_parameters(base)
        else:
            name = args.motion or args.movement or "slow"
            p = base
            if Path(name).suffix.lower() in (".mot", ".csv"):
                motion = read_motion(name, columns=cols, field="--motion" if args.motion else "--movement")
            else:
                step = 0.01 if args.step is None else args.step
                if not step > 0:
                    raise InputError("--step", f"{step:g} s not allowed: the step must be > 0 s")
                motion = paper_movement(name, step)
        if args.hand_mass is not None:
            try:
                p = p.replace(hand_mass_kg=args.hand_mass)
            except InputError as err:
                raise InputError("--hand-mass", err.problem) from None
        out = ensure_dir(prepare_output(args.out, files, args.force))
        table, meta = run_stability_3d(p, motion, st, args.path)
        meta["model"] = "3d"
        x_key, x_label, peak = "time_s", "time (s)", np.nanmax(table["R_BW"])
    write_table(out / "recruit.csv", table, list(table))
    write_json(out / "recruit.json", dict(meta, version=__version__))
    plot_recruit(table, out / "recruit.png", f"{args.model} recruitment, stability {st.name}", x_key, x_label,
                 st.glenoid_distance_mm)
    failed = len(meta["failed_frames"])
    print(f"{args.model} recruitment ({st.name}): {meta['frames']} frames, peak GH force {100 * peak:.1f} %BW, "
          f"{failed} frames without a solution, {meta['wall_s']:.2f} s; written to {out}")
    return EXIT_OK if failed == 0 else EXIT_SOLVER


def _cmd_verify(args) -> int:
    from ..io.files import ensure_dir, prepare_output, write_json
    from ..studies.verification import run_all

    out = prepare_output(args.out, ("verify.json",), args.force) if args.out else None

    def echo(r):
        mark = "ok  " if r["passed"] else "FAIL"
        print(f"{mark} {r['case']:28s} {r['quantity'][:70]:70s} {r['value']:12.6g} "
              f"ref {r['reference']:12.6g} err {r['rel_error']:9.2e} tol {r['tolerance']:8.2g}")

    records = run_all(echo)
    failed = [r for r in records if not r["passed"]]
    print(f"{len(records) - len(failed)} passed, {len(failed)} failed")
    if out is not None:
        write_json(ensure_dir(out) / "verify.json", records)
    return EXIT_OK if not failed else EXIT_SOLVER


def _cmd_validate(args) -> int:
    from ..io.files import ensure_dir, prepare_output
    from ..studies.sweep import sweep_angles
    from ..studies.validate_bs import run_validation
    from . import outputs

    angles = sweep_angles(0.0, 180.0, args.step)
    out = prepare_output(args.out, outputs.VALIDATION_FILES, args.force)
    res = run_validation(angles)
    outputs.save_validation(ensure_dir(out), res)
    print("\n".join(res.lines))
    print(f"written to {out}")
    return EXIT_OK if res.success else EXIT_SOLVER


def _cmd_sweep(args) -> int:
    from ..io.files import prepare_output
    from ..io.reports import sweep_summary
    from ..studies.sweep import run_sweep, sweep_angles
    from . import outputs

    t0 = time.perf_counter()
    angles = sweep_angles(args.start, args.stop, args.step)
    if args.reverse:
        angles = angles[::-1]
    params = _parameters(args)
    prepare_output(args.out, outputs.SWEEP_FILES, args.force)     # refuse before computing
    fe = _fe_parameters(args)
    if args.fields and args.model == "algebraic":
        raise InputError("--fields", "field output needs a finite-element model (--model bs or ac)")
    res = run_sweep(args.model, params, angles, fe, progress=sys.stderr.isatty())
    if args.fields:
        outputs.save_fields(args.out, res)
    res.meta["command"] = " ".join(["fecontact"] + sys.argv[1:])
    out = outputs.save_sweep(args.out, res, figures=not args.no_figures, force=args.force)
    print(sweep_summary(args.model, res.table() if res.columns else {}), end="")
    print(f"written to {out} in {time.perf_counter() - t0:.2f} s")
    meta = res.meta
    if not res.success:
        if meta.get("only_known_limits"):
            print(f"note: no solution at {', '.join(f'{a:g}' for a in meta['unsolved_deg'])} deg, the "
                  "model's known limits (no equilibrium in the socket at the lowest angles; slack "
                  f"muscles at 180 deg); see sweep.json: {meta['message']}", file=sys.stderr)
            return EXIT_OK
        print(f"fecontact: solver failure: {meta['message']} (the converged angles are kept "
              f"in {out})", file=sys.stderr)
        return EXIT_SOLVER
    return EXIT_OK


def _cmd_config(args) -> int:
    from pathlib import Path

    params = _parameters(args)
    path = Path(args.out)
    if path.exists() and not args.force:
        raise InputError("--out", f"{path} exists; pass --force to overwrite it")
    save_parameters(params, path, _fe_parameters(args) or FEParameters())
    print(f"parameters written to {path}")
    return EXIT_OK


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return EXIT_INPUT
        commands = {"sweep": _cmd_sweep, "config": _cmd_config, "validate": _cmd_validate,
                    "verify": _cmd_verify, "study": _cmd_study, "recruit3d": _cmd_recruit3d,
                    "recruit": _cmd_recruit}
        return commands[args.command](args)
    except InputError as err:
        print(f"fecontact: error: {err}", file=sys.stderr)
        return EXIT_INPUT
    except SolverError as err:
        print(f"fecontact: solver failure: {err}", file=sys.stderr)
        return EXIT_SOLVER
    except OSError as err:
        print(f"fecontact: error: {err.filename or ''}: {err.strerror}", file=sys.stderr)
        return EXIT_INPUT


if __name__ == "__main__":
    sys.exit(main())
