"""The glenoid cap under a free rigid head loaded at its centre: the 3D model's contact
problem without its muscles, for any sequence of joint forces. It is what the cartilage
sees of a recruitment's solution (the one-way coupling): each joint force pushes the head
into the cap, and the head translates until the deformed cartilage carries it.

The contact is frictionless on a sphere, so every contact force passes through the head
centre and a force on the centre is all the head needs; its rotation does not matter. The
loads are given in the cap's frame (mm, N: ``cap_geometry``), as the pull on the head
(= the load on the glenoid: the force the humerus applies to it). They are labelled by
time: between two frames the load is interpolated linearly, so that a frame the march
cannot reach in one step is reached by cut-back, as the abduction sweep's poses are. A
force the cap cannot hold (the head would roll over the rim, or the force pulls it off the
glenoid) ends the march at that frame with the reason; the head is then seated afresh at
the next frame, so every frame is either solved or reported.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..fe.assembly import DofMap, System
from ..fe.contribution import Component, State
from ..fe.loads import PointLoad
from ..fe.materials3d import NeoHookean3D
from ..fe.model import BuildContext, FEModel, FESweep, Seating, SolverSettings
from ..fe.points import PointSet3D
from ..fe.solver import NewtonOptions, newton
from ..result import Status
from .cap_mesh import cap_mesh
from .cap_part import CapSurface, CartilageCap, rim_name
from .parameters import Contact3DParameters
from .parts import CENTRE, HeadRelease

FORCE_RTOL = 1e-8
"""The Newton tolerance as a fraction of the largest load: the contact force equals the
applied force to this (at least ``newton_atol_N``)."""
MIN_INCREMENT_FRACTION = 0.25
"""The smallest load increment, as a fraction of the frame step: a frame that a quarter of
its step from the last cannot reach is reported (below it, the march crept towards the
rim in ever smaller steps, minutes per frame, to find the same limit)."""
LIMIT_INCREMENT_FRACTION = 0.5
"""A failed increment this small (of the frame step) at the rim ends the march there."""
MAX_ITER = 10
"""Newton iterations per increment: a frame from the last converges in 1 to 4."""
RAY_MARGIN_DEG = 10.0
"""A force whose line through the head centre at rest meets the articular sphere this far
beyond the rim has no equilibrium: the frictionless contact's resultant passes through the
head centre and must cross the loaded face, and the head translates far less than
R_a sin(10 deg) = 4.6 mm."""


SEAT_MARGIN_DEG = 15.0
"""A frame without a converged one before it is released by the holding spring (after the
held seat failed) only where its force points this far inside the rim: nearer the rim the
head rides to where the cap stops holding it, and the spring's twelve stages found the same
failures at a cost (the None formulation's anterior raise: 20 minutes, then 7 minutes on
its first 56 frames)."""
HOLD_MAX_ITER = 12
"""Newton iterations of one solve with the head centre held: a centre moved by a fraction
of a millimetre from a converged state converges in 2 to 4, one seated from rest in 3 to 5."""
HOLD_SUBSTEPS = 4
"""How many times a move of the held centre that Newton cannot make at once is halved."""
FAR_BACKTRACKS = 2
"""Line-search halvings per Newton step of a frame tried from far (``_far_attempt``)."""
SEAT_HALVINGS = 1
"""How many times the move of a seat (from the probe to the load's seat centre) may be
halved: a seat the cap cannot hold fails in at most three held solves."""
PROBE_MM = 0.1
"""The indentation along the glenoid's axis at which the cap is first held (once per model):
a load's seating depth is scaled from the axial load there as the square root of the load
(a thin layer under a sphere carries a load close to quadratic in the indentation: 32, 140
and 572 N at 0.05, 0.1 and 0.2 mm on the thoracoscapular subject's 2 mm mesh)."""


@dataclass(frozen=True)
class HeadLoad:
    """The load step of a frame of the one-way contact.

    Parameters
    ----------
    label : float
        The frame's time, in s.
    load : ndarray, shape (3,)
        The pull on the head centre, in N (the cap's frame).
    release_anchor : ndarray, optional
        Every point's position the seating spring holds (default None: no spring).
    release_N_per_mm : float, optional
        The seating spring's stiffness, in N/mm (default 0).
    """

    label: float
    load: np.ndarray
    release_anchor: np.ndarray | None = None
    release_N_per_mm: float = 0.0


class CentreLoad:
    """The step's load on the head centre."""

    def build(self, ctx: BuildContext) -> list[Component]:
        """Add the point load of the step's ``load`` on the head centre.

        Parameters
        ----------
        ctx : BuildContext
            The DOF map, point set and the shared names (the point ``humerus.centre``).

        Returns
        -------
        list of Component
            The point load.
        """
        self.load = PointLoad([ctx.points[CENTRE]], lambda step: np.asarray(step.load, dtype=float)[None, :])
        return [self.load]


@dataclass(kw_only=True)
class LoadedHeadSweep(FESweep):
    """A ``FESweep`` over the frames (``key`` = ``time_s``) with the frames that have no
    solution.

    Parameters
    ----------
    success : bool
        Whether every frame was solved.
    status : Status, optional
        Why it ended; by default ``SUCCESS`` on success, else ``NOT_CONVERGED``.
    message : str
        Where and why it stopped, or a short word on success.
    nit : int
        Newton iterations spent.
    timings : dict
        Wall times in seconds, by name.
    rows : list of dict
        One row of outputs per solved frame.
    failed_at : float or None
        The time of the failed increment, or None.
    states : list of ndarray
        The converged states, one per row.
    key : str
        The output that holds each row's label (``time_s``).
    failures : dict of int to str
        Frame index -> why that frame has no solution (the rim the head would cross, or the
        solver's reason).
    """

    failures: dict[int, str] = field(default_factory=dict)


class LoadedHead(FEModel):
    """The cap under a free rigid sphere loaded at its centre, frame by frame.

    Parameters
    ----------
    params : Contact3DParameters
        The cap (``params.cap``: its geometry, the head radius, the mesh), the material and
        the solver settings.
    times : array_like, shape (n,)
        The frames' times (s, increasing).
    loads : array_like, shape (n, 3)
        The pull on the head's centre at each frame (N, the cap's frame): the load on the
        glenoid.
    cap : CapSurface, optional
        The meshed cap (default: meshed from ``params.cap``).
    """

    label_unit = "s"

    def __init__(self, params: Contact3DParameters, times, loads, cap: CapSurface | None = None):
        self.params = params
        self.times = np.asarray(times, dtype=float)
        self.loads = np.asarray(loads, dtype=float).reshape(len(self.times), 3)
        if len(self.times) > 1 and not np.all(np.diff(self.times) > 0):
            raise ValueError("times must increase")
        if not np.all(np.isfinite(self.loads)):
            raise ValueError("loads must be finite (a frame without a joint force has no contact problem)")
        params.check_machine()
        ctx = BuildContext(DofMap(), PointSet3D(), params, params)
        self.head_dofs = ctx.dofmap.add("head", 3)
        self.centre = ctx.points[CENTRE] = ctx.pointset.add_node(np.zeros(3), *self.head_dofs)
        self.surface = cap or CapSurface.from_cap(cap_mesh(params.cap))
        self.cartilage = CartilageCap(self.surface, NeoHookean3D(params.c10_MPa, params.bulk_modulus_MPa),
                                      params.cap.head_radius_mm)
        dt = float(np.median(np.diff(self.times))) if len(self.times) > 1 else 1.0
        scale = float(np.linalg.norm(self.loads, axis=1).max(initial=0.0))
        settings = SolverSettings(atol=max(params.newton_atol_N, FORCE_RTOL * scale), max_iter=MAX_ITER,
                                  min_increment=MIN_INCREMENT_FRACTION * dt,
                                  limit_increment=LIMIT_INCREMENT_FRACTION * dt, linear_solver=params.linear_solver)
        self._failures: dict[int, str] = {}
        self._held_system: System | None = None
        self._probed: tuple[np.ndarray, float] | None = None
        self._rim_azimuth, self._rim_deg = self._rim_angles()
        super().__init__(ctx, [CentreLoad(), self.cartilage, HeadRelease()], settings)

    # -- the load step --------------------------------------------------------------------
    def load_at(self, t: float) -> np.ndarray:
        """The pull on the head at a time: linear between the frames of the load path (those
        without a solution left out).

        Parameters
        ----------
        t : float
            The time (s).

        Returns
        -------
        numpy.ndarray, shape (3,)
            The pull (N, the cap's frame).
        """
        keep = [k for k in range(len(self.times)) if k not in self._failures] or list(range(len(self.times)))
        return np.array([np.interp(t, self.times[keep], self.loads[keep, i]) for i in range(3)])

    def step(self, t: float) -> HeadLoad:
        """The load step at a time: the pull on the head centre interpolated between the frames.

        Parameters
        ----------
        t : float
            The time, in s.

        Returns
        -------
        HeadLoad
            The step, without seating spring.
        """
        return HeadLoad(float(t), self.load_at(t))

    # -- outputs --------------------------------------------------------------------------
    def model_outputs(self, st: State, residual) -> dict:
        """The time, the head centre's translation, and the contact force with its error.

        Parameters
        ----------
        st : State
            A converged state.
        residual : ndarray or None
            The residual there, if known (unused: the contact gives the force).

        Returns
        -------
        dict
            ``time_s``, ``translation_si_mm``, ``translation_ap_mm``, ``translation_ml_mm``
            (along the cap's superior, anterior and outward-normal axes), ``contact_force_N``
            (the cap's resultant on the head) and ``contact_force_error`` (its difference from
            the applied load, relative to the load).
        """
        frame = self.surface.frame
        c = st.x[self.centre]
        contact = self.cartilage.head_force(st)
        load = np.asarray(st.step.load, dtype=float)
        return {"time_s": float(st.step.label), "translation_si_mm": float(c @ frame[0]),
                "translation_ap_mm": float(c @ frame[1]), "translation_ml_mm": float(c @ frame[2]),
                "contact_force_N": float(np.linalg.norm(contact)),
                "contact_force_error": float(np.linalg.norm(contact + load) / max(float(np.linalg.norm(load)), 1e-300))}

    def model_lines(self, st: State) -> dict[str, np.ndarray]:
        """The head's outline in the cap's superior-normal and anterior-normal planes.

        Parameters
        ----------
        st : State
            A converged state.

        Returns
        -------
        dict
            ``head_superior_plane`` and ``head_anterior_plane``: circles of the head's radius
            about its centre, in mm, shape (97, 3).
        """
        ang = np.linspace(0, 2 * np.pi, 97)
        ring = np.stack([np.cos(ang), np.sin(ang)], axis=1) * self.params.cap.head_radius_mm
        c, f = st.x[self.centre], self.surface.frame
        return {"head_superior_plane": c + ring @ f[[0, 2]], "head_anterior_plane": c + ring @ f[[1, 2]]}

    # -- solving --------------------------------------------------------------------------
    def compression(self, k: int) -> float:
        """The load's component into the cap at a frame.

        Parameters
        ----------
        k : int
            The frame's index.

        Returns
        -------
        float
            The compression (N; <= 0 pulls the head off the glenoid).
        """
        return float(-self.loads[k] @ self.surface.frame[2])

    def beyond_rim(self, k: int) -> str | None:
        """Why frame k's force has no equilibrium with the head in the socket, read off its
        direction alone: it pulls the head off the glenoid, or its line meets the articular
        sphere more than ``RAY_MARGIN_DEG`` beyond the rim. None where Newton must decide.

        Parameters
        ----------
        k : int
            The frame's index.

        Returns
        -------
        str or None
            The reason, naming the rim.
        """
        if self.compression(k) <= 0.0:
            return f"the joint force pulls the head off the glenoid (compression {self.compression(k):.3g} N)"
        f = self.surface.frame
        d = self.loads[k] / np.linalg.norm(self.loads[k])
        angle, limit = self._angle_and_rim(k)
        if angle <= limit + RAY_MARGIN_DEG:
            return None
        return (f"the joint force points beyond the {rim_name(d @ f[0], d @ f[1])} rim ({angle:.0f} deg from the "
                f"glenoid's axis, the rim at {limit:.0f} deg there): no equilibrium with the head in the socket")

    def well_inside(self, k: int) -> bool:
        """Whether frame k's force points well inside the rim: its line through the head
        centre at rest meets the articular sphere at least ``SEAT_MARGIN_DEG`` inside the rim
        (the first frames worth releasing by the holding spring where the held seat fails).

        Parameters
        ----------
        k : int
            The frame's index.

        Returns
        -------
        bool
            True where the force compresses the joint and points that far inside.
        """
        if self.compression(k) <= 0.0:
            return False
        angle, limit = self._angle_and_rim(k)
        return angle <= limit - SEAT_MARGIN_DEG

    def _angle_and_rim(self, k: int) -> tuple[float, float]:
        """Frame k's force: its angle from the glenoid's axis and the rim's in its azimuth (deg)."""
        return self.angle_and_rim(self.loads[k])

    def angle_and_rim(self, load) -> tuple[float, float]:
        """A load's angle from the glenoid's axis and the rim's in its azimuth, seen from the
        head centre at rest.

        Parameters
        ----------
        load : array_like, shape (3,)
            The pull on the head (N, the cap's frame; not zero).

        Returns
        -------
        angle, rim : float
            In degrees.
        """
        f = self.surface.frame
        d = np.asarray(load, dtype=float) / np.linalg.norm(load)
        az = np.arctan2(d @ f[1], d @ f[0])
        limit = float(np.interp(az, self._rim_azimuth, self._rim_deg, period=2 * np.pi))
        return float(np.degrees(np.arccos(np.clip(-(d @ f[2]), -1.0, 1.0)))), limit

    def _rim_angles(self) -> tuple[np.ndarray, np.ndarray]:
        """The rim's articular nodes seen from the head centre at rest: their azimuths on the
        glenoid face (rad, increasing) and their angles from the glenoid's axis (deg)."""
        f = self.surface.frame
        rim = self.surface.mesh.p[:, self.surface.rim].T
        rim = rim / np.linalg.norm(rim, axis=1, keepdims=True)
        azimuth = np.arctan2(rim @ f[1], rim @ f[0])
        order = np.argsort(azimuth)
        return azimuth[order], np.degrees(np.arccos(np.clip(-(rim @ f[2]), -1.0, 1.0)))[order]

    def _seating(self) -> Seating:
        options = NewtonOptions(atol=self.solver.atol, max_iter=max(60, self.params.newton_max_iter),
                                accept_growth=10.0, stall_iterations=30)
        return Seating(self.head_dofs, self.cartilage.contact, self.cartilage,
                       lambda t, anchor, k: replace(self.step(t), release_anchor=anchor, release_N_per_mm=k), options)

    def solve(self, on_frame=None) -> LoadedHeadSweep:
        """Every frame in turn, each from the last converged one. A frame without a solution
        is reported and left out of the load path; after one, each frame is first tried by
        Newton straight from the last converged frame (forces a cap cannot hold come in
        runs: the march's cut-backs would spend minutes on each), then, where that fails, by
        seating the head afresh under it; the march resumes at the first that converges. A
        frame is seated by holding the head where its load seats it (``seat_centre``) and
        freeing it; the holding spring is tried too only on a frame without a converged one
        before it whose force points well inside the rim (``well_inside``).

        Parameters
        ----------
        on_frame : callable, optional
            ``on_frame(row)`` after each solved frame.

        Returns
        -------
        LoadedHeadSweep
            The rows of the solved frames (``time_s``, the translations, the contact force
            and its error, the cap's outputs) and their states; ``failures`` the frames
            without a solution and why.
        """
        t0 = time.perf_counter()
        n = len(self.times)
        failures = {k: why for k in range(n) if (why := self.beyond_rim(k))}
        self._failures = failures
        rows: list[dict] = []
        states: list[np.ndarray] = []
        nit, last, direct = 0, None, False
        ahead = [k for k in range(n) if k not in failures]
        while ahead:
            if last is None or direct:
                k = ahead.pop(0)
                u, its, why = (self._seat_at(k, spring=self.well_inside(k)) if last is None
                               else self._direct(k, last))
                if why is not None and last is not None:      # too far from the last: held where it seats
                    u, more, seated_why = self._seat_at(k, spring=False)
                    its += more
                    why = None if seated_why is None else f"{why}; seated afresh: {seated_why}"
                nit += its
                if why is not None:
                    failures[k] = why
                    continue
                row = self.outputs(u, float(self.times[k]))
                row.update(iterations=its, increments=1, converged=True)
                rows.append(row)
                states.append(u)
                last, direct = (u, float(self.times[k])), False
                if on_frame:
                    on_frame(row)
                continue
            run = self.march(self.times[ahead], last[0], last[1], on_step=on_frame)
            nit += run.nit
            rows += run.rows
            states += run.states
            if run.rows:
                last = (run.states[-1], float(run.rows[-1]["time_s"]))
            del ahead[:len(run.rows)]
            if run.success:
                break
            k = ahead.pop(0)
            failures[k] = run.message + ("" if run.status == Status.KNOWN_LIMIT else self._rim_reason(k))
            direct = True
        self._failures = {}
        success = not failures
        first = min(failures) if failures else None
        message = "every frame converged" if first is None else (
            f"{len(failures)} of {n} frames without a contact solution (first at {self.times[first]:g} s: "
            f"{failures[first]})")
        return LoadedHeadSweep(success=success, status=Status.SUCCESS if success else Status.NO_SOLUTION,
                               message=message, nit=nit, timings={"solve": time.perf_counter() - t0}, rows=rows,
                               states=states, key="time_s", failures=dict(sorted(failures.items())),
                               failed_at=None if first is None else float(self.times[first]))

    def _seat_at(self, k: int, spring: bool = True):
        """The head seated at frame k: held where the load seats it and freed, else (with
        ``spring``) released into contact by the holding spring (``FEModel.seat``): (state,
        iterations, why it failed)."""
        t = float(self.times[k])
        u, its, why = self._seat_held(k)
        if why is None or not spring:
            return u, its, None if why is None else f"seated where the load points: {why}{self._rim_reason(k)}"
        u, more, why = self.seat(t, self._seating())
        return u, its + more, None if why is None else f"{why}{self._rim_reason(k)}"

    def _seat_held(self, k: int):
        """Frame k from the cap held with the head at ``seat_centre``: Newton with the head
        freed (state, iterations, why it failed)."""
        t = float(self.times[k])
        probe, centre = self._probe(), self.seat_centre(self.loads[k])
        if probe is None or centre is None:
            return None, 0, "the cap cannot be held on its axis"
        u, its, why = self.hold(centre, probe[0], t, halvings=SEAT_HALVINGS)
        if u is None:
            return None, its, why
        sol = newton(self.system, u, self.step(t), self._far_attempt())
        why = self.check(sol.x, t) if sol.success else sol.message
        return (sol.x if why is None else None), its + sol.nit, why

    # -- the head held --------------------------------------------------------------------
    @property
    def held_system(self) -> System:
        """The model with the head centre's unknowns fixed (built once).

        Returns
        -------
        System
            The system over the same components.
        """
        if self._held_system is None:
            self._held_system = self.with_fixed(self.head_dofs)
        return self._held_system

    def rest(self) -> np.ndarray:
        """The undeformed state with the head at rest, touching the cap's middle.

        Returns
        -------
        numpy.ndarray
            Zeros, all unknowns.
        """
        return np.zeros(self.dofmap.size)

    def hold(self, centre, u0, label: float = 0.0, options: NewtonOptions | None = None,
             halvings: int = HOLD_SUBSTEPS):
        """The cartilage with the head centre at ``centre``, by Newton from the state ``u0``;
        a move Newton cannot make at once is made in halves (up to ``halvings`` times).

        Parameters
        ----------
        centre : array_like, shape (3,)
            The head centre (mm, the cap's frame).
        u0 : numpy.ndarray
            The start state, all unknowns.
        label : float, optional
            The time, in s, of the step the parts see (default 0).
        options : NewtonOptions, optional
            Default: the model's tolerance and ``HOLD_MAX_ITER`` iterations.
        halvings : int, optional
            How many times a move may be halved (default ``HOLD_SUBSTEPS``).

        Returns
        -------
        u : numpy.ndarray or None
            The converged state (None where Newton failed).
        nit : int
            Newton iterations spent.
        why : str or None
            Why it failed, or None.
        """
        options = options or NewtonOptions(atol=self.solver.atol, max_iter=HOLD_MAX_ITER)
        step = HeadLoad(float(label), np.zeros(3))
        return self._reach(np.asarray(u0, dtype=float), np.asarray(centre, dtype=float), step, options,
                           halvings)

    def _reach(self, u0, target, step, options, halvings: int):
        """Newton with the centre at ``target`` from ``u0``; on failure, halfway first."""
        start = u0.copy()
        start[self.head_dofs] = target
        sol = newton(self.held_system, start, step, options)
        if sol.success:
            return sol.x, sol.nit, None
        if halvings == 0:
            return None, sol.nit, sol.message
        middle = 0.5 * (u0[self.head_dofs] + target)
        u_mid, n1, why = self._reach(u0, middle, step, options, halvings - 1)
        if why is not None or u_mid is None:
            return None, sol.nit + n1, why
        u, n2, why = self._reach(u_mid, target, step, options, halvings - 1)
        return u, sol.nit + n1 + n2, why

    def seat_centre(self, load) -> np.ndarray | None:
        """Where a load seats the head, by the cap's geometry: touching the articular sphere
        where the load's line from the articular centre meets it, indented along the load by
        the depth at which the cap carries it (``PROBE_MM``).

        Parameters
        ----------
        load : array_like, shape (3,)
            The pull on the head (N, the cap's frame; not zero).

        Returns
        -------
        numpy.ndarray, shape (3,) or None
            The head centre (mm), or None where the cap cannot be held at the probe.
        """
        probe = self._probe()
        if probe is None:
            return None
        load = np.asarray(load, dtype=float)
        size = float(np.linalg.norm(load))
        depth = PROBE_MM * np.sqrt(size / probe[1])
        cap = self.params.cap
        return cap.articular_centre() + (cap.articular_radius_mm - cap.head_radius_mm + depth) * load / size

    def _probe(self) -> tuple[np.ndarray, float] | None:
        """The cap held ``PROBE_MM`` deep on the glenoid's axis: (state, axial load in N)."""
        if self._probed is None:
            axis = self.surface.frame[2]
            u, _, why = self.hold(-PROBE_MM * axis, self.rest())
            if u is None or why is not None:
                return None
            load = -float(self.held_system.residual(u, HeadLoad(0.0, np.zeros(3)))[self.head_dofs] @ axis)
            if load <= 0.0:
                return None
            self._probed = (u, load)
        return self._probed

    def _direct(self, k: int, last):
        """Newton on frame k straight from the last converged state ``last`` (u, time)."""
        t = float(self.times[k])
        sol = newton(self.system, last[0], self.step(t), self._far_attempt())
        why = self.check(sol.x, t) if sol.success else sol.message
        if why is None:
            return sol.x, sol.nit, None
        return None, sol.nit, f"no solution from the last converged frame ({last[1]:g} s): {why}{self._rim_reason(k)}"

    def _far_attempt(self) -> NewtonOptions:
        """Newton's settings for a frame tried from far (a far converged frame or a seat):
        at most ``FAR_BACKTRACKS`` halvings per step, since every trial step assembles the
        tangent and the frames the cap cannot hold spent most of their time there."""
        return replace(self.solver.newton(), max_backtracks=FAR_BACKTRACKS)

    def _rim_reason(self, k: int) -> str:
        """Where frame k's force points on the glenoid face (which rim it drives the head to)."""
        s, a = self.loads[k] @ self.surface.frame[0], self.loads[k] @ self.surface.frame[1]
        angle, limit = self._angle_and_rim(k)
        return (f" (the force's shear points {rim_name(s, a)}, {shear_direction_deg(s, a):.0f} deg; the force "
                f"{angle:.0f} deg from the glenoid's axis, the rim at {limit:.0f} deg there)")


def shear_direction_deg(superior, anterior) -> np.ndarray:
    """The direction of a shear on the glenoid face.

    Parameters
    ----------
    superior, anterior : array_like
        The shear's components (N).

    Returns
    -------
    numpy.ndarray
        The direction (deg): 0 superior, 90 anterior, +-180 inferior.
    """
    return np.degrees(np.arctan2(anterior, superior))

