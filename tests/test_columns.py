"""One vocabulary for every output: the column reference is the vocabulary's, every
command's header is in it, and the renamed columns hold the numbers the old names held
(``tests/data/before_vocabulary``: the commands' outputs before the renames)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from fecontact.cli.main import main
from fecontact.core.columns import OUTPUTS, VOCABULARY, column, header_problems, markdown
from fecontact.io.files import read_table
from fecontact.stability.registry import FORMULATIONS

ROOT = Path(__file__).parent.parent
BEFORE = Path(__file__).parent / "data" / "before_vocabulary"

RENAMED = {
    "stability_ratio": "r_sc", "translation_mm": "translation_si_mm", "status_ok": "success",
    "R_x_N": "F_GH_x_N", "R_y_N": "F_GH_y_N", "R_z_N": "F_GH_z_N", "R_N": "F_GH_N", "R_BW": "F_GH_BW",
    "R_compression_N": "F_GH_compression_N", "glenoid_si": "direction_si", "glenoid_ap": "direction_ap",
    "reserve_Nm": "reserve_norm_Nm", "mean_si": "mean_direction_si", "mean_ap": "mean_direction_ap",
    "measured_mean_si": "measured_mean_direction_si", "measured_mean_ap": "measured_mean_direction_ap",
    "measured_si": "measured_direction_si", "measured_ap": "measured_direction_ap",
    "max_translation_mm": "max_translation_si_mm", "max_abs_translation_mm": "max_abs_translation_si_mm",
    "sample.max_translation_mm": "sample.max_translation_si_mm",
}
"""Old name -> new name, the same values."""
SIGN_FLIPPED = {"R_superior_N": "F_GH_superior_N", "R_anterior_N": "F_GH_anterior_N"}
"""Old -> new where the new name follows the vocabulary's sign: the 3D model's old columns
were the shear of the force on the humerus, the new ones the load on the glenoid."""
TIMINGS = {"solve_ms", "task_s", "ms_per_frame", "wall_s"}


def new_name(old: str) -> tuple[str, float]:
    """(new name, sign) of an old column (a frames table's ``<variant>_si`` included)."""
    if old in SIGN_FLIPPED:
        return SIGN_FLIPPED[old], -1.0
    if old in RENAMED:
        return RENAMED[old], 1.0
    for end in ("_si", "_ap"):
        if old.endswith(end) and not old.startswith("direction"):
            return f"{old[:-3]}_direction{end}", 1.0
    return old, 1.0


def test_the_reference_page_is_the_vocabulary():
    path = ROOT / "docs" / "columns.md"
    if os.environ.get("FECONTACT_WRITE_DOCS"):
        path.write_text(markdown())
    assert path.read_text() == markdown(), "docs/columns.md is stale: FECONTACT_WRITE_DOCS=1 rewrites it"
    assert all(c.unit and c.meaning for c in VOCABULARY.values())
    for o in OUTPUTS.values():
        for c in o.columns:
            assert c in VOCABULARY or column(c), (o.key, c)      # a concrete name of a template, or the template
    assert column("F_SS_N").name == "F_<muscle>_N" and column("a_DeltoideusScapula_P").name == "a_<muscle>"
    with pytest.raises(KeyError):
        column("R_BW")


# (name, command line, files, output keys): small runs of every command
RUNS = [
    ("sweep_alg", ["sweep", "--model", "algebraic", "--step", "5"], "sweep.csv", "sweep"),
    ("sweep_bs", ["sweep", "--model", "bs", "--step", "10", "--no-figures"], "sweep.csv", "sweep"),
    ("sweep_ac", ["sweep", "--model", "ac", "--step", "10", "--no-figures"], "sweep.csv", "sweep"),
    ("sweep_ac_def", ["sweep", "--model", "ac", "--step", "10", "--deficient", "SS,SC,IS", "--hand-mass", "2",
                      "--no-figures"], "sweep.csv", "sweep"),
    ("recruit_2d", ["recruit", "--model", "2d", "--stability", "circle", "--step", "10"], "recruit.csv",
     "recruit-2d"),
    ("recruit_3d_task", ["recruit", "--model", "3d", "--stability", "ellipse", "--task", "lateral"], "recruit.csv",
     "recruit-3d"),
    ("recruit_3d_slow", ["recruit", "--model", "3d", "--stability", "planar", "--movement", "slow", "--step", "0.1"],
     "recruit.csv", "recruit-3d"),
    ("recruit3d", ["recruit3d", "--movement", "slow", "--step", "0.05"], "recruit3d.csv", "recruit3d"),
    ("study_stab", ["study", "stability", "--tasks", "lateral", "--every", "5", "--no-sensitivity"],
     "stability_summary.csv", "stability-summary"),
    ("study_def", ["study", "deficiency", "--step", "20"], "deficiency.csv", "deficiency"),
    ("study_load", ["study", "load", "--step", "20"], "load.csv", "load"),
    ("study_coup", ["study", "coupling", "--step", "20", "--formulations", "none,circle,planar"], "coupling.csv",
     "coupling"),
]
SLOW_RUNS = [
    ("recruit_tsm", ["recruit", "--model", "thoracoscapular", "--task", "posterior", "--stability", "ellipse"],
     "recruit.csv", "recruit-thoracoscapular"),
    ("study_stab_tsm", ["study", "stability", "--model", "thoracoscapular", "--tasks", "posterior",
                        "--no-sensitivity", "--formulations", ",".join(FORMULATIONS)], "stability_summary.csv",
     "stability-summary-thoracoscapular"),
]
EXTRA_FILES = {"study_stab": [("frames_lateral.csv", "stability-frames")],
               "study_stab_tsm": [("frames_posterior.csv", "stability-frames")],
               "study_coup": [("coupling_summary.csv", "coupling-summary")]}


def compare(old: dict, new: dict, where: str) -> None:
    """Every old column's values under its new name (timings aside); columns dropped as
    duplicates are checked against what carries them now."""
    for name, values in old.items():
        if name in TIMINGS:
            continue
        target, sign = new_name(name)
        if target not in new and name == "direction_si" and "contact_angle_deg" in new:
            target_values = np.tan(np.radians(new["contact_angle_deg"]))        # the 2D direction: tan(beta)
        else:
            assert target in new, f"{where}: {name} -> {target} missing"
            target_values = sign * new[target]
        ok = np.isfinite(values)
        if not ok.any():
            assert not np.isfinite(target_values).any(), f"{where}: {name} -> {target}: values where none were"
            continue
        assert np.array_equal(ok, np.isfinite(target_values)) or not np.isfinite(target_values[~ok]).any(), \
            f"{where}: {name} -> {target}: NaNs differ"
        # The SLSQP paths (ftol 1e-12) move with the BLAS kernels' round-off: OPENBLAS_CORETYPE=Sandybridge
        # against Haswell moved an activation in a flat direction by 5.6e-5 and forces by 2e-6 relative.
        # 1e-3 of the column's scale is 18 times that and far below any rename or sign slip (order 1).
        scale = max(np.abs(values[ok]).max(), 1)
        worst = np.abs(target_values[ok] - values[ok]).max()
        assert np.allclose(target_values[ok], values[ok], rtol=1e-5, atol=1e-3 * scale), \
            f"{where}: {name} -> {target}: values differ by {worst:.3g} (scale {scale:.3g})"


def run_and_compare(name, argv, csv, key, tmp_path):
    out = tmp_path / name
    code = main(argv + ["--out", str(out)])
    assert code == 0
    for file, output in [(csv, key)] + EXTRA_FILES.get(name, []):
        new = read_table(out / file)
        header = (out / file).read_text().splitlines()[0].split(",")
        assert not header_problems(header, OUTPUTS[output]), (name, file, header_problems(header, OUTPUTS[output]))
        compare(read_table(BEFORE / f"{name}__{file}"), new, f"{name}/{file}")


INNER = {"sweep_alg", "sweep_bs", "sweep_ac", "recruit_2d", "recruit_3d_task", "recruit3d"}
"""The runs of the inner loop; the others (studies, a second AC sweep) are in the slow tier."""


@pytest.mark.parametrize("name, argv, csv, key", [r if r[0] in INNER else pytest.param(*r, marks=pytest.mark.slow)
                                                  for r in RUNS], ids=[r[0] for r in RUNS])
def test_every_command_speaks_the_vocabulary_with_the_old_numbers(name, argv, csv, key, tmp_path):
    run_and_compare(name, argv, csv, key, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("name, argv, csv, key", SLOW_RUNS, ids=[r[0] for r in SLOW_RUNS])
def test_the_opensim_commands_speak_the_vocabulary_with_the_old_numbers(name, argv, csv, key, tmp_path):
    pytest.importorskip("opensim")
    run_and_compare(name, argv, csv, key, tmp_path)
