"""The third round of hostile input: an option that does nothing for the chosen model or
formulation is refused by every command through one table of what each option is for;
every integer (an option or a config field) is a whole number within stated bounds, a
fractional value refused rather than cut. Each refusal: one line on stderr, exit 2, nothing
written."""

import argparse

import numpy as np
import pytest

from fecontact.cli.main import build_parser, main
from fecontact.errors import InputError


def refused(capsys, argv, flag, *texts):
    code = main(argv)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and flag in lines[0] and "Traceback" not in err, (code, err)
    for text in texts:
        assert text in lines[0], (text, lines[0])
    return lines[0]


# ------------------------------------------------------------------ options that do nothing

@pytest.mark.parametrize("argv, flag, what", [
    (["recruit", "--model", "3d", "--stability", "none", "--u", "5"], "--u", "with a penalty (conditional, planar"),
    (["recruit", "--model", "2d", "--stability", "circle", "--u", "5"], "--u", "penalty"),
    (["recruit", "--model", "3d", "--stability", "planar", "--scale", "2"], "--scale", "with a perimeter (circle"),
    (["recruit", "--model", "2d", "--stability", "point", "--scale", "2"], "--scale", "perimeter"),
    (["recruit", "--model", "3d", "--from", "20"], "--from", "--model 2d"),
    (["recruit", "--model", "3d", "--to", "90"], "--to", "--model 2d"),
    (["recruit", "--model", "2d", "--columns", "a,b,c"], "--columns", "--model 3d with a motion file"),
    (["recruit", "--model", "3d", "--movement", "fast", "--columns", "a,b,c"], "--columns", "motion file"),
    (["recruit", "--model", "3d", "--task", "lateral", "--columns", "a,b,c"], "--columns", "motion file"),
    (["recruit", "--model", "3d", "--task", "lateral", "--step", "0.1"], "--step", "the paper's movements"),
    (["recruit", "--model", "2d", "--movement", "fast"], "--movement", "--model 3d"),
    (["recruit", "--model", "2d", "--task", "lateral"], "--task", "--model 3d or thoracoscapular"),
    (["recruit", "--model", "2d", "--osim", "m.osim"], "--osim", "--model thoracoscapular"),
    (["recruit", "--model", "3d", "--motion", "m.mot", "--body-weight", "700"], "--body-weight", "thoracoscapular"),
    (["recruit", "--model", "3d", "--cache", "somewhere"], "--cache", "--model thoracoscapular"),
    (["recruit", "--model", "2d", "--rebuild-cache"], "--rebuild-cache", "thoracoscapular"),
    (["recruit", "--model", "3d", "--contact"], "--contact", "thoracoscapular"),
    (["recruit", "--model", "3d", "--reserve-rule", "joint"], "--reserve-rule", "thoracoscapular"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--from", "20"], "--from", "--model 2d"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--columns", "a,b,c"], "--columns", "3d"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--hand-mass", "2"], "--hand-mass", "2d or 3d"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--step", "0.1"], "--step", "--model 2d"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--movement", "fast"], "--movement", "3d"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--fields"], "--fields", "with --contact"),
    (["recruit", "--model", "thoracoscapular", "--task", "lateral", "--stability", "none", "--u", "1"], "--u",
     "penalty"),
    (["recruit3d", "--movement", "slow", "--columns", "a,b,c"], "--columns", "motion file"),
    (["sweep", "--model", "algebraic", "--fields"], "--fields", "finite-element models"),
    (["sweep", "--model", "ac", "--drive", "ratios"], "--drive", "--model ac3d"),
    (["sweep", "--model", "ac3d", "--drive", "ratios", "--stability", "circle"], "--stability", "--drive recruitment"),
    (["sweep", "--model", "ac3d", "--reverse"], "--reverse", "the 2D models"),
    (["study", "deficiency", "--seed", "3"], "--seed", "study uncertainty"),
])
def test_an_option_that_does_nothing_is_refused_naming_what_it_is_for(tmp_path, capsys, argv, flag, what):
    """Before this, ``--u`` without a penalty, ``--scale`` without a perimeter, ``--from``
    beside a 3D or OpenSim model, ``--columns`` beside a paper movement or an Orthoload task
    were ignored without a word; every command now refuses them with the same sentence."""
    out = tmp_path / "out"
    line = refused(capsys, argv + ["--out", str(out)], flag, what, "only for ", ": it does nothing there")
    assert line.startswith(f"fecontact: error: {flag}: only for ")
    assert not out.exists() and not (tmp_path / "somewhere").exists()


