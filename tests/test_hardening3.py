"""The third round of hostile input: every integer (an option or a config field) is a whole
number within stated bounds, a fractional value refused rather than cut. Each refusal: one
line on stderr, exit 2, nothing written."""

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
