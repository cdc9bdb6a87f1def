"""The parts the finite-element shoulder is built from (Terrier et al. 2008, Fig. 1).

A part adds its unknowns and points to the model's DOF map and point set and returns its
kernel components; it may report outputs of a converged state and Dirichlet DOFs. The
model builds its parts in order (the middle deltoid first: the others refer to its
captor), then any parts the user adds, so a new structure (a ligament, a capsule) is one
new class, not an edit of the model::

    class Ligament:
        def build(self, model):
            o = model.pointset.add_fixed(self.origin_mm)
            i = model.pointset.add_rigid(self.insertion_mm, (0.0, 0.0), model.humerus)
            self.truss = Truss([i], [o], self.slack_mm, self.EA_N, tension_only=True)
            return [self.truss]

    ShoulderFE(params, head="free", parts=[Ligament(...)])
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from ..core.geometry import rotate, unit
from ..core.muscles import MUSCLES
from ..errors import InputError
from ..fe.actuators import PrescribedAngle, TensionConnector
from ..fe.contact import CircleContact
from ..fe.contribution import Component, State
from ..fe.loads import AdaptiveStabilization, GroundSpring, PointLoad
from ..fe.ratio_element import RatioElement
from ..fe.truss import Truss
from ..fe.wrapping_cable import WrappingCable, WrappingConnector
from .cable_paths import path_length, wrapped_path
from .loads import gravity_direction

if TYPE_CHECKING:
    from .fe_model import ShoulderFE

ORIGIN = np.zeros(2)
"""The humerus reference node: the head centre, at the origin of the scapula frame at rest."""


@runtime_checkable
class Part(Protocol):
    """The contract of a part: ``build`` adds its unknowns and points to ``model.dofmap``
    and ``model.pointset`` and returns its components. Optional methods: ``outputs(model,
    st) -> dict`` (values of a converged state, added to the result rows) and an attribute
    ``fixed_dofs`` (Dirichlet DOFs, held at their initial values)."""

    def build(self, model: ShoulderFE) -> list[Component]: ...


@dataclass
class Chain:
    """A cable chain: its point ids (first one fixed or rigid), trusses and contact."""

    points: np.ndarray
    trusses: Truss
    contact: CircleContact

    def polyline(self, x) -> np.ndarray:
        return x[self.points]

    def end_tension(self, x) -> float:
        """The axial force where the chain ends (at its free end)."""
        return float(self.trusses.axial_forces(x)[-1])

    def outputs(self, prefix: str, st: State) -> dict:
        return {f"{prefix}_wrapped_nodes": int(self.contact.active(st).sum())}

    def components(self) -> list[Component]:
        return [self.trusses, self.contact]


@dataclass
class AnalyticCable:
    """A muscle's cable as one analytic wrapping element from ``start`` to ``end``, and the
    contact of its end points (and of any other points, such as the MD node 1) with the
    circle: an origin the head rolls onto pushes the head away, as the chain's does."""

    cable: WrappingCable
    start: int
    end: int
    contact: CircleContact

    def polyline(self, x, pieces: int = 60) -> np.ndarray:
        p, q, c = x[self.start], x[self.end], x[self.cable.c[0]]
        radius, sense = self.cable.radius, self.cable.sense
        if min(np.linalg.norm(p - c), np.linalg.norm(q - c)) <= radius or self.cable.arcs(x)[0] <= 0.0:
            return np.vstack([p, q])
        length = path_length(p, q, radius, sense, c)
        return wrapped_path(p, q, radius, sense, length * (1 - 1e-12), length / pieces, c)

    def end_tension(self, x) -> float:
        """The tension of an elastic cable (the SS; the MD's tension is its unknown)."""
        return float(self.cable.tensions(x)[0])

    def outputs(self, prefix: str, st: State) -> dict:
        return {f"{prefix}_wrap_deg": float(np.degrees(max(self.cable.arcs(st.x)[0], 0.0)))}

    def components(self) -> list[Component]:
        return [self.cable, self.contact]


def _sense_from_start(name: str, muscle) -> int:
    """The wrap sense followed from where a cable starts: the MD from its origin, the SS
    from its insertion (against the muscle's origin-to-insertion sense)."""
    return muscle.wrap_sense if name == "MD" else -muscle.wrap_sense


