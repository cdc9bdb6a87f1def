"""Prescribed nodal forces on DOFs, scaled by the load step (a load factor)."""

from __future__ import annotations

import numpy as np

from .contribution import DofTerms


class NodalForces:
    """R -= factor(step) * f on ``dofs`` (a load factor times fixed nodal forces, N).

    Examples
    --------
    >>> import numpy as np
    >>> from fecontact.fe.contribution import State
    >>> NodalForces([0, 1], [2.0, -1.0]).terms(State(np.zeros(2), np.zeros((0, 2)), 0.5)).res.tolist()
    [-1.0, 0.5]
    """

    def __init__(self, dofs, forces, factor=lambda step: float(step)):
        self.dofs = np.asarray(dofs, dtype=np.int64).ravel()
        self.forces = np.asarray(forces, dtype=float).ravel()
        self.factor = factor

    def terms(self, st) -> DofTerms:
        return DofTerms(self.dofs, -self.factor(st.step) * self.forces)
