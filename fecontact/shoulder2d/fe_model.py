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

from ..core.geometry import rotate, unit
from ..core.muscles import MUSCLES
from ..errors import InputError
from ..fe.actuators import PrescribedAngle, TensionConnector
from ..fe.assembly import DofMap, System
from ..fe.contact import CircleContact
from ..fe.loads import AdaptiveStabilization, GroundSpring, PointLoad
from ..fe.points import PointSet
from ..fe.ratio_element import RatioElement
from ..fe.solver import LoadPath, MarchOptions, NewtonOptions, StepRecord, march, newton
from ..fe.truss import Truss
from ..result import Result
from .cable_paths import path_length, wrapped_path
from .fe_parameters import FEParameters
from .loads import gravity_direction
from .parameters import ShoulderParameters

MOMENT_LENGTH_MM = 100.0          # moments divided by this in the convergence test
SLACK_TENSION_N = 5.0             # below this MD tension a failed step is retried stabilised
SEED_MIN_DEG = 10.0               # the free head is released into contact at this angle or above
RELEASE_STIFFNESS_N_PER_MM = (1e4, 3e3, 1e3, 3e2, 1e2, 30.0, 10.0, 3.0, 1.0, 0.3, 0.1, 0.0)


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


@dataclass
class Chain:
    """A cable chain: its point ids (first one fixed or rigid), trusses and contact."""

    points: np.ndarray
    trusses: Truss
    contact: CircleContact


