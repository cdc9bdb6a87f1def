"""The glenohumeral stability formulations of Hasan et al. 2025 as objects, one class each,
in one registry: what each adds to the convex program (cone rows, the penalty search), to
the nonlinear program (branches: a penalty and constraints), its penalty as a function of
r_sc, and its convex neighbours for warm starts.

- none: no stability term;
- point: the force through the cavity centre (r_sc = 0), Eq. 7;
- circle, ellipse, polynomial: perimeters of the allowed direction, Eqs. 8-11;
- conditional: the planar penalty only outside the circle, Eq. 12;
- planar: u r_sc^2, Eq. 13;
- curve: u tan^2(alpha) on the spherical cavity, Eqs. 14-17.

The planar penalty u r^2 = u |v|^2 / c^2 is not convex in F (its Hessian in (v, c) is
indefinite), although it is often called quadratic-over-linear; it is still solved
globally, as min over t of [min J subject to |v| <= t c] + u t^2, a one-dimensional search
over cone programs. The conditional penalty is the better of the circle solution and that
search restricted to t >= the limit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .formulations import FORMULATIONS, Stability, curve_tan2, polynomial_limit
from .problem import (
    ConeRows,
    FrameProblem,
    Lifted,
    circle_constraint,
    circle_program,
    cone_program,
    cost,
    curve_penalty,
    ellipse_constraint,
    muscle_cost,
    penalty_scan,
    planar_penalty,
    point_constraint,
    polynomial_constraint,
    ratio,
    soc_rows,
)

R_SC_MAX = 20.0
"""Upper end of the penalty scan: beyond it u r^2 outweighs any muscle cost (<= 6 + reserves)."""
POLYNOMIAL_MIN = float(polynomial_limit(np.arange(360.0))[0].min())
"""The largest circle inside the polynomial perimeter (scale 1): a feasible warm start."""


@dataclass
class Branch:
    """One nonlinear program of a formulation: an optional penalty (value and gradient in
    (c, v) of q = r_sc^2, times u) and its constraints (builders from ``problem``)."""

    penalty: Callable | None = None
    constraints: list = field(default_factory=list)


class Formulation:
    """The default: no stability term (a quadratic program)."""

    name = "none"
    perimeter: str | None = None
    """The perimeter the formulation holds the direction to, if any."""

    def has_convex(self, two_d: bool) -> bool:
        return True

    def solve_convex(self, prob: FrameProblem, s: Stability, two_d: bool = False):
        """(x, status, interior-point iterations) on the convex path."""
        return cone_program(prob, s, self.cone_rows(prob, s))

    def cone_rows(self, prob: FrameProblem, s: Stability) -> ConeRows:
        return ConeRows()

    def branches(self, s: Stability) -> list[Branch]:
        return [Branch()]

    def penalty_of(self, s: Stability, r: float) -> float:
        """The penalty at r_sc = r (for the objective that compares solution paths)."""
        return 0.0

    def neighbours(self, s: Stability) -> list[Stability]:
        """Formulations with a convex path whose solutions start the nonlinear one."""
        return [s.replace(name="none")]


class Point(Formulation):
    name = "point"

    def cone_rows(self, prob, s):
        return ConeRows(zero_A=[prob.V], zero_b=[-prob.v0], nonneg_A=[-prob.Cc], nonneg_b=[[prob.c0]])

    def branches(self, s):
        return [Branch(constraints=[point_constraint])]


class Circle(Formulation):
    name = "circle"
    perimeter = "circle"

    def solve_convex(self, prob, s, two_d=False):
        return circle_program(prob, s, s.circle_limit * s.scale)

    def branches(self, s):
        return [Branch(constraints=[circle_constraint])]


class Ellipse(Formulation):
    name = "ellipse"
    perimeter = "ellipse"

    def cone_rows(self, prob, s):
        return soc_rows(prob, 1.0 / (np.array([s.ellipse_si, s.ellipse_ap])[:prob.V.shape[0]] * s.scale))

    def branches(self, s):
        return [Branch(constraints=[ellipse_constraint])]


class Polynomial(Formulation):
    """Convex only in 2D, where the perimeter is two half-planes (superior and inferior)."""

    name = "polynomial"
    perimeter = "polynomial"

    def has_convex(self, two_d):
        return two_d

    def solve_convex(self, prob, s, two_d=False):
        if not two_d:
            raise ValueError("polynomial has no convex path in 3D")
        return super().solve_convex(prob, s, two_d)

    def cone_rows(self, prob, s):
        l_sup, l_inf = polynomial_limit(np.array([0.0, 180.0]))[0] * s.scale
        rows = np.vstack([prob.V[0] - l_sup * prob.Cc, -prob.V[0] - l_inf * prob.Cc])
        return ConeRows(nonneg_A=[rows], nonneg_b=[[l_sup * prob.c0 - prob.v0[0], l_inf * prob.c0 + prob.v0[0]]])

    def branches(self, s):
        return [Branch(constraints=[polynomial_constraint])]

    def neighbours(self, s):
        return [s.replace(name="circle", circle_limit=POLYNOMIAL_MIN)]


class Planar(Formulation):
    name = "planar"

    def solve_convex(self, prob, s, two_d=False):
        x0, status, it0 = cone_program(prob, s)
        if x0 is None:
            return None, status, it0
        r0 = min(ratio(prob, x0), R_SC_MAX)        # c <= 0 (a distracted joint) gives inf
        x, _, it = penalty_scan(prob, s, 0.0, max(r0, 1e-6))
        return x, "solved (penalty scan)", it0 + it

    def branches(self, s):
        return [Branch(penalty=planar_penalty)]

    def penalty_of(self, s, r):
        return s.u * r * r


def outside_circle(L: Lifted, s: Stability):
    """The conditional penalty's branch: the direction outside (or on) the circle."""
    return circle_constraint(L, s, sign=-1.0)


