"""``fecontact sweep``: a model over an abduction sweep (the 2D models, and the 3D
articular-contact model)."""

from __future__ import annotations

import sys
import time

import numpy as np

from ..io.reports import solved_rows
from ..result import Status
from . import flags, options, outputs
from .applies import Applies, for_values, refuse_inapplicable, remember_defaults


def add(sub) -> None:
    from ..shoulder2d.algebraic import ANGLE_RANGE_DEG
    from ..studies.sweep import DEFAULT_MODEL, DEFAULT_STEP_DEG, MODELS

    first, last = ANGLE_RANGE_DEG
    sw = sub.add_parser("sweep", help="run an abduction sweep and write table, metadata, figures",
                        description="Run a model over total abduction angles FROM, FROM+STEP, ... "
                        "TO (degrees, within [0, 180]) and write OUT/sweep.csv (the result-table "
                        "columns), OUT/sweep.json (model, parameters, version, timings) and "
                        "figures OUT/forces.png and OUT/contact_angle.png.")
    from ..contact3d.parameters import DRIVES
    from ..stability.registry import FORMULATIONS

    sw.add_argument("--model", default=DEFAULT_MODEL, choices=MODELS,
                    help=f"algebraic: closed-form ball-socket; bs: finite-element "
                    f"ball-socket; ac: finite-element articular contact with the deformable "
                    f"cartilage: humeral translation, contact pressure; ac3d: the same in 3D, a "
                    f"cartilage cap under a free humeral head, muscles wrapping spheres (default {DEFAULT_MODEL})")
    sw.add_argument("--from", dest="start", type=float, default=first, metavar="DEG",
                    help=f"first abduction angle (default {first:g})")
    sw.add_argument("--to", dest="stop", type=float, default=last, metavar="DEG",
                    help=f"last abduction angle (default {last:g})")
    sw.add_argument("--step", type=float, default=DEFAULT_STEP_DEG, metavar="DEG",
                    help=f"angle step (default {DEFAULT_STEP_DEG:g})")
    sw.add_argument("--reverse", action="store_true", help="walk the same angles downwards, from TO to "
                    "FROM (finite-element models: the path is marched backwards; rows in that order)")
    sw.add_argument("--drive", default=DRIVES[0], choices=DRIVES,
                    help="ac3d: the muscle forces from the 3D recruitment at the current head position "
                    "(recruitment, default) or in the 2D model's ratios to the middle deltoid (ratios)")
    sw.add_argument("--stability", default=None, metavar="NAME",
                    help=f"ac3d with --drive recruitment: recruit with a stability formulation "
                    f"({', '.join(FORMULATIONS)}; its geometry from the config's [stability] table) instead of "
                    "the pseudo-inverse and null space of Terrier et al. 2010")
    options.add_parameter_options(sw)
    options.add_output(sw)
    sw.add_argument("--no-figures", action="store_true", help="write the table and metadata only")
    sw.add_argument("--fields", action="store_true", help="finite-element models: also write ParaView "
                    "files (OUT/fields.pvd, OUT/fields/*.vtu: deformed cartilage with displacement, "
                    "contact pressure, von Mises and hydrostatic stress; head and muscle paths)")
    sw.set_defaults(run=run)
    remember_defaults(sw)


APPLIES = {
    "drive": for_values("model", "ac3d"),
    "stability": Applies(lambda a: a.model == "ac3d" and a.drive == "recruitment",
                         "--model ac3d with --drive recruitment (it recruits the muscle forces)"),
    "reverse": Applies(lambda a: a.model != "ac3d", "the 2D models (the 3D model marches up and down from where "
                       "it seats the head)"),
    "fields": Applies(lambda a: a.model != "algebraic", "the finite-element models (bs, ac, ac3d)"),
}
"""What the options only some models use are for (``applies``)."""


def run(args) -> int:
    from ..io.reports import sweep_summary
    from ..io.result_folder import ResultFolder
    from ..studies.sweep import run_sweep, sweep_angles

    t0 = time.perf_counter()
    refuse_inapplicable(args, APPLIES, f"--model {args.model}" + (f" --drive {args.drive}" if args.model == "ac3d"
                                                                  else ""))
    angles = sweep_angles(args.start, args.stop, args.step)
    if args.model == "ac3d":
        return _run_ac3d(args, angles, t0)
    if args.reverse:
        angles = angles[::-1]
    params = options.shoulder_parameters(args)
    fe = options.fe_parameters(args)
    if not args.no_figures:
        options.require_plotting()
    with ResultFolder(args.out, outputs.SWEEP_FILES, args.force) as staging:
        res = run_sweep(args.model, params, angles, fe, progress=sys.stderr.isatty())
        if args.fields:
            outputs.save_fields(staging, res)
        res.meta["command"] = " ".join(["fecontact"] + sys.argv[1:])
        outputs.save_sweep(staging, res, figures=not args.no_figures)
    print(sweep_summary(args.model, res.table() if res.columns else {}), end="")
    print(f"written to {args.out} in {time.perf_counter() - t0:.2f} s")
    return _exit_code(res, args.out)


def _run_ac3d(args, angles, t0: float) -> int:
    from ..io.reports import sweep_summary
    from ..io.result_folder import ResultFolder
    from ..studies.ac3d import run_ac3d

    params = options.contact3d_parameters(args)
    stability = None
    if args.stability is not None:
        with flags.scope("stability"):
            stability = options.config(args).stability.replace(name=args.stability)
    if not args.no_figures:
        options.require_plotting()
    with ResultFolder(args.out, outputs.SWEEP_FILES, args.force) as staging:
        res = run_ac3d(params, angles, args.drive, stability, progress=sys.stderr.isatty())
        if args.fields:
            outputs.save_fields(staging, res)
        res.meta["command"] = " ".join(["fecontact"] + sys.argv[1:])
        outputs.save_sweep(staging, res, figures=not args.no_figures)
    print(sweep_summary("ac3d", res.table() if res.columns else {}), end="")
    print(f"written to {args.out} in {time.perf_counter() - t0:.2f} s")
    return _exit_code(res, args.out)


def _exit_code(res, out) -> int:
    meta = res.meta
    if res.success:
        return options.EXIT_OK
    if not np.any(solved_rows(res.table())):
        print(f"fecontact: solver failure: no angle converged: {meta['message']}", file=sys.stderr)
        return options.EXIT_SOLVER
    if res.status == Status.KNOWN_LIMIT:
        print(f"note: no solution at {', '.join(f'{a:g}' for a in meta['unsolved_deg'])} deg, the "
              "model's known limits (no equilibrium in the socket at the lowest and highest angles); "
              f"see sweep.json: {meta['message']}", file=sys.stderr)
        return options.EXIT_OK
    print(f"fecontact: solver failure: {meta['message']} (the converged angles are kept "
          f"in {out})", file=sys.stderr)
    return options.EXIT_SOLVER
