"""``fecontact recruit3d``: the 3D rigid shoulder of Terrier et al. 2010 over a movement
(pseudo-inverse and null-space recruitment). SI units inside; angles in degrees."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._version import __version__
from ..core import checks
from ..errors import InputError
from . import options
from .applies import Applies, refuse_inapplicable, remember_defaults

FILES = ("recruit3d.csv", "recruit3d.json", "recruit3d.png")
MOVEMENT_SECONDS = 10.0
"""The longest of the paper's movements, rounded up."""
BYTES_PER_FRAME = 8 << 10
"""What a frame of a 3D run keeps (geometry, forces, table row), rounded up."""


def add(sub) -> None:
    from ..shoulder3d.movements import DEFAULT_STEP_S, MOVEMENTS

    r3 = sub.add_parser("recruit3d", help="3D recruitment (Terrier et al. 2010): pseudo-inverse and null-space QP",
                        description="Drive the 3D rigid shoulder of Terrier et al. 2010 through a movement ("
                        f"{', '.join(MOVEMENTS)}, or a .mot/.csv file with plane_elv, shoulder_elv, "
                        "axial_rot in degrees) and write OUT/recruit3d.csv (per frame: angles, Q, "
                        "forces and % Fmax, the joint force in the thorax frame and the load on the glenoid in "
                        "its frame, %BW, glenoid-plane direction, r_sc, solve time), recruit3d.json and "
                        "recruit3d.png.")
    r3.add_argument("--movement", default=MOVEMENTS[0], metavar="NAME|FILE",
                    help=f"{', '.join(MOVEMENTS)} or a file (default {MOVEMENTS[0]})")
    options.add_hand_mass(r3, where="at 0.64 m")
    options.add_columns(r3)
    r3.add_argument("--step", type=float, default=None, metavar="S",
                    help=f"time step of the paper's movements (s, default {DEFAULT_STEP_S:g})")
    r3.add_argument("--config", metavar="FILE.toml", help="its [shoulder3d] table overrides "
                    "Terrier et al. 2010 Table 1 "
                    "(scalars of Shoulder3DParameters and [shoulder3d.muscles.NAME] tables)")
    options.add_output(r3)
    r3.set_defaults(run=run)
    remember_defaults(r3)


def is_motion_file(name: str | None) -> bool:
    """Whether a --movement or --motion value names a recorded motion (.mot or CSV)."""
    return Path(name or "").suffix.lower() in (".mot", ".csv")


def _recorded(args) -> bool:
    """Whether the motion is a recorded one (``recruit`` also has --motion and --task)."""
    return (getattr(args, "motion", None) is not None or getattr(args, "task", None) is not None
            or is_motion_file(args.movement))


APPLIES = {
    "columns": Applies(lambda a: getattr(a, "task", None) is None and _recorded(a),
                       "a motion file (a .mot or .csv file's columns)"),
    "step": Applies(lambda a: not _recorded(a), "the paper's movements (--movement slow, rotation, fast, "
                    "invivo; a recorded motion keeps its own frames)"),
}
"""What the motion options are for (``applies``): the columns of a motion file, the step of
the paper's movements."""


def movement(name: str, step: float | None, cols, field: str = "movement"):
    """A paper movement by name (sampled every ``step`` s) or a motion file."""
    from ..shoulder3d.movements import DEFAULT_STEP_S, paper_movement, read_motion

    if is_motion_file(name):
        return read_motion(name, columns=cols, field=field)
    step = DEFAULT_STEP_S if step is None else step
    if not (math.isfinite(step) and step > 0):
        raise InputError("--step", f"{step:g} s not allowed: the step must be a number > 0 s")
    checks.fits_in_memory("--step", MOVEMENT_SECONDS / step, BYTES_PER_FRAME, f"{step:g} s gives frames",
                          lambda most: f"a step of at least {MOVEMENT_SECONDS / most:.3g} s")
    return paper_movement(name, step)


def run(args) -> int:
    from ..io.files import write_json, write_table
    from ..io.result_folder import ResultFolder
    from ..shoulder3d.motion_run import run_motion

    refuse_inapplicable(args, APPLIES, f"--movement {args.movement}")
    p = options.with_hand_mass(options.shoulder3d_parameters(args), args.hand_mass)
    motion = movement(args.movement, args.step, options.columns(args))
    options.require_plotting()
    with ResultFolder(args.out, FILES, args.force) as staging:
        from ..plotting.shoulder import plot_recruit3d

        res = run_motion(p, motion)
        table = res.table()
        write_table(staging / "recruit3d.csv", table, list(table))
        write_json(staging / "recruit3d.json", dict(res.meta, hand_mass_kg=p.hand_mass_kg, version=__version__,
                                                        timings_s=res.timings))
        plot_recruit3d(table, staging / "recruit3d.png", motion.name)
    ok = table["success"] > 0
    print(f"{motion.name}: {len(ok)} frames, peak reaction {100 * np.nanmax(table['F_GH_BW']):.1f} %BW, "
          f"{int((~ok).sum())} infeasible frames, {res.timings['solve']:.2f} s; written to {args.out}")
    return options.EXIT_OK if res.success else options.EXIT_SOLVER
