"""A contractile connector whose tension is an unknown, and the constraint that fixes a
rigid-body angle through it.

``TensionConnector``: tension T = u[dof] pulls its two points towards each other (residual
-T e at a, +T e at b). ``PrescribedAngle``: the equation on T's row is theta - target(step)
= 0. Together they prescribe the abduction angle exactly while the connector's length (an
output) is what the muscle shortening is; equivalent to controlling the length of a rigid
connector, with its tension as the multiplier."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ._blocks import chord, pair_blocks, transverse
from .contribution import DofTerms, PointTerms


class TensionConnector:
    def __init__(self, a: int, b: int, tension_dof: int):
        self.a, self.b, self.dof = np.array([a]), np.array([b]), int(tension_dof)

    def length(self, x) -> float:
        return float(chord(x, self.a, self.b)[1][0])

    def terms(self, st) -> PointTerms:
        _, length, e = chord(st.x, self.a, self.b)
        t = np.array([st.u[self.dof]])
        pi, pj, pp = pair_blocks(self.a, self.b, transverse(e, t, length))
        return PointTerms(force_pts=np.concatenate([self.a, self.b]), force=np.concatenate([-t * e, t * e]),
                          pp_i=pi, pp_j=pj, pp=pp,
                          ps_i=np.concatenate([self.a, self.b]), ps_s=np.array([self.dof, self.dof]),
                          ps=np.concatenate([-e, e]))


class PrescribedAngle:
    def __init__(self, row_dof: int, theta_dof: int, target: Callable[[object], float]):
        self.row, self.theta, self.target = int(row_dof), int(theta_dof), target

    def terms(self, st) -> DofTerms:
        return DofTerms(res_dofs=np.array([self.row]), res=np.array([st.u[self.theta] - self.target(st.step)]),
                        rows=np.array([self.row]), cols=np.array([self.theta]), vals=np.array([1.0]))
