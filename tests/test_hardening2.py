"""The second round of hostile input: each class ends with one line on stderr,
exit 2 and nothing written. A FIFO or anything not a regular file is refused before it is
read (it would block); integer options are checked over their whole range; options that do
nothing for the chosen study or model are refused; a step larger than the range; a motion
sampled too slowly for its filter; no command at all."""

import os
import subprocess
import sys
import time

import numpy as np
import pytest

from fecontact.cli.main import main
from fecontact.errors import InputError


def run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def refused(capsys, argv, flag, text=""):
    code, _, err = run(argv, capsys)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and flag in lines[0] and text in lines[0], (code, err)
    return lines[0]


def test_no_command_prints_the_usage_and_an_error_to_stderr(capsys):
    code, out, err = run([], capsys)
    assert code == 2 and out == ""
    assert err.startswith("usage: fecontact") and "give a command: sweep, config" in err


@pytest.mark.parametrize("seed", ["-1", "4294967296", "1e3"])
def test_the_seed_is_checked_over_its_whole_range(tmp_path, capsys, seed):
    out = tmp_path / "study"
    refused(capsys, ["study", "uncertainty", "--model", "ishigami", "--samples", "4", "--seed", seed,
                     "--out", str(out)], "--seed")
    assert not out.exists()


def test_a_step_larger_than_the_range_is_refused(tmp_path, capsys):
    out = tmp_path / "v"
    refused(capsys, ["validate", "--step", "200", "--out", str(out)], "--step", "at most 180 deg")
    refused(capsys, ["sweep", "--model", "bs", "--from", "30", "--to", "60", "--step", "31", "--out", str(out)],
            "--step", "at most 30 deg")
    assert not out.exists()


@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "pipe.mot"
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("flags, field", [
    (["recruit", "--model", "thoracoscapular", "--osim", "{fifo}", "--motion", "{file}", "--body-weight", "700"],
     "--osim"),
    (["recruit", "--model", "thoracoscapular", "--osim", "{file}", "--motion", "{fifo}", "--body-weight", "700"],
     "--motion"),
    (["sweep", "--model", "bs", "--config", "{fifo}"], "--config"),
    (["study", "uncertainty", "--model", "bs", "--ranges", "{fifo}"], "--ranges"),
    (["recruit", "--model", "3d", "--motion", "{fifo}"], "--motion"),
])
def test_a_fifo_is_refused_before_it_is_read(tmp_path, fifo, flags, field):
    """In a process of its own with a time limit: a command that opens the FIFO would wait
    for a writer for ever, and fails the test by the limit instead of hanging it."""
    pytest.importorskip("opensim") if "thoracoscapular" in flags else None
    regular = tmp_path / "file.txt"
    regular.write_text("x\n")
    out = tmp_path / "out"
    argv = [a.format(fifo=fifo, file=regular) for a in flags] + ["--out", str(out)]
    proc = subprocess.run([sys.executable, "-m", "fecontact", *argv], capture_output=True, text=True, timeout=60,
                          env={**os.environ, "OPENBLAS_NUM_THREADS": "1", "MPLBACKEND": "Agg"})
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and field in lines[0], proc.stderr
    assert "a FIFO, not a regular file" in lines[0] and not out.exists()


def test_a_folder_given_as_a_file_is_named_as_one(tmp_path, capsys):
    refused(capsys, ["sweep", "--model", "bs", "--config", str(tmp_path), "--out", str(tmp_path / "o")],
            "--config", "a folder, not a regular file")


@pytest.mark.parametrize("argv, flag", [
    (["study", "uncertainty", "--model", "ishigami", "--every", "2"], "--every"),
    (["study", "uncertainty", "--model", "ishigami", "--from", "30"], "--from"),
    (["study", "uncertainty", "--model", "thoracoscapular", "--step", "5"], "--step"),
    (["study", "uncertainty", "--model", "ishigami", "--task", "anterior"], "--task"),
    (["study", "uncertainty", "--model", "bs", "--cache", "somewhere"], "--cache"),
    (["study", "deficiency", "--tasks", "lateral"], "--tasks"),
    (["study", "deficiency", "--samples", "8"], "--samples"),
    (["study", "load", "--model", "bs"], "--model"),
    (["study", "coupling", "--no-sensitivity"], "--no-sensitivity"),
    (["study", "stability", "--formulations", "circle"], "--formulations"),
    (["study", "stability", "--from", "20"], "--from"),
    (["study", "stability", "--model", "thoracoscapular", "--every", "2"], "--every"),
    (["study", "stability", "--every", "1001"], "--every"),
])
def test_an_option_that_does_nothing_for_the_study_is_refused(tmp_path, capsys, argv, flag):
    out = tmp_path / "out"
    text = "outside the allowed range [1, 1000]" if "1001" in argv else "it does nothing there"
    refused(capsys, argv + ["--out", str(out)], flag, text)
    assert not out.exists()


def _motion(path, rate_hz, frames=40, in_degrees=True):
    t = np.arange(frames) / rate_hz
    rows = "\n".join(f"{ti:.6f}\t{10 * np.sin(ti):.6f}" for ti in t)
    path.write_text(f"m\nversion=1\ninDegrees={'yes' if in_degrees else 'no'}\nendheader\ntime\tq1\n{rows}\n")
    return path


def test_a_motion_sampled_too_slowly_for_its_filter_is_refused(tmp_path):
    from fecontact.osim.motion import read_motion

    assert read_motion(_motion(tmp_path / "ok.mot", 100.0)).t.size == 40
    with pytest.raises(InputError, match=r"motion_path: .*sampled at 5 Hz; the 3 Hz filter .* more than 6 Hz"):
        read_motion(_motion(tmp_path / "slow.mot", 5.0))


@pytest.mark.parametrize("weight", [5e-324, 1e-300, 0.0, -800.0, 1e6, float("nan")])
def test_a_body_weight_outside_its_range_is_refused(weight):
    from fecontact.stability.formulations import Stability
    from fecontact.studies.osim_recruit import check_inputs

    with pytest.raises(InputError, match=r"body_weight_N: .*outside the allowed range \[10, 10000\]"):
        check_inputs(Stability("circle", reserve_weight=10.0), weight)


def test_the_curve_cavity_is_checked_only_for_the_curve():
    """A head-to-glenoid distance beyond the curve cavity's centre (a model's own glenoid) is
    refused for the curve formulation, which needs that cavity, and for no other."""
    from fecontact.stability.formulations import Stability

    for name in ("none", "circle", "polynomial", "planar"):
        assert Stability(name, glenoid_distance_mm=500.0).glenoid_distance_mm == 500.0
    with pytest.raises(InputError, match="glenoid_depth_mm: the cavity's centre distance"):
        Stability("curve", glenoid_distance_mm=500.0)


@pytest.mark.parametrize("extra, flag", [([], "--ranges"), (["--samples", "100"], "--samples"),
                                         (["--seed", "-3"], "--seed"), (["--method", "latin"], "--method")])
def test_a_thoracoscapular_study_is_refused_before_its_maps_are_built(tmp_path, capsys, extra, flag):
    (tmp_path / "r.toml").write_text('"u" = [0.0, 1.0]\n')
    ranges = ["--ranges", str(tmp_path / "r.toml")] if flag != "--ranges" else []
    cache = tmp_path / "cache"
    t0 = time.perf_counter()
    refused(capsys, ["study", "uncertainty", "--model", "thoracoscapular", *ranges, *extra, "--cache", str(cache),
                     "--out", str(tmp_path / "out")], flag)
    assert not cache.exists() and time.perf_counter() - t0 < 10
