"""`fecontact recruit` (2D and 3D) and `fecontact study stability|coupling` end to end,
with their one-line errors."""

import json

import numpy as np
import pytest

from fecontact.cli.main import main
from fecontact.io.files import read_table


def test_recruit_2d_and_3d(tmp_path, capsys):
    assert main(["recruit", "--model", "2d", "--stability", "circle", "--from", "10", "--to", "170", "--step", "20",
                 "--out", str(tmp_path / "a")]) == 0
    t = read_table(tmp_path / "a" / "recruit.csv")
    assert np.all(t["r_sc"] <= 0.5 + 1e-6) and np.all(t["success"] == 1)
    # without stability, the 2D recruitment peaks near the algebraic model's 80.7 %BW
    assert main(["recruit", "--model", "2d", "--from", "60", "--to", "100", "--step", "2", "--reserve-weight", "none",
                 "--out", str(tmp_path / "b")]) == 0
    assert read_table(tmp_path / "b" / "recruit.csv")["F_GH_BW"].max() == pytest.approx(0.84, abs=0.03)
    assert main(["recruit", "--model", "3d", "--stability", "planar", "--movement", "fast", "--step", "0.05",
                 "--out", str(tmp_path / "c")]) == 0
    t = read_table(tmp_path / "c" / "recruit.csv")
    meta = json.loads((tmp_path / "c" / "recruit.json").read_text())
    assert meta["stability"] == "planar" and len(t["time_s"]) == meta["frames"]
    assert main(["recruit", "--task", "posterior", "--stability", "curve", "--out", str(tmp_path / "d")]) == 0
    assert (tmp_path / "d" / "recruit.png").exists()


@pytest.mark.parametrize("argv, field", [
    (["--stability", "square"], "--stability"), (["--u", "-1"], "--u"), (["--scale", "0"], "--scale"),
    (["--reserve-weight", "lots"], "--reserve-weight"), (["--task", "jump"], "--task"),
    (["--model", "2d", "--from", "200"], "--from"), (["--movement", "fast", "--task", "lateral"], "--movement"),
    (["--model", "2d", "--task", "lateral"], "--task"), (["--model", "2d", "--step", "0"], "--step"),
    (["--motion", "/no/such.mot"], "--motion"), (["--columns", "a,b"], "--columns")])
def test_recruit_bad_input_is_one_line(tmp_path, capsys, argv, field):
    assert main(["recruit", *argv, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert field in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_recruit_reads_named_columns(tmp_path, capsys):
    path = tmp_path / "m.csv"
    path.write_text("time,pe,el,ar\n" + "\n".join(f"{0.05 * k},0,{3.0 * k},0" for k in range(20)) + "\n")
    assert main(["recruit", "--motion", str(path), "--out", str(tmp_path / "a")]) == 2
    assert "no column 'plane_elv'" in capsys.readouterr().err
    assert main(["recruit", "--motion", str(path), "--columns", "pe,el,ar", "--out", str(tmp_path / "b")]) == 0
    t = read_table(tmp_path / "b" / "recruit.csv")
    assert np.allclose(-t["theta_deg"], 3.0 * np.arange(20))


def test_study_stability_quick(tmp_path, capsys):
    assert main(["study", "stability", "--tasks", "posterior", "--no-sensitivity", "--every", "5",
                 "--out", str(tmp_path / "s")]) == 0
    t = read_table(tmp_path / "s" / "stability_summary.csv")
    assert len(t["rmse_BW_pct"]) == 8 and np.all(np.isfinite(t["rmse_BW_pct"]))
    assert (tmp_path / "s" / "direction_posterior.png").exists()
    assert main(["study", "stability", "--tasks", "sideways", "--out", str(tmp_path / "t")]) == 2
    assert "--tasks" in capsys.readouterr().err
    assert main(["study", "coupling", "--formulations", "cube", "--out", str(tmp_path / "u")]) == 2
    assert "--formulations" in capsys.readouterr().err


def test_study_coupling(tmp_path):
    assert main(["study", "coupling", "--formulations", "planar", "--from", "30", "--to", "120", "--step", "30",
                 "--out", str(tmp_path / "c")]) == 0
    t = read_table(tmp_path / "c" / "coupling.csv")
    assert np.all(t["converged"] == 1)
    # the deformable contact follows the rigid prediction of the direction within a degree
    assert np.max(np.abs(t["fe_contact_angle_deg"] - t["rigid_contact_angle_deg"])) < 1.0


def test_the_config_file_sets_a_formulations_geometry(tmp_path, capsys):
    """[stability] sets the circle's limit; a flag given on the command line wins over it."""
    cfg = tmp_path / "c.toml"
    cfg.write_text("[stability]\nname = \"circle\"\ncircle_limit = 0.3\n")
    base = ["recruit", "--model", "2d", "--from", "10", "--to", "150", "--step", "20", "--config", str(cfg)]
    assert main(base + ["--out", str(tmp_path / "a")]) == 0
    tight = read_table(tmp_path / "a" / "recruit.csv")
    assert np.nanmax(tight["r_sc"]) <= 0.3 + 1e-6 and np.nanmax(tight["r_sc"]) > 0.29      # active at the limit
    assert main(base + ["--stability", "none", "--out", str(tmp_path / "b")]) == 0
    assert np.nanmax(read_table(tmp_path / "b" / "recruit.csv")["r_sc"]) > 0.3
    capsys.readouterr()


def test_command_line_defaults_are_the_librarys():
    from fecontact.cli.main import build_parser
    from fecontact.shoulder2d.algebraic import ANGLE_RANGE_DEG
    from fecontact.stability.registry import FORMULATIONS
    from fecontact.studies.sweep import DEFAULT_MODEL, DEFAULT_STEP_DEG, MODELS

    parser = build_parser()
    sweep = parser.parse_args(["sweep", "--out", "x"])
    assert (sweep.model, sweep.start, sweep.stop, sweep.step) == (DEFAULT_MODEL, *ANGLE_RANGE_DEG, DEFAULT_STEP_DEG)
    action = next(a for a in parser._subparsers._group_actions[0].choices["sweep"]._actions if a.dest == "model")
    assert tuple(action.choices) == MODELS
    study = parser.parse_args(["study", "coupling", "--out", "x"])
    assert study.formulations is None       # per study: coupling the eight, thoracoscapular also the cartilage's
    from fecontact.studies.osim_stability import STUDY_FORMULATIONS

    assert STUDY_FORMULATIONS == (*FORMULATIONS, "contact", "contact-one-way")