def test_an_option_that_applies_is_not_refused(tmp_path, capsys):
    """The same options where they do something: the penalty weight of the planar penalty,
    the scale of the circle, the columns of a motion file, --from of the 2D sweep."""
    motion = tmp_path / "m.csv"
    motion.write_text("time,pe,el,ar\n" + "\n".join(f"{0.05 * k},0,{3.0 * k},0" for k in range(8)) + "\n")
    assert main(["recruit", "--model", "3d", "--motion", str(motion), "--columns", "pe,el,ar", "--stability",
                 "planar", "--u", "1", "--out", str(tmp_path / "a")]) == 0
    assert main(["recruit", "--model", "2d", "--stability", "circle", "--scale", "1.5", "--from", "30", "--to", "60",
                 "--step", "15", "--out", str(tmp_path / "b")]) == 0
    capsys.readouterr()


def test_the_formulations_parameters_follow_the_registry():
    """Which formulations take --u and --scale is read from the registry (a penalty branch, a
    perimeter), not listed by hand."""
    from fecontact.cli.recruit import applies
    from fecontact.stability.formulations import Stability

    args = argparse.Namespace()
    for name, u, scale in (("none", False, False), ("point", False, False), ("circle", False, True),
                           ("ellipse", False, True), ("polynomial", False, True), ("conditional", True, True),
                           ("planar", True, False), ("curve", True, False)):
        table = applies(Stability(name))
        assert (table["u"].when(args), table["scale"].when(args)) == (u, scale), name


def test_a_formulation_from_the_config_file_counts(tmp_path, capsys):
    """--u is judged against the formulation in force: the config's [stability] table when
    --stability is not given."""
    cfg = tmp_path / "c.toml"
    cfg.write_text('[stability]\nname = "circle"\n')
    refused(capsys, ["recruit", "--model", "2d", "--config", str(cfg), "--u", "2", "--out", str(tmp_path / "o")],
            "--u", "--stability circle")
    cfg.write_text('[stability]\nname = "planar"\n')
    assert main(["recruit", "--model", "2d", "--config", str(cfg), "--u", "2", "--from", "30", "--to", "60", "--step",
                 "30", "--out", str(tmp_path / "p")]) == 0
    capsys.readouterr()


# ------------------------------------------------------------------ integers

def _integer_fields(mapping, path=()):
    for key, value in mapping.items():
        if isinstance(value, dict):
            yield from _integer_fields(value, path + (key,))
        elif isinstance(value, int) and not isinstance(value, bool):
            yield path + (key,), value


def _nested(path, value):
    out: dict = {}
    node = out
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value
    return out


def test_every_integer_config_field_is_whole_and_bounded():
    """Every integer field of every table a config file holds (found by walking the
    defaults, so that a new one is covered too): a fractional value is refused, not cut, and
    a huge one is refused by the field's upper bound; both errors name the field and the
    range."""
    from fecontact.io.config import Config, config_from_mapping, config_to_mapping

    found = list(_integer_fields(config_to_mapping(Config())))
    assert {".".join(p) for p, _ in found} >= {"fe.newton_max_iter", "ac3d.newton_max_iter", "ac3d.cap.layers",
                                                "muscles.SS.wrap_sense"}
    for path, default in found:
        field = ".".join(path)
        for value, text in ((default + 0.5, "is not a whole number"), (10**400, "outside the allowed range"),
                            (True, "expected a whole number")):
            with pytest.raises(InputError) as err:
                config_from_mapping(_nested(path, value))
            assert err.value.field == field and text in err.value.problem, (field, value, str(err.value))
            assert "[" in err.value.problem and "\n" not in str(err.value)
        assert config_from_mapping(_nested(path, float(default))) == config_from_mapping(_nested(path, default))


