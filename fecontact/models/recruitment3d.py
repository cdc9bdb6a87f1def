"""S4: muscle recruitment of the 3D rigid shoulder (seed 000): moment-arm matrix from
spherical wrapping, W = J^T B, pseudo-inverse W+ = E^-1 W^T (W E^-1 W^T)^-1 with
E = diag(1/PCSA^2), then the null-space QP for 0 <= F <= Fmax (Eq. 12-17), and the joint
reaction from Eq. 18.

At theta = 0 (gimbal lock) the inverse in Eq. 9 is the Moore-Penrose one.

Note on Eq. 12-14: h = F0^T E N vanishes identically (W+ Q is E-orthogonal to the null
space of W), so the QP is min mu^T N^T E N mu under the bounds, and the factor 1/2 printed
in Eq. 13 does not change its solution. The QP is solved by Clarabel through qpsolvers; a
direct QP (min F^T E F, W F = Q, bounds) cross-checks it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import qpsolvers
import scipy.sparse as sp
from scipy.linalg import null_space
from scipy.spatial.transform import Rotation

from ..kinematics3d import com_acceleration, generalized_force, jacobian, rotation, scapula_rotation
from ..parameters import MUSCLES
from ..parameters3d import Shoulder3DParameters
from ..wrapping3d import sphere_wrap

QP_SOLVER = "clarabel"


def muscle_geometry(p: Shoulder3DParameters, q):
    """Per muscle: application point (m), unit direction, wrapped flag; world frame."""
    R = rotation(q)
    S = scapula_rotation(q[1], p.rhythm)
    pts, dirs, wrapped = [], [], []
    for name in MUSCLES:
        m = p.muscles[name]
        w, x, d = sphere_wrap(S @ np.asarray(m.origin_mm), R @ np.asarray(m.insertion_mm), m.wrap_radius_mm)
        pts.append(x / 1000.0)
        dirs.append(d)
        wrapped.append(w)
    return np.array(pts), np.array(dirs), np.array(wrapped)


def moment_arms(p: Shoulder3DParameters, q):
    """B (3x6, m: world moment per newton of each muscle) and W = J^T B (3x6)."""
    pts, dirs, _ = muscle_geometry(p, q)
    B = np.cross(pts, dirs).T
    return B, jacobian(q).T @ B


def glenoid_frame(p: Shoulder3DParameters, theta) -> np.ndarray:
    """Rows: superior-inferior axis s, anterior-posterior axis a, and the outward normal n of
    the glenoid face (from the glenoid towards the head), in the world frame. The face points
    laterally (+X), inclined inferiorly and posteriorly, and turns with the scapula."""
    tilt = Rotation.from_euler("YZ", [np.radians(p.glenoid_inferior_deg), -np.radians(p.glenoid_posterior_deg)])
    base = tilt.as_matrix()
    S = scapula_rotation(theta, p.rhythm)
    axes = S @ base                                     # columns: tilted x (normal), y, z
    return np.array([axes[:, 2], axes[:, 1], axes[:, 0]])


@dataclass
class Frame:
    forces: np.ndarray          # N, MUSCLES order
    status: str                 # 'ok', or why the frame has no solution
    solve_s: float
    reaction: np.ndarray        # N, world: the force of the glenoid on the humerus
    Q: np.ndarray               # N m
    W: np.ndarray


def recruit(p: Shoulder3DParameters, q, qdot, qddot) -> Frame:
    t0 = time.perf_counter()
    Q = generalized_force(p, q, qdot, qddot)
    B, W = moment_arms(p, q)
    E = np.diag(1.0 / p.pcsa**2)
    Einv = np.diag(p.pcsa**2)
    # at theta = 0 the Z-Y-Z angles are in gimbal lock (phi and psi turn about the same
    # axis): W loses a rank and Q_phi = Q_psi; the Moore-Penrose inverse keeps Eq. 9 valid
    Wplus = Einv @ W.T @ np.linalg.pinv(W @ Einv @ W.T, rcond=1e-10)
    f0 = Wplus @ Q
    N = null_space(W, rcond=1e-10)
    fmax = p.fmax
    status = "ok"
    if np.all(f0 >= 0) and np.all(f0 <= fmax):
        forces = f0
    else:
        H = N.T @ E @ N
        h = N.T @ E @ f0                                  # zero up to round-off
        A = np.vstack([N, -N])
        b = np.concatenate([fmax - f0, f0])
        mu = qpsolvers.solve_qp(sp.csc_matrix(H), h, sp.csc_matrix(A), b, solver=QP_SOLVER)
        if mu is None:
            forces, status = np.full(6, np.nan), "infeasible: no force distribution within 0 <= F <= Fmax balances the arm"
        else:
            forces = f0 + N @ mu
    reaction = np.full(3, np.nan)
    if status == "ok":
        reaction = joint_reaction(p, q, qdot, qddot, forces)
    return Frame(forces, status, time.perf_counter() - t0, reaction, Q, W)


def direct_qp(p: Shoulder3DParameters, q, qdot, qddot):
    """min F^T E F subject to W F = Q and 0 <= F <= Fmax, solved directly (cross-check)."""
    Q = generalized_force(p, q, qdot, qddot)
    _, W = moment_arms(p, q)
    E = np.diag(1.0 / p.pcsa**2)
    return qpsolvers.solve_qp(sp.csc_matrix(2 * E), np.zeros(6), A=sp.csc_matrix(W), b=Q, lb=np.zeros(6),
                              ub=p.fmax, solver=QP_SOLVER)


def joint_reaction(p: Shoulder3DParameters, q, qdot, qddot, forces) -> np.ndarray:
    """Eq. 18: R = m a - sum F_i - m g (arm and hand), the force on the humerus at the joint."""
    _, dirs, _ = muscle_geometry(p, q)
    g = np.array([0.0, 0.0, -p.gravity_m_s2])
    m_arm, m_hand = p.arm_mass_kg, p.hand_mass_kg
    a_arm = com_acceleration(p, q, qdot, qddot, p.arm_com_m)
    a_hand = com_acceleration(p, q, qdot, qddot, p.hand_distance_m)
    return m_arm * a_arm + m_hand * a_hand - (forces[:, None] * dirs).sum(axis=0) - (m_arm + m_hand) * g
