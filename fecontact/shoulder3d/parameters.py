"""Parameters of the 3D rigid shoulder model of Terrier et al. 2010 (Table 1), typed and validated.

Axes (Table 1): X lateral, Y anterior, Z superior, origin at the joint centre; the 2D
model of Terrier et al. 2008 is the XZ plane. Origins are fixed to the scapula, insertions given in
the initial position (arm hanging); mm, cm^2, N, kg m^2.

Euler angles (the only place the mapping to ISB is stated): the paper's ISB Y-X-Y sequence
(Y the humeral long axis) is, in Table 1 axes, the intrinsic Z-Y-Z sequence
R = Rz(phi) Ry(theta) Rz(psi): phi the plane of elevation, theta the elevation (negative for
abduction towards +X), psi the axial rotation. ISB thorax axes (X anterior, Y superior, Z
lateral) are Table 1's (Y, Z, X).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..core import checks
from ..core.muscles import MUSCLES
from ..errors import InputError


@dataclass(frozen=True)
class Muscle3D:
    pcsa_cm2: float
    insertion_mm: tuple[float, float, float]
    origin_mm: tuple[float, float, float]
    wrap_radius_mm: float

    def checked(self, name: str) -> Muscle3D:
        f = f"muscles.{name}"
        pcsa = checks.number(f"{f}.pcsa_cm2", self.pcsa_cm2, low=0.0, low_open=True)
        r = checks.number(f"{f}.wrap_radius_mm", self.wrap_radius_mm, low=0.0, low_open=True)
        pts = []
        for label in ("insertion_mm", "origin_mm"):
            p = checks.point(f"{f}.{label}", getattr(self, label), dim=3)
            if math.hypot(*p) <= r:
                raise InputError(f"{f}.{label}", f"{list(p)} lies inside the wrap sphere of radius {r:g} mm: "
                                 "the muscle cannot wrap (it must lie outside the sphere)")
            pts.append(p)
        checks.distinct(f"{f}.origin_mm", pts[0], pts[1])
        return Muscle3D(pcsa, (pts[0][0], pts[0][1], pts[0][2]), (pts[1][0], pts[1][1], pts[1][2]), r)


def _table1() -> dict[str, Muscle3D]:
    return {
        "MD": Muscle3D(10.0, (20.0, 0.0, -90.0), (2.0, 0.0, 33.0), 30.0),
        "AD": Muscle3D(10.0, (20.0, 0.0, -90.0), (-15.0, 32.0, 29.0), 30.0),
        "PD": Muscle3D(10.0, (20.0, 0.0, -90.0), (-55.0, -28.0, 23.0), 30.0),
        "SS": Muscle3D(5.0, (26.0, 0.0, 7.0), (-81.0, 0.0, 25.0), 26.0),
        "SC": Muscle3D(15.0, (5.0, 21.0, 5.0), (-99.0, 2.0, -23.0), 22.0),
        "IS": Muscle3D(15.0, (5.0, -21.0, 8.0), (-97.0, -15.0, -22.0), 22.0),
    }


@dataclass(frozen=True)
class Shoulder3DParameters:
    """arm_weight_N w and arm_com_m d (the arm's weight at d on the humeral axis),
    inertia_long / inertia_transverse (kg m^2, about the centre of mass; the paper's unit
    kg/m^2 is a typo), stress_limit_N_cm2 (Fmax = k PCSA), rhythm (glenohumeral over
    scapulothoracic elevation, about Y), gravity_m_s2, hand_mass_kg at hand_distance_m,
    body_weight_N (the %BW unit), glenoid_inferior_deg and glenoid_posterior_deg (the
    inclination of the glenoid face)."""

    muscles: dict[str, Muscle3D] = field(default_factory=_table1)
    arm_weight_N: float = 37.5
    arm_com_m: float = 0.32
    inertia_long: float = 0.024
    inertia_transverse: float = 0.003
    stress_limit_N_cm2: float = 40.0
    rhythm: float = 2.0
    gravity_m_s2: float = 9.81
    hand_mass_kg: float = 0.0
    hand_distance_m: float = 0.64
    body_weight_N: float = 750.0
    glenoid_inferior_deg: float = 5.0
    glenoid_posterior_deg: float = 5.0

    def __post_init__(self):
        object.__setattr__(self, "muscles", checks.muscle_set(self.muscles, MUSCLES))
        pos = dict(low=0.0, low_open=True)
        checks.frozen_numbers(self, {
            "arm_weight_N": pos, "arm_com_m": pos, "inertia_long": dict(low=0.0),
            "inertia_transverse": dict(low=0.0), "stress_limit_N_cm2": pos, "rhythm": pos,
            "gravity_m_s2": pos, "hand_mass_kg": dict(low=0.0, high=checks.HAND_MASS_LIMIT_KG), "hand_distance_m": pos,
            "body_weight_N": pos, "glenoid_inferior_deg": dict(low=-45.0, high=45.0),
            "glenoid_posterior_deg": dict(low=-45.0, high=45.0)})

    @property
    def pcsa(self) -> np.ndarray:
        return np.array([self.muscles[m].pcsa_cm2 for m in MUSCLES])

    @property
    def fmax(self) -> np.ndarray:
        return self.stress_limit_N_cm2 * self.pcsa

    @property
    def arm_mass_kg(self) -> float:
        return self.arm_weight_N / self.gravity_m_s2

    def replace(self, **changes) -> Shoulder3DParameters:
        return dataclasses.replace(self, **changes)
