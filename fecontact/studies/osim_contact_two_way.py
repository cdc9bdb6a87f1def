"""The cartilage as a stability formulation (the two-way coupling): per frame of an OpenSim
motion, the activations, the reserves and the humeral head's translation are solved
together, the joint force held to the one the deformed glenoid cap carries with the head in
contact.

Per frame, with x the recruitment's unknowns (``osim.recruitment``) and d the head centre
(mm, the cap's frame; the cap placed as in the one-way coupling, ``osim_contact``)::

    min  sum a^2 + sum w c^2 + u (d_si^2 + d_ap^2)
    s.t. the reachable accelerations, the activation bounds (as every formulation),
         L(x) = P(d)

L(x): the load on the glenoid the recruitment gives (affine in x); P(d): the load that holds
the head at d against the deformed cartilage (``contact3d.held_head``), with its exact
stiffness dP/dd (the condensed contact tangent). The program is solved by sequential
linearisation: P(d) ~ P(d_k) + dP/dd (d - d_k) turns it into a convex quadratic program in
(x, d) (Clarabel), solved within a trust region about d_k; the cap is then solved with the
head at the new d and the step repeated until L(x) = P(d) to ``FORCE_RTOL``. Each frame
starts from the previous frame's cap (warm start).

What the coupling holds: a frictionless sphere carries any force whose line through its
centre meets the cartilage inside the rim, so with u = 0 the cap decides only the frames
whose unconstrained (None) force points beyond the rim; there it tilts the force back to
what the rim can hold. The weight ``u`` (per mm^2) on the head's translation across the
glenoid face (superior-inferior and anterior-posterior; the compression's indentation
along the normal is left free, since no compressive force holds the head at zero
indentation) plays the part of the penalty formulations: as u grows the head is held at the
glenoid's middle and the force turns to the glenoid's axis, the Point formulation.

The muscle paths do not follow the head's translation (the maps are the OpenSim model's at
the recorded pose). The error this leaves: with the humerus translated by |d| on the
scapula, a muscle's segment from its last point on the humerus (a wrap on the head moves
with it) to its first point off it, of length l, turns by at most |d| / l, and so does its
force; the contact force passes through the translated centre. In the shipped
thoracoscapular model that segment is at least 30 mm long for every muscle crossing the
humerus except the biceps' long head (5 to 25 mm), so a 1 mm translation turns those lines
of action by at most 3.3 % (2 degrees).

Units: mm and N in the cap, SI (m, N m) in the OpenSim maps; the weight u is per mm^2.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..contact3d.cap_geometry import CapGeometry
from ..contact3d.cap_mesh import cap_mesh
from ..contact3d.cap_part import CapSurface
from ..contact3d.held_head import CapLinearisation, HeldHead
from ..contact3d.loaded_head import SEAT_MARGIN_DEG, HeadLoad, LoadedHead, LoadedHeadSweep
from ..contact3d.parameters import Contact3DParameters
from ..core.columns import OSIM_CONTACT
from ..result import Status
from ..stability.formulations import CARTILAGE, Stability
from ..stability.frame import StabilityFrame, solve_frame
from ..stability.problem import ConeRows, FrameProblem, cone_program, muscle_cost
from ..stability.problem import cost as problem_cost
from .osim_contact import IANNOTTI_OUTLINE_MM, CartilageResponse, subject_cap

NAME = CARTILAGE
"""The formulation's name beside Hasan et al. 2025's eight."""
FORCE_RTOL = 1e-6
"""The joint force equals the cap's load to this, relative (at least 1e-6 N)."""
MAX_OUTER = 40
"""Linearisations per frame before it is reported unsolved."""
TRUST_MM = 0.5
"""The trust region's half-width about the last centre, mm (doubled on success up to
``TRUST_MAX_MM``, halved where the cap cannot follow, down to ``TRUST_MIN_MM``)."""
TRUST_MAX_MM = 4.0
TRUST_MIN_MM = 1e-7
CYCLE_SHRINK = 0.1
"""Where a step did not halve the force gap, the next may move the centre this fraction
of that step."""
NEWTON_STEP_LIMIT = 0.02
"""A Newton step of the coupled equations that leaves the cartilage out of balance by more
than this fraction of the joint force is replaced by the cap solved afresh at its centre."""
MESH_MM = 2.0
"""The two-way coupling's default cap mesh size (mm): each frame solves the cap several
times, and the 1 mm mesh of the one-way coupling costs four times as much per solve."""
RECRUITMENT = Stability("none", reserve_weight=None)
"""The recruitment without a formulation's term (the reserves are among the unknowns)."""


