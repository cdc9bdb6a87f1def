"""Every example is also a test: it runs, exits 0, and prints the numbers it promises."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).parents[1] / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script, tmp_path):
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip()


def test_handheld_example_numbers(tmp_path):
    script = next(p for p in EXAMPLES if p.name == "handheld_load.py")
    out = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout.splitlines()
    ten = [float(v) for v in out[-1].split()]
    assert ten[0] == 10.0 and abs(ten[1] - 1160) < 12 and abs(ten[2] - 3800) < 40


def test_fe_example_numbers(tmp_path):
    script = next(p for p in EXAMPLES if p.name == "bs_vs_algebraic.py")
    out = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout.splitlines()[1:]
    diffs = [float(v) for line in out for v in (line.split()[3], line.split()[6])]
    assert len(diffs) == 12 and max(diffs) < 1e-4                 # BS within 0.01 % of S1


def test_stability_example_numbers(tmp_path):
    script = next(p for p in EXAMPLES if p.name == "stability_formulations.py")
    out = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout.splitlines()
    rows = {line.split()[0]: [float(v) for v in line.split()[1:5]] for line in out[1:5]}
    assert rows["none"][3] < 90 and rows["circle"][3] == 100             # circle keeps it inside
    assert rows["planar"][2] < rows["circle"][2]                         # penalty: more central
    assert abs(rows["none"][0] - 38.4) < 3                               # the study's RMSE
