"""Mutation testing of the physics: realistic one-line mutants of the kernel and the models,
each run against the tests that should catch it; prints every mutant, whether the tests
killed it, and the kill rate.

Each mutant is applied to a copy of the package in a temporary folder (the working tree is
never touched) and its tests run with that copy first on the path.

Run: python benchmarks/mutation_score.py [--jobs 2] [--only NAME[,NAME]] [--from K]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KERNEL = ["tests/test_fe_components.py", "tests/test_kernel_properties.py", "tests/test_verification.py",
          "fecontact/fe"]
BS = ["tests/test_bs.py", "tests/test_algebraic.py"]
AC = ["tests/test_ac.py"]
STABILITY = ["tests/test_stability.py", "tests/test_orthoload.py"]
THREE_D = ["tests/test_recruitment3d.py"]

CABLE = ["tests/test_wrapping_cable.py", "tests/test_verification.py"]
OSIM = ["tests/test_osim.py"]
COMPONENTS = ["tests/test_fe_components.py"]
SOLVERS = ["tests/test_linear_solvers.py"]
RANK = ["tests/test_osim.py::test_the_closed_chain_rank_does_not_change_with_the_units"]
MAPS = ["tests/test_maps_cache.py"]
STUDY = ["tests/test_uncertainty.py", "tests/test_uncertainty_folder.py", "-m", "not slow"]
HOSTILE = ["tests/test_hardening2.py", "tests/test_result_folder.py"]
FRAME = ["tests/test_stability.py::test_a_frame_without_a_solution_has_the_unknowns_of_a_solved_one"]
TWO_WAY = ["tests/test_osim_contact_two_way.py", "-m", "not slow"]
ONE_WAY = ["tests/test_osim_contact.py", "-m", "not slow"]

# (name, file, the line as it is, the mutant, tests)
MUTANTS = [
    ("wrapping cable: span curvature R instead of R^2", "fecontact/fe/wrapping_cable.py",
     "f2 = np.where(outside, radius**2 / (np.maximum(span, MIN_SPAN * radius) * rho2), 0.0)",
     "f2 = np.where(outside, radius / (np.maximum(span, MIN_SPAN * radius) * rho2), 0.0)", CABLE),
    ("wrapping cable: the circle pulled the wrong way", "fecontact/fe/wrapping_cable.py",
     'grads = {"p": g_p, "q": g_q, "c": -(g_p + g_q)}', 'grads = {"p": g_p, "q": g_q, "c": g_p + g_q}', CABLE),
    ("wrapping cable: wraps where the chord misses the circle", "fecontact/fe/wrapping_cable.py",
     "cuts = np.linalg.norm(p + t[:, None] * pq - c, axis=1) < self.radius",
     "cuts = np.linalg.norm(p + t[:, None] * pq - c, axis=1) < 1.5 * self.radius", CABLE),
    ("pressure without thickness", "fecontact/shoulder2d/cartilage.py",
     "return st.u[self.contact.mult] / (self.tributary * self.thickness_mm)",
     "return st.u[self.contact.mult] / self.tributary", AC),
    ("F_MD reads the AD column", "fecontact/shoulder2d/algebraic.py",
     "return self.muscle_forces[:, 0]", "return self.muscle_forces[:, 1]", BS),
    ("circle perimeter 0.6", "fecontact/stability/formulations.py",
     "circle_limit: float = 0.5", "circle_limit: float = 0.6", STABILITY),
    ("tension-only switch inverted", "fecontact/fe/truss.py", "taut = n > 0.0", "taut = n < 0.0", KERNEL),
    ("line search disabled", "fecontact/fe/solver.py",
     "if np.isfinite(n_t) and (n_t < opt.accept_growth * merit0 or n_t <= opt.atol):", "if True:", KERNEL),
    ("truss stiffness EA/L0 halved", "fecontact/fe/truss.py",
     "k = self.EA / self.rest_length", "k = 0.5 * self.EA / self.rest_length", KERNEL),
    ("geometric stiffness sign", "fecontact/fe/_blocks.py",
     'return (tension / length)[:, None, None] * (EYE - outer(e, e))',
     'return -(tension / length)[:, None, None] * (EYE - outer(e, e))', KERNEL),
    ("contact gap sign", "fecontact/fe/contact.py", "return d / r[:, None], r, r - self.radius",
     "return d / r[:, None], r, self.radius - r", KERNEL),
    ("contact force on the centre", "fecontact/fe/contact.py",
     "force_pts=np.concatenate([self.pts, c]), force=np.concatenate([-f, f]),",
     "force_pts=np.concatenate([self.pts, c]), force=np.concatenate([-f, 0 * f]),", KERNEL),
    ("captor without rest length", "fecontact/fe/ratio_element.py",
     "return float(self.kc * (chord(x, self.c1, self.c2)[1][0] - self.lc0))",
     "return float(self.kc * chord(x, self.c1, self.c2)[1][0])", KERNEL),
    ("isochoric exponent", "fecontact/fe/materials.py",
     "return 2.0 * self.c10 * j ** (-2.0 / 3.0) * (F - i1 / 3.0 * inv_t2(F))",
     "return 2.0 * self.c10 * j ** (-1.0 / 3.0) * (F - i1 / 3.0 * inv_t2(F))", KERNEL),
    ("volumetric pressure halved", "fecontact/fe/materials.py",
     "return self.bulk_modulus * (j - 1.0)", "return 0.5 * self.bulk_modulus * (j - 1.0)", KERNEL),
    ("mean dilatation unweighted", "fecontact/fe/continuum.py",
     "theta = (j * self.dx).sum(axis=1) / self.volume", "theta = j.mean(axis=1)", KERNEL),
    ("rigid-point Jacobian sign", "fecontact/fe/points.py",
     "jac[:, 0, 2] = -s * sx - c * sy", "jac[:, 0, 2] = s * sx - c * sy", KERNEL),
    ("rotation curvature dropped", "fecontact/fe/points.py",
     "return -rs * (self.dofs[:, 2] >= 0)[:, None]", "return 0 * rs", KERNEL),
    ("gravity not turned with the scapula", "fecontact/shoulder2d/loads.py",
     "return np.stack([-np.sin(alpha_st), -np.cos(alpha_st)], axis=-1)",
     "return np.stack([np.sin(alpha_st), -np.cos(alpha_st)], axis=-1)", BS),
    ("rhythm inverted", "fecontact/shoulder2d/parameters.py",
     "gh = alpha * self.rhythm / (1.0 + self.rhythm)", "gh = alpha / (1.0 + self.rhythm)", BS),
    ("contact angle sign", "fecontact/core/joint_force.py",
     "return np.degrees(np.arctan2(-f[..., 1], f[..., 0]))", "return np.degrees(np.arctan2(f[..., 1], f[..., 0]))",
     BS),
    ("stability ratio on the magnitude", "fecontact/core/joint_force.py",
     "return shear_ratio(f[..., 0], f[..., 1:2])", "return shear_ratio(np.linalg.norm(f, axis=-1), f[..., 1:2])",
     BS),
    ("glenoid compression sign", "fecontact/core/joint_force.py",
     'return np.einsum("...i,...i->...", f, g[..., -1, :]), -np.einsum("...ij,...j->...i", g[..., :-1, :], f)',
     'return -np.einsum("...i,...i->...", f, g[..., -1, :]), -np.einsum("...ij,...j->...i", g[..., :-1, :], f)',
     STABILITY + THREE_D),
    ("polynomial in per mille", "fecontact/stability/formulations.py",
     "return np.polyval(c, b) / 100.0, np.polyval(np.polyder(c), b) / 100.0",
     "return np.polyval(c, b) / 1000.0, np.polyval(np.polyder(c), b) / 1000.0", STABILITY),
    ("cavity radius formula", "fecontact/stability/formulations.py",
     "return (self.glenoid_height_mm**2 / 4 + self.glenoid_depth_mm**2) / (2 * self.glenoid_depth_mm)",
     "return (self.glenoid_height_mm**2 / 4 + self.glenoid_depth_mm**2) / self.glenoid_depth_mm", STABILITY),
    ("activations not squared", "fecontact/stability/problem.py",
     "w = 2.0 / prob.fmax**2", "w = 2.0 / prob.fmax", STABILITY),
    ("planar penalty gradient", "fecontact/stability/problem.py",
     "return q, -2 * q / c, 2 * v / (c * c)", "return q, -q / c, 2 * v / (c * c)", STABILITY),
    ("subject body weight", "fecontact/shoulder3d/orthoload.py", "BODY_WEIGHT_N = 830.0", "BODY_WEIGHT_N = 750.0",
     STABILITY),
    ("pseudo-inverse unweighted", "fecontact/shoulder3d/recruitment.py",
     "Wplus = Einv @ W.T @ np.linalg.pinv(W @ Einv @ W.T, rcond=1e-10)",
     "Wplus = W.T @ np.linalg.pinv(W @ W.T, rcond=1e-10)", THREE_D),
    ("joint reaction sign of the muscles", "fecontact/shoulder3d/recruitment.py",
     'reaction = s.rest_reaction[k] - forces @ s.directions[k] if status == "ok" else np.full(3, np.nan)',
     'reaction = s.rest_reaction[k] + forces @ s.directions[k] if status == "ok" else np.full(3, np.nan)', THREE_D),
    ("arm weight at the hand", "fecontact/shoulder2d/fe_parts.py",
     "arm = ps.add_rigid((0.0, -p.arm_com_mm), ORIGIN, model.humerus)",
     "arm = ps.add_rigid((0.0, -p.hand_distance_mm), ORIGIN, model.humerus)", BS),
    ("abduction prescribed as the scapular part", "fecontact/shoulder2d/fe_parts.py",
     "lambda step: step.alpha_gh)]", "lambda step: step.alpha_st)]", BS),
    ("contact-width edge linear in p", "fecontact/shoulder2d/cartilage.py",
     "s, q = self.arc_position, p**2", "s, q = self.arc_position, p", AC),
    ("tributary length whole segments", "fecontact/shoulder2d/mesh.py",
     "out[:-1] += seg / 2", "out[:-1] += seg", AC + KERNEL),
    ("head force sign", "fecontact/shoulder2d/cartilage.py",
     "return -self.contact.forces(st).sum(axis=0)", "return self.contact.forces(st).sum(axis=0)", AC),
    ("ratio schedule ignored", "fecontact/shoulder2d/fe_parts.py",
     "ratios = (model.params.ratios[1:] if schedule is None", "ratios = (model.params.ratios[1:] if True", BS + AC),
    ("connector pulls the wrong way", "fecontact/fe/actuators.py",
     "line.ps = np.concatenate([-e, e])", "line.ps = np.concatenate([e, -e])", KERNEL + BS),
    ("moment weight in the convergence test", "fecontact/shoulder2d/fe_model.py",
     "w[self.humerus[2]] = 1.0 / MOMENT_LENGTH_MM", "w[self.humerus[2]] = 1.0e-6", BS),
    ("osim: deactivation at the activation time constant", "fecontact/osim/recruitment.py",
     "lower = np.maximum(a - a * k * dt / DEACTIVATION_TIME_S, 0.0)",
     "lower = np.maximum(a - a * k * dt / ACTIVATION_TIME_S, 0.0)", OSIM),
    ("osim: rank tolerance drops reachable directions", "fecontact/osim/recruitment.py",
     "RANK_RTOL = 1e-9", "RANK_RTOL = 1e-3", OSIM),
    ("osim: superior and anterior swapped", "fecontact/osim/glenoid.py",
     "return np.stack([-z, -y, x], axis=-2)", "return np.stack([-y, -z, x], axis=-2)", OSIM),
    ("osim: the published reserve weights by joint", "fecontact/osim/recruitment.py",
     "joints = list(maps.coordinate_joints[:len(maps.reserves)])",
     "joints = [by_coord.get(c, \"\") for c in maps.reserve_coordinates]", OSIM),
    ("osim: motion filtered at 6 Hz", "fecontact/osim/motion.py", "CUTOFF_HZ = 3.0", "CUTOFF_HZ = 6.0", OSIM),
    ("osim: baseline without passive forces", "fecontact/osim/linear_maps.py",
     "        self._muscle_forces(pf)\n", "        self._muscle_forces(0 * pf)\n", OSIM),
    ("osim: curve cavity through the glenoid centre", "fecontact/osim/tasks.py",
     '"cavity_centre_mm": 90.0', '"cavity_centre_mm": 100.0', OSIM),
    # the newer layers: the kernel's force-DOF and march paths, PARDISO, the closed chain, the maps
    # cache and the uncertainty study (its folder, samples, scheduler and analysis)
    ("ratio pairs of a force DOF: origin side sign", "fecontact/fe/ratio_element.py",
     "pairs.ps = np.concatenate([-r[:, None] * ek, r[:, None] * ek])",
     "pairs.ps = np.concatenate([-r[:, None] * ek, -r[:, None] * ek])", COMPONENTS),
    ("march: any failed increment ends at a known limit", "fecontact/fe/solver.py",
     "small = abs(t_try - t_cur) <= opt.limit_increment", "small = True", COMPONENTS),
    ("PARDISO refinement limit 1e-2", "fecontact/fe/linear_solvers.py",
     "REFINE_LIMIT = 1e-8", "REFINE_LIMIT = 1e-2", SOLVERS),
    ("osim: absolute rank tolerance", "fecontact/osim/recruitment.py",
     "r = int((S > rtol * S[0]).sum())", "r = int((S > rtol).sum())", RANK),
    ("maps cache: key without the route", "fecontact/io/maps_cache.py",
     'f"{method}:v{MAPS_VERSION}"', 'f"v{MAPS_VERSION}"', MAPS),
    ("maps cache: another key served", "fecontact/io/maps_cache.py",
     'if "cache_key" not in data.files or str(data["cache_key"]) != key:', 'if "cache_key" not in data.files:', MAPS),
    ("maps cache: non-finite maps served", "fecontact/osim/linear_maps.py",
     'if value.dtype.kind != "f" or not np.all(np.isfinite(value)):', 'if value.dtype.kind != "f":', MAPS),
    ("resume: the keys both definitions have", "fecontact/io/sample_store.py",
     "for k in set(held) | set(definition) if", "for k in set(held) & set(definition) if", STUDY),
    ("resume: a sample of another study kept", "fecontact/io/sample_store.py",
     'if set(table.column("sample_study").to_pylist()) != {self.study}:', "if False:", STUDY),
    ("resume: a sample holding another id kept", "fecontact/io/sample_store.py",
     "if ids != {sample_id}:", "if False:", STUDY),
    ("study --force drops foreign files", "fecontact/io/study_folder.py",
     "for name in previous_files(self.out, self.names):", "for name in os.listdir(self.out):", STUDY),
    ("study runs without the lock", "fecontact/io/study_folder.py",
     "        self.lock.acquire()\n", "        pass\n", STUDY),
    ("study.json before the scheduler answers", "fecontact/cli/uncertainty.py",
     "client = _client(args)                     # the scheduler answers before anything is written",
     "folder.start({STUDY_FILE: json_text(study['definition'])}); client = _client(args)", STUDY),
    ("scheduler: tls:// and ucx:// tried", "fecontact/studies/uncertainty/runner.py",
     'SCHEMES = ("tcp://",)', 'SCHEMES = ("tcp://", "tls://", "ucx://")', STUDY),
    ("every sample failed: analysed as a success", "fecontact/cli/uncertainty.py",
     "everything_failed = bool(failed.all())", "everything_failed = False", STUDY),
    ("disc offset: linear radius", "fecontact/studies/uncertainty/ranges.py",
     "r = self.a * math.sqrt(float(sampled[0]))", "r = self.a * float(sampled[0])", STUDY),
    ("Sobol ranked by S1", "fecontact/studies/uncertainty/design.py",
     '"sobol": ("ST", "ST_conf")', '"sobol": ("S1", "S1_conf")', STUDY),
    ("Morris: unfiltered x beside filtered y", "fecontact/studies/uncertainty/analysis.py",
     "indices(method, problem, x[keep], y[keep], seed)", "indices(method, problem, x, y[keep], seed)", STUDY),
    ("unsolved frame with reserves it never has", "fecontact/stability/frame.py",
     "nres = cost(prob, s)[1]", "nres = prob.k", FRAME),
    ("glenoid markers: the edge on the axis accepted", "fecontact/osim/glenoid.py",
     "bad = ~(normal > MIN_MARKER_DISTANCE_M) | ~(off_axis > MIN_MARKER_DISTANCE_M)",
     "bad = ~(normal > MIN_MARKER_DISTANCE_M)", MAPS),
    ("a FIFO opened", "fecontact/core/text_files.py", "if not stat.S_ISREG(mode):", "if stat.S_ISDIR(mode):",
     HOSTILE),
    ("seed without a lower bound", "fecontact/studies/uncertainty/design.py",
     "0 <= seed <= MAX_SEED", "seed <= MAX_SEED", HOSTILE),
    ("a step beyond the range", "fecontact/studies/sweep.py",
     "if stop > start and step > stop - start:", "if False:", HOSTILE),
    ("an option that does nothing accepted", "fecontact/cli/study.py",
     "if applies is None or applies(args) or getattr(args, dest) == default:", "if True:", HOSTILE),
    ("a denormal body weight", "fecontact/studies/osim_recruit.py",
     "BODY_WEIGHT_RANGE_N = (10.0, 1e4)", "BODY_WEIGHT_RANGE_N = (0.0, 1e4)", HOSTILE),
    ("a closed stdout fails the run", "fecontact/cli/streams.py",
     "            except BrokenPipeError:\n                self._drop()\n        return len(text)",
     "            except OSError:\n                raise\n        return len(text)", HOSTILE),
    ("the curve's cavity checked for every formulation", "fecontact/stability/formulations.py",
     'if self.name == "curve" and self.curve_centre_mm', "if self.curve_centre_mm", HOSTILE),
    ("two-way: the condensed stiffness's sign", "fecontact/contact3d/held_head.py",
     "return CapLinearisation(u, u[self.head].copy(), load, k_hh - k_hf @ sol[:, 1:],",
     "return CapLinearisation(u, u[self.head].copy(), load, k_hh + k_hf @ sol[:, 1:],", TWO_WAY),
    ("two-way: the compression pulls the head out", "fecontact/studies/osim_contact_two_way.py",
     "Lx = np.outer(f[0], prob.V[0]) + np.outer(f[1], prob.V[1]) - np.outer(f[2], prob.Cc)",
     "Lx = np.outer(f[0], prob.V[0]) + np.outer(f[1], prob.V[1]) + np.outer(f[2], prob.Cc)", TWO_WAY),
    ("two-way: a frame ends with the force 1 % off the cap's and the cartilage out of balance",
     "fecontact/studies/osim_contact_two_way.py",
     "if gap <= self.settings.force_rtol and new.free_residual_N <= self.held.atol:",
     "if gap <= 1e-2:", TWO_WAY),
    ("seat: the head seated at the articular sphere's centre (no mismatch)", "fecontact/contact3d/loaded_head.py",
     "return cap.articular_centre() + (cap.articular_radius_mm - cap.head_radius_mm + depth) * load / size",
     "return cap.articular_centre() + depth * load / size", ONE_WAY),
    ("seat: the depth linear in the load", "fecontact/contact3d/loaded_head.py",
     "depth = PROBE_MM * np.sqrt(size / probe[1])", "depth = PROBE_MM * size / probe[1]", ONE_WAY),
    ("seat: the spring on every first frame", "fecontact/contact3d/loaded_head.py",
     "u, its, why = (self._seat_at(k, spring=self.well_inside(k)) if last is None",
     "u, its, why = (self._seat_at(k) if last is None", ONE_WAY),
    ("pardiso: right-hand sides in row-major order", "fecontact/fe/linear_solvers.py",
     "x = self._solver._call_pardiso(k, np.asfortranarray(b, dtype=float))",
     "x = self._solver._call_pardiso(k, np.ascontiguousarray(b, dtype=float))", SOLVERS),
]


def copy_tree(dest: Path) -> None:
    for name in ("fecontact", "tests", "examples", "meshes"):
        shutil.copytree(ROOT / name, dest / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, dest / name)


def run_mutant(mutant) -> tuple[str, bool, float, str]:
    """(name, killed, wall time, problem); a mutant with ``old == new`` is the control run."""
    name, path, old, new, tests = mutant
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="fecontact-mutant-") as tmp:
        dest = Path(tmp)
        copy_tree(dest)
        src = (dest / path).read_text()
        if src.count(old) != 1:
            return name, False, 0.0, f"the line is not found once in {path}: the mutant list is stale"
        (dest / path).write_text(src.replace(old, new))
        env = dict(os.environ, PYTHONPATH=str(dest), OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg")
        proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
                              cwd=dest, env=env, capture_output=True, text=True, timeout=1800)
        where = subprocess.run([sys.executable, "-c", "import fecontact; print(fecontact.__file__)"], cwd=dest,
                               env=env, capture_output=True, text=True).stdout
        if not where.startswith(str(dest)):
            return name, False, 0.0, f"the copy is not the package imported ({where.strip()})"
        tail = proc.stdout.strip().splitlines()[-1:] if proc.returncode else []
    return name, proc.returncode != 0, time.perf_counter() - t0, " ".join(tail)


def controls(mutants) -> list:
    """Every test selection of ``mutants`` on the unmutated copy: each must pass, or the kills
    mean nothing."""
    groups = {tuple(m[4]) for m in mutants}
    line = "from ._version import __version__"
    return [(f"control: {' '.join(g)}", "fecontact/__init__.py", line, line, list(g)) for g in sorted(groups)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default=None, help="run the mutants whose name contains this (or any of A,B,...)")
    ap.add_argument("--from", dest="start", type=int, default=0, metavar="K",
                    help="run the mutants from the K-th of the list on (0-based)")
    args = ap.parse_args()
    words = args.only.split(",") if args.only else None
    mutants = [m for m in MUTANTS[args.start:] if words is None or any(w in m[0] for w in words)]
    t0 = time.perf_counter()
    with ThreadPoolExecutor(args.jobs) as pool:
        failed_controls = [r for r in pool.map(run_mutant, controls(mutants)) if r[1] or r[3]]
        if failed_controls:
            for name, _, _, problem in failed_controls:
                print(f"FAILED {name}: {problem}")
            sys.exit("the unmutated tests fail: fix them before scoring mutants")
        results = list(pool.map(run_mutant, mutants))
    killed = 0
    for name, dead, wall, problem in results:
        killed += dead
        print(f"{'killed ' if dead else 'SURVIVED'} {name:45s} {wall:6.1f} s {problem}")
    print(f"kill rate: {killed} of {len(results)} mutants ({100 * killed / max(len(results), 1):.0f} %), "
          f"{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