def two_way_cap() -> Contact3DParameters:
    """The two-way coupling's default cap: the 3D model's, meshed at ``MESH_MM``.

    Returns
    -------
    Contact3DParameters
        The parameters.
    """
    return Contact3DParameters(cap=CapGeometry(mesh_size_mm=MESH_MM))


COLD_COMPRESSION_N = 50.0
"""The least compression a frame without a converged predecessor is started under."""


@dataclass
class CouplingSettings:
    """The two-way coupling's settings.

    Parameters
    ----------
    u : float
        The weight on the head's translation across the glenoid face, per mm^2 (>= 0;
        default 0).
    force_rtol : float
        The joint force equals the cap's load to this, relative (default ``FORCE_RTOL``).
    max_outer : int
        Linearisations per frame (default ``MAX_OUTER``).
    """

    u: float = 0.0
    force_rtol: float = FORCE_RTOL
    max_outer: int = MAX_OUTER


def load_map(prob: FrameProblem, frame) -> tuple[np.ndarray, np.ndarray]:
    """The load on the glenoid a recruitment gives, in the cap's frame, affine in the
    unknowns: L(x) = L0 + Lx x.

    Parameters
    ----------
    prob : FrameProblem
        The frame's recruitment problem (compression c0 + Cc x, shear v0 + V x).
    frame : array_like, shape (3, 3)
        The cap's frame: rows superior, anterior, outward normal.

    Returns
    -------
    L0 : numpy.ndarray, shape (3,)
        The load at x = 0 (N).
    Lx : numpy.ndarray, shape (3, nx)
        Its derivative in x (N per unit).
    """
    f = np.asarray(frame, dtype=float)
    L0 = prob.v0[0] * f[0] + prob.v0[1] * f[1] - prob.c0 * f[2]
    Lx = np.outer(f[0], prob.V[0]) + np.outer(f[1], prob.V[1]) - np.outer(f[2], prob.Cc)
    return L0, Lx


def linearised_program(prob: FrameProblem, L0, Lx, lin: CapLinearisation, frame, u: float, trust_mm: float):
    """The frame's program with the cap linearised at ``lin``, in z = (x, e), e = frame d
    the centre's (superior, anterior, normal) components.

    Parameters
    ----------
    prob : FrameProblem
        The frame's recruitment problem (its equality and bounds).
    L0, Lx : numpy.ndarray
        ``load_map``'s.
    lin : CapLinearisation
        The cap at the last centre (its load and stiffness).
    frame : array_like, shape (3, 3)
        The cap's frame.
    u : float
        The weight on e_si^2 + e_ap^2 (per mm^2).
    trust_mm : float
        The half-width of the box about the last centre's e.

    Returns
    -------
    ConvexSolution
        The solution over z (its ``x`` None where the program has none).
    """
    f = np.asarray(frame, dtype=float)
    e0 = f @ lin.centre
    stiffness_e = lin.stiffness @ f.T                        # dP/de
    scale_e = np.array([1.0 / np.sqrt(u), 1.0 / np.sqrt(u), np.inf]) if u > 0 else np.full(3, np.inf)
    pad = np.zeros((prob.k, 3))
    zeros = np.zeros(3)
    z_prob = FrameProblem(np.hstack([prob.W, pad]), prob.Q, np.concatenate([prob.fmax, scale_e]), prob.c0,
                          np.concatenate([prob.Cc, zeros]), prob.v0,
                          np.hstack([prob.V, np.zeros((prob.V.shape[0], 3))]),
                          lower=np.concatenate([prob.lo, e0 - trust_mm]),
                          upper=np.concatenate([prob.hi, e0 + trust_mm]), force_scale=prob.force_scale)
    rows = ConeRows(zero_A=[np.hstack([Lx, -stiffness_e])], zero_b=[lin.load - stiffness_e @ e0 - L0])
    return cone_program(z_prob, RECRUITMENT, rows)