def _chain_nodes(model: ShoulderFE, name: str, start, end, overhang: float) -> np.ndarray:
    """Chain nodes from ``start`` over the muscle's circle, ``overhang`` past the tangent
    point on the ``end`` side; checks that the chain never reaches its far end over the
    abduction range (the humerus carries the MD insertion, at the end, and the SS insertion,
    at the start)."""
    muscle = model.params.muscles[name]
    radius = muscle.wrap_radius_mm
    sense = _sense_from_start(name, muscle)
    if radius is None:
        raise InputError(f"muscles.{name}.wrap_radius_mm", "the finite-element model needs the "
                         f"{name} wrap circle (a positive radius)")
    start, end = np.asarray(start, float), np.asarray(end, float)
    total = path_length(start, end, radius, sense)
    length = total - np.sqrt(max(end @ end - radius**2, 0.0)) + overhang
    gh_max = np.radians(180.0 * model.params.rhythm / (1.0 + model.params.rhythm))
    turns = np.linspace(0.0, gh_max, 181)
    shortest = min(path_length(start, rotate(end, a), radius, sense) if name == "MD"
                   else path_length(rotate(start, a), end, radius, sense) for a in turns)
    spare = shortest - length - (model.fe.captor_length_mm if name == "MD" else 0.0)
    if spare < 2.0:
        raise InputError(f"fe.{name.lower()}_overhang_mm", f"{overhang:g} mm leaves the {name} chain "
                         f"{spare:.3g} mm from its end during abduction; allowed: at most "
                         f"{max(overhang + spare - 2.0, 0.0):.3g} mm")
    return wrapped_path(start, end, radius, sense, length, model.fe.cable_element_mm)


def _chain(model: ShoulderFE, pts, nodes, radius: float | None, block: str, extra=(), skip_first=False) -> Chain:
    """Trusses between consecutive chain points and their contact with the wrap circle
    (``radius``: checked by ``_chain_nodes``)."""
    assert radius is not None
    rest = np.linalg.norm(np.diff(nodes, axis=0), axis=1)
    trusses = Truss(pts[:-1], pts[1:], rest, model.fe.cable_EA_N)
    contact_pts = list(pts[1:] if skip_first else pts) + list(extra)
    mult = model.dofmap.add(block, len(contact_pts))
    contact = CircleContact(contact_pts, model.centre, radius, mult, complementarity_scale=1.0)
    return Chain(np.asarray(pts), trusses, contact)


def _analytic(model: ShoulderFE, name: str, start: int, end: int, nodes, block: str, contact_pts) -> AnalyticCable:
    """One wrapping element from ``start`` to ``end`` over the muscle's circle, stress-free
    along the chain's initial path ``nodes``, and the contact of ``contact_pts``."""
    muscle = model.params.muscles[name]
    sense = _sense_from_start(name, muscle)
    radius = muscle.wrap_radius_mm
    assert radius is not None                           # checked by _chain_nodes
    rest = path_length(nodes[0], nodes[-1], radius, sense)
    contact = CircleContact(contact_pts, model.centre, radius, model.dofmap.add(block, len(contact_pts)),
                            complementarity_scale=1.0)
    return AnalyticCable(WrappingCable([start], [end], [model.centre], radius, sense, rest, model.fe.cable_EA_N),
                         start, end, contact)


def _free_nodes(model: ShoulderFE, block: str, nodes) -> list[int]:
    """Points for chain nodes with two displacement unknowns each."""
    dofs = model.dofmap.add(block, 2 * len(nodes))
    return [model.pointset.add_node(p, dofs[2 * k], dofs[2 * k + 1]) for k, p in enumerate(nodes)]


