"""Property tests of the kernel (hypothesis): every component's Jacobian matches central
finite differences on random states, and the components are objective: a rigid rotation of
the whole configuration rotates their forces and leaves their magnitudes (and the
continuum's energy) unchanged."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from skfem import MeshQuad

from fecontact.fe.actuators import TensionConnector
from fecontact.fe.assembly import DofMap, System
from fecontact.fe.contact import CircleContact
from fecontact.fe.continuum import HyperelasticContinuum
from fecontact.fe.contribution import PointTerms, State
from fecontact.fe.fdcheck import jacobian_error
from fecontact.fe.materials import NeoHookean
from fecontact.fe.points import PointSet
from fecontact.fe.ratio_element import RatioElement
from fecontact.fe.truss import Truss

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
finite = st.floats(-1.0, 1.0, allow_nan=False)


def free_points(coords):
    """Free nodes at ``coords`` (n, 2), two unknowns each, and a DOF map."""
    dm, ps = DofMap(), PointSet()
    d = dm.add("nodes", 2 * len(coords))
    pts = [ps.add_node(c, d[2 * k], d[2 * k + 1]) for k, c in enumerate(coords)]
    return dm, ps, pts


def point_components(pts, extra):
    """A truss, a tension-only truss, a connector, a ratio element and a contact, on five
    points; ``extra``: DOFs of the connector tension and the contact multipliers."""
    return [Truss([pts[0], pts[1]], [pts[1], pts[2]], [8.0, 11.0], 500.0),
            Truss([pts[3]], [pts[4]], [3.0], 200.0, tension_only=True),
            TensionConnector(pts[0], pts[3], int(extra[0])),
            RatioElement((pts[1], pts[2]), [(pts[3], pts[4]), (pts[0], pts[4])], 300.0, 9.0, [0.7, 0.4]),
            CircleContact([pts[2], pts[3]], pts[4], 5.0, extra[1:3], complementarity_scale=30.0)]


BASE = np.array([[0.0, 0.0], [9.0, 1.0], [18.0, -2.0], [4.0, 8.0], [6.0, 14.0]])


@SETTINGS
@given(st.lists(finite, min_size=13, max_size=13))
def test_point_component_jacobians_match_finite_differences(values):
    dm, ps, pts = free_points(BASE)
    extra = dm.add("extra", 3)
    system = System(dm, ps, point_components(pts, extra))
    v = np.array(values)
    u = np.concatenate([2.0 * v[:10], [20.0 * v[10], 5.0 + 5.0 * v[11], 40.0 + 30.0 * v[12]]])
    # keep away from the tension-only switch and the contact's active-set boundary, where
    # the residual has a kink and no finite difference can agree
    x = ps.positions(u)
    stretch = np.linalg.norm(x[4] - x[3]) - 3.0
    gaps = np.linalg.norm(x[[2, 3]] - x[4], axis=1) - 5.0
    switch = u[extra[1:3]] - 30.0 * (gaps - 1e-8)
    if abs(stretch) < 1e-3 or np.any(np.abs(switch) < 1e-2):
        return
    assert jacobian_error(system, u, None) < 1e-6


@SETTINGS
@given(st.lists(st.floats(-0.15, 0.15, allow_nan=False), min_size=8, max_size=8))
def test_continuum_jacobian_matches_finite_differences(values):
    cont = HyperelasticContinuum(MeshQuad(), NeoHookean(1.8, 34.8))
    dm = DofMap()
    dm.claim("u", cont)
    system = System(dm, PointSet(), [cont])
    assert jacobian_error(system, np.array(values), None) < 1e-6


def rotation(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def point_forces(terms: PointTerms, n_points: int) -> np.ndarray:
    """The residual forces summed per point (n, 2)."""
    f = np.zeros((n_points, 2))
    np.add.at(f, terms.force_pts, terms.force)
    return f


@SETTINGS
@given(st.lists(finite, min_size=10, max_size=10), st.floats(-np.pi, np.pi))
def test_point_components_are_objective(values, theta):
    R = rotation(theta)
    dm, ps, pts = free_points(BASE)
    extra = dm.add("extra", 3)
    ps.freeze()
    comps = point_components(pts, extra)
    u = np.concatenate([2.0 * np.array(values), [25.0, 4.0, 60.0]])
    x = ps.positions(u)
    x_rot = x @ R.T                                   # the whole configuration turned rigidly
    for comp in comps:
        f = point_forces(comp.terms(State(u, x, None)), len(x))
        f_rot = point_forces(comp.terms(State(u, x_rot, None)), len(x))
        assert np.allclose(f_rot, f @ R.T, atol=1e-9 * max(1.0, np.abs(f).max()))


@SETTINGS
@given(st.lists(st.floats(-0.2, 0.2, allow_nan=False), min_size=8, max_size=8), st.floats(-np.pi, np.pi))
def test_continuum_is_objective(values, theta):
    """u' = R (X + u) - X: the internal forces rotate with the body, their sum stays zero."""
    mesh = MeshQuad()
    cont = HyperelasticContinuum(mesh, NeoHookean(1.8, 34.8))
    dm = DofMap()
    dm.claim("u", cont)
    nd = cont.node_dofs(np.arange(mesh.nvertices))
    u = np.array(values)
    X = mesh.p.T
    x_rot = (X + u[nd]) @ rotation(theta).T
    u_rot = np.zeros_like(u)
    u_rot[nd] = x_rot - X

    def nodal(uu):
        t = cont.terms(State(uu, np.zeros((0, 2)), None))
        r = np.zeros(dm.size)
        np.add.at(r, t.res_dofs, t.res)
        return r[nd]

    f, f_rot = nodal(u), nodal(u_rot)
    assert np.allclose(f_rot, f @ rotation(theta).T, atol=1e-9 * max(1.0, np.abs(f).max()))
    assert np.allclose(f_rot.sum(axis=0), 0.0, atol=1e-9 * max(1.0, np.abs(f).max()))
