"""The ``fecontact`` command line: one module per command (``add`` its parser, ``run``
it), the shared options in ``options``, the files of each command in ``outputs``.

Exit codes (each failure is one line on stderr, never a traceback):

- 0: success (also when the only unsolved angles are the model's known limits);
- 2: bad input, naming the field and what is allowed; nothing written;
- 3: the model could not be solved; the converged part is written and the line says where
  and why;
- 4: a result could not be written (disk full, permission) or the environment cannot do
  what was asked; a previous result is left as it was (a closed stdout is not a failure:
  its messages are dropped, see ``streams``);
- 5: an internal error (a bug: please report it with the command);
- 130 / 143: interrupted by SIGINT / SIGTERM; nothing written, a previous result intact (while
  OpenSim builds a motion's maps, at the end of the frame: ``interrupts``).
"""

from __future__ import annotations

import contextlib
import os
import sys
import warnings

import numpy as np

from .._version import __version__
from ..errors import InputError, Interrupted, OutputError, SolverError
from . import config, interrupts, recruit, recruit3d, study, sweep, validate, verify
from .flags import in_flags
from .options import (
    EXIT_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OUTPUT,
    EXIT_SOLVER,
    Parser,
    numeric_values_as_options,
)
from .streams import stdout_that_may_close

EXIT_INTERNAL = 5
COMMANDS = (sweep, config, validate, verify, study, recruit, recruit3d)


def build_parser() -> Parser:
    parser = Parser(prog="fecontact", description=(
        "Glenohumeral biomechanics (Terrier et al. 2008 and 2010, Hasan et al. 2025): 2D shoulder "
        "abduction with the algebraic ball-socket model, the finite-element ball-socket model and the "
        "finite-element articular-contact model (deformable cartilage: humeral translation, "
        "contact pressure); the 3D recruitment model and the stability formulations. Units: mm, N, "
        "MPa, s in the 2D models, SI in the 3D model; angles in degrees. Exit codes: 0 success, 2 bad "
        "input, 3 not solved, 4 output or environment failure, 5 internal error, 130/143 interrupted."))
    parser.add_argument("--version", action="version", version=f"fecontact {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for command in COMMANDS:
        command.add(sub)
    return parser


def _fail(code: int, text: str) -> int:
    with contextlib.suppress(OSError):
        print(f"fecontact: {text}", file=sys.stderr)
    return code


def _run(argv) -> int:
    parser = build_parser()
    args = parser.parse_args(numeric_values_as_options(sys.argv[1:] if argv is None else list(argv)))
    if args.command is None:
        parser.print_usage(sys.stderr)
        raise InputError("fecontact", f"give a command: {', '.join(c.__name__.rsplit('.', 1)[-1] for c in COMMANDS)} "
                         "(fecontact --help says more)")
    return args.run(args)


def main(argv=None) -> int:
    os.environ["MPLBACKEND"] = "Agg"          # figures go to files; an invalid setting cannot stop them
    try:
        with interrupts.handled(), stdout_that_may_close(), warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")   # results are checked for finite values, not for warnings
            return _run(argv)
    except InputError as err:
        return _fail(EXIT_INPUT, f"error: {in_flags(err)}")
    except SolverError as err:
        return _fail(EXIT_SOLVER, f"solver failure: {err}")
    except OutputError as err:
        return _fail(EXIT_OUTPUT, f"cannot write: {err}")
    except OSError as err:
        return _fail(EXIT_OUTPUT, f"cannot write: {err.filename or ''}: {err.strerror or err}")
    except MemoryError:
        return _fail(EXIT_OUTPUT, "out of memory: the request is too large for this machine")
    except KeyboardInterrupt:
        return _fail(EXIT_INTERRUPTED, "interrupted (SIGINT); nothing was written")
    except Interrupted as err:
        return _fail(err.code, f"interrupted ({err.signal_name}); {err.kept}")
    except Exception as err:                  # a bug: one line, and the way to see more
        if os.environ.get("FECONTACT_DEBUG"):
            raise
        return _fail(EXIT_INTERNAL, f"internal error: {type(err).__name__}: {err} (rerun with FECONTACT_DEBUG=1 "
                     "for the traceback, and please report it)")


if __name__ == "__main__":
    sys.exit(main())