@dataclass(kw_only=True)
class ContactFrame(StabilityFrame):
    """A frame of the two-way coupling: a ``StabilityFrame`` with the cap's state.

    Parameters
    ----------
    success : bool
        Whether the frame was solved.
    status : Status, optional
        Why it ended.
    message : str
        The solver's words, or why the frame has no solution.
    nit : int
        Interior-point iterations over all linearisations.
    timings : dict
        Wall times in seconds, by name.
    x : ndarray
        The unknowns (activations, reserve controls); NaN without a solution.
    forces, reserves : ndarray
        The unknowns apart.
    objective : float
        The cost, with the translation's term.
    compression : float
        Compression on the glenoid, in N.
    shear : ndarray
        Shear (superior, anterior), in N.
    solve_s : float
        Solve time, in s.
    path : str
        ``"contact"``.
    held : CapLinearisation or None
        The cap at the frame's head centre.
    linearisations : int
        The cap solves of the frame.
    force_gap : float
        |L(x) - P(d)| / |L(x)| at the solution.
    """

    held: CapLinearisation | None = None
    linearisations: int = 0
    force_gap: float = np.nan


class CartilageStability:
    """The two-way coupling's frame solver over one motion: the cap of the subject's head,
    warm-started from frame to frame.

    Parameters
    ----------
    head_radius_mm : float
        The subject's head radius (mm).
    params : Contact3DParameters, optional
        The material, mesh size and solver settings (``osim_contact.subject_cap``; default
        the 3D model's, meshed at ``MESH_MM``).
    settings : CouplingSettings, optional
        The weight u and the tolerances.
    outline_mm : tuple of 2 float, optional
        The glenoid's height and width (mm; default Iannotti et al. 1992's mean).
    """

    def __init__(self, head_radius_mm: float, params: Contact3DParameters | None = None,
                 settings: CouplingSettings | None = None, outline_mm: tuple[float, float] = IANNOTTI_OUTLINE_MM):
        base = params or two_way_cap()
        self.params = subject_cap(head_radius_mm, base, outline_mm)
        self.settings = settings or CouplingSettings()
        self.surface = CapSurface.from_cap(cap_mesh(self.params.cap))
        self.model = LoadedHead(self.params, [0.0], np.zeros((1, 3)), cap=self.surface)
        self.held = HeldHead(self.model)
        self.frame = self.surface.frame
        self.head_radius_mm = float(head_radius_mm)
        self._last: CapLinearisation | None = None

    def cold(self, prob: FrameProblem, label: float, L0, Lx) -> CapLinearisation | None:
        """The cap of a frame without a converged predecessor: the head held where the
        frame's unconstrained (None) force seats it (``LoadedHead.seat_centre``), or on the
        glenoid's axis under its compression where that force points less than
        ``SEAT_MARGIN_DEG`` inside the rim.

        Parameters
        ----------
        prob : FrameProblem
            The frame's recruitment problem.
        label : float
            The frame's time, in s.
        L0, Lx : numpy.ndarray
            The frame's ``load_map``.

        Returns
        -------
        CapLinearisation or None
            The cap there (None where the cap has no solution).
        """
        free = solve_frame(prob, RECRUITMENT, path="convex")
        compression = max(float(free.compression), COLD_COMPRESSION_N) if free.success else COLD_COMPRESSION_N
        load = -compression * self.frame[2]
        if free.success:
            free_load = L0 + Lx @ free.x
            angle, rim = self.model.angle_and_rim(free_load)
            if angle <= rim - SEAT_MARGIN_DEG:
                load = free_load
        centre = self.model.seat_centre(load)
        return None if centre is None else self.held.solve(centre, None, label).linearisation

    def solve(self, prob: FrameProblem, label: float) -> ContactFrame:
        """One frame, from the last converged one's cap (or cold).

        Each step solves the program with the cap linearised at the current state, then
        moves the cartilage by that linearisation's Newton step (one assembly and
        factorisation per step: Newton on the coupled equations). Where that step leaves the
        cartilage far out of balance the cap is solved afresh with the head at the new
        centre; where it cannot follow, the trust region is halved.

        Parameters
        ----------
        prob : FrameProblem
            The frame's recruitment problem.
        label : float
            The frame's time, in s.

        Returns
        -------
        ContactFrame
            The unknowns, the joint force and the cap, or NaN with the reason.
        """
        t0 = time.perf_counter()
        L0, Lx = load_map(prob, self.frame)
        lin = self._last if self._last is not None else self.cold(prob, label, L0, Lx)
        if lin is None:
            return self._failed(prob, t0, Status.NOT_CONVERGED, "the cap has no start state", 0, 0)
        trust, nit, why, last_gap = TRUST_MM, 0, "no linearisation converged", np.inf
        for outer in range(1, self.settings.max_outer + 1):
            sol = linearised_program(prob, L0, Lx, lin, self.frame, self.settings.u, trust)
            nit += sol.nit
            if sol.x is None:
                if trust < TRUST_MAX_MM:
                    trust = min(2 * trust, TRUST_MAX_MM)
                    continue
                why = f"no recruitment within {TRUST_MAX_MM:g} mm of the last head centre ({sol.message})"
                return self._failed(prob, t0, sol.status, why, nit, outer)
            x, e = sol.x[:prob.m], sol.x[prob.m:]
            load = L0 + Lx @ x
            scale = max(float(np.linalg.norm(load)), 1.0)
            centre = self.frame.T @ e
            step_mm = float(np.max(np.abs(e - self.frame @ lin.centre)))
            new = self.held.linearise(lin.state_at(centre), label)
            if not np.isfinite(new.free_residual_N) or new.free_residual_N > NEWTON_STEP_LIMIT * scale:
                held = self.held.solve(centre, lin.u, label)   # far out of balance: the cap afresh
                if held.linearisation is None:
                    trust = 0.5 * step_mm
                    why = f"the cap cannot follow the head: {held.message}"
                    if trust < TRUST_MIN_MM:
                        break
                    continue
                new = held.linearisation
            lin = new
            gap = float(np.linalg.norm(load - new.load)) / scale
            if gap <= self.settings.force_rtol and new.free_residual_N <= self.held.atol:
                out_of_contact = self.model.check(new.u, label)
                if out_of_contact is not None:
                    why = out_of_contact
                    break
                self._last = new
                return self._solved(prob, x, e, new, t0, nit, outer, gap)
            # the gap must fall by half a step, else the steps cycle (the contact's nodes
            # coming and going make P(d) piecewise smooth): the trust region closes in
            trust = min(2 * trust, TRUST_MAX_MM) if gap < 0.5 * last_gap else max(CYCLE_SHRINK * step_mm, TRUST_MIN_MM)
            last_gap = gap
            why = (f"the joint force and the cap's load differ by {gap:.2g} (the cartilage by "
                   f"{new.free_residual_N:.2g} N) after {outer} linearisations")
        return self._failed(prob, t0, Status.NOT_CONVERGED, why, nit, self.settings.max_outer)

    def _solved(self, prob, x, e, held, t0, nit, outer, gap) -> ContactFrame:
        c, v = prob.glenoid_force(x)
        cost = muscle_cost(x, problem_cost(prob, RECRUITMENT)[0]) + self.settings.u * float(e[0] ** 2 + e[1] ** 2)
        return ContactFrame(success=True, message="converged", nit=nit, x=x, forces=x, reserves=np.zeros(0),
                            objective=cost, compression=float(c), shear=v, solve_s=time.perf_counter() - t0,
                            path=NAME, held=held, linearisations=outer, force_gap=gap)

    def _failed(self, prob, t0, status, why, nit, outer) -> ContactFrame:
        self._last = None
        return ContactFrame(success=False, status=status, message=why, nit=nit, x=np.full(prob.m, np.nan),
                            forces=np.full(prob.m, np.nan), reserves=np.zeros(0), shear=np.full(2, np.nan),
                            solve_s=time.perf_counter() - t0, path=NAME, linearisations=outer)

    def response(self, frames, times) -> CartilageResponse:
        """The cap along the motion, as the one-way coupling reports it: the cap's columns
        (``OSIM_CONTACT``; NaN and ``contact_converged`` 0 where a frame has no solution),
        the frames without one and why, the model and a sweep of the solved frames (for
        the figures and the field files).

        Parameters
        ----------
        frames : sequence of ContactFrame
            The frames' solutions.
        times : array_like
            Their times, in s.

        Returns
        -------
        CartilageResponse
            The cap's response.
        """
        times = np.asarray(times, dtype=float)
        columns = {c: np.full(len(frames), np.nan) for c in OSIM_CONTACT}
        columns["contact_converged"] = np.zeros(len(frames))
        rows, states, failures = [], [], {}
        for k, (fr, t) in enumerate(zip(frames, times)):
            if not fr.success or fr.held is None:
                failures[k] = fr.message
                continue
            row = self.model.outputs(fr.held.u, float(t), step=HeadLoad(float(t), fr.held.load))
            row.update(iterations=fr.linearisations, increments=1, converged=True)
            rows.append(row)
            states.append(fr.held.u)
            for c in OSIM_CONTACT[:-1]:
                columns[c][k] = row[c]
            columns["contact_converged"][k] = 1.0
        first = min(failures) if failures else None
        sweep = LoadedHeadSweep(success=not failures, status=Status.SUCCESS if not failures else Status.NO_SOLUTION,
                                message="every frame converged" if first is None else
                                f"{len(failures)} of {len(frames)} frames without a solution",
                                nit=int(sum(f.linearisations for f in frames)),
                                timings={"solve": float(sum(f.solve_s for f in frames))}, rows=rows, states=states,
                                key="time_s", failures=failures,
                                failed_at=None if first is None else float(times[first]))
        return CartilageResponse(columns, failures, self.model, sweep, self.head_radius_mm)


