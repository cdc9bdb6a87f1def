"""Sparse direct solvers for the Newton corrections, behind one contract.

The Jacobian's sparsity pattern is fixed for a system (components emit a fixed structure),
so the symbolic analysis (ordering, elimination tree) is done once and only the numeric
factorisation is repeated each iteration. Measured on this package's articular-contact
Jacobians, PARDISO (Intel MKL, through pypardiso) with its analysis reused takes 0.9 ms per
solve at 1139 unknowns to SciPy's SuperLU's 2.7, and 15 ms to 149 at 16 129; KLU and
UMFPACK (through kvxopt) were slower than PARDISO at every size, KLU slower than SuperLU on
the finest mesh. SuperLU is used for small systems and where MKL is not installed (the
optional extra ``pardiso``; x86-64 only): it refactors from scratch, after dropping the
pattern's explicit zeros, which it would otherwise factor.
"""

from __future__ import annotations

import glob
import os
import sys
import warnings
from typing import Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

SOLVERS = ("auto", "pardiso", "superlu")


@runtime_checkable
class LinearSolver(Protocol):
    """Solves K x = b for a square CSR matrix K whose pattern may repeat between calls.

    Parameters
    ----------
    *args, **kwargs
        Unused: a protocol is a type to implement, not to instantiate.
    """

    name: str

    def solve(self, k: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        """Solve K x = b.


        Parameters
        ----------
        k : scipy.sparse.csr_matrix
            The square matrix K.
        b : ndarray
            The right-hand side.

        Returns
        -------
        ndarray
            x.
        """
        ...


class SuperLU:
    """SciPy's SuperLU: a full factorisation per call, explicit zeros dropped first."""

    name = "superlu"

    def solve(self, k: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        """Solve K x = b.


        Parameters
        ----------
        k : scipy.sparse.csr_matrix
            The square matrix K.
        b : ndarray
            The right-hand side.

        Returns
        -------
        ndarray
            x.
        """
        kc = k.tocsc()
        kc.eliminate_zeros()
        with warnings.catch_warnings():               # a singular K: NaN, which every caller checks
            warnings.simplefilter("ignore", spla.MatrixRankWarning)
            return np.asarray(spla.spsolve(kc, b))


PARDISO_SETTINGS = {0: 1, 1: 2, 7: 20, 9: 13, 10: 1, 12: 1}
"""iparm (0-based): user settings, nested-dissection ordering, up to 20 steps of iterative
refinement, pivot perturbation 1e-13, scaling and weighted matching. PARDISO pivots
statically: the zero diagonal of the contact multipliers' rows is perturbed in nearly every
solve of a contact model, and its two default refinement steps left a median relative
residual of 4e-6 on the articular-contact sweep; 20 steps bring it to 7e-16."""


class Pardiso:
    """MKL PARDISO (real nonsymmetric), the analysis redone only when the pattern changes.
    Zero or near-zero pivots are perturbed by PARDISO and corrected by iterative
    refinement (``PARDISO_SETTINGS``); a solve that still leaves a residual above
    ``REFINE_LIMIT`` of the right-hand side (1.5 % of the solves of the articular-contact
    sweep) is redone by SuperLU, so a Newton step is never worse than SuperLU's."""

    name = "pardiso"
    REFINE_LIMIT = 1e-8

    def __init__(self):
        import pypardiso

        _locate_mkl()
        self._solver = pypardiso.PyPardisoSolver(mtype=11)
        for i, v in PARDISO_SETTINGS.items():
            self._solver.iparm[i] = v
        self._pattern: tuple[np.ndarray, np.ndarray] | None = None

    def _analyse(self, k: sp.csr_matrix) -> None:
        self._solver._check_A(k)
        self._solver.set_phase(11)
        self._solver._call_pardiso(k, np.zeros(k.shape[0]))
        self._pattern = (k.indptr.copy(), k.indices.copy())

    def solve(self, k: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        """Solve K x = b; the analysis is redone only when K's pattern changes, and SuperLU
        redoes a solve PARDISO leaves inaccurate. Several right-hand sides (the columns of a
        2D ``b``) go to PARDISO in column-major order, as it reads them.


        Parameters
        ----------
        k : scipy.sparse.csr_matrix
            The square matrix K.
        b : ndarray
            The right-hand side.

        Returns
        -------
        ndarray
            x.
        """
        if not k.has_sorted_indices:
            k = k.sorted_indices()
        same = (self._pattern is not None and np.array_equal(self._pattern[0], k.indptr)
                and np.array_equal(self._pattern[1], k.indices))
        if not same:
            self._analyse(k)
        self._solver.set_phase(23)
        try:
            x = self._solver._call_pardiso(k, np.asfortranarray(b, dtype=float))   # columns contiguous
        except Exception:  # noqa: BLE001 - a PARDISO error code (e.g. a zero pivot): SuperLU says why
            return SuperLU().solve(k, b)
        scale = max(float(np.abs(b).max(initial=0.0)), 1e-300)
        if not np.all(np.isfinite(x)) or float(np.abs(k @ x - b).max(initial=0.0)) > self.REFINE_LIMIT * scale:
            return SuperLU().solve(k, b)
        return x

    def __del__(self):
        try:
            self._solver.free_memory(everything=False)
        except Exception:  # noqa: BLE001 - interpreter shutdown, nothing to free
            pass


def _locate_mkl() -> None:
    """pypardiso searches the whole installation for MKL's runtime library at every solver
    it makes (0.8 s here, where the loader cannot find it by name); point it at the place
    the mkl wheel installs it, through the variable it reads first."""
    if "PYPARDISO_MKL_RT" in os.environ:
        return
    for pattern in ("lib/libmkl_rt.so*", "lib/libmkl_rt*.dylib", "Library/bin/mkl_rt*.dll"):
        found = sorted(glob.glob(os.path.join(sys.prefix, pattern)), key=len)
        if found:
            os.environ["PYPARDISO_MKL_RT"] = found[0]
            return


def pardiso_available() -> bool:
    """Whether PARDISO loads here (pypardiso and MKL installed and loadable).

    Returns
    -------
    bool
        True where a ``Pardiso`` solver can be made.
    """
    try:
        Pardiso()
    except Exception:  # noqa: BLE001 - ImportError, or MKL present but not loadable
        return False
    return True


AUTO_PARDISO_FROM = 1000
"""'auto' takes PARDISO from this many unknowns: below, both solve in well under a
millisecond (0.45 against 0.6 ms at 316 unknowns) and loading MKL (0.24 s, once per
process) would cost more than it saves; at 1139 unknowns PARDISO takes 1.1 ms to
SuperLU's 2.7."""


def linear_solver(name: str = "auto", size: int | None = None) -> LinearSolver:
    """The solver called ``name``: 'pardiso', 'superlu', or 'auto' (PARDISO where it
    loads and the system has at least ``AUTO_PARDISO_FROM`` unknowns, else SuperLU).

    Parameters
    ----------
    name : {"auto", "pardiso", "superlu"}
        The solver.
    size : int, optional
        The number of unknowns (for "auto"; None: PARDISO where it loads).

    Returns
    -------
    LinearSolver
        A ``Pardiso`` or ``SuperLU``.

    Raises
    ------
    ValueError
        Where ``name`` is not one of ``SOLVERS``.
    """
    if name not in SOLVERS:
        raise ValueError(f"linear solver {name!r} is not one of {', '.join(SOLVERS)}")
    if name == "superlu" or (name == "auto" and size is not None and size < AUTO_PARDISO_FROM):
        return SuperLU()
    try:
        return Pardiso()
    except Exception:  # noqa: BLE001 - ImportError, or MKL present but not loadable
        if name == "pardiso":
            raise
        return SuperLU()
