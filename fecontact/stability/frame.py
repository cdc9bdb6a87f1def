"""Static-optimisation muscle recruitment with a glenohumeral stability formulation,
for one frame of the 3D model or one angle of the 2D model.

Unknowns x = (F, m): the muscle forces F (0 <= F <= Fmax) and, optionally, one reserve
moment m per coordinate (N m, free). Equilibrium W F + m = Q. Cost: sum (F / Fmax)^2 (the
squared activations of Hasan et al. 2025; the same minimiser as Terrier et al. 2010's sum (F / PCSA)^2, Fmax
being proportional to PCSA) + v |m|^2, plus the formulation's penalty. The force on the
glenoid is affine in F: compression c = c0 + Cc F, shear v = v0 + V F (see stability.py).

Two solution paths:
- convex (Clarabel, global optimum): none (QP), point (linear equalities), circle and
  ellipse (second-order cones). The planar penalty u r^2 = u |v|^2 / c^2 is NOT convex in F
  (its Hessian in (v, c) is indefinite), although it is often called
  "quadratic-over-linear"; it is still solved globally, as min over t of [min J subject to |v| <= t c] +
  u t^2, a one-dimensional search over a family of cone programs. The conditional penalty
  is the better of the circle solution and that search restricted to t >= the limit.
- nonlinear (scipy SLSQP with analytic gradients, warm-started from the previous frame
  and from a convex neighbour): every formulation, and the only one for the polynomial
  perimeter (3D) and the curve penalty.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp
from scipy.optimize import minimize, minimize_scalar

from ..core.joint_force import glenoid_split, shear_ratio
from ..core.muscles import MUSCLES
from .formulations import PERIMETERS, Stability, curve_tan2, direction_angle_deg, inside, polynomial_limit

R_SC_MAX = 20.0
"""Upper end of the penalty scan: beyond it u r^2 outweighs any muscle cost (<= 6 + reserves)."""
CONVEX_PATH = ("none", "point", "circle", "ellipse", "planar", "conditional")   # and the 2D polynomial
POLYNOMIAL_MIN = float(polynomial_limit(np.arange(360.0))[0].min())
"""The largest circle inside the polynomial perimeter (scale 1): a feasible warm start."""


@dataclass
class FrameProblem:
    """One frame: W (k, m), Q (k,), Fmax (m,), compression c0 + Cc F, shear v0 + V F
    (V: (d, m), d = 2 in 3D, 1 in 2D)."""

    W: np.ndarray
    Q: np.ndarray
    fmax: np.ndarray
    c0: float
    Cc: np.ndarray
    v0: np.ndarray
    V: np.ndarray

    @classmethod
    def from_reaction(cls, W, Q, fmax, r0, D, glenoid):
        """From the reaction on the humerus r0 - F @ D (D: (m, d+1) lines of action) and the
        glenoid frame ``glenoid`` (rows: shear axes..., outward normal)."""
        c0, v0 = glenoid_split(r0, glenoid)
        c_d, v_d = glenoid_split(D, glenoid)               # per muscle; the reaction is r0 - F @ D
        return cls(np.asarray(W, float), np.asarray(Q, float), np.asarray(fmax, float), float(c0), -c_d, v0, -v_d.T)

    def glenoid_force(self, F):
        """(compression, shear) on the glenoid for muscle forces F."""
        return self.c0 + self.Cc @ F, self.v0 + self.V @ F

    @property
    def m(self) -> int:
        return self.W.shape[1]

    @property
    def k(self) -> int:
        return self.W.shape[0]


@dataclass
class StabilityFrame:
    """scipy.optimize-style result of one frame."""

    x: np.ndarray            # muscle forces (N), then reserve moments (N m)
    forces: np.ndarray
    reserves: np.ndarray
    success: bool
    message: str
    objective: float
    compression: float       # N, force on the glenoid along the inward normal
    shear: np.ndarray        # N, (superior, anterior)
    solve_s: float
    path: str
    iterations: int = 0

    @property
    def r_sc(self) -> float:
        return float(shear_ratio(self.compression, self.shear))


def _cost(prob: FrameProblem, s: Stability):
    """Quadratic part: 1/2 x^T P x with P diagonal."""
    w = 2.0 / prob.fmax**2
    nres = prob.k if s.reserve_weight is not None else 0
    return np.concatenate([w, np.full(nres, 2.0 * (s.reserve_weight or 0.0))]), nres


def _muscle_cost(x, P):
    return 0.5 * float(x @ (P * x))


# ---------------------------------------------------------------- convex path (Clarabel)

def _cone_program(prob: FrameProblem, s: Stability, cone: str, limit: float | None = None):
    P, nres = _cost(prob, s)
    n = prob.m + nres
    rows_A, rows_b, cones = [], [], []
    Aeq = np.hstack([prob.W, np.eye(prob.k)[:, :nres]])
    rows_A.append(Aeq)
    rows_b.append(prob.Q)
    nzero = prob.k

    def pad(M):
        M = np.atleast_2d(M)
        return np.hstack([M, np.zeros((M.shape[0], nres))])

    if cone == "point":
        rows_A.append(pad(prob.V))                 # s = -v0 - V F = 0
        rows_b.append(-prob.v0)
        nzero += prob.V.shape[0]
    cones.append(clarabel.ZeroConeT(nzero))
    rows_A += [pad(-np.eye(prob.m)), pad(np.eye(prob.m))]
    rows_b += [np.zeros(prob.m), prob.fmax]
    nn = 2 * prob.m
    if cone == "point":
        rows_A.append(pad(-prob.Cc))
        rows_b.append([prob.c0])
        nn += 1
    if cone == "polynomial2d":                    # 2D: v_s <= L(0) c, -v_s <= L(180) c
        l_sup, l_inf = polynomial_limit(np.array([0.0, 180.0]))[0] * s.scale
        rows_A.append(pad(np.vstack([prob.V[0] - l_sup * prob.Cc, -prob.V[0] - l_inf * prob.Cc])))
        rows_b.append([l_sup * prob.c0 - prob.v0[0], l_inf * prob.c0 + prob.v0[0]])
        nn += 2
    cones.append(clarabel.NonnegativeConeT(nn))
    if cone in ("circle", "ellipse"):
        if cone == "circle":
            scale_v = np.full(prob.V.shape[0], 1.0 / limit)
        else:
            scale_v = 1.0 / (np.array([s.ellipse_si, s.ellipse_ap])[:prob.V.shape[0]] * s.scale)
        rows_A.append(pad(-prob.Cc))               # s_0 = c
        rows_b.append([prob.c0])
        rows_A.append(pad(-prob.V * scale_v[:, None]))
        rows_b.append(prob.v0 * scale_v)
        cones.append(clarabel.SecondOrderConeT(1 + prob.V.shape[0]))
    A = sp.csc_matrix(np.vstack(rows_A))
    b = np.concatenate([np.atleast_1d(np.asarray(r, float)) for r in rows_b])
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = 1e-10
    settings.tol_feas = 1e-10
    sol = clarabel.DefaultSolver(sp.triu(sp.diags(P)).tocsc(), np.zeros(n), A, b, cones, settings).solve()
    ok = sol.status in (clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved)
    return (np.asarray(sol.x) if ok else None), str(sol.status), int(sol.iterations)


def _penalty_scan(prob: FrameProblem, s: Stability, t_lo: float, t_hi: float):
    """min over t in [t_lo, t_hi] of [min J subject to r_sc <= t] + u t^2."""
    P, _ = _cost(prob, s)
    solved = {}                                    # t -> (value, x): every cone program once
    calls = 0

    def g(t):
        nonlocal calls
        t = float(t)
        if t not in solved:
            x, _, it = _cone_program(prob, s, "circle", limit=max(t, 1e-9))
            calls += it
            solved[t] = (np.inf, None) if x is None else (_muscle_cost(x, P) + s.u * t * t, x)
        return solved[t][0]

    grid = np.linspace(t_lo, t_hi, 13)
    vals = [g(t) for t in grid]
    j = int(np.argmin(vals))
    lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
    res = minimize_scalar(g, bounds=(lo, hi), method="bounded", options={"xatol": 1e-7})
    t_best = float(res.x) if res.fun <= vals[j] else float(grid[j])
    g(t_best)                                      # already solved: a look-up
    val, x = solved[t_best]
    return x, val, calls


def solve_convex(prob: FrameProblem, s: Stability, two_d: bool = False) -> tuple[np.ndarray | None, str, int]:
    """(x, status, interior-point iterations) on the convex path."""
    name = s.name
    if name in ("none", "point"):
        return _cone_program(prob, s, name)
    if name == "circle":
        return _cone_program(prob, s, "circle", limit=s.circle_limit * s.scale)
    if name == "ellipse":
        return _cone_program(prob, s, "ellipse")
    if name == "polynomial" and two_d:
        return _cone_program(prob, s, "polynomial2d")
    if name in ("planar", "conditional"):
        x0, status, it0 = _cone_program(prob, s, "none")
        if x0 is None:
            return None, status, it0
        r0 = min(_ratio(prob, x0), R_SC_MAX)       # c <= 0 (a distracted joint) gives inf
        lim = s.circle_limit * s.scale
        if name == "planar":
            x, _, it = _penalty_scan(prob, s, 0.0, max(r0, 1e-6))
            return x, "solved (penalty scan)", it0 + it
        if r0 <= lim:                           # the penalty never triggers
            return x0, "solved (inside the perimeter)", it0
        xc, status, itc = _cone_program(prob, s, "circle", limit=lim)
        best, best_val = xc, (_muscle_cost(xc, _cost(prob, s)[0]) if xc is not None else np.inf)
        xp, val, it = _penalty_scan(prob, s, lim, r0)
        if xp is not None and _ratio(prob, xp) >= lim * (1 - 1e-9) and val < best_val:
            best = xp
        return best, "solved (circle vs penalty branch)", it0 + itc + it
    raise ValueError(f"{name} has no convex path")


def _ratio(prob: FrameProblem, x):
    return float(shear_ratio(*prob.glenoid_force(x[:prob.m])))


# ---------------------------------------------------------------- nonlinear path (SLSQP)

def _nonlinear_problem(prob: FrameProblem, s: Stability, branch: str):
    """(objective, gradient, constraints) of SLSQP for a formulation (``branch`` picks the
    conditional penalty's side)."""
    P, nres = _cost(prob, s)
    m = prob.m
    eps = 1e-6 * max(prob.fmax.max(), 1.0)

    def cv(x):
        return prob.glenoid_force(x[:m])

    def lift(gc, gv):
        """Gradient in x from gradients in c (scalar) and v (d,)."""
        return np.concatenate([gc * prob.Cc + gv @ prob.V, np.zeros(nres)])

    penalty = branch in ("planar", "curve", "conditional-penalty")

    def fun(x):
        val = _muscle_cost(x, P)
        if penalty:
            c, v = cv(x)
            q = (v @ v) / (c * c)
            val += s.u * (curve_tan2(np.sqrt(q), s)[0] if branch == "curve" else q)
        return val

    def jac(x):
        g = P * x
        if penalty:
            c, v = cv(x)
            q = (v @ v) / (c * c)
            if branch == "curve":
                gr = curve_tan2(np.sqrt(q), s)[1]       # d(tan^2)/dr / r
                g = g + s.u * lift(-gr * q / c, gr * v / (c * c))
            else:
                g = g + s.u * lift(-2 * q / c, 2 * v / (c * c))
        return g

    A_eq = np.hstack([prob.W, np.eye(prob.k)[:, :nres]])
    cons = [{"type": "eq", "fun": lambda x: A_eq @ x - prob.Q, "jac": lambda x: A_eq},
            {"type": "ineq", "fun": lambda x: np.atleast_1d(cv(x)[0] - eps),
             "jac": lambda x: lift(1.0, 0 * prob.v0)[None]}]
    if branch == "point":
        cons.append({"type": "eq", "fun": lambda x: cv(x)[1],
                     "jac": lambda x: np.hstack([prob.V, np.zeros((prob.V.shape[0], nres))])})
    elif branch in ("circle", "conditional-penalty"):
        lim = s.circle_limit * s.scale
        sign = 1.0 if branch == "circle" else -1.0      # inside, or outside, the circle

        def f_circ(x):
            c, v = cv(x)
            return np.atleast_1d(sign * (lim * lim * c * c - v @ v))

        def j_circ(x):
            c, v = cv(x)
            return sign * lift(2 * lim * lim * c, -2 * v)[None]
        cons.append({"type": "ineq", "fun": f_circ, "jac": j_circ})
    elif branch == "ellipse":
        ax = np.array([s.ellipse_si, s.ellipse_ap])[:prob.V.shape[0]] * s.scale

        def f_ell(x):
            c, v = cv(x)
            return np.atleast_1d(c * c - ((v / ax) ** 2).sum())

        cons.append({"type": "ineq", "fun": f_ell, "jac": lambda x: lift(2 * cv(x)[0], -2 * cv(x)[1] / ax**2)[None]})
    elif branch == "polynomial":
        def f_pol(x):
            c, v = cv(x)
            L = polynomial_limit(direction_angle_deg(v))[0] * s.scale
            return np.atleast_1d(L * L * c * c - v @ v)

        def j_pol(x):
            c, v = cv(x)
            L, dL = polynomial_limit(direction_angle_deg(v))
            L, dL = L * s.scale, dL * s.scale * 180.0 / np.pi     # per radian
            n2 = v @ v
            if len(v) > 1 and n2 > 0:
                dbeta = np.array([-v[1], v[0]]) / n2
            else:
                dbeta = np.zeros_like(v)
            return lift(2 * L * L * c, 2 * L * dL * c * c * dbeta - 2 * v)[None]
        cons.append({"type": "ineq", "fun": f_pol, "jac": j_pol})
    return fun, jac, cons


def _scaled(fun, jac, cons, S, cscale):
    """The problem in x = S y (activations instead of newtons), constraints divided by
    their natural sizes: SLSQP is sensitive to scaling."""
    out = []
    for c, k in zip(cons, cscale):
        out.append({"type": c["type"], "fun": (lambda y, c=c, k=k: c["fun"](S * y) / k),
                    "jac": (lambda y, c=c, k=k: c["jac"](S * y) * S[None, :] / k)})
    return (lambda y: fun(S * y)), (lambda y: jac(S * y) * S), out


def solve_nonlinear(prob: FrameProblem, s: Stability, starts) -> tuple[np.ndarray | None, str, int]:
    """Best SLSQP solution over the given starting points (feasible ones only)."""
    _, nres = _cost(prob, s)
    S = np.concatenate([prob.fmax, np.ones(nres)])
    lo = np.concatenate([np.zeros(prob.m), np.full(nres, -np.inf)])
    hi = np.concatenate([np.ones(prob.m), np.full(nres, np.inf)])
    bounds = [(0.0, 1.0)] * prob.m + [(None, None)] * nres
    fsum = float(prob.fmax.sum())
    branches = ["circle", "conditional-penalty"] if s.name == "conditional" else [s.name]
    best, best_val, msg, iters = None, np.inf, "no start converged", 0
    for branch in branches:
        fun, jac, cons = _nonlinear_problem(prob, s, branch)
        # sizes: equilibrium in N m, compression in N, quadratic constraints in N^2
        cscale = [max(1.0, np.abs(prob.Q).max()), fsum] + [fsum if branch == "point" else fsum**2] * (len(cons) - 2)
        f_s, j_s, c_s = _scaled(fun, jac, cons, S, cscale)
        for x0 in starts:
            if x0 is None:
                continue
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                r = minimize(f_s, np.clip(x0 / S, lo, hi), jac=j_s, bounds=bounds, constraints=c_s,
                             method="SLSQP", options={"maxiter": 500, "ftol": 1e-12})
            iters += int(r.nit)
            feasible = all(np.all(np.abs(c["fun"](r.x)) < 1e-7) if c["type"] == "eq"
                           else np.all(c["fun"](r.x) > -1e-7) for c in c_s)
            if r.success and feasible and r.fun < best_val:
                best, best_val, msg = S * r.x, r.fun, "solved (SLSQP)"
            elif best is None:
                msg = f"SLSQP: {r.message}"
    return best, msg, iters


# ---------------------------------------------------------------- one frame

def objective(prob: FrameProblem, s: Stability, x) -> float:
    """The full cost of x under the formulation (for comparing paths)."""
    P, _ = _cost(prob, s)
    val = _muscle_cost(x, P)
    r = _ratio(prob, x)
    # the conditional penalty's jump at r_sc = limit: the perimeter itself counts as inside
    # (the infimum over r_sc < limit), to within the solvers' tolerance
    if s.name in ("planar", "curve") or (s.name == "conditional" and r > s.circle_limit * s.scale * (1 + 1e-6)):
        val += s.u * (curve_tan2(r, s)[0] if s.name == "curve" else r * r)
    return val


def solve_frame(prob: FrameProblem, s: Stability, previous=None, path: str = "auto",
                two_d: bool = False) -> StabilityFrame:
    """One frame. ``path``: 'convex', 'nonlinear' or 'auto' (convex where it exists)."""
    t0 = time.perf_counter()
    has_convex = s.name in CONVEX_PATH or (s.name == "polynomial" and two_d)
    if path == "convex" and not has_convex:
        raise ValueError(f"{s.name} has no convex path")
    if path in ("convex", "auto") and has_convex:
        x, status, it = solve_convex(prob, s, two_d)
        used = "convex"
    else:
        # warm start from the previous frame; without one (or if it fails), from the
        # formulation's convex neighbours (the polynomial's: the largest circle inside it)
        x, status, it = (None, "", 0) if previous is None else solve_nonlinear(prob, s, [previous])
        if x is None:
            neighbours = {"polynomial": [s.replace(name="circle", circle_limit=POLYNOMIAL_MIN)],
                          "curve": [s.replace(name="none"), s.replace(name="point")]}.get(
                              s.name, [s.replace(name="none")])
            x, status, it2 = solve_nonlinear(prob, s, [solve_convex(prob, nb)[0] for nb in neighbours])
            it += it2
        used = "nonlinear"
    elapsed = time.perf_counter() - t0
    m = prob.m
    if x is None:
        nan = np.full(m, np.nan)
        return StabilityFrame(np.full(m + prob.k, np.nan), nan, np.full(prob.k, np.nan), False,
                              f"infeasible or unsolved: {status}", np.nan, np.nan,
                              np.full(prob.V.shape[0], np.nan), elapsed, used, it)
    F = x[:m]
    c, v = prob.glenoid_force(F)
    return StabilityFrame(x, F, x[m:], True, status, objective(prob, s, x), float(c), v, elapsed, used, it)


def frame_columns(frames, forces) -> dict:
    """The recruitment outputs every model reports: success, reserves, rotator-cuff share,
    r_sc, direction on the glenoid plane, whether it lies inside each published perimeter
    (scale 1), solve time."""
    comp = np.array([f.compression for f in frames])
    shear = np.array([f.shear for f in frames])
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = shear / comp[:, None]
        cuff = forces[:, [MUSCLES.index(m) for m in ("SS", "SC", "IS")]].sum(1) / forces.sum(1)
    out = {"success": np.array([float(f.success) for f in frames]),
           "reserve_Nm": np.array([np.linalg.norm(f.reserves) for f in frames]),
           "rotator_cuff_share": cuff,
           "r_sc": np.array([f.r_sc for f in frames]),
           "direction_si": direction[:, 0]}
    if shear.shape[1] > 1:
        out["direction_ap"] = direction[:, 1]
    for name in PERIMETERS:
        out[f"inside_{name}"] = np.where(np.isnan(comp), np.nan,
                                         inside(name, np.nan_to_num(shear), np.nan_to_num(comp),
                                                Stability())).astype(float)
    out["solve_ms"] = np.array([1e3 * f.solve_s for f in frames])
    return out