def test_a_fractional_iteration_limit_in_a_config_file_is_refused(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[fe]\nnewton_max_iter = 2.5\n")
    refused(capsys, ["sweep", "--model", "bs", "--config", str(cfg), "--out", str(tmp_path / "o")],
            "fe.newton_max_iter", "2.5 is not a whole number", "[1, 1000]")
    assert not (tmp_path / "o").exists()


def _integer_options():
    parser = build_parser()
    commands = parser._subparsers._group_actions[0].choices
    return [(name, action) for name, sub in commands.items() for action in sub._actions
            if action.type is int or getattr(action.type, "__name__", "") == "whole number"]


def test_every_integer_option_is_checked_by_the_shared_check():
    """No option parses with a bare int (which would say nothing of the range): each one's
    type refuses a fraction, an exponent and a huge value, stating its range."""
    options = _integer_options()
    assert {a.option_strings[-1] for _, a in options} >= {"--every", "--samples", "--seed", "--workers"}
    for name, action in options:
        assert action.type is not int, (name, action.option_strings)
        for text in ("2.5", "1e3", "nan", str(10**30), "-" + str(10**30)):
            with pytest.raises(argparse.ArgumentTypeError, match=r"\[-?\d+, \d+\]"):
                action.type(text)


@pytest.mark.parametrize("argv, flag, allowed", [
    (["study", "stability", "--every", "2.5"], "--every", "[1, 1000]"),
    (["study", "uncertainty", "--model", "ishigami", "--samples", "2.5"], "--samples", "[2, 4194304]"),
    (["study", "uncertainty", "--model", "ishigami", "--seed", "2.5"], "--seed", "[0, 4294967295]"),
    (["study", "uncertainty", "--model", "ishigami", "--workers", "2.5"], "--workers", "[1, 1024]"),
    (["study", "uncertainty", "--model", "ishigami", "--workers", "0"], "--workers", "[1, 1024]"),
    (["study", "uncertainty", "--model", "ishigami", "--workers", "5000"], "--workers", "[1, 1024]"),
])
def test_integer_options_name_their_range(tmp_path, capsys, argv, flag, allowed):
    refused(capsys, argv + ["--out", str(tmp_path / "o")], flag, allowed)
    assert not (tmp_path / "o").exists()


def test_the_design_takes_whole_numbers_only():
    from fecontact.studies.uncertainty.design import check_design

    assert check_design("mc", 4.0, np.int64(7)) == (4, 7)
    for n, seed, field in ((4.5, 1, "samples"), (True, 1, "samples"), (4, 1.5, "seed"), (4, "1", "seed"),
                           (4, 2**40, "seed")):
        with pytest.raises(InputError) as err:
            check_design("mc", n, seed)
        assert err.value.field == field and "[" in err.value.problem


def test_the_integer_check():
    from fecontact.core.checks import integer

    assert integer("n", np.int64(5), low=1, high=9) == 5 and integer("n", 5.0, low=1, high=9) == 5
    for value, text in ((2.5, "2.5 is not a whole number; allowed: a whole number in [1, 9]"),
                        (float("nan"), "not a whole number"), (10**400, "outside the allowed range [1, 9]"),
                        ("5", "expected a whole number in [1, 9], got '5'"), (False, "expected a whole number"),
                        (0, "0 is outside the allowed range [1, 9]")):
        with pytest.raises(InputError, match=None) as err:
            integer("n", value, low=1, high=9)
        assert text in str(err.value), (value, str(err.value))


# ------------------------------------------------------------------ OpenSim models the maps cannot use

MUSCLE = "TrapeziusScapula_M"
"""The first muscle of the shipped posterior-raise model (a Millard2012EquilibriumMuscle)."""


def _model_variant(tmp_path, old: str, new: str, count: int = 1):
    """A copy of the shipped posterior-raise model with ``old`` replaced by ``new`` in the
    XML text (the first ``count`` times)."""
    from fecontact.osim.tasks import model_path

    text = model_path("posterior").read_text()
    assert old in text
    path = tmp_path / "variant.osim"
    path.write_text(text.replace(old, new, count))
    return path


def _thelen(tmp_path):
    """The first muscle's element renamed Thelen2003Muscle (its Millard curves then unknown
    properties, which OpenSim ignores)."""
    from fecontact.osim.tasks import model_path

    text = model_path("posterior").read_text()
    start = text.index(f'<Millard2012EquilibriumMuscle name="{MUSCLE}">')
    end = text.index("</Millard2012EquilibriumMuscle>", start)
    body = text[start:end].replace("<Millard2012EquilibriumMuscle", "<Thelen2003Muscle", 1)
    path = tmp_path / "thelen.osim"
    path.write_text(text[:start] + body + "</Thelen2003Muscle>" + text[end + len("</Millard2012EquilibriumMuscle>"):])
    return path


def test_a_thelen_muscle_is_refused_when_the_model_is_loaded(tmp_path):
    """OpenSim 4 implements neither a rigid tendon nor the absence of activation dynamics for
    Thelen2003Muscle (the maps' assumptions): the model is refused on loading, naming the
    muscle, its type and the supported types, instead of an internal error in the first frame."""
    pytest.importorskip("opensim")
    from fecontact.osim.model import SUPPORTED_MUSCLES, layout, load_model

    with pytest.raises(InputError) as err:
        layout(load_model(_thelen(tmp_path)))
    assert err.value.field == "model_path" and "\n" not in str(err.value)
    for text in (repr(MUSCLE), "Thelen2003Muscle", *SUPPORTED_MUSCLES):
        assert text in err.value.problem


@pytest.mark.parametrize("old, new, parameter", [
    ("<max_isometric_force>470.39999999999998</max_isometric_force>", "<max_isometric_force>NaN</max_isometric_force>",
     "max_isometric_force: nan"),
    ("<max_isometric_force>470.39999999999998</max_isometric_force>", "<max_isometric_force>-470</max_isometric_force>",
     "max_isometric_force: -470"),
    ("<tendon_slack_length>0.034882023585736832</tendon_slack_length>",
     "<tendon_slack_length>inf</tendon_slack_length>", "tendon_slack_length: inf"),
    ("<pennation_angle_at_optimal>0</pennation_angle_at_optimal>",
     "<pennation_angle_at_optimal>nan</pennation_angle_at_optimal>", "pennation_angle_at_optimal: nan"),
    ("<max_contraction_velocity>10</max_contraction_velocity>",
     "<max_contraction_velocity>-1</max_contraction_velocity>", "max_contraction_velocity: -1"),
])
def test_a_muscle_parameter_that_is_not_finite_or_in_range_is_named(tmp_path, old, new, parameter):
    pytest.importorskip("opensim")
    from fecontact.osim.model import layout, load_model

    with pytest.raises(InputError) as err:
        layout(load_model(_model_variant(tmp_path, old, new)))
    assert err.value.field == "model_path" and f"muscle {MUSCLE!r} (Millard2012EquilibriumMuscle)" in err.value.problem
    assert parameter in err.value.problem and "outside the allowed range" in err.value.problem


@pytest.mark.parametrize("variant, texts", [
    ("thelen", ("Thelen2003Muscle", "supported: Millard2012EquilibriumMuscle")),
    ("nan", ("max_isometric_force: nan",)),
])
def test_the_command_refuses_such_a_model_before_any_frame(tmp_path, capsys, variant, texts):
    """One line, exit 2, under --osim, before a frame is computed: no cache file, no output
    (it was exit 5 for the Thelen muscle, and for the NaN a note on the maps after building
    every frame)."""
    import time

    pytest.importorskip("opensim")
    from fecontact.osim.tasks import motion_path

    model = _thelen(tmp_path) if variant == "thelen" else _model_variant(
        tmp_path, "<max_isometric_force>470.39999999999998</max_isometric_force>",
        "<max_isometric_force>NaN</max_isometric_force>")
    cache, out = tmp_path / "cache", tmp_path / "o"
    t0 = time.perf_counter()
    refused(capsys, ["recruit", "--model", "thoracoscapular", "--osim", str(model), "--motion",
                     str(motion_path("posterior")), "--body-weight", "700", "--cache", str(cache), "--out", str(out)],
            "--osim", repr(MUSCLE), *texts)
    assert time.perf_counter() - t0 < 10
    assert not out.exists() and not list(cache.rglob("*.npz"))