class MiddleDeltoid:
    """The middle deltoid, origin to insertion. As a chain (the paper's discretisation):
    origin -> truss chain over its circle -> node 2 -> force captor -> node 1 ->
    contractile connector -> insertion. As an analytic cable: one wrapping connector from
    origin to insertion. Either way its tension is an unknown (the one that produces the
    prescribed angle), and the connector's length (an output) is the muscle's shortening."""

    def build(self, model: ShoulderFE) -> list[Component]:
        md, ps = model.params.muscles["MD"], model.pointset
        nodes = _chain_nodes(model, "MD", md.origin_mm, md.insertion_mm, model.fe.md_overhang_mm)
        origin = ps.add_fixed(md.origin_mm)
        insertion = ps.add_rigid(md.insertion_mm, ORIGIN, model.humerus)
        model.insertion_pts["MD"], model.origin_pts["MD"] = insertion, origin
        model.tension_dof = int(model.dofmap.add("md_tension", 1)[0])
        if model.fe.cable == "chain":
            return self._chain(model, nodes, origin, insertion)
        assert md.wrap_radius_mm is not None                  # checked by _chain_nodes
        model.connector = WrappingConnector(origin, insertion, model.centre, md.wrap_radius_mm, md.wrap_sense,
                                            model.tension_dof)
        contact = CircleContact([origin], model.centre, md.wrap_radius_mm, model.dofmap.add("md_contact", 1),
                                complementarity_scale=1.0)
        model.md_chain = AnalyticCable(model.connector, origin, insertion, contact)
        return model.md_chain.components()

    def _chain(self, model: ShoulderFE, nodes, origin: int, insertion: int) -> list[Component]:
        md, fe, ps = model.params.muscles["MD"], model.fe, model.pointset
        free = model.dofmap.add("md_chain", 2 * (len(nodes) - 1))
        pts = [origin] + [ps.add_node(p, free[2 * k], free[2 * k + 1]) for k, p in enumerate(nodes[1:])]
        along = unit(np.asarray(md.insertion_mm) - nodes[-1])
        n1 = model.dofmap.add("md_node1", 2)
        node1_x = nodes[-1] + fe.captor_length_mm * along
        node1 = ps.add_node(node1_x, n1[0], n1[1])
        model.connector = TensionConnector(node1, insertion, model.tension_dof)
        model.md_chain = _chain(model, pts, nodes, md.wrap_radius_mm, "md_contact", extra=[node1])
        model.nodes.update(node1=node1, node2=pts[-1])
        model.free_cable += pts[1:] + [node1]
        model.cable_anchors += list(nodes[1:]) + [node1_x]
        return [model.connector, model.md_chain.trusses, model.md_chain.contact]

    @staticmethod
    def path(model: ShoulderFE, x) -> np.ndarray:
        """The muscle's path, origin to insertion, as a polyline."""
        if isinstance(model.md_chain, AnalyticCable):
            return model.md_chain.polyline(x)
        return np.vstack([model.md_chain.polyline(x), x[model.nodes["node1"]], x[model.insertion_pts["MD"]]])

    def outputs(self, model: ShoulderFE, st: State) -> dict:
        length = (model.connector.length(st.x) if isinstance(model.md_chain, AnalyticCable)
                  else np.linalg.norm(np.diff(self.path(model, st.x), axis=0), axis=1).sum())
        return {"md_length_mm": float(length),
                "md_tension_N": st.u[model.tension_dof], **model.md_chain.outputs("md", st)}


class Supraspinatus:
    """Insertion -> truss chain over its circle -> node 7, pulled towards node 8 (its
    origin) by the ratio element. A deficient SS (ratio 0) has no chain: it would be a
    slack, singular cable."""

    def build(self, model: ShoulderFE) -> list[Component]:
        ss, ps = model.params.muscles["SS"], model.pointset
        insertion = ps.add_rigid(ss.insertion_mm, ORIGIN, model.humerus)
        node8 = ps.add_fixed(ss.origin_mm)
        model.insertion_pts["SS"], model.origin_pts["SS"] = insertion, node8
        model.nodes["node8"] = node8
        if ss.ratio <= 0.0:
            model.ss_chain, model.nodes["node7"] = None, insertion
            return []
        nodes = _chain_nodes(model, "SS", ss.insertion_mm, ss.origin_mm, model.fe.ss_overhang_mm)
        if model.fe.cable == "chain":
            pts = [insertion] + _free_nodes(model, "ss_chain", nodes[1:])
            model.ss_chain = _chain(model, pts, nodes, ss.wrap_radius_mm, "ss_contact", skip_first=True)
        else:
            pts = [insertion] + _free_nodes(model, "ss_node7", nodes[-1:])
            model.ss_chain = _analytic(model, "SS", insertion, pts[-1], nodes, "ss_contact", pts[1:])
        model.nodes["node7"] = pts[-1]
        model.free_cable += pts[1:]
        model.cable_anchors += list(nodes[len(nodes) + 1 - len(pts):])
        return model.ss_chain.components()

    def outputs(self, model: ShoulderFE, st: State) -> dict:
        if model.ss_chain is None:
            return {"ss_wrapped_nodes" if model.fe.cable == "chain" else "ss_wrap_deg": 0}
        return model.ss_chain.outputs("ss", st)


