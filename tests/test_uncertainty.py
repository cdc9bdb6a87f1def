"""Uncertainty studies: Sobol indices against the Ishigami function's analytical ones, the
ranges' validation, the same stored results on one worker and on a real Dask cluster
(a `dask scheduler` and two `dask worker` processes), resuming a killed study without
recomputing, and the bad inputs that must end with one line and exit 2."""

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from fecontact.cli.main import main
from fecontact.errors import InputError
from fecontact.io.sample_store import SampleStore
from fecontact.studies.uncertainty import design
from fecontact.studies.uncertainty.adapters import ISHIGAMI_INDICES, Ishigami, SampleOutput, Shoulder2D
from fecontact.studies.uncertainty.analysis import analyse
from fecontact.studies.uncertainty.ranges import check_ranges, parse_ranges, problem
from fecontact.studies.uncertainty.runner import evaluate_sample

ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "MPLBACKEND": "Agg"}
BS_RANGES = '"muscles.SS.ratio" = [0.3, 0.7]\n"hand_mass_kg" = [0.0, 2.0]\n'


def test_sobol_indices_of_the_ishigami_function():
    """SALib's convention (a = 7, b = 0.1): first-order indices 0.314, 0.442, 0; total 0.558, 0.442, 0.244."""
    model = Ishigami()
    ranges = parse_ranges(model.default_ranges, model.base())
    prob = problem(ranges)
    x = design.samples("sobol", prob, 8192, seed=3)
    y = np.array([evaluate_sample(model, model.base(), ranges, i, row).output.scalars["y"] for i, row in enumerate(x)])
    result = analyse("sobol", prob, x, {"y": y}, np.zeros(len(y), bool), seed=3)
    got = result["outputs"]["y"]["indices"]
    assert result["ranking"]["y"] == ["x1", "x2", "x3"]      # by the total index (by "S1" it would be x2, x1, x3)
    for k, name in enumerate(("x1", "x2", "x3")):
        assert got[name]["S1"] == pytest.approx(ISHIGAMI_INDICES["S1"][k], abs=0.03), name
        assert got[name]["ST"] == pytest.approx(ISHIGAMI_INDICES["ST"][k], abs=0.03), name
        assert got[name]["ST_conf"] < 0.05


def test_ranges_are_validated_like_the_parameters():
    model = Shoulder2D("ac", [30.0])
    base = model.base()
    cases = {"unknown parameter path": {"muscles.XX.ratio": [0.1, 0.2]},
             "empty range": {"muscles.SS.ratio": [0.7, 0.3]},
             "not supported": {"fe.thickness_mm": {"distribution": "weibull", "k": 2}},
             "names a table": {"muscles.SS": [0, 1]},
             "moves a point": {"fe.thickness_mm": {"offset_mm": 3}}}
    for expected, data in cases.items():
        with pytest.raises(InputError, match=expected):
            parse_ranges(data, base)
    outside = parse_ranges({"fe.thickness_mm": [-5.0, 10.0]}, base)
    with pytest.raises(InputError, match=r"fe.thickness_mm.*invalid value.*outside the allowed range"):
        check_ranges(outside, base, model.build)
    disc = parse_ranges({"muscles.MD.origin_mm": {"offset_mm": 3.0}, "fe.c10_MPa": {"distribution": "normal",
                                                                                   "mean": 1.8, "sd": 0.1}}, base)
    check_ranges(disc, base, model.build)
    prob = problem(disc)
    assert prob["groups"] == ["muscles.MD.origin_mm"] * 2 + ["fe.c10_MPa"] and prob["dists"][-1] == "norm"


def test_a_failing_sample_is_kept_with_its_reason():
    class Broken:
        def evaluate(self, mapping):
            raise ZeroDivisionError("no joint force")

    r = evaluate_sample(Broken(), {"x": 0.0}, [], 7, [])
    assert r.failed and r.sample_id == 7 and "ZeroDivisionError: no joint force" in r.message
    assert isinstance(r.output, SampleOutput) and not r.output.converged


def _study(out, *extra, samples=8):
    return [sys.executable, "-m", "fecontact", "study", "uncertainty", "--model", "bs", "--ranges",
            str(out.parent / "ranges.toml"), "--samples", str(samples), "--from", "30", "--to", "150",
            "--step", "40", "--out", str(out), *extra]


