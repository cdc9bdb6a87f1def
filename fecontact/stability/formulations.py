"""Glenohumeral stability formulations of Hasan et al. 2025: their names, parameters and the
functions of the joint force they use, in one place.

The force is the one the humerus applies to the glenoid, split in the glenoid frame into
the compression c (along the inward normal, towards the cavity; c > 0 is a stable,
compressed joint) and the shear vector v in the glenoid plane, components (superior,
anterior) in 3D and (superior,) in 2D. Its direction on the glenoid plane is v / c (the
tangent of its angle to the normal; times the head-to-glenoid distance it is where the
line of action meets the glenoid plane, Hasan et al. 2025 Eq. 15), and r_sc = |v| / c (Eq. 6).

Polynomial limit L(beta): beta is the
polar angle of the direction on the glenoid plane measured from superior (beta = 0)
towards anterior (beta = 90), inferior 180, posterior 270, in degrees 0..360. That
orientation is the one that puts the fit's minima at the anterior (27 %) and posterior
(30 %) rims and its maxima at superior (51 %) and inferior (53 %), as Lippitt and Matsen's
concavity-compression tests have them.

Curve penalty: the cavity is a sphere of radius R (R = (h^2/4 + s^2) / (2 s) = 101 mm for
height h = 40 mm and depth s = 2 mm) whose centre lies on the glenoid axis, R - d_hg beyond
the head centre (d_hg: head centre to cavity centre); alpha is the angle of the force to
the cavity normal where its line of action meets the cavity (Hasan et al. 2025 Eqs. 16-17).
A radius and a centre distance can also be given directly (``cavity_radius_mm``,
``cavity_centre_mm``: glenoid centre to the centre of curvature): the published solver's
code uses 100 mm and 90 mm.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..core import checks
from ..errors import InputError

CARTILAGE = "contact"
"""The ninth formulation, outside the registry: the deformable glenoid cap itself holds the
joint force (the two-way coupling of the 3D contact model with an OpenSim recruitment,
``fecontact.studies.osim_contact_two_way``)."""
CARTILAGE_ONE_WAY = "contact-one-way"
"""The None formulation's joint force under the cap (the one-way coupling): the frames the
cap cannot hold count as unsolved."""
POLYNOMIAL = (-5.430378773797311e-12, 5.880441464447251e-09, -2.309728860559176e-06,
              3.899916118022262e-04, -0.024526120335986, 0.116047310713347, 50.915928515941545)


@dataclass(frozen=True)
class Stability:
    """A glenohumeral stability formulation (Hasan et al. 2025) and its parameters.

    Parameters
    ----------
    name : str
        The formulation, one of ``registry.FORMULATIONS``: 'none', 'point', 'circle',
        'ellipse', 'polynomial', 'conditional', 'planar', 'curve' (default 'none').
    u : float
        Penalty weight of the conditional, planar and curve formulations (>= 0; default 3).
    scale : float
        Perimeter scale, multiplying every stability limit (circle, ellipse, polynomial, and
        the conditional threshold) (> 0; default 1).
    circle_limit : float
        The circle's r_sc, shear over compression (> 0; default 0.5).
    ellipse_si, ellipse_ap : float
        The ellipse's semi-axes as ratios of shear to compression, superior-inferior and
        anterior-posterior (> 0; default 0.61 and 0.34).
    glenoid_distance_mm : float
        Head centre to cavity centre, in mm (> 0; default 25).
    glenoid_height_mm, glenoid_depth_mm : float
        The cavity of the curve penalty, in mm (> 0; default 40 and 2); the centre of
        curvature must lie beyond the head centre.
    reserve_weight : float or None
        Weight of the squared reserve moments (N m) beside the muscles' squared activations
        (> 0; default 10, as Hasan et al. 2025); None: no reserves, frames without a muscle
        solution are reported infeasible.
    cavity_radius_mm, cavity_centre_mm : float or None
        The cavity's radius and the glenoid centre's distance to its centre of curvature,
        in mm (> 0), given directly; None (default): from height and depth.

    Raises
    ------
    InputError
        Naming the first field out of its range.

    Examples
    --------
    >>> Stability("circle", scale=2.0).replace(u=1.0).u
    1.0
    >>> round(Stability().curve_radius_mm, 2)
    101.0
    """

    name: str = "none"
    u: float = 3.0
    scale: float = 1.0
    circle_limit: float = 0.5
    ellipse_si: float = 0.61
    ellipse_ap: float = 0.34
    glenoid_distance_mm: float = 25.0
    glenoid_height_mm: float = 40.0
    glenoid_depth_mm: float = 2.0
    reserve_weight: float | None = 10.0
    cavity_radius_mm: float | None = None
    cavity_centre_mm: float | None = None

    def __post_init__(self):
        from .registry import FORMULATIONS  # the registry imports this module: here, not at the top

        checks.choice("name", self.name, FORMULATIONS)
        pos = dict(low=0.0, low_open=True)
        checks.frozen_numbers(self, {"u": dict(low=0.0), "scale": pos, "circle_limit": pos, "ellipse_si": pos,
                                     "ellipse_ap": pos, "glenoid_distance_mm": pos, "glenoid_height_mm": pos,
                                     "glenoid_depth_mm": pos})
        for name in ("reserve_weight", "cavity_radius_mm", "cavity_centre_mm"):
            if getattr(self, name) is not None:
                checks.frozen_numbers(self, {name: pos})
        if self.name == "curve" and self.curve_centre_mm <= self.glenoid_distance_mm:   # only the curve has a cavity
            raise InputError("glenoid_depth_mm", f"the cavity's centre distance {self.curve_centre_mm:.3g} mm must "
                             f"exceed the head-to-glenoid distance {self.glenoid_distance_mm:g} mm (use a shallower "
                             "depth)")

    @property
    def curve_radius_mm(self) -> float:
        """R: given, or from the glenoid's height and depth."""
        if self.cavity_radius_mm is not None:
            return self.cavity_radius_mm
        return (self.glenoid_height_mm**2 / 4 + self.glenoid_depth_mm**2) / (2 * self.glenoid_depth_mm)

    @property
    def curve_centre_mm(self) -> float:
        """Glenoid centre to the centre of curvature: given, or R (a sphere through the centre)."""
        return self.curve_radius_mm if self.cavity_centre_mm is None else self.cavity_centre_mm

    def replace(self, **changes) -> Stability:
        """A copy with some fields replaced (and validated).


        Parameters
        ----------
        **changes
            Field name -> value.

        Returns
        -------
        Stability
            The copy.
        """
        return dataclasses.replace(self, **changes)


