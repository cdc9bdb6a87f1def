"""Large-displacement truss (cable) element: axial stiffness only, optionally tension-only.

Axial force N = EA (L - L0) / L0 (engineering strain), residual (-N e, +N e) at its
end points, tangent EA/L0 e e^T + N/L (I - e e^T) (material plus geometric stiffness).
A slack tension-only element carries nothing (and adds no stiffness).
"""

from __future__ import annotations

import numpy as np

from ._blocks import chord, pair_blocks, transverse
from .contribution import PointTerms


class Truss:
    def __init__(self, a, b, rest_length, axial_stiffness, tension_only: bool = False):
        self.a = np.asarray(a, dtype=np.int64).ravel()
        self.b = np.asarray(b, dtype=np.int64).ravel()
        self.rest_length = np.broadcast_to(np.asarray(rest_length, dtype=float), self.a.shape).copy()
        self.EA = np.broadcast_to(np.asarray(axial_stiffness, dtype=float), self.a.shape).copy()
        self.tension_only = tension_only
        if np.any(self.rest_length <= 0) or np.any(self.EA <= 0):
            raise ValueError("truss rest lengths and axial stiffnesses must be positive")

    def axial_forces(self, x) -> np.ndarray:
        _, length, _ = chord(x, self.a, self.b)
        n = self.EA * (length - self.rest_length) / self.rest_length
        return np.maximum(n, 0.0) if self.tension_only else n

    def terms(self, st) -> PointTerms:
        _, length, e = chord(st.x, self.a, self.b)
        n = self.EA * (length - self.rest_length) / self.rest_length
        k_mat = self.EA / self.rest_length
        if self.tension_only:
            taut = n > 0.0
            n, k_mat = np.where(taut, n, 0.0), np.where(taut, k_mat, 0.0)
        block = k_mat[:, None, None] * np.einsum("mi,mj->mij", e, e) + transverse(e, n, length)
        f = n[:, None] * e
        pi, pj, pp = pair_blocks(self.a, self.b, block)
        return PointTerms(force_pts=np.concatenate([self.a, self.b]), force=np.concatenate([-f, f]),
                          pp_i=pi, pp_j=pj, pp=pp)
