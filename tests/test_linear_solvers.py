"""The sparse direct solvers: each solves what SciPy's SuperLU solves, PARDISO reuses its
analysis while the pattern stays and redoes it when it changes, 'auto' falls back to
SuperLU without MKL, and a sweep gives the same results with either."""

import sys

import numpy as np
import pytest
import scipy.sparse as sp

from fecontact import ShoulderParameters
from fecontact.fe.linear_solvers import Pardiso, SuperLU, linear_solver, pardiso_available
from fecontact.shoulder2d.fe_model import ShoulderFE
from fecontact.shoulder2d.fe_parameters import FEParameters

needs_pardiso = pytest.mark.skipif(not pardiso_available(), reason="MKL PARDISO not available on this platform")


def random_system(n=200, seed=0, density=0.02):
    rng = np.random.default_rng(seed)
    a = sp.random(n, n, density=density, random_state=seed, format="csr") + sp.eye(n, format="csr") * 4.0
    a = a.tocsr()
    rows = np.repeat(np.arange(n), np.diff(a.indptr))
    a.data[(rng.uniform(size=a.nnz) < 0.05) & (rows != a.indices)] = 0.0     # explicit zeros in the pattern
    return a, rng.normal(size=n)


@pytest.mark.parametrize("name", ["superlu", pytest.param("pardiso", marks=needs_pardiso)])
def test_each_solver_solves_a_nonsymmetric_system(name):
    a, b = random_system()
    x = linear_solver(name).solve(a, b)
    assert np.abs(a @ x - b).max() < 1e-10 * np.abs(b).max()


@needs_pardiso
def test_pardiso_reuses_its_analysis_until_the_pattern_changes():
    solver = Pardiso()
    a, b = random_system()
    solver.solve(a, b)
    first = solver._pattern
    a2 = a.copy()
    a2.data *= 1.5                                        # same pattern, new values
    x2 = solver.solve(a2, b)
    assert solver._pattern is first
    assert np.allclose(a2 @ x2, b, atol=1e-10)
    a3, b3 = random_system(seed=1)                        # a new pattern: analysed again
    x3 = solver.solve(a3, b3)
    assert solver._pattern is not first and np.allclose(a3 @ x3, b3, atol=1e-10)


@needs_pardiso
def test_pardiso_solves_several_right_hand_sides_itself(monkeypatch):
    """Four right-hand sides at once (the held head's condensation): PARDISO's answer, not
    SuperLU's rescue of a wrongly ordered one (a C-ordered block came back with errors of
    order one)."""
    a, _ = random_system()
    b = np.random.default_rng(4).normal(size=(a.shape[0], 4))
    monkeypatch.setattr(SuperLU, "solve", lambda self, k, rhs: pytest.fail("PARDISO's answer was redone"))
    x = Pardiso().solve(a, b)
    assert x.shape == b.shape and np.abs(a @ x - b).max() < 1e-10 * np.abs(b).max()


@needs_pardiso
@pytest.mark.parametrize("error", [1e-6, 1e-3])
def test_an_inaccurate_pardiso_answer_is_redone_by_superlu(monkeypatch, error):
    """A PARDISO answer whose residual exceeds REFINE_LIMIT (1e-8) of the right-hand side
    (here 1e-6 or 1e-3 of it, as a perturbed pivot can leave) is not returned: SuperLU's is."""
    solver = Pardiso()
    a, b = random_system()
    exact = SuperLU().solve(a, b)
    inexact = exact + error * np.abs(b).max() / 4.0 * np.random.default_rng(2).normal(size=len(b))
    assert np.abs(a @ inexact - b).max() > 10 * Pardiso.REFINE_LIMIT * np.abs(b).max()
    monkeypatch.setattr(solver._solver, "_call_pardiso", lambda k, rhs: inexact.copy())
    x = solver.solve(a, b)
    assert np.abs(a @ x - b).max() < 1e-10 * np.abs(b).max()


def test_auto_falls_back_to_superlu_without_mkl(monkeypatch):
    monkeypatch.setitem(sys.modules, "pypardiso", None)     # import fails as on a platform without MKL
    assert isinstance(linear_solver("auto"), SuperLU)
    with pytest.raises(ImportError):
        linear_solver("pardiso")


@needs_pardiso
def test_sweeps_agree_with_either_solver():
    p, angles = ShoulderParameters(), np.array([10.0, 30.0, 90.0, 150.0])
    tables = [ShoulderFE(p, FEParameters(linear_solver=s), head="free").sweep(angles).table()
              for s in ("superlu", "pardiso")]
    for col in ("translation_si_mm", "F_GH_N", "max_pressure_MPa"):
        assert np.allclose(tables[0][col], tables[1][col], rtol=1e-7, atol=1e-7), col


def test_asking_for_pardiso_without_mkl_is_a_parameter_error(monkeypatch):
    """The parameters can be made and written anywhere; building a model on a machine without
    MKL says what to install."""
    from fecontact.errors import InputError

    monkeypatch.setitem(sys.modules, "pypardiso", None)
    fe = FEParameters(linear_solver="pardiso")
    with pytest.raises(InputError, match=r"linear_solver: 'pardiso' needs MKL PARDISO.*fecontact\[pardiso\]"):
        fe.check_machine()
    with pytest.raises(InputError, match=r"linear_solver: 'pardiso' needs MKL PARDISO"):
        ShoulderFE(ShoulderParameters(), fe)
    FEParameters(linear_solver="auto").check_machine()
