"""The cartilage as a stability formulation (two-way): the cap with its head held (its load
and exact stiffness against finite differences and against the loaded head), and the
recruitment solved with the cap on a small frame problem whose answers are known: the
unconstrained force where the cap holds it, the joint force equal to the cap's load, the
equality and bounds kept, the translation driven to zero by a large weight, and a stiff cap
with a high rim giving back the unconstrained solution."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fecontact.contact3d.cap_geometry import CapGeometry
from fecontact.contact3d.held_head import HeldHead
from fecontact.contact3d.loaded_head import LoadedHead
from fecontact.contact3d.parameters import Contact3DParameters
from fecontact.stability.formulations import Stability
from fecontact.stability.frame import solve_frame
from fecontact.stability.problem import FrameProblem
from fecontact.studies.osim_contact import subject_cap
from fecontact.studies.osim_contact_two_way import CartilageStability, CouplingSettings, load_map

RADIUS = 24.578322293452427
COARSE = Contact3DParameters(cap=CapGeometry(mesh_size_mm=2.0))


@pytest.fixture(scope="module")
def held():
    params = subject_cap(RADIUS, COARSE)
    return HeldHead(LoadedHead(params, [0.0], np.zeros((1, 3))))


def test_the_held_heads_stiffness_is_the_derivative_of_its_load(held):
    f = held.model.surface.frame
    centre = -0.15 * f[2] + 0.6 * f[0] + 0.2 * f[1]
    state = held.solve(centre)
    assert state.success, state.message
    lin = state.linearisation
    fd = np.zeros((3, 3))
    for j in range(3):
        step = np.zeros(3)
        step[j] = 1e-5
        plus, minus = held.solve(centre + step, lin.u), held.solve(centre - step, lin.u)
        fd[:, j] = (plus.linearisation.load - minus.linearisation.load) / 2e-5
    assert np.abs(fd - lin.stiffness).max() < 1e-6 * np.abs(lin.stiffness).max()
    assert lin.free_residual_N < 1e-6 and -lin.load @ f[2] > 100.0      # compressed, in balance
    # one Newton step of the linearisation from a nearby centre lands near the exact state
    near = held.solve(centre + 0.05 * f[0], lin.u).linearisation
    predicted = lin.load_at(near.centre)
    assert np.linalg.norm(predicted - near.load) < 0.02 * np.linalg.norm(near.load)


def test_the_held_heads_load_is_what_the_loaded_head_carries_there(held):
    f = held.model.surface.frame
    centre = -0.12 * f[2] - 0.4 * f[0] + 0.3 * f[1]
    lin = held.solve(centre).linearisation
    loaded = LoadedHead(held.model.params, [0.0, 1.0], np.array([0.5 * lin.load, lin.load]),
                        cap=held.model.surface)
    sweep = loaded.solve()
    assert sweep.success
    assert np.allclose(sweep.states[-1][loaded.head_dofs], centre, atol=1e-6)


def _frame_problem(shear_superior: float) -> FrameProblem:
    """Twelve unit 'muscles' (forces 0 to 1) balancing three moments; compression 400 to 700
    N per unit, a superior shear per unit about ``shear_superior`` (N), some far from it."""
    rng = np.random.default_rng(3)
    W = rng.normal(size=(3, 12))
    x_ref = np.full(12, 0.3)
    Cc = np.tile([400.0, 500.0, 600.0, 700.0, 450.0, 550.0], 2)
    V = np.vstack([np.linspace(-1.0, 1.0, 12) * 300.0 + shear_superior, np.linspace(1.0, -1.0, 12) * 30.0])
    return FrameProblem(W, W @ x_ref, np.ones(12), 0.0, Cc, np.zeros(2), V)


def _none(prob: FrameProblem):
    return solve_frame(prob, Stability("none", reserve_weight=None), path="convex")


def _tilt_deg(c, v) -> float:
    return float(np.degrees(np.arctan2(np.linalg.norm(v), c)))


def test_where_the_cap_holds_the_unconstrained_force_the_coupling_gives_it_back():
    prob = _frame_problem(100.0)
    free = _none(prob)
    cap = CartilageStability(RADIUS, COARSE)
    fr = cap.solve(prob, 0.0)
    assert fr.success, fr.message
    assert np.allclose(fr.x, free.x, atol=1e-5)
    L0, Lx = load_map(prob, cap.frame)
    load = L0 + Lx @ fr.x
    assert np.linalg.norm(load - fr.held.load) <= 1e-6 * np.linalg.norm(load)     # the joint force is the cap's
    assert fr.force_gap <= 1e-6 and fr.held.free_residual_N <= cap.held.atol


def test_a_force_beyond_what_the_cap_holds_is_tilted_back_with_the_equality_and_bounds_kept():
    cap = CartilageStability(RADIUS, COARSE)
    for shear in (260.0, 300.0):                  # the frames before, each warm from the last
        assert cap.solve(_frame_problem(shear), 0.0).success
    prob = _frame_problem(340.0)                  # the unconstrained force 33 deg from the axis
    free = _none(prob)
    fr = cap.solve(prob, 0.0)
    assert fr.success, fr.message
    assert _tilt_deg(free.compression, free.shear) > 32.0
    assert _tilt_deg(fr.compression, fr.shear) < _tilt_deg(free.compression, free.shear) - 4.0
    assert np.allclose(prob.W @ fr.x, prob.Q, atol=1e-7) and np.all(fr.x >= -1e-9) and np.all(fr.x <= 1 + 1e-9)
    assert fr.objective > 1.2 * free.objective
    L0, Lx = load_map(prob, cap.frame)
    assert np.linalg.norm(L0 + Lx @ fr.x - fr.held.load) <= 1e-6 * np.linalg.norm(L0 + Lx @ fr.x)
    assert fr.held.centre @ cap.frame[0] > 2.0    # the head rides up towards the superior rim


def test_a_large_weight_on_the_translation_holds_the_head_at_the_middle():
    prob = _frame_problem(60.0)
    translation = []
    for u in (0.0, 1e2, 1e5):
        cap = CartilageStability(RADIUS, COARSE, CouplingSettings(u=u))
        fr = cap.solve(prob, 0.0)
        assert fr.success, (u, fr.message)
        translation.append(float(np.linalg.norm(cap.frame[:2] @ fr.held.centre)))
    assert translation[0] > translation[1] > translation[2]
    assert translation[2] < 0.1 * translation[0]           # towards zero: the force towards the axis


def test_a_stiff_cap_with_a_high_rim_gives_back_the_unconstrained_solution():
    prob = _frame_problem(340.0)
    free = _none(prob)
    high = replace(COARSE, c10_MPa=10 * COARSE.c10_MPa, bulk_modulus_MPa=10 * COARSE.bulk_modulus_MPa)
    cap = CartilageStability(RADIUS, high, outline_mm=(46.0, 46.0))
    fr = cap.solve(prob, 0.0)
    assert fr.success, fr.message
    assert np.allclose(fr.x, free.x, atol=1e-4)


@pytest.mark.parametrize("argv, flag", [
    (["--model", "3d", "--stability", "contact"], "--stability"),
    (["--model", "2d", "--stability", "contact"], "--stability"),
    (["--model", "thoracoscapular", "--task", "lateral", "--stability", "contact", "--scale", "2"], "--scale"),
    (["--model", "thoracoscapular", "--task", "lateral", "--stability", "contact", "--contact"], "--contact"),
    (["--model", "thoracoscapular", "--task", "lateral", "--stability", "contact", "--path", "convex"], "--path"),
    (["--model", "thoracoscapular", "--task", "lateral", "--stability", "contact", "--u", "-1"], "--u"),
])
def test_the_cartilage_formulation_refuses_what_does_not_apply(argv, flag, tmp_path, capsys):
    from fecontact.cli.main import main

    out = tmp_path / "r"
    assert main(["recruit", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert flag in err and len(err.strip().splitlines()) == 1 and not out.exists()