class ShoulderFE:
    """Builds the coupled system. ``head``: 'pinned' (ball-socket, BS) or 'free'
    (articular contact, AC: needs ``cartilage``, see models.contact_case).
    ``ratio_schedule``: optional callable alpha_deg -> the six ratios r_K (MUSCLES order,
    r_MD = 1) at that total abduction, replacing the constant ratios of ``params`` in the
    ratio element (a muscle whose ratio is zero everywhere should be made deficient)."""

    def __init__(self, params: ShoulderParameters, fe: FEParameters | None = None,
                 head: str = "pinned", cartilage=None, ratio_schedule=None):
        self.params, self.fe, self.head = params, fe or FEParameters(), head
        fe = self.fe
        dm, ps = DofMap(), PointSet()
        self.dofmap, self.pointset = dm, ps
        hum = dm.add("humerus", 3)
        self.humerus = hum
        ref = np.zeros(2)
        centre = ps.add_rigid(ref, ref, hum)
        self.centre = centre
        comps = []
        m = params.muscles

        # ---- middle deltoid: origin -> chain over R_MD -> node 2 -> captor -> node 1 -> connector
        md = m["MD"]
        md_nodes = self._chain_nodes("MD", md.origin_mm, md.insertion_mm, md.wrap_radius_mm,
                                     md.wrap_sense, fe.md_overhang_mm, fe.cable_element_mm)
        free_md = dm.add("md_chain", 2 * (len(md_nodes) - 1))
        md_origin = ps.add_fixed(md.origin_mm)
        md_pts = [md_origin] + [ps.add_node(p, free_md[2 * k], free_md[2 * k + 1])
                                for k, p in enumerate(md_nodes[1:])]
        node2 = md_pts[-1]
        along = unit(np.asarray(md.insertion_mm) - md_nodes[-1])
        n1 = dm.add("md_node1", 2)
        node1 = ps.add_node(md_nodes[-1] + fe.captor_length_mm * along, n1[0], n1[1])
        md_ins = ps.add_rigid(md.insertion_mm, ref, hum)
        tension = dm.add("md_tension", 1)[0]
        self.tension_dof = tension
        self.connector = TensionConnector(node1, md_ins, tension)
        comps.append(self.connector)
        k_cable = fe.cable_EA_N / fe.cable_element_mm
        self.md_chain = self._chain(dm, md_pts, md_nodes, md.wrap_radius_mm, "md_contact", k_cable,
                                    extra=[node1])
        comps += [self.md_chain.trusses, self.md_chain.contact]

        # ---- supraspinatus: insertion -> chain over R_SS -> node 7, pulled towards node 8
        ss = m["SS"]
        ss_ins = ps.add_rigid(ss.insertion_mm, ref, hum)
        node8 = ps.add_fixed(ss.origin_mm)
        if ss.ratio > 0.0:
            ss_nodes = self._chain_nodes("SS", ss.insertion_mm, ss.origin_mm, ss.wrap_radius_mm,
                                         -ss.wrap_sense, fe.ss_overhang_mm, fe.cable_element_mm)
            free_ss = dm.add("ss_chain", 2 * (len(ss_nodes) - 1))
            ss_pts = [ss_ins] + [ps.add_node(p, free_ss[2 * k], free_ss[2 * k + 1])
                                 for k, p in enumerate(ss_nodes[1:])]
            node7 = ss_pts[-1]
            self.ss_chain = self._chain(dm, ss_pts, ss_nodes, ss.wrap_radius_mm, "ss_contact", k_cable,
                                        skip_first=True)
            comps += [self.ss_chain.trusses, self.ss_chain.contact]
        else:
            # a deficient SS carries no force: no chain (it would be a slack, singular cable)
            ss_nodes, ss_pts, node7, self.ss_chain = np.zeros((1, 2)), [ss_ins], ss_ins, None

        # ---- the ratio element: captor 1-2 and the other five pairs
        pairs = []
        self.insertion_pts, self.origin_pts = {"MD": md_ins, "SS": ss_ins}, {"MD": md_origin, "SS": node8}
        for name in MUSCLES[1:]:
            if name == "SS":
                pairs.append((node7, node8))
                continue
            ins = ps.add_rigid(m[name].insertion_mm, ref, hum)
            org = ps.add_fixed(m[name].origin_mm)
            self.insertion_pts[name], self.origin_pts[name] = ins, org
            pairs.append((ins, org))
        self.uel = RatioElement((node1, node2), pairs, fe.captor_stiffness_N_per_mm,
                                fe.captor_length_mm,
                                params.ratios[1:] if ratio_schedule is None
                                else (lambda step: np.asarray(ratio_schedule(step.alpha_deg))[1:]))
        comps.append(self.uel)
        self.nodes = {"node1": node1, "node2": node2, "node7": node7, "node8": node8}

        # ---- weak springs on the free cable nodes (zero-tension start)
        free_cable = md_pts[1:] + [node1] + ss_pts[1:]
        if fe.cable_stabilization_N_per_mm > 0:
            anchors = np.concatenate([md_nodes[1:], [md_nodes[-1] + fe.captor_length_mm * along],
                                      ss_nodes[1:]])
            self.stabilization = GroundSpring(free_cable, anchors, fe.cable_stabilization_N_per_mm)
            comps.append(self.stabilization)
        else:
            self.stabilization = None
        self.adaptive = AdaptiveStabilization(free_cable)
        comps.append(self.adaptive)

        # ---- loads: arm weight and hand load on the humeral axis, gravity turned by -alpha_st
        arm = ps.add_rigid((0.0, -params.arm_com_mm), ref, hum)
        hand = ps.add_rigid((0.0, -params.hand_distance_mm), ref, hum)
        weights = np.array([params.arm_weight_N, params.hand_weight_N])

        def gravity(step: FEStep):
            return weights[:, None] * gravity_direction(step.alpha_st)[None, :]

        self.loads = PointLoad([arm, hand], gravity)
        comps.append(self.loads)
        comps.append(PrescribedAngle(tension, hum[2], lambda step: step.alpha_gh))

        # ---- articular contact: the cartilage and its contact with the head
        self.cartilage = None
        if head == "free":
            from .cartilage import CartilageLayer

            cartilage = cartilage or CartilageLayer.default(fe)
            self.cartilage = cartilage.attach(dm, ps, centre, fe)
            comps += self.cartilage.components
            # a spring that holds the head while it is released into contact (off otherwise)
            comps.append(AdaptiveStabilization([centre], "release_anchor", "release_N_per_mm"))
        elif head != "pinned":
            raise ValueError(f"head must be 'pinned' or 'free', not {head!r}")

        weights_vec = np.ones(dm.size)
        weights_vec[hum[2]] = 1.0 / MOMENT_LENGTH_MM
        fixed = list(hum[:2]) if head == "pinned" else []
        if self.cartilage is not None:
            fixed += list(self.cartilage.fixed_dofs)
        self.system = System(dm, ps, comps, fixed=fixed, weights=weights_vec)
        self.u0 = np.zeros(dm.size)

    # -- construction helpers ---------------------------------------------------------------
    def _chain_nodes(self, name, start, end, radius, sense, overhang, element):
        """Chain nodes from ``start`` over the circle, ``overhang`` past the tangent point on
        the ``end`` side; checks that the chain never reaches its far end over the sweep."""
        if radius is None:
            raise InputError(f"muscles.{name}.wrap_radius_mm", "the finite-element model needs the "
                             f"{name} wrap circle (a positive radius)")
        start, end = np.asarray(start, float), np.asarray(end, float)
        total = path_length(start, end, radius, sense)
        length = total - np.sqrt(max(end @ end - radius**2, 0.0)) + overhang
        gh_max = np.radians(180.0 * self.params.rhythm / (1.0 + self.params.rhythm))
        turns = np.linspace(0.0, gh_max, 181)
        # the humerus carries the MD insertion (chain end side) and the SS insertion (start)
        shortest = min(path_length(start, rotate(end, a), radius, sense) if name == "MD"
                       else path_length(rotate(start, a), end, radius, sense) for a in turns)
        spare = shortest - length - (self.fe.captor_length_mm if name == "MD" else 0.0)
        if spare < 2.0:
            raise InputError(f"fe.{name.lower()}_overhang_mm", f"{overhang:g} mm leaves the {name} chain "
                             f"{spare:.3g} mm from its end during abduction; allowed: at most "
                             f"{max(overhang + spare - 2.0, 0.0):.3g} mm")
        return wrapped_path(start, end, radius, sense, length, element)

    def _chain(self, dm, pts, nodes, radius, block, k_cable, extra=(), skip_first=False):
        rest = np.linalg.norm(np.diff(nodes, axis=0), axis=1)
        trusses = Truss(pts[:-1], pts[1:], rest, self.fe.cable_EA_N)
        contact_pts = list(pts[1:] if skip_first else pts) + list(extra)
        mult = dm.add(block, len(contact_pts))
        contact = CircleContact(contact_pts, self.centre, radius, mult, complementarity_scale=1.0)
        return Chain(np.asarray(pts), trusses, contact)

    # -- solving --------------------------------------------------------------------------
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

    def outputs(self, u, alpha_deg: float, step: FEStep | None = None) -> dict:
        """Result-table values (and diagnostics) of a converged state."""
        step = step or self.step(alpha_deg)
        st = self.system.state(u, step)
        f_md = self.uel.captor_force(st.x)
        forces = np.concatenate([[f_md], self.uel.pair_forces(st)])
        hum = self.humerus
        if self.cartilage is None:
            f_gh = self.system.residual(u, step)[hum[:2]]           # the pin's reaction
        else:
            f_gh = self.cartilage.head_force(st)
        out = {"alpha_deg": alpha_deg, "alpha_gh_deg": np.degrees(step.alpha_gh),
               "alpha_st_deg": np.degrees(step.alpha_st), "F_GH": f_gh, "forces": forces,
               "head_x_mm": u[hum[0]], "head_y_mm": u[hum[1]], "translation_mm": u[hum[1]],
               "md_connector_length_mm": self.connector.length(st.x),
               "md_tension_N": u[self.tension_dof],
               "md_wrapped_nodes": int(self.md_chain.contact.active(st).sum()),
               "ss_wrapped_nodes": int(self.ss_chain.contact.active(st).sum()) if self.ss_chain else 0,
               "stabilization_max_N": (float(np.abs(self.stabilization.forces(st.x)).max())
                                       if self.stabilization else 0.0)}
        out["adaptive_stabilization_max_N"] = float(np.abs(self.adaptive.forces(st)).max())
        if self.cartilage is not None:
            out.update(self.cartilage.contact_outputs(st))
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
        opts = NewtonOptions(atol=fe.newton_atol_N, max_iter=fe.newton_max_iter)
        gap = max(np.max(np.abs(np.diff(np.concatenate([[0.0], alpha_deg])))), 1e-9)
        march_opts = MarchOptions(min_fraction=fe.min_increment_deg / gap, first_increment=0.25)
        t0 = time.perf_counter()
        rows = []

        def record(rec: StepRecord):
            out = self.outputs(rec.x, rec.target, rec.step)
            out.update(iterations=rec.nit, increments=rec.increments, converged=True)
            rows.append(out)
            if on_step:
                on_step(out)

        path = LoadPath(alpha_deg, step=self.step, check=self.check if check else None,
                        stabilized=self.stabilized_step, start=start)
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
        order = np.argsort(alpha_deg, kind="stable")
        sorted_a = alpha_deg[order]
        above = sorted_a[sorted_a >= SEED_MIN_DEG]
        seed = float(above[0]) if above.size else float(sorted_a[-1])
        pinned = System(self.dofmap, self.pointset, self.system.components,
                        fixed=np.concatenate([self.system.fixed, self.humerus[:2]]), weights=self.system.weights)
        pre = self._march_sweep(np.array([seed]), pinned, self.u0, 0.0, check=False)
        if not pre.success:
            return _fe_sweep([], False, f"the ball-socket start at {seed:g} deg failed: {pre.message}",
                           seed, pre.nit, time.perf_counter() - t0)
        u = pre.states[-1].copy()
        f_gh = pinned.residual(u, self.step(seed))[self.humerus[:2]]      # the pin's reaction
        # release: a spring holds the head at the pin while the contact takes over: move the
        # head against F_GH just past its nearest articular node, then soften the spring
        st = self.system.state(u, self.step(seed))
        d = -np.asarray(f_gh) / np.linalg.norm(f_gh)
        gaps = self.cartilage.contact.gaps(st)
        anchor = self.pointset.positions(u)
        u[self.humerus[:2]] += d * (max(gaps.min(), 0.0) + 1e-6)
        base = self.step(seed)
        # the contact is taking over from the spring: a careful line search, more patience
        opts = NewtonOptions(atol=self.fe.newton_atol_N, max_iter=max(60, self.fe.newton_max_iter),
                             accept_growth=10.0, stall_iterations=30)
        its = pre.nit
        for k in RELEASE_STIFFNESS_N_PER_MM:
            step = FEStep(base.alpha_deg, base.alpha_gh, base.alpha_st, release_anchor=anchor,
                          release_N_per_mm=k)
            res = newton(self.system, u, step, opts)
            its += res.nit
            if not res.success:
                return _fe_sweep([], False, f"releasing the head into contact at {seed:g} deg failed "
                               f"(holding spring {k:g} N/mm): {res.message}", seed, its,
                               time.perf_counter() - t0)
            u = res.x
        up = self._march_sweep(sorted_a[sorted_a >= seed], self.system, u, seed)
        rows, states, its = list(up.rows), list(up.states), its + up.nit
        success, failed = up.success, up.failed_at
        messages = [] if up.success else [f"upward from {seed:g} deg: {up.message}"]
        below = sorted_a[sorted_a < seed][::-1]
        if below.size and up.rows:
            down = self._march_sweep(below, self.system, up.states[0], seed)
            rows += down.rows
            states += down.states
            its += down.nit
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
                  "max_pressure_MPa", "contact_width_mm", "md_connector_length_mm",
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
