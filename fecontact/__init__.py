"""fecontact: glenohumeral biomechanics, from the algebraic ball-socket model to
finite-element articular contact.

The package is layered; each layer imports only from the layers before it:

- ``errors``, ``result`` and ``core``: errors, the result type, muscle names, joint-force
  conventions, plane geometry and input checks;
- ``fe``: the finite-element kernel (points, components, assembly, Newton, materials),
  which knows nothing of shoulders;
- the model families: ``shoulder2d`` (the scapular-plane models of Terrier et al. 2008:
  algebraic ball-socket, finite-element ball-socket and articular contact; mm, N, MPa, s),
  ``shoulder3d`` (the rigid 3D shoulder of Terrier et al. 2010; SI units, m) and
  ``stability`` (the glenohumeral stability formulations of Hasan et al. 2025);
- ``studies``: runs and comparisons that compute and return results;
- ``io`` and ``plotting``: files, reports and figures;
- ``cli``: the ``fecontact`` command.

Degrees at every user-facing boundary. Frames, signs and result columns: see the README.
"""

from ._version import __version__
from .core.muscles import MUSCLES
from .errors import InputError, SolverError
from .shoulder2d.algebraic import solve_algebraic
from .shoulder2d.parameters import Muscle2D, ShoulderParameters

__all__ = [
    "__version__",
    "InputError",
    "SolverError",
    "MUSCLES",
    "Muscle2D",
    "ShoulderParameters",
    "solve_algebraic",
]
