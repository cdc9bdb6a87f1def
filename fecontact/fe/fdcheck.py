"""Central finite-difference check of a system's Jacobian (used by tests and `verify`)."""

from __future__ import annotations

import numpy as np


def fd_jacobian(system, u, step, h: float = 1e-6) -> np.ndarray:
    """Dense dR/du by central differences with step ``h`` scaled by (1 + |u_j|)."""
    n = system.n
    k = np.zeros((n, n))
    for j in range(n):
        hj = h * (1.0 + abs(u[j]))
        up, um = u.copy(), u.copy()
        up[j] += hj
        um[j] -= hj
        k[:, j] = (system.residual(up, step) - system.residual(um, step)) / (2 * hj)
    return k


def jacobian_error(system, u, step, h: float = 1e-6) -> float:
    """max |K - K_fd| / max |K_fd|: the relative error of the assembled Jacobian.

    Examples
    --------
    >>> import numpy as np
    >>> from fecontact.fe.assembly import DofMap, System
    >>> from fecontact.fe.points import PointSet
    >>> from fecontact.fe.truss import Truss
    >>> dm, ps = DofMap(), PointSet()
    >>> d = dm.add("tip", 2)
    >>> a, b = ps.add_fixed((0.0, 0.0)), ps.add_node((1.0, 0.0), d[0], d[1])
    >>> jacobian_error(System(dm, ps, [Truss([a], [b], 0.9, 100.0)]), np.array([0.1, 0.2]), None) < 1e-8
    True
    """
    _, k = system.assemble(u, step)
    fd = fd_jacobian(system, u, step, h)
    return float(np.max(np.abs(k.toarray() - fd)) / max(np.max(np.abs(fd)), 1e-300))
