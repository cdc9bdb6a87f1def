"""The ``fecontact`` command line: one module per command (``add`` its parser, ``run``
it), the shared options in ``options``, the files of each command in ``outputs``.

Exit codes: 0 success, 2 bad input (one line naming the field and what is allowed;
nothing written), 3 the model could not be solved (one line saying where and why).
"""

from __future__ import annotations

import sys

from .._version import __version__
from ..errors import InputError, SolverError
from . import config, recruit, recruit3d, study, sweep, validate, verify
from .options import EXIT_INPUT, EXIT_SOLVER, Parser

COMMANDS = (sweep, config, validate, verify, study, recruit, recruit3d)


def build_parser() -> Parser:
    parser = Parser(prog="fecontact", description=(
        "Glenohumeral biomechanics (Terrier et al. 2008 and 2010, Hasan et al. 2025): 2D shoulder "
        "abduction with the algebraic ball-socket model, the finite-element ball-socket model and the "
        "finite-element articular-contact model (deformable cartilage: humeral translation, "
        "contact pressure); the 3D recruitment model and the stability formulations. Units: mm, N, "
        "MPa, s in the 2D models, SI in the 3D model; angles in degrees."))
    parser.add_argument("--version", action="version", version=f"fecontact {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for command in COMMANDS:
        command.add(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return EXIT_INPUT
        return args.run(args)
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
