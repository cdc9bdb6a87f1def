"""Shortest path of a muscle over a sphere centred on the joint: it lies in the plane
through the centre, origin and insertion, so it is the circle wrapping of the 2D model in
that plane, around the side the straight line passes (the shorter way)."""

from __future__ import annotations

import numpy as np

from .geometry import circle_wrap


def sphere_wrap(origin, insertion, radius: float):
    """(wrapped, point, direction): where the origin-side span pulls the humerus (the
    tangent point when wrapped, else the insertion) and its unit direction (to the origin)."""
    o = np.asarray(origin, dtype=float)
    i = np.asarray(insertion, dtype=float)
    e1 = o / np.linalg.norm(o)
    n = np.cross(o, i)
    if np.linalg.norm(n) < 1e-12 * np.linalg.norm(o) * np.linalg.norm(i):
        e2 = np.cross(e1, [0.0, 1.0, 0.0]) if abs(e1[1]) < 0.9 else np.cross(e1, [1.0, 0.0, 0.0])
    else:
        e2 = np.cross(n, e1)
    e2 = e2 / np.linalg.norm(e2)
    o2 = np.array([o @ e1, o @ e2])
    i2 = np.array([i @ e1, i @ e2])
    # sense: the centre on the right of origin -> insertion winds clockwise (+1)
    d = i2 - o2
    sense = 1 if d[0] * (-o2[1]) - d[1] * (-o2[0]) < 0 else -1
    wrapped, p2, d2, _ = circle_wrap(o2, i2, radius, sense)
    point = p2[0] * e1 + p2[1] * e2
    direction = d2[0] * e1 + d2[1] * e2
    return bool(wrapped), point, direction
