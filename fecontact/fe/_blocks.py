"""Small vectorised helpers shared by the point components."""

from __future__ import annotations

import numpy as np

EYE = np.eye(2)


def chord(x, a, b):
    """Vector, length and unit vector from points a to b (arrays of ids)."""
    d = x[b] - x[a]
    length = np.linalg.norm(d, axis=1)
    return d, length, d / length[:, None]


def pair_blocks(a, b, block):
    """pp terms of a two-point element whose residual is (-f, +f) with df/dx_b = block:
    (a,a)=+B, (a,b)=-B, (b,a)=-B, (b,b)=+B."""
    return (np.concatenate([a, a, b, b]), np.concatenate([a, b, a, b]),
            np.concatenate([block, -block, -block, block]))


def transverse(e, tension, length):
    """Geometric stiffness of a line under tension: N/L (I - e e^T), per element."""
    return (tension / length)[:, None, None] * (EYE - np.einsum("mi,mj->mij", e, e))
