"""Parameters of the 2D shoulder models (Terrier et al. 2008, Table A1), typed and validated.

Frame fixed to the scapula, origin at the humeral head centre in the initial position,
x lateral (the glenoid faces +x), y superior; mm, N, kg. Origins are fixed to the
scapula; insertions are given at alpha = 0 and rotate with the humerus by alpha_gh.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..core import checks
from ..core.muscles import MUSCLES, REFERENCE_MUSCLE
from ..errors import InputError


@dataclass(frozen=True)
class Muscle2D:
    """One muscle of the 2D model (scapula frame, mm; checked by ``checked``).

    Parameters
    ----------
    origin_mm : tuple of 2 float
        Fixed on the scapula, in mm (each coordinate within +-1000).
    insertion_mm : tuple of 2 float
        On the humerus at alpha = 0, in mm (within +-1000, distinct from the origin).
    ratio : float
        r_K = F_K / F_MD, 0 to 10 (the published ratios are at most 1; MD's is 1 by
        definition).
    wrap_radius_mm : float or None
        Radius of the rigid circle centred on the humeral head the muscle wraps on, in mm
        (> 0, both ends outside it); None: a straight line.
    wrap_sense : {1, -1}
        +1 when the wrapped muscle pulls the circle counter-clockwise (abducting), -1
        otherwise.
    """

    origin_mm: tuple[float, float]
    insertion_mm: tuple[float, float]
    ratio: float
    wrap_radius_mm: float | None = None
    wrap_sense: int = 1

    def checked(self, name: str) -> Muscle2D:
        """The muscle with every field validated.


        Parameters
        ----------
        name : str
            The muscle's name (errors name ``muscles.<name>.<field>``).

        Returns
        -------
        Muscle2D
            The checked muscle.

        Raises
        ------
        InputError
            Naming the field and what is allowed.
        """
        f = f"muscles.{name}"
        o, i = checks.point(f"{f}.origin_mm", self.origin_mm), checks.point(f"{f}.insertion_mm", self.insertion_mm)
        origin, insertion = (o[0], o[1]), (i[0], i[1])
        checks.distinct(f"{f}.insertion_mm", origin, insertion)
        ratio = checks.number(f"{f}.ratio", self.ratio, low=0.0, high=checks.RATIO_LIMIT)
        if name == REFERENCE_MUSCLE and ratio != 1.0:
            raise InputError(f"{f}.ratio", f"{ratio:g} not allowed: {REFERENCE_MUSCLE} is the "
                             "reference muscle, its ratio is 1 by definition")
        radius = self.wrap_radius_mm
        if radius is not None:
            radius = checks.number(f"{f}.wrap_radius_mm", radius, low=0.0, low_open=True)
            for label, p in (("origin_mm", origin), ("insertion_mm", insertion)):
                dist = math.hypot(*p)
                if dist <= radius:
                    raise InputError(f"{f}.{label}", f"{list(p)} lies {dist:.3g} mm from the head "
                                     f"centre, inside the wrap circle of radius {radius:g} mm: "
                                     "the muscle cannot wrap (it must lie outside the circle)")
        sense = checks.choice(f"{f}.wrap_sense", checks.integer(f"{f}.wrap_sense", self.wrap_sense, low=-1, high=1),
                              (1, -1))
        return Muscle2D(origin, insertion, ratio, radius, sense)


def _table_a1() -> dict[str, Muscle2D]:
    # Terrier et al. 2008, Table A1 (PD insertion symbols swapped in print: its value is (20, -90)).
    return {
        "MD": Muscle2D((2.0, 33.0), (20.0, -90.0), 1.0, 30.0),
        "AD": Muscle2D((-15.0, 29.0), (20.0, -90.0), 0.8),
        "PD": Muscle2D((-55.0, 23.0), (20.0, -90.0), 0.2),
        "SS": Muscle2D((-81.0, 25.0), (23.0, 13.0), 0.5, 26.0),
        "SC": Muscle2D((-99.0, -23.0), (0.0, 10.0), 0.5),
        "IS": Muscle2D((-97.0, -22.0), (5.0, 9.0), 0.5),
    }


@dataclass(frozen=True)
class ShoulderParameters:
    """Everything the 2D models share. Defaults: Terrier et al. 2008 Table A1.

    Parameters
    ----------
    muscles : dict
        Name -> ``Muscle2D``: exactly MD, AD, PD, SS, SC, IS (default Table A1).
    arm_mass_kg : float
        Arm mass, in kg (> 0; default 3.75, 5 % of 75 kg).
    arm_com_mm : float
        Where the arm's weight acts on the humeral axis, in mm from the head centre (> 0;
        default 320).
    hand_mass_kg : float
        Handheld mass, in kg (0 to 50; default 0).
    hand_distance_mm : float
        Where the hand's load acts on the humeral axis, in mm (> 0; default 640).
    rhythm : float
        alpha_gh / alpha_st (> 0; default 2).
    gravity_m_s2 : float
        g, in m/s^2 (> 0; default 10).
    body_weight_N : float
        The %BW unit, in N (> 0; default 750).

    Raises
    ------
    InputError
        Naming the first field out of its range.
    """

    muscles: dict[str, Muscle2D] = field(default_factory=_table_a1)
    arm_mass_kg: float = 3.75
    arm_com_mm: float = 320.0
    hand_mass_kg: float = 0.0
    hand_distance_mm: float = 640.0
    rhythm: float = 2.0
    gravity_m_s2: float = 10.0
    body_weight_N: float = 750.0

    def __post_init__(self):
        object.__setattr__(self, "muscles", checks.muscle_set(self.muscles, MUSCLES))
        pos = dict(low=0.0, low_open=True)
        checks.frozen_numbers(self, {"arm_mass_kg": pos, "arm_com_mm": pos,
                                     "hand_mass_kg": dict(low=0.0, high=checks.HAND_MASS_LIMIT_KG),
                                     "hand_distance_mm": pos, "rhythm": pos, "gravity_m_s2": pos,
                                     "body_weight_N": pos})

    # -- derived quantities --------------------------------------------------------------
    @property
    def ratios(self) -> np.ndarray:
        """r_K in MUSCLES order."""
        return np.array([self.muscles[k].ratio for k in MUSCLES])

    @property
    def arm_weight_N(self) -> float:
        """The arm's weight, arm_mass_kg g, in N."""
        return self.arm_mass_kg * self.gravity_m_s2

    @property
    def hand_weight_N(self) -> float:
        """The hand's load, hand_mass_kg g, in N."""
        return self.hand_mass_kg * self.gravity_m_s2

    def split_abduction(self, alpha_deg):
        """Total abduction (deg) -> (alpha_gh, alpha_st) in degrees, by the rhythm.

        Parameters
        ----------
        alpha_deg : float or array_like
            Total abduction, in degrees.

        Returns
        -------
        alpha_gh, alpha_st : ndarray
            Glenohumeral and scapulothoracic abduction, in degrees.
        """
        alpha = np.asarray(alpha_deg, dtype=float)
        gh = alpha * self.rhythm / (1.0 + self.rhythm)
        return gh, alpha - gh

    # -- variants ------------------------------------------------------------------------
    def with_ratios(self, **ratios: float) -> ShoulderParameters:
        """A copy with some ratios replaced, e.g. ``p.with_ratios(SS=0.3)``.

        Parameters
        ----------
        **ratios : float
            Muscle name -> new ratio r_K.

        Returns
        -------
        ShoulderParameters
            The copy.

        Raises
        ------
        InputError
            Naming the field and what is allowed.
        """
        muscles = dict(self.muscles)
        for name, r in ratios.items():
            if name not in MUSCLES:
                raise InputError("ratio", f"unknown muscle {name!r}; allowed: {', '.join(MUSCLES)}")
            muscles[name] = dataclasses.replace(muscles[name], ratio=r)
        return dataclasses.replace(self, muscles=muscles)

    def with_deficient(self, names) -> ShoulderParameters:
        """A copy with the ratios of the deficient muscles set to zero.

        Parameters
        ----------
        names : iterable of str
            The deficient muscles (not MD).

        Returns
        -------
        ShoulderParameters
            The copy.

        Raises
        ------
        InputError
            Naming the field and what is allowed.
        """
        names = list(names)
        for name in names:
            if name not in MUSCLES or name == REFERENCE_MUSCLE:
                allowed = ", ".join(m for m in MUSCLES if m != REFERENCE_MUSCLE)
                raise InputError("deficient", f"{name!r} cannot be deficient; allowed: {allowed}"
                                 + (" (MD is the reference muscle)" if name == REFERENCE_MUSCLE else ""))
        return self.with_ratios(**{n: 0.0 for n in names})

    def replace(self, **changes) -> ShoulderParameters:
        """A copy with some fields replaced (and validated).


        Parameters
        ----------
        **changes
            Field name -> value.

        Returns
        -------
        ShoulderParameters
            The copy.
        """
        return dataclasses.replace(self, **changes)


def parameters_to_mapping(params: ShoulderParameters) -> dict:
    """A TOML-ready mapping of every parameter (round-trips through the loader).

    Parameters
    ----------
    params : ShoulderParameters
        The parameters.

    Returns
    -------
    dict
        Field name -> value; muscles as tables.
    """
    out = {f.name: getattr(params, f.name) for f in dataclasses.fields(params) if f.name != "muscles"}
    out["muscles"] = {}
    for name, m in params.muscles.items():
        d = {"origin_mm": list(m.origin_mm), "insertion_mm": list(m.insertion_mm), "ratio": m.ratio}
        if m.wrap_radius_mm is not None:
            d["wrap_radius_mm"] = m.wrap_radius_mm
            d["wrap_sense"] = m.wrap_sense
        out["muscles"][name] = d
    return out