class Conditional(Formulation):
    name = "conditional"
    perimeter = "circle"            # beyond it the penalty acts

    def solve_convex(self, prob, s, two_d=False):
        x0, status, it0 = cone_program(prob, s)
        if x0 is None:
            return None, status, it0
        r0 = min(ratio(prob, x0), R_SC_MAX)
        lim = s.circle_limit * s.scale
        if r0 <= lim:                              # the penalty never triggers
            return x0, "solved (inside the perimeter)", it0
        xc, status, itc = circle_program(prob, s, lim)
        best, best_val = xc, (muscle_cost(xc, cost(prob, s)[0]) if xc is not None else np.inf)
        xp, val, it = penalty_scan(prob, s, lim, r0)
        if xp is not None and ratio(prob, xp) >= lim * (1 - 1e-9) and val < best_val:
            best = xp
        return best, "solved (circle vs penalty branch)", it0 + itc + it

    def branches(self, s):
        return [Branch(constraints=[circle_constraint]), Branch(penalty=planar_penalty, constraints=[outside_circle])]

    def penalty_of(self, s, r):
        # the jump at r_sc = limit: the perimeter itself counts as inside (the infimum over
        # r_sc < limit), to within the solvers' tolerance
        return s.u * r * r if r > s.circle_limit * s.scale * (1 + 1e-6) else 0.0


class Curve(Formulation):
    name = "curve"

    def has_convex(self, two_d):
        return False

    def solve_convex(self, prob, s, two_d=False):
        raise ValueError("curve has no convex path")

    def branches(self, s):
        return [Branch(penalty=curve_penalty)]

    def penalty_of(self, s, r):
        return s.u * curve_tan2(r, s)[0]

    def neighbours(self, s):
        return [s.replace(name="none"), s.replace(name="point")]


_OBJECTS = {f.name: f for f in (Formulation(), Point(), Circle(), Ellipse(), Polynomial(), Conditional(), Planar(),
                                 Curve())}
REGISTRY: dict[str, Formulation] = {name: _OBJECTS[name] for name in FORMULATIONS}
"""Every formulation by name, in the order of ``FORMULATIONS``."""


def formulation(s: Stability) -> Formulation:
    """The formulation object of the parameters ``s``."""
    return REGISTRY[s.name]

