"""The analytic wrapping cable: its length against the path construction of the chains,
its exact Jacobian against finite differences, and continuity where it wraps, unwraps and
where an end crosses its circle."""

import numpy as np
import pytest

from fecontact.fe.assembly import DofMap, System
from fecontact.fe.fdcheck import jacobian_error
from fecontact.fe.points import PointSet
from fecontact.fe.wrapping_cable import WrappingCable, WrappingConnector
from fecontact.shoulder2d.cable_paths import path_length

R = 10.0


def cable_system(p, q, connector=False):
    """Free end points p and q, the circle on a free rigid body (translation and turn)."""
    dm, ps = DofMap(), PointSet()
    body, dp, dq = dm.add("body", 3), dm.add("p", 2), dm.add("q", 2)
    c = ps.add_rigid((0.0, 0.0), (0.0, 0.0), body)
    a, b = ps.add_node(p, dp[0], dp[1]), ps.add_node(q, dq[0], dq[1])
    if connector:
        comp = WrappingConnector(a, b, c, R, 1, int(dm.add("tension", 1)[0]))
    else:
        comp = WrappingCable([a], [b], [c], R, 1, 30.0, 1e3)
    return System(dm, ps, [comp]), comp


def test_length_is_the_shortest_wrapped_path():
    rng = np.random.default_rng(1)
    for _ in range(50):
        p, q = rng.uniform(-30, 30, size=(2, 2))
        if min(np.linalg.norm(p), np.linalg.norm(q)) < 1.05 * R:
            continue
        system, cable = cable_system(p, q)
        x = system.state(np.zeros(system.n), None).x
        cuts = cable.arcs(x)[0] > 0
        reference = path_length(p, q, R, 1) if cuts else np.linalg.norm(q - p)
        assert cable.lengths(x)[0] == pytest.approx(reference, rel=1e-12)


@pytest.mark.parametrize("connector", [False, True])
def test_jacobian_matches_finite_differences(connector):
    rng = np.random.default_rng(2)
    kinds = {"wrapped": 0, "straight": 0, "end inside": 0}
    for _ in range(60):
        p, q = rng.uniform(-25, 25, size=(2, 2))
        system, cable = cable_system(p, q, connector)
        u = np.concatenate([rng.uniform(-1, 1, 2), rng.uniform(-0.3, 0.3, 1), rng.uniform(-2, 2, 4),
                            [40.0] if connector else []])
        x = system.state(u, None).x
        rho = np.linalg.norm(x[1:] - x[0], axis=1)
        if np.any(np.abs(rho - R) < 0.5):               # the capped curvature next to the circle
            continue
        kind = "end inside" if rho.min() < R else "wrapped" if cable.arcs(x)[0] > 0 else "straight"
        kinds[kind] += 1
        assert jacobian_error(system, u, None, 1e-6) < 1e-6, kind
    assert min(kinds.values()) >= 3, kinds


def _length_and_force(p, q):
    system, cable = cable_system(p, q)
    u = np.zeros(system.n)
    x = system.state(u, None).x
    return cable.lengths(x)[0], system.residual(u, None), cable.arcs(x)[0]


def test_continuous_through_the_wrap_switch_and_across_the_circle():
    """An end moving so that the chord starts to cut the circle (the arc grows from 0), and
    an end crossing the circle: length and force change by O(step), not by a jump."""
    q = np.array([25.0, R])                              # the chord y = R is tangent at x = 0
    for eps in (1e-4, 1e-6):
        above = _length_and_force(np.array([-25.0, R + eps]), q)
        below = _length_and_force(np.array([-25.0, R - eps]), q)
        assert above[2] == 0.0 < below[2]               # straight above, wrapped below
        assert abs(above[0] - below[0]) < 10 * eps
        assert np.abs(above[1] - below[1]).max() < 1e3 * 10 * eps / 30.0 + 1e-9
    far = np.array([-25.0, -8.0])
    for eps in (1e-4, 1e-6):
        out = _length_and_force(np.array([0.0, R + eps]), far)
        inside = _length_and_force(np.array([0.0, R - eps]), far)
        assert abs(out[0] - inside[0]) < 10 * np.sqrt(eps)
        assert np.abs(out[1] - inside[1]).max() < 1e3 * 10 * np.sqrt(eps)
