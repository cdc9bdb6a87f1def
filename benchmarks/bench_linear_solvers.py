"""Sparse direct solvers on the articular-contact Jacobians: the free block at 30 degrees
(converged, with its explicit zeros) on meshes of 0.7 to 0.0875 mm. Times one numeric
factorisation plus solve with the symbolic analysis reused where the library allows it,
and the relative residual. Candidates: SciPy's SuperLU (always), MKL PARDISO (pypardiso,
the optional extra pardiso), KLU and UMFPACK (kvxopt, measured when installed:
``pip install kvxopt``).

Run: python benchmarks/bench_linear_solvers.py
"""

import time

import numpy as np
import scipy.sparse.linalg as spla

from fecontact import ShoulderParameters
from fecontact.fe.linear_solvers import Pardiso, pardiso_available
from fecontact.shoulder2d.fe_model import ShoulderFE
from fecontact.shoulder2d.fe_parameters import FEParameters


def jacobian(mesh_mm: float):
    model = ShoulderFE(ShoulderParameters(), FEParameters(mesh_size_mm=mesh_mm, linear_solver="superlu"), head="free")
    u = model.sweep(np.array([30.0])).states[0]
    r, k = model.system.assemble_free(u, model.step(30.0))
    return k.sorted_indices(), -r[model.system.free]


def timed(solve, reps):
    x = solve()
    t = time.perf_counter()
    for _ in range(reps):
        solve()
    return (time.perf_counter() - t) / reps, x


def candidates(k, b):
    kz = k.tocsc()
    kz.eliminate_zeros()
    out = {"SuperLU (zeros dropped)": lambda: spla.spsolve(kz, b)}
    if pardiso_available():
        pardiso = Pardiso()
        out["PARDISO (analysis reused)"] = lambda: pardiso.solve(k, b)
    try:
        import kvxopt
        from kvxopt import klu, umfpack
    except ImportError:
        return out
    coo = kz.tocoo()

    def matrix():
        return kvxopt.spmatrix(coo.data, coo.row.tolist(), coo.col.tolist(), kz.shape)

    a = matrix()
    fk, fu = klu.symbolic(a), umfpack.symbolic(a)

    def with_klu():
        m, x = matrix(), kvxopt.matrix(b)
        klu.solve(m, fk, klu.numeric(m, fk), x)
        return np.array(x).ravel()

    def with_umfpack():
        m, x = matrix(), kvxopt.matrix(b)
        umfpack.solve(m, umfpack.numeric(m, fu), x)
        return np.array(x).ravel()

    out["KLU (kvxopt, symbolic reused)"] = with_klu
    out["UMFPACK (kvxopt, symbolic reused)"] = with_umfpack
    return out


def main():
    for h in (0.7, 0.35, 0.175, 0.0875):
        k, b = jacobian(h)
        reps = 100 if k.shape[0] < 2000 else 10 if k.shape[0] < 10000 else 3
        print(f"mesh {h} mm: {k.shape[0]} free unknowns, {k.nnz} stored entries")
        for name, solve in candidates(k, b).items():
            t, x = timed(solve, reps)
            rel = np.abs(k @ x - b).max() / np.abs(b).max()
            print(f"   {name:36s} {1e3 * t:9.3f} ms   relative residual {rel:.1e}")


if __name__ == "__main__":
    main()
