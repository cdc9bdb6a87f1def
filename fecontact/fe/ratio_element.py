"""The ratio user element of Terrier et al. 2008 (Fig. 1): one element, six node pairs.

Pair 0 (nodes 1-2) is the force captor inside the middle deltoid: a stiff spring whose
elongation gives F_MD = k_c (L_c - L_c0). Every other pair K (insertion side i, origin side
j) receives r_K F_MD along its current direction: residual -N_K e_K at i, +N_K e_K at j,
N_K = r_K F_MD. The Jacobian is exact and nonsymmetric: besides each pair's geometric
stiffness N_K/L_K (I - e e^T), every pair's force depends on the captor's nodes through
dN_K/dx = r_K k_c (+-e_c). Ratios are constants or functions of the load step.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ._blocks import chord, pair_blocks, transverse
from .contribution import PointTerms


class RatioElement:
    def __init__(self, captor, pairs, captor_stiffness: float, captor_rest_length: float,
                 ratios: Callable[[object], np.ndarray] | np.ndarray):
        """captor = (p1, p2) point ids; pairs = [(i, j), ...] (insertion side, origin side);
        captor_stiffness k_c (N/mm); ratios r_K per pair (array, or callable of the step)."""
        self.c1, self.c2 = np.array([captor[0]]), np.array([captor[1]])
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        self.i, self.j = pairs[:, 0], pairs[:, 1]
        self.kc, self.lc0 = float(captor_stiffness), float(captor_rest_length)
        self._ratios = ratios

    def ratios(self, step) -> np.ndarray:
        r = self._ratios(step) if callable(self._ratios) else self._ratios
        return np.broadcast_to(np.asarray(r, dtype=float), self.i.shape)

    def captor_force(self, x) -> float:
        return float(self.kc * (chord(x, self.c1, self.c2)[1][0] - self.lc0))

    def pair_forces(self, st) -> np.ndarray:
        return self.ratios(st.step) * self.captor_force(st.x)

    def terms(self, st) -> PointTerms:
        x = st.x
        _, lc, ec = chord(x, self.c1, self.c2)
        f_md = self.kc * (lc[0] - self.lc0)
        r = self.ratios(st.step)
        _, lk, ek = chord(x, self.i, self.j)
        nk = r * f_md
        m = len(self.i)
        # captor spring (pair 0): its own axial + geometric stiffness
        cap_block = self.kc * np.einsum("mi,mj->mij", ec, ec) + transverse(ec, lc * 0 + f_md, lc)
        ci, cj, cpp = pair_blocks(self.c1, self.c2, cap_block)
        # other pairs: geometric stiffness at fixed N_K
        pi, pj, ppp = pair_blocks(self.i, self.j, transverse(ek, nk, lk))
        # dependence of N_K on the captor nodes: d(+N_K e_K)/dx_c2 = r_K k_c e_K e_c^T
        dn = r[:, None, None] * self.kc * np.einsum("mi,j->mij", ek, ec[0])
        c1s, c2s = np.full(m, self.c1[0]), np.full(m, self.c2[0])
        return PointTerms(
            force_pts=np.concatenate([self.c1, self.c2, self.i, self.j]),
            force=np.concatenate([-f_md * ec, f_md * ec, -nk[:, None] * ek, nk[:, None] * ek]),
            pp_i=np.concatenate([ci, pi, self.i, self.i, self.j, self.j]),
            pp_j=np.concatenate([cj, pj, c2s, c1s, c2s, c1s]),
            pp=np.concatenate([cpp, ppp, -dn, dn, dn, -dn]),
        )
