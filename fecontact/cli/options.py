"""What every command shares: the one-line parser, exit codes, and the options and their
checks (parameters, hand mass, ratios, deficient muscles, motion columns, output folder)."""

from __future__ import annotations

import argparse

from ..core import checks
from ..core.muscles import MUSCLES, REFERENCE_MUSCLE
from ..core.text_files import is_number
from ..errors import InputError, OutputError

EXIT_OK, EXIT_INPUT, EXIT_SOLVER, EXIT_OUTPUT = 0, 2, 3, 4
EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143


def default_of(owner, name: str):
    """The library's default of ``name``: a field of a dataclass, or an argument of a
    function (so that no default of the command line is copied by hand)."""
    import dataclasses
    import inspect

    if dataclasses.is_dataclass(owner):
        f = next(f for f in dataclasses.fields(owner) if f.name == name)
        if f.default is dataclasses.MISSING and f.default_factory is not dataclasses.MISSING:
            return f.default_factory()
        return f.default
    return inspect.signature(owner).parameters[name].default


class Parser(argparse.ArgumentParser):
    """argparse, with its errors reduced to one line (and exit code 2)."""

    def error(self, message):
        raise InputError(self.prog, message)


def whole_number(low: int, high: int):
    """The ``type`` of an integer option: its text an integer literal in [low, high]
    (``core.checks.integer``, the check of every integer parameter); ``2.5`` or ``1e3`` is
    refused, naming the range, not cut.

    Parameters
    ----------
    low, high : int
        The allowed range, ends included.

    Returns
    -------
    callable
        ``parse(text) -> int``, raising ``argparse.ArgumentTypeError`` (argparse names the flag).
    """
    def parse(text: str) -> int:
        value: int | str
        try:
            value = int(text)
        except ValueError:
            value = text                          # not an integer literal: refused below, with the range
        try:
            return checks.integer("", value, low=low, high=high)
        except InputError as err:
            raise argparse.ArgumentTypeError(err.problem) from None
    parse.__name__ = "whole number"
    return parse


def ratio(text: str) -> tuple[str, float]:
    """NAME=VALUE of ``--ratio``."""
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep:
        raise InputError("--ratio", f"{text!r}: expected NAME=VALUE, e.g. SS=0.4")
    if name not in MUSCLES:
        raise InputError("--ratio", f"unknown muscle {name!r}; allowed: {', '.join(MUSCLES)}")
    try:
        return name, float(value)
    except ValueError:
        raise InputError("--ratio", f"{text!r}: {value!r} is not a number") from None


def muscle_list(text: str) -> list[str]:
    """The muscles of ``--deficient`` (the reference muscle is refused by the parameters)."""
    allowed = ", ".join(m for m in MUSCLES if m != REFERENCE_MUSCLE)
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise InputError("--deficient", f"{text!r} names no muscle; allowed: {allowed}")
    for n in names:
        if n not in MUSCLES:
            raise InputError("--deficient", f"unknown muscle {n!r}; allowed: {allowed}")
    return names


def add_output(p: argparse.ArgumentParser, required: bool = True, default=None,
               help_text: str = "output folder", metavar: str = "DIR") -> None:
    p.add_argument("--out", required=required, default=default, metavar=metavar, help=help_text)
    p.add_argument("--force", action="store_true", help="overwrite results already there")


def add_hand_mass(p: argparse.ArgumentParser, default=None, where: str = "at the hand distance") -> None:
    p.add_argument("--hand-mass", type=float, default=default, metavar="KG",
                   help=f"handheld mass in kg {where} (default {default or 0:g})")


def add_parameter_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", metavar="FILE.toml",
                   help="parameters overriding Terrier et al. 2008 Table A1 (see `fecontact config`)")
    add_hand_mass(p)
    p.add_argument("--deficient", default="", metavar="SS,SC,IS",
                   help="comma-separated deficient muscles: their ratios are set to zero")
    p.add_argument("--ratio", action="append", default=[], metavar="NAME=VALUE",
                   help="override a muscle ratio r_K = F_K / F_MD (repeatable), e.g. --ratio SS=0.4")