class RatioPairs:
    """The ratio user element: the captor (nodes 1-2) and the pairs of the other five
    muscles, each pulled with r_K F_MD. ``schedule``: optional callable alpha_deg -> the six
    ratios (MUSCLES order, r_MD = 1), replacing the constant ratios of the parameters."""

    def __init__(self, schedule: Callable[[float], Any] | None = None):
        self.schedule = schedule

    def build(self, model: ShoulderFE) -> list[Component]:
        ps, m = model.pointset, model.params.muscles
        pairs = []
        for name in MUSCLES[1:]:
            if name == "SS":
                pairs.append((model.nodes["node7"], model.nodes["node8"]))
                continue
            ins = ps.add_rigid(m[name].insertion_mm, ORIGIN, model.humerus)
            org = ps.add_fixed(m[name].origin_mm)
            model.insertion_pts[name], model.origin_pts[name] = ins, org
            pairs.append((ins, org))
        schedule = self.schedule
        ratios = (model.params.ratios[1:] if schedule is None
                  else (lambda step: np.asarray(schedule(step.alpha_deg))[1:]))
        if "node1" in model.nodes:
            model.uel = RatioElement((model.nodes["node1"], model.nodes["node2"]), pairs,
                                     model.fe.captor_stiffness_N_per_mm, model.fe.captor_length_mm, ratios)
        else:
            model.uel = RatioElement.from_force_dof(model.tension_dof, pairs, ratios)
        return [model.uel]


class CableStabilization:
    """Weak springs on the free cable nodes (the zero-tension start) and the adaptive
    springs the driver switches on to retry a step where the cables are slack."""

    def build(self, model: ShoulderFE) -> list[Component]:
        k = model.fe.cable_stabilization_N_per_mm
        comps: list[Component] = []
        model.stabilization = None
        if k > 0 and model.free_cable:
            model.stabilization = GroundSpring(model.free_cable, np.array(model.cable_anchors), k)
            comps.append(model.stabilization)
        model.adaptive = AdaptiveStabilization(model.free_cable)
        return comps + [model.adaptive]

    def outputs(self, model: ShoulderFE, st: State) -> dict:
        return {"stabilization_max_N": (float(np.abs(model.stabilization.forces(st.x)).max(initial=0.0))
                                        if model.stabilization else 0.0),
                "adaptive_stabilization_max_N": float(np.abs(model.adaptive.forces(st)).max(initial=0.0))}


class ArmLoads:
    """The arm's weight and the hand load on the humeral axis; gravity turns by -alpha_st
    in the scapula frame."""

    def build(self, model: ShoulderFE) -> list[Component]:
        p, ps = model.params, model.pointset
        arm = ps.add_rigid((0.0, -p.arm_com_mm), ORIGIN, model.humerus)
        hand = ps.add_rigid((0.0, -p.hand_distance_mm), ORIGIN, model.humerus)
        weights = np.array([p.arm_weight_N, p.hand_weight_N])

        def gravity(step) -> np.ndarray:
            return weights[:, None] * gravity_direction(step.alpha_st)[None, :]

        model.loads = PointLoad([arm, hand], gravity)
        return [model.loads]


class AbductionControl:
    """theta = alpha_gh exactly, on the MD connector's tension row."""

    def build(self, model: ShoulderFE) -> list[Component]:
        return [PrescribedAngle(model.tension_dof, int(model.humerus[2]), lambda step: step.alpha_gh)]


class HeadRelease:
    """A spring that holds the head while it is released into contact (off otherwise)."""

    def build(self, model: ShoulderFE) -> list[Component]:
        return [AdaptiveStabilization([model.centre], "release_anchor", "release_N_per_mm")]


def standard_parts(ratio_schedule=None) -> list:
    """The parts of the ball-socket model, in build order."""
    return [MiddleDeltoid(), Supraspinatus(), RatioPairs(ratio_schedule), CableStabilization(), ArmLoads(),
            AbductionControl()]