@dataclass
class TwoWayReport:
    """What the two-way coupling adds to a recruitment's metadata.

    Parameters
    ----------
    u : float
        The weight on the translation (per mm^2).
    head_radius_mm : float
        The head's radius (mm).
    linearisations : list of int
        The cap solves per frame.
    force_gap_max : float
        The largest |L(x) - P(d)| / |L(x)| over the solved frames.
    """

    u: float
    head_radius_mm: float
    linearisations: list = field(default_factory=list)
    force_gap_max: float = np.nan


def recruit_with_cartilage(maps, stability: Stability, body_weight_N: float, head_radius_mm: float,
                           reserve_rule: str = "joint", params: Contact3DParameters | None = None,
                           settings: CouplingSettings | None = None, on_frame=None):
    """Recruitment over a motion with the cartilage as its stability formulation (the
    two-way coupling; see the module's docstring).

    Parameters
    ----------
    maps : MotionMaps
        The motion's maps (SI units).
    stability : Stability
        Where the reserve weight comes from (its formulation is replaced by the cartilage's).
    body_weight_N : float
        The body weight (N), the unit of ``F_GH_BW``.
    head_radius_mm : float
        The subject's head radius (mm; ``osim.glenoid.head_radius_mm``).
    reserve_rule : {"joint", "position"}
        How the reserve weight is applied (``osim.recruitment.reserve_weights``).
    params : Contact3DParameters, optional
        The cartilage's material, mesh size and solver settings.
    settings : CouplingSettings, optional
        The weight u on the translation and the tolerances.
    on_frame : callable, optional
        ``on_frame(frame)`` after each frame (a progress bar).

    Returns
    -------
    StudyResult
        ``osim_recruit.recruit``'s table with the cap's columns (``OSIM_CONTACT``);
        ``meta["stability"]`` ``"contact"``, ``meta["u"]`` the weight, and the
        linearisations per frame and the largest force gap; ``parts["cartilage"]`` the
        cap's ``CartilageResponse`` (its model and sweep, for the figures and field files).
    """
    from .osim_recruit import recruit

    coupling = CartilageStability(head_radius_mm, params, settings)

    def solve_one(prob, k, previous):
        fr = coupling.solve(prob, float(maps.t[k]))
        if on_frame:
            on_frame(fr)
        return fr

    res = recruit(maps, stability, body_weight_N, reserve_rule, solve_one=solve_one)
    frames = res.parts["frames"]
    response = coupling.response(frames, maps.t)
    res.columns.update(response.columns)
    gaps = [f.force_gap for f in frames if f.success]
    report = TwoWayReport(coupling.settings.u, coupling.head_radius_mm, [f.linearisations for f in frames],
                          float(max(gaps)) if gaps else np.nan)
    res.name = NAME
    res.parts["cartilage"] = response
    res.meta.update(stability=NAME, u=report.u, scale=None, path=NAME, head_radius_mm=report.head_radius_mm,
                    linearisations=report.linearisations, force_gap_max=report.force_gap_max)
    return res
