"""Points as kinematic maps of the unknowns.

Every point that a component acts on is ``x = X0 + (u[d0], u[d1]) + (R(u[d2]) - I) s``:
a free node (d0, d1 its displacement DOFs, no rotation, s = 0), a slave point of a rigid
body (d0, d1 the body's reference-node translation, d2 its rotation, s the offset from the
reference node at theta = 0), or a fixed point (no DOFs). Components see world positions;
their forces are pulled back to the DOFs with dx/dq, and the rigid rotation adds the
second-order term f . d2x/dtheta2 to the tangent.
"""

from __future__ import annotations

import numpy as np

NO_DOF = -1


class PointSet:
    """A growing table of points; ``freeze()`` turns it into arrays.

    Examples
    --------
    A point 10 mm right of a rigid body's reference node, the body turned by 90 degrees:

    >>> import numpy as np
    >>> ps = PointSet()
    >>> p = ps.add_rigid((10.0, 0.0), (0.0, 0.0), (0, 1, 2))
    >>> n = ps.add_node((5.0, 5.0), 3, 4)
    >>> _ = ps.freeze()
    >>> u = np.array([0.0, 0.0, np.pi / 2, 1.0, -1.0])
    >>> np.round(ps.positions(u), 12).tolist()
    [[0.0, 10.0], [6.0, 4.0]]
    >>> np.round(ps.jacobians(u)[0], 12).tolist()      # dx/d(cx, cy, theta)
    [[1.0, 0.0, -10.0], [0.0, 1.0, 0.0]]
    """

    X0: np.ndarray
    dofs: np.ndarray
    offset: np.ndarray

    def __init__(self):
        self._x0: list[np.ndarray] = []
        self._dofs: list[tuple[int, ...]] = []
        self._s: list[np.ndarray] = []
        self.frozen = False

    def __len__(self):
        return len(self._x0)

    def _add(self, x0, dofs, s) -> int:
        if self.frozen:
            raise RuntimeError("the point set is frozen")
        self._x0.append(np.asarray(x0, dtype=float).reshape(2))
        self._dofs.append(tuple(int(d) for d in dofs))
        self._s.append(np.asarray(s, dtype=float).reshape(2))
        return len(self._x0) - 1

    def add_fixed(self, x0) -> int:
        return self._add(x0, (NO_DOF, NO_DOF, NO_DOF), (0.0, 0.0))

    def add_node(self, x0, dof_x: int, dof_y: int) -> int:
        return self._add(x0, (dof_x, dof_y, NO_DOF), (0.0, 0.0))

    def add_rigid(self, x0, reference, dofs) -> int:
        """A point at world position ``x0`` (at q = 0) fixed to a rigid body whose reference
        node is at ``reference`` with DOFs ``(cx, cy, theta)``."""
        return self._add(x0, dofs, np.asarray(x0, dtype=float) - np.asarray(reference, dtype=float))

    def freeze(self) -> PointSet:
        self.X0 = np.array(self._x0).reshape(-1, 2)
        self.dofs = np.array(self._dofs, dtype=np.int64).reshape(-1, 3)
        self.offset = np.array(self._s).reshape(-1, 2)
        self.frozen = True
        return self

    # -- kinematics ---------------------------------------------------------------------
    def _gather(self, u):
        ue = np.append(u, 0.0)                    # index -1 reads the appended zero
        return ue[self.dofs]                      # (n, 3)

    def positions(self, u) -> np.ndarray:
        q = self._gather(u)
        c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
        sx, sy = self.offset[:, 0], self.offset[:, 1]
        rs = np.stack([c * sx - s * sy, s * sx + c * sy], axis=1)
        return self.X0 + q[:, :2] + rs - self.offset

    def jacobians(self, u) -> np.ndarray:
        """dx/d(q0, q1, q2) per point, (n, 2, 3); columns of missing DOFs are zero."""
        q = self._gather(u)
        c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
        sx, sy = self.offset[:, 0], self.offset[:, 1]
        jac = np.zeros((len(q), 2, 3))
        jac[:, 0, 0] = 1.0
        jac[:, 1, 1] = 1.0
        jac[:, 0, 2] = -s * sx - c * sy
        jac[:, 1, 2] = c * sx - s * sy
        jac *= (self.dofs >= 0)[:, None, :]
        return jac

    def curvatures(self, u) -> np.ndarray:
        """d2x/dtheta2 per point, (n, 2): -R(theta) s (zero without a rotation DOF)."""
        q = self._gather(u)
        c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
        sx, sy = self.offset[:, 0], self.offset[:, 1]
        rs = np.stack([c * sx - s * sy, s * sx + c * sy], axis=1)
        return -rs * (self.dofs[:, 2] >= 0)[:, None]