def add_columns(p: argparse.ArgumentParser) -> None:
    from ..shoulder3d.movements import OPENSIM_COLUMNS

    default = ",".join(OPENSIM_COLUMNS)
    p.add_argument("--columns", default=default, metavar="PLANE,ELEV,ROT",
                   help="a motion file's columns (degrees) for the plane of elevation, the elevation "
                   f"(positive up) and the axial rotation (default: OpenSim's {default})")


def columns(args) -> tuple[str, str, str]:
    cols = tuple(c.strip() for c in args.columns.split(","))
    if len(cols) != 3 or not all(cols):
        raise InputError("--columns", f"{args.columns!r}: give three column names separated by commas")
    return cols[0], cols[1], cols[2]


def name_list(field: str, text: str, allowed) -> list[str]:
    """Comma-separated names, each one of ``allowed`` and none twice."""
    names = [n.strip() for n in text.split(",")]
    if not any(names) or not all(names):
        raise InputError(field, f"{text!r}: give names separated by commas, from {', '.join(allowed)}")
    for n in names:
        if n not in allowed:
            raise InputError(field, f"{n!r} is not one of {', '.join(allowed)}")
    if len(set(names)) < len(names):
        twice = next(n for n in names if names.count(n) > 1)
        raise InputError(field, f"{twice!r} is given twice")
    return names


def require_plotting() -> None:
    """Fail before computing when figures cannot be drawn (a bad MPLBACKEND)."""
    from ..plotting import backend_problem

    problem = backend_problem()
    if problem:
        raise OutputError("MPLBACKEND", problem)


def with_hand_mass(params, hand_mass):
    """``params`` (2D or 3D) with the ``--hand-mass`` of the command line, if given."""
    if hand_mass is None:
        return params
    return params.replace(hand_mass_kg=hand_mass)


def config(args):
    """Every parameter of ``--config`` (the defaults without one): ``io.config.Config``."""
    from ..io.config import Config, read_config

    path = getattr(args, "config", None)
    return read_config(path) if path else Config()


def shoulder_parameters(args):
    """The 2D parameters: config file, then --hand-mass, --ratio and --deficient."""
    params = config(args).shoulder
    params = with_hand_mass(params, getattr(args, "hand_mass", None))
    if getattr(args, "ratio", None):
        params = params.with_ratios(**dict(ratio(r) for r in args.ratio))
    if getattr(args, "deficient", ""):
        params = params.with_deficient(muscle_list(args.deficient))
    return params


def shoulder3d_parameters(args):
    """The 3D parameters: Table 1 of Terrier et al. 2010, with the [shoulder3d] table of
    ``--config`` on top of it."""
    return config(args).shoulder3d


def contact3d_parameters(args):
    """The 3D articular-contact model's parameters: the config's [ac3d] table, then
    --hand-mass, --ratio and --deficient; checked against this machine (its linear solver,
    the memory of the cap's factorisation) before anything is computed."""
    params = with_hand_mass(config(args).ac3d, getattr(args, "hand_mass", None))
    if getattr(args, "ratio", None):
        params = params.replace(ratios=params.ratios | dict(ratio(r) for r in args.ratio))
    if getattr(args, "deficient", ""):
        params = params.with_deficient(muscle_list(args.deficient))
    try:
        params.check_machine()
    except InputError as err:
        where = f"{args.config}: ac3d." if getattr(args, "config", None) else "ac3d."
        raise InputError(f"{where}{err.field}", err.problem) from None
    return params


def fe_parameters(args):
    """The [fe] table of ``--config``, checked against this machine (its linear solver,
    its memory) before anything is computed; None without a config file."""
    if not getattr(args, "config", None):
        return None
    fe = config(args).fe
    try:
        fe.check_machine()
    except InputError as err:
        raise InputError(f"{args.config}: fe.{err.field}", err.problem) from None
    return fe


def numeric_values_as_options(argv: list[str]) -> list[str]:
    """``--from -inf`` as ``--from=-inf``: argparse reads a value starting with '-' that is
    not a plain negative number as an option; every option's value then gets its own check."""
    out, i = [], 0
    while i < len(argv):
        token = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if token.startswith("--") and "=" not in token and nxt.startswith("-") and is_number(nxt):
            out.append(f"{token}={nxt}")
            i += 2
        else:
            out.append(token)
            i += 1
    return out
