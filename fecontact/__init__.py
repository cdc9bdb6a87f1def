"""fecontact: glenohumeral biomechanics, from the algebraic ball-socket model to
finite-element articular contact.

Units: mm, N, MPa, s inside and in files; degrees at every user-facing boundary.
Frames, signs and result columns follow ``shared/SPEC.md`` (see README).
"""

__version__ = "0.1.0"

from .errors import InputError, SolverError  # noqa: E402
from .parameters import MUSCLES, Muscle2D, ShoulderParameters  # noqa: E402
from .models.algebraic import solve_algebraic  # noqa: E402

__all__ = [
    "__version__",
    "InputError",
    "SolverError",
    "MUSCLES",
    "Muscle2D",
    "ShoulderParameters",
    "solve_algebraic",
]