def _frame(out):
    f = SampleStore(out, []).read().drop(columns=["sample_wall_s", "sample_worker"])
    return f.sort_values(["sample_id", "alpha_deg"]).reset_index(drop=True)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_one_worker_and_a_real_cluster_store_the_same_results(tmp_path):
    """The same study on one local worker and on a `dask scheduler` with two `dask worker`
    processes, one of them killed midway: every sample stored once, the same values."""
    (tmp_path / "ranges.toml").write_text(BS_RANGES)
    one = tmp_path / "one"
    subprocess.run(_study(one, "--workers", "1", samples=32), check=True, env=ENV, capture_output=True, timeout=300)
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    quiet = dict(env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    dask = [sys.executable, "-m", "dask"]                 # this environment's, whatever is on PATH
    procs = [subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              **quiet)]
    try:
        time.sleep(2.0)
        procs += [subprocess.Popen([*dask, "worker", address, "--nthreads", "1", "--no-dashboard"], **quiet)
                  for _ in range(2)]
        cluster = tmp_path / "cluster"
        study = subprocess.Popen(_study(cluster, "--scheduler", address, samples=32), env=ENV,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        store = SampleStore(cluster, [])
        deadline = time.time() + 240
        while len(store.stored_ids()) < 20 and time.time() < deadline and study.poll() is None:
            time.sleep(0.05)
        assert study.poll() is None and len(store.stored_ids()) < 128      # still running
        os.killpg(procs[1].pid, signal.SIGKILL)             # a worker dies mid-study
        _, err = study.communicate(timeout=300)
        assert study.returncode == 0, err
    finally:
        for p in procs:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            p.wait(timeout=30)
    a, b = _frame(one), _frame(cluster)
    assert len(a) == 128 * 4 and a.equals(b)                # 32 (2 + 2) samples x 4 angles, none lost or twice
    assert len(set(SampleStore(cluster, []).read()["sample_worker"])) >= 2     # both workers ran samples
    assert json.loads((cluster / "summary.json").read_text())["stored"] == 128


@pytest.mark.slow
def test_a_killed_study_resumes_without_recomputing(tmp_path):
    (tmp_path / "ranges.toml").write_text(BS_RANGES)
    out = tmp_path / "study"
    proc = subprocess.Popen(_study(out, "--workers", "1", samples=32), env=ENV, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    store = SampleStore(out, [])
    deadline = time.time() + 240
    while len(store.stored_ids()) < 12 and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    before = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in store.dir.glob("sample-*.parquet")}
    assert 12 <= len(before) < 128, len(before)
    run = subprocess.run(_study(out, "--workers", "1", "--resume", samples=32), env=ENV, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    after = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in store.dir.glob("sample-*.parquet")}
    assert len(after) == 128 and all(after[name] == v for name, v in before.items())
    summary = json.loads((out / "summary.json").read_text())
    assert summary["computed_now"] == 128 - len(before) and summary["stored"] == 128


@pytest.mark.parametrize("args, field", [
    pytest.param(["--scheduler", "tcp://127.0.0.1:9"], "--scheduler", marks=pytest.mark.slow),   # a 10 s timeout
    (["--method", "latin"], "--method"),
    (["--samples", "100"], "--samples"),
    (["--resume"], "--resume"),
    (["--workers", "0"], "--workers"),
])
def test_bad_study_inputs_end_with_one_line(tmp_path, capsys, args, field):
    (tmp_path / "ranges.toml").write_text(BS_RANGES)
    out = tmp_path / "out"
    code = main(_study(out, *args)[3:])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and field in err[0], err
    assert not (out / "samples").exists()


@pytest.mark.parametrize("text, field", [
    ('"muscles.XX.ratio" = [0.1, 0.2]\n', "unknown parameter path"),
    ('"muscles.SS.ratio" = []\n', "a range is [low, high]"),
    ('"fe.thickness_mm" = [-1, 10]\n', "invalid value"),
    ('"fe.thickness_mm" = { distribution = "gamma" }\n', "not supported"),
    ("not toml at all [", "--ranges"),
])
def test_bad_ranges_files_end_with_one_line(tmp_path, capsys, text, field):
    (tmp_path / "ranges.toml").write_text(text)
    out = tmp_path / "out"
    code = main(_study(out)[3:])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and field in err[0], err
    assert not out.exists()


@pytest.mark.slow
def test_resume_refuses_another_study(tmp_path, capsys):
    (tmp_path / "ranges.toml").write_text(BS_RANGES)
    out = tmp_path / "out"
    assert main(_study(out, "--workers", "1", samples=4)[3:]) == 0
    capsys.readouterr()
    assert main(_study(out, "--workers", "1", "--resume", samples=8)[3:]) == 2
    assert "holds another study (it differs in: samples)" in capsys.readouterr().err
    assert len(SampleStore(out, []).stored_ids()) == 16


def test_example_ranges_parse(capsys):
    assert main(["study", "uncertainty", "--example-ranges"]) == 0
    import tomllib

    data = tomllib.loads(capsys.readouterr().out)
    model = Shoulder2D("ac", [30.0])
    ranges = parse_ranges(data, model.base())
    check_ranges(ranges, model.base(), model.build)
    assert {r.path for r in ranges} == {"muscles.SS.ratio", "fe.thickness_mm", "fe.head_radius_mm",
                                        "muscles.MD.origin_mm"}


def test_the_stability_adapter_maps_penalty_and_scale_to_the_in_vivo_error():
    """One adapter serves a recruitment family: the circle formulation's perimeter scale
    against the in vivo RMSE of the lateral raise (every 4th frame)."""
    from fecontact.studies.uncertainty.adapters import adapter

    model = adapter("stability", formulation="circle", task="lateral")
    ranges = parse_ranges({"stability.scale": [0.5, 1.5], "stability.u": [1.0, 10.0]}, model.base())
    check_ranges(ranges, model.base(), model.build)
    out = [evaluate_sample(model, model.base(), ranges, i, row) for i, row in enumerate([[1.0, 3.0], [0.5, 3.0]])]
    assert not any(r.failed for r in out), [r.message for r in out]
    rmse = [r.output.scalars["rmse_BW_pct"] for r in out]
    assert all(np.isfinite(rmse)) and 0.0 < rmse[0] < 100.0
    assert rmse[0] != rmse[1]                              # the perimeter scale changes the solution
    with pytest.raises(InputError, match="stability.u"):
        check_ranges(parse_ranges({"stability.u": [-1.0, 1.0]}, model.base()), model.base(), model.build)


def test_a_missing_value_drops_its_whole_saltelli_block():
    model = Ishigami()
    ranges = parse_ranges(model.default_ranges, model.base())
    prob = problem(ranges)
    x = design.samples("sobol", prob, 1024, seed=5)
    y = np.array([model.evaluate(dict(zip(("x1", "x2", "x3"), row))).scalars["y"] for row in x])
    y[[7, 4000]] = np.nan                                  # two runs without a value, in blocks 1 and 800
    entry = analyse("sobol", prob, x, {"y": y}, np.zeros(len(y), bool), seed=5)["outputs"]["y"]
    assert "on 1022 of 1024 base samples" in entry["note"]
    assert entry["indices"]["x2"]["S1"] == pytest.approx(ISHIGAMI_INDICES["S1"][1], abs=0.08)


def test_a_missing_value_drops_its_whole_morris_trajectory():
    """Morris with a run without a value: its trajectory is dropped from x and y alike, and
    mu* is that of the remaining trajectories."""
    from SALib.analyze import morris

    model = Ishigami()
    ranges = parse_ranges(model.default_ranges, model.base())
    prob = problem(ranges)
    x = design.samples("morris", prob, 20, seed=2)
    y = np.array([model.evaluate(dict(zip(("x1", "x2", "x3"), row))).scalars["y"] for row in x])
    y[5] = np.nan                                          # in trajectory 1 (4 rows each)
    entry = analyse("morris", prob, x, {"y": y}, np.zeros(len(y), bool), seed=2)["outputs"]["y"]
    assert "on 19 of 20 trajectories" in entry["note"]
    keep = np.r_[0:4, 8:len(y)]
    ref = morris.analyze(prob, x[keep], y[keep], num_levels=4, seed=2)
    for k, name in enumerate(("x1", "x2", "x3")):
        assert entry["indices"][name]["mu_star"] == pytest.approx(ref["mu_star"][k], rel=1e-12)


def test_a_disc_offset_is_uniform_over_the_disc():
    """The radius of a point moved within a disc of radius R is R sqrt(u): at u = 0.25 it is
    R / 2, and a quarter of the uniform u fall within R / 2 (a linear radius would put half
    of them there)."""
    from fecontact.studies.uncertainty.ranges import Range

    disc = Range("p", "disc", 4.0)
    at = disc.value([1.0, 2.0], [0.25, 0.0])
    assert at == pytest.approx([3.0, 2.0], abs=1e-12)                       # R / 2 = 2 along the angle 0
    u = np.random.default_rng(0).uniform(size=(20000, 2)) * [1.0, 2 * np.pi]
    r = np.array([np.hypot(*(np.array(disc.value([0.0, 0.0], row)))) for row in u])
    assert np.mean(r < 2.0) == pytest.approx(0.25, abs=0.01) and r.max() <= 4.0


def test_a_task_lost_with_its_worker_is_the_clusters_error_not_the_samples():
    """A worker removed from the cluster (stopped, killed) takes its task and the scattered
    model with it: the study says so, keeps its stored samples and points to --resume,
    instead of an internal error."""
    from concurrent.futures import CancelledError

    from fecontact.errors import SolverError
    from fecontact.studies.uncertainty.runner import result_of

    class Lost:
        def result(self):
            raise CancelledError("already forgotten")

    with pytest.raises(SolverError, match="worker was lost.*--resume"):
        result_of(Lost())
