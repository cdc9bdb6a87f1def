"""Kinematics and inverse dynamics of the 3D arm (seed 000), in Table 1 axes.

Orientation R(q) = Rz(phi) Ry(theta) Rz(psi) (scipy.spatial.transform, intrinsic 'ZYZ').
World angular velocity omega = J(q) qdot with J = [e_z, Rz(phi) e_y, Rz(phi) Ry(theta) e_z];
a moment M (world frame) does the virtual work Q = J^T M on the generalised coordinates.
The arm is a rigid body rotating about the fixed joint centre: inertia about the joint
diag(I_t + m l^2, I_t + m l^2, I_l) in the body frame (long axis body z), centre of mass at
-l on the long axis. The generalised force the muscles must supply, Q, follows from the
moment balance about the joint centre, dH/dt = M_muscles + M_weight (the reaction passes
through the centre); tests check it against Lagrange's equations with the paper's T (Eq. 2)
and V (Eq. 3), and J^T against the paper's projection P (Eq. 6).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from .parameters3d import Shoulder3DParameters

EZ, EY = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])


def rotation(q) -> np.ndarray:
    """R(q) for q = (phi, theta, psi) in radians, (..., 3) -> (..., 3, 3)."""
    return Rotation.from_euler("ZYZ", np.atleast_2d(q)).as_matrix().reshape(np.shape(q)[:-1] + (3, 3))


def jacobian(q) -> np.ndarray:
    """World angular-velocity Jacobian J(q), (3, 3): omega = J qdot."""
    phi, theta, _ = q
    rz = Rotation.from_euler("Z", phi).as_matrix()
    ry = Rotation.from_euler("Y", theta).as_matrix()
    return np.column_stack([EZ, rz @ EY, rz @ ry @ EZ])


def jacobian_rate(q, qdot, h: float = 1e-6) -> np.ndarray:
    """dJ/dt = sum_k dJ/dq_k qdot_k (central differences in q)."""
    out = np.zeros((3, 3))
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = h
        out += (jacobian(q + dq) - jacobian(q - dq)) / (2 * h) * qdot[k]
    return out


def scapula_rotation(theta, rhythm: float) -> np.ndarray:
    """The scapula turns about Y by the scapulothoracic share theta / (1 + rhythm)."""
    return Rotation.from_euler("Y", theta / (1.0 + rhythm)).as_matrix()


def inertia_joint(p: Shoulder3DParameters) -> np.ndarray:
    """Body-frame inertia about the joint centre (kg m^2) of the arm and a hand mass."""
    m, l = p.arm_mass_kg, p.arm_com_m
    it = p.inertia_transverse + m * l**2 + p.hand_mass_kg * p.hand_distance_m**2
    return np.diag([it, it, p.inertia_long])


def weight_moment(p: Shoulder3DParameters, R) -> np.ndarray:
    """Moment (N m, world) of the arm and hand weights about the joint centre."""
    down = np.array([0.0, 0.0, -1.0])
    axis = R @ np.array([0.0, 0.0, -1.0])
    return np.cross(p.arm_com_m * axis, p.arm_weight_N * down) + np.cross(
        p.hand_distance_m * axis, p.hand_mass_kg * p.gravity_m_s2 * down)


def generalized_force(p: Shoulder3DParameters, q, qdot, qddot) -> np.ndarray:
    """Q (N m) the muscles must supply along the Euler coordinates."""
    R = rotation(q)
    J = jacobian(q)
    w = J @ qdot
    wdot = J @ qddot + jacobian_rate(q, qdot) @ qdot
    I_world = R @ inertia_joint(p) @ R.T
    dH = I_world @ wdot + np.cross(w, I_world @ w)
    return J.T @ (dH - weight_moment(p, R))


def com_acceleration(p: Shoulder3DParameters, q, qdot, qddot, distance_m) -> np.ndarray:
    """Acceleration (m/s^2, world) of the point at ``distance_m`` on the humeral axis."""
    R = rotation(q)
    J = jacobian(q)
    w = J @ qdot
    wdot = J @ qddot + jacobian_rate(q, qdot) @ qdot
    c = R @ np.array([0.0, 0.0, -distance_m])
    return np.cross(wdot, c) + np.cross(w, np.cross(w, c))


def paper_projection(q) -> np.ndarray:
    """The paper's Eq. 6 (ISB axes: body moment components ordered X, Y, Z of ISB)."""
    _, theta, psi = q
    return np.array([[np.sin(theta) * np.sin(psi), np.cos(theta), -np.sin(theta) * np.cos(psi)],
                     [np.cos(psi), 0.0, np.sin(psi)], [0.0, 1.0, 0.0]])