def polynomial_limit(beta_deg):
    """L(beta) as a fraction, and dL/dbeta per degree.

    Parameters
    ----------
    beta_deg : float or array_like
        The direction's polar angle on the glenoid plane, in degrees (taken modulo 360).

    Returns
    -------
    L : ndarray
        The limit, as a fraction (shear over compression).
    dL : ndarray
        dL/dbeta, per degree.
    """
    b = np.mod(np.asarray(beta_deg, dtype=float), 360.0)
    c = np.asarray(POLYNOMIAL)
    return np.polyval(c, b) / 100.0, np.polyval(np.polyder(c), b) / 100.0


def direction_angle_deg(v):
    """beta (degrees, 0..360) of a 3D direction (superior, anterior) on the glenoid plane;
    in 2D (superior only) 0 for superior and 180 for inferior.

    Parameters
    ----------
    v : array_like
        Directions (..., 2) (superior, anterior) or (..., 1) (superior).

    Returns
    -------
    ndarray
        beta, in degrees (0 to 360).
    """
    v = np.asarray(v, dtype=float)
    ant = v[..., 1] if v.shape[-1] > 1 else np.zeros(v.shape[:-1])
    return np.mod(np.degrees(np.arctan2(ant, v[..., 0])), 360.0)


def curve_tan2(r, s: Stability):
    """tan^2(alpha) of Eq. 17 as a function of r = tan(theta), and its derivative over r
    divided by r (finite at r = 0), for the spherical cavity of ``s``.

    Parameters
    ----------
    r : float or array_like
        r = tan(theta), shear over compression.
    s : Stability
        The cavity (its radius and centre distance).

    Returns
    -------
    tan2 : ndarray
        tan^2(alpha).
    g : ndarray
        d(tan^2 alpha)/dr divided by r.
    """
    R, d_hg = s.curve_radius_mm, s.glenoid_distance_mm
    d = s.curve_centre_mm - d_hg                   # head centre to cavity centre of curvature
    th = np.arctan(np.asarray(r, dtype=float))
    c, sn = np.cos(th), np.sin(th)
    root = np.sqrt(d * d * c * c - d * d + R * R)
    h = -d * c + root                              # Eq. 16 with cos(theta') = -cos(theta)
    dh = d * sn - d * d * c * sn / root
    x = h * sn / R
    alpha = th - np.arcsin(x)
    dalpha = 1.0 - (dh * sn + h * c) / R / np.sqrt(1.0 - x * x)
    t = np.tan(alpha)
    dt2_dth = 2.0 * t / np.cos(alpha) ** 2 * dalpha
    dth_dr = 1.0 / (1.0 + np.asarray(r) ** 2)
    # near r = 0, alpha ~ k theta with k = d / R, so d(tan^2)/dr / r -> 2 k^2
    k = d / R
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where(np.abs(r) > 1e-8, dt2_dth * dth_dr / np.where(np.abs(r) > 1e-8, r, 1.0), 2 * k * k)
    return t * t, g
