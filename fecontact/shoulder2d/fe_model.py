"""The 2D finite-element shoulder model of Terrier et al. 2008, composed from the
kernel: the humerus as a rigid body, the MD and SS as truss chains wrapping on rigid
circles riding on the humerus, the MD force captor and connector, the ratio element, the
loads, and (articular contact) the cartilage layer against the rigid head.

Control: the glenohumeral angle is prescribed exactly (theta = alpha_gh) and the MD
connector's tension is the unknown that produces it; the connector's length, the muscle
shortening, is an output.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..core.muscles import MUSCLES
from ..fe.actuators import TensionConnector
from ..fe.assembly import DofMap, System
from ..fe.loads import AdaptiveStabilization, GroundSpring, PointLoad
from ..fe.points import PointSet
from ..fe.ratio_element import RatioElement
from ..fe.solver import LoadPath, MarchOptions, NewtonOptions, StepRecord, march, newton
from ..fe.wrapping_cable import WrappingConnector
from ..result import Result
from .cartilage import CartilageLayer
from .fe_parameters import FEParameters
from .fe_parts import ORIGIN, AnalyticCable, Chain, HeadRelease, standard_parts
from .parameters import ShoulderParameters

MOMENT_LENGTH_MM = 100.0          # moments divided by this in the convergence test
SLACK_TENSION_N = 5.0             # below this MD tension a failed step is retried stabilised
LIMIT_INCREMENT_DEG = 1.0        # a failed step this small from a state at a glenoid rim ends the march
SEED_MIN_DEG = 10.0               # the free head is released into contact at this angle or above
RELEASE_STIFFNESS_N_PER_MM = (1e4, 3e3, 1e3, 3e2, 1e2, 30.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.0)
SEAT_BULK_RATIO = 50.0            # K / mu of the layer the head is released into (nu 0.49)
BULK_STEP = 3.0                   # the largest factor on K per continuation step beyond it


@dataclass(frozen=True)
class FEStep:
    """The load step every component reads: total abduction and its two parts (rad)."""

    alpha_deg: float
    alpha_gh: float
    alpha_st: float
    anchor: np.ndarray | None = None          # point positions for adaptive stabilisation
    stabilization_N_per_mm: float = 0.0
    release_anchor: np.ndarray | None = None  # point positions holding the head while released
    release_N_per_mm: float = 0.0


class ShoulderFE:
    """The finite-element shoulder, built from parts (see ``fe_parts``).

    Parameters
    ----------
    params : ShoulderParameters
        Geometry, ratios and loads (mm, N).
    fe : FEParameters, optional
        Finite-element settings.
    head : {'pinned', 'free'}
        'pinned': ball-socket (BS); 'free': articular contact (AC) with a cartilage layer.
    cartilage : CartilageLayer, optional
        The layer of the free head (default: generated from ``fe``).
    ratio_schedule : callable, optional
        alpha_deg -> the six ratios r_K (MUSCLES order, r_MD = 1) at that total abduction,
        replacing the constant ratios of ``params`` (a muscle whose ratio is zero
        everywhere should be made deficient).
    parts : sequence of Part, optional
        Extra parts (ligaments, capsules, other loads), built after the standard ones.
    """

    # handles the standard parts register (see fe_parts)
    connector: TensionConnector | WrappingConnector
    tension_dof: int
    md_chain: Chain | AnalyticCable
    ss_chain: Chain | AnalyticCable | None
    uel: RatioElement
    stabilization: GroundSpring | None
    adaptive: AdaptiveStabilization
    loads: PointLoad
    cartilage: CartilageLayer | None
    no_equilibrium_below: float | None = None

    def __init__(self, params: ShoulderParameters, fe: FEParameters | None = None,
                 head: str = "pinned", cartilage=None, ratio_schedule=None, parts=()):
        if head not in ("pinned", "free"):
            raise ValueError(f"head must be 'pinned' or 'free', not {head!r}")
        self.params, self.fe, self.head = params, fe or FEParameters(), head
        self.dofmap, self.pointset = DofMap(), PointSet()
        self.humerus = self.dofmap.add("humerus", 3)
        self.centre = self.pointset.add_rigid(ORIGIN, ORIGIN, self.humerus)
        # handles the parts register for one another and for the outputs
        self.nodes: dict[str, int] = {}
        self.insertion_pts: dict[str, int] = {}
        self.origin_pts: dict[str, int] = {}
        self.free_cable: list[int] = []
        self.cable_anchors: list = []
        self.cartilage = None
        self.parts = standard_parts(ratio_schedule)
        if head == "free":
            self.cartilage = cartilage or CartilageLayer.default(self.fe)
            self.parts += [self.cartilage, HeadRelease()]
        self.parts += list(parts)
        components = [c for part in self.parts for c in part.build(self)]
        self.system = System(self.dofmap, self.pointset, components, fixed=self._fixed_dofs(),
                             weights=self._residual_weights(), solver=self.fe.linear_solver)
        self.u0 = np.zeros(self.dofmap.size)

    def _fixed_dofs(self) -> list[int]:
        fixed = list(self.humerus[:2]) if self.head == "pinned" else []
        for part in self.parts:
            fixed += list(getattr(part, "fixed_dofs", ()))
        return fixed

    def _residual_weights(self) -> np.ndarray:
        w = np.ones(self.dofmap.size)
        w[self.humerus[2]] = 1.0 / MOMENT_LENGTH_MM
        return w

    # -- solving --------------------------------------------------------------------------
    @property
    def tolerance_N(self) -> float:
        """The Newton residual tolerance: ``newton_rtol`` of the applied loads, at least
        ``newton_atol_N``."""
        loads = self.params.arm_weight_N + self.params.hand_weight_N
        return max(self.fe.newton_atol_N, self.fe.newton_rtol * loads)

    def step(self, alpha_deg: float) -> FEStep:
        gh, st = self.params.split_abduction(alpha_deg)
        return FEStep(float(alpha_deg), float(np.radians(gh)), float(np.radians(st)))

    def stabilized_step(self, alpha_deg: float, u_anchor) -> FEStep | None:
        """The step with springs anchoring the cable nodes at their positions in
        ``u_anchor`` (the predicted state; ``adaptive_stabilization_N_per_mm``): the retry
        for slack cables. None (no retry) where the MD carries tension: then a failure is
        not the slack-cable singularity and stabilising would only cost iterations."""
        if abs(u_anchor[self.tension_dof]) > SLACK_TENSION_N:
            return None
        s = self.step(alpha_deg)
        return FEStep(s.alpha_deg, s.alpha_gh, s.alpha_st, self.pointset.positions(u_anchor),
                      self.fe.adaptive_stabilization_N_per_mm)

    def outputs(self, u, alpha_deg: float, step: FEStep | None = None, residual=None) -> dict:
        """Result-table values (and diagnostics) of a converged state, with every part's;
        ``residual``: the residual at ``u`` if known (its pin rows are the ball-socket's
        joint force)."""
        step = step or self.step(alpha_deg)
        st = self.system.state(u, step)
        f_md = self.uel.reference_force(st)
        forces = np.concatenate([[f_md], self.uel.pair_forces(st)])
        hum = self.humerus
        if self.cartilage is None:
            r = self.system.residual(u, step) if residual is None else residual
            f_gh = r[hum[:2]]                                        # the pin's reaction
        else:
            f_gh = self.cartilage.head_force(st)
        out = {"alpha_deg": alpha_deg, "alpha_gh_deg": np.degrees(step.alpha_gh),
               "alpha_st_deg": np.degrees(step.alpha_st), "F_GH": f_gh, "forces": forces,
               "head_x_mm": u[hum[0]], "head_y_mm": u[hum[1]], "translation_mm": u[hum[1]]}
        for part in self.parts:
            if hasattr(part, "outputs"):
                out.update(part.outputs(self, st))
        return out

    def sweep(self, alpha_deg, on_step=None) -> FESweep:
        """Solve at every angle of ``alpha_deg`` (degrees, in the given order), starting
        from the stress-free state at 0 degrees. Stops at the first angle that cannot be
        solved; every converged angle is kept. With a free head, see ``sweep_free``."""
        if self.head == "free":
            result = self.sweep_free(np.asarray(alpha_deg, dtype=float), on_step)
        else:
            result = self._march_sweep(np.asarray(alpha_deg, dtype=float), self.system, self.u0, 0.0, on_step)
        result.body_weight_N = self.params.body_weight_N
        return result

    def _march_sweep(self, alpha_deg, system, u0, start, on_step=None, check=True) -> FESweep:
        fe = self.fe
        opts = NewtonOptions(atol=self.tolerance_N, max_iter=fe.newton_max_iter)
        march_opts = MarchOptions(min_fraction=0.0, min_increment=fe.min_increment_deg, first_increment=0.25,
                                  limit_increment=LIMIT_INCREMENT_DEG)
        t0 = time.perf_counter()
        rows = []

        def record(rec: StepRecord):
            out = self.outputs(rec.x, rec.target, rec.step, rec.fun)
            out.update(iterations=rec.nit, increments=rec.increments, converged=True)
            rows.append(out)
            if on_step:
                on_step(out)

        path = LoadPath(alpha_deg, step=self.step, check=self.check if check else None,
                        limit=self.limit if check else None, stabilized=self.stabilized_step, start=start)
        res = march(system, path, u0, opts, march_opts, on_step=record)
        return _fe_sweep(rows, res.success, res.message, res.failed_at, res.nit + res.wasted_iterations,
                       time.perf_counter() - t0, [r.x for r in res.steps])

    def sweep_free(self, alpha_deg, on_step=None) -> FESweep:
        """Articular contact. The stress-free start (head at O, muscles slack) is no
        equilibrium for a free head, so: solve with the head pinned up to a seed angle (the
        first requested angle of at least ``SEED_MIN_DEG``), release it into contact there,
        then march up through the larger requested angles and down through the smaller ones.
        Where no equilibrium with the head in the socket exists (low angles: the arm's
        weight pulls the head over the inferior rim) the downward march stops and says so;
        every converged angle is kept."""
        t0 = time.perf_counter()
        self.no_equilibrium_below = None
        sorted_a = alpha_deg[np.argsort(alpha_deg, kind="stable")]
        above = sorted_a[sorted_a >= SEED_MIN_DEG]
        seed = float(above[0]) if above.size else float(sorted_a[-1])
        u, its, failure = self._seat_head(seed)
        if failure:
            return _fe_sweep([], False, failure, seed, its, time.perf_counter() - t0)
        up = self._march_sweep(sorted_a[sorted_a >= seed], self.system, u, seed)
        rows, states, its = list(up.rows), list(up.states), its + up.nit
        success, failed = up.success, up.failed_at
        messages = [] if up.success else [f"upward from {seed:g} deg: {up.message}"]
        below = sorted_a[sorted_a < seed][::-1]
        if below.size and up.rows:
            down = self._march_sweep(below, self.system, up.states[0], seed)
            rows, states, its = rows + down.rows, states + down.states, its + down.nit
            if not down.success:
                success, failed = False, down.failed_at if failed is None else failed
                lowest = down.rows[-1]["alpha_deg"] if down.rows else seed
                messages.append(f"no equilibrium with the head in the socket below {lowest:g} deg "
                                f"(stopped at {down.failed_at:g} deg: {down.message}); the arm's weight "
                                "pulls the head over the inferior rim where no passive structure holds it")
                self.no_equilibrium_below = lowest
        # back to the requested order
        pos = {float(a): k for k, a in enumerate(alpha_deg)}
        ranked = sorted(zip(rows, states), key=lambda rs: pos.get(float(rs[0]["alpha_deg"]), 0))
        rows, states = [r for r, _ in ranked], [s for _, s in ranked]
        return _fe_sweep(rows, success, "; ".join(messages) if not success else "all targets converged",
                         failed, its, time.perf_counter() - t0, states)

    def _seat_head(self, seed: float):
        """Solve the ball-socket model up to ``seed`` deg, then release the head into
        contact: a spring holds it at the pin while the contact takes over (the head is
        moved against F_GH just past its nearest articular node, then the spring softens).
        A layer stiffer in bulk than ``SEAT_BULK_RATIO`` times its shear modulus (nu above
        0.49) is seated at that ratio and then brought to its own bulk modulus by
        continuation, a factor of at most ``BULK_STEP`` per solve: released directly, the
        nearly incompressible layer's contact does not settle (nu = 0.4999).
        Returns (state, Newton iterations, None) or (None, iterations, why it failed)."""
        pinned = System(self.dofmap, self.pointset, self.system.components,
                        fixed=np.concatenate([self.system.fixed, self.humerus[:2]]), weights=self.system.weights,
                        solver=self.fe.linear_solver)
        pre = self._march_sweep(np.array([seed]), pinned, self.u0, 0.0, check=False)
        if not pre.success:
            return None, pre.nit, f"the ball-socket start at {seed:g} deg failed: {pre.message}"
        layer = self.cartilage
        assert layer is not None                              # a free head has its layer
        target = layer.material.bulk_modulus
        seat = min(target, SEAT_BULK_RATIO * 2.0 * layer.material.c10)
        layer.set_bulk_modulus(seat)
        try:
            u, its, failure = self._release(pinned, pre.states[-1].copy(), seed)
            if failure is None and target > seat:
                u, more, failure = self._stiffen(u, seed, seat, target)
                its += more
        finally:
            layer.set_bulk_modulus(target)
        return u, pre.nit + its, failure

    def _release_options(self) -> NewtonOptions:
        # the contact is taking over from the spring: a careful line search, more patience
        return NewtonOptions(atol=self.tolerance_N, max_iter=max(60, self.fe.newton_max_iter),
                             accept_growth=10.0, stall_iterations=30)

    def _release(self, pinned: System, u, seed: float):
        """From the pinned state ``u`` at ``seed`` deg, the head released into contact."""
        base = self.step(seed)
        assert self.cartilage is not None
        f_gh = pinned.residual(u, base)[self.humerus[:2]]      # the pin's reaction
        gaps = self.cartilage.contact.gaps(self.system.state(u, base))
        anchor = self.pointset.positions(u)
        u[self.humerus[:2]] += -np.asarray(f_gh) / np.linalg.norm(f_gh) * (max(gaps.min(), 0.0) + 1e-6)
        return self._solve_in_turn(u, (
            (FEStep(base.alpha_deg, base.alpha_gh, base.alpha_st, release_anchor=anchor, release_N_per_mm=k),
             f"releasing the head into contact at {seed:g} deg (holding spring {k:g} N/mm)")
            for k in RELEASE_STIFFNESS_N_PER_MM))

    def _stiffen(self, u, seed: float, start: float, target: float):
        """The seated state carried from bulk modulus ``start`` to ``target`` (MPa)."""
        assert self.cartilage is not None
        layer = self.cartilage
        steps = int(np.ceil(np.log(target / start) / np.log(BULK_STEP)))

        def stages():
            for k in np.geomspace(start, target, steps + 1)[1:]:
                layer.set_bulk_modulus(float(k))
                yield self.step(seed), f"stiffening the seated layer to K = {k:.4g} MPa at {seed:g} deg"

        return self._solve_in_turn(u, stages())

    def _solve_in_turn(self, u, stages):
        """Newton on each stage in turn from the last solution; ``stages`` yields (step, what
        it does). Returns (state, iterations, None) or (None, iterations, why it failed)."""
        its = 0
        for step, what in stages:
            res = newton(self.system, u, step, self._release_options())
            its += res.nit
            if not res.success:
                return None, its, f"{what} failed: {res.message}"
            u = res.x
        return u, its, None

    def limit(self, u, alpha_deg) -> str | None:
        """A known limit at a converged state: the contact has reached a glenoid rim."""
        if self.cartilage is not None:
            return self.cartilage.rim_limit(self.system.state(u, self.step(alpha_deg)))
        return None

    def check(self, u, alpha_deg) -> str | None:
        """Why a converged state is not an equilibrium in the socket (None if it is)."""
        if self.cartilage is not None:
            return self.cartilage.check(self.system.state(u, self.step(alpha_deg)))
        return None


@dataclass
class FESweep(Result):
    """A finite-element sweep: the converged ``rows`` (dicts of outputs), the angle it
    failed at, the converged states; ``message`` says where and why it stopped, ``nit``
    counts every Newton iteration, ``timings["solve"]`` the wall time."""

    rows: list = field(default_factory=list)
    failed_at: float | None = None
    states: list = field(repr=False, default_factory=list)
    body_weight_N: float = 750.0

    @property
    def wall_s(self) -> float:
        return self.timings.get("solve", 0.0)

    def table(self, body_weight_N: float | None = None, requested=None) -> dict:
        """The result-table columns (plus FE columns) as arrays; with ``requested``
        angles, one row per requested angle, NaN and converged = 0 where none converged."""
        from ..core.joint_force import gh_columns

        body_weight_N = self.body_weight_N if body_weight_N is None else body_weight_N
        if not self.rows:
            return {}
        if requested is not None:
            return _fill_requested(self.table(body_weight_N), requested)
        col = lambda k: np.array([r[k] for r in self.rows])  # noqa: E731
        t = {"alpha_deg": col("alpha_deg"), "alpha_gh_deg": col("alpha_gh_deg"),
             "alpha_st_deg": col("alpha_st_deg")}
        forces = col("forces")
        t.update({f"F_{m}_N": forces[:, k] for k, m in enumerate(MUSCLES)})
        t.update(gh_columns(col("F_GH"), body_weight_N))
        for k in ("head_x_mm", "head_y_mm", "translation_mm", "iterations", "converged",
                  "max_pressure_MPa", "contact_width_mm", "md_length_mm",
                  "stabilization_max_N", "adaptive_stabilization_max_N", "increments"):
            if k in self.rows[0]:
                t[k] = col(k)
        return t


def _fe_sweep(rows, success: bool, message: str, failed_at, nit: int, wall_s: float, states=()) -> FESweep:
    return FESweep(success=success, message=message, nit=nit, timings={"solve": wall_s}, rows=list(rows),
                   failed_at=failed_at, states=list(states))


def _fill_requested(table: dict, requested) -> dict:
    requested = np.asarray(requested, dtype=float)
    got = {float(a): k for k, a in enumerate(table["alpha_deg"])}
    out = {}
    for key, col in table.items():
        full = np.full((len(requested),) + col.shape[1:], np.nan)
        for i, a in enumerate(requested):
            if float(a) in got:
                full[i] = col[got[float(a)]]
        out[key] = full
    out["alpha_deg"] = requested
    out["converged"] = np.array([float(a) in got for a in requested], dtype=float)
    out["iterations"] = np.nan_to_num(out["iterations"], nan=0.0)
    return out
