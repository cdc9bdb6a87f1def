"""Parameters to and from TOML files.

A file overrides the defaults field by field: top-level keys are the scalar fields of
ShoulderParameters, ``[muscles.NAME]`` tables override fields of one muscle. A muscle
without wrapping has no ``wrap_radius_mm`` key in a saved file; ``wrap_radius_mm =
"none"`` removes a default wrap circle.
"""

from __future__ import annotations

import dataclasses
import os
import tomllib
from pathlib import Path

import tomli_w

from ..core.muscles import MUSCLES
from ..errors import InputError
from ..shoulder2d.fe_parameters import FEParameters
from ..shoulder2d.parameters import ShoulderParameters, parameters_to_mapping

SECTIONS = ("fe", "shoulder3d")
"""Tables of a config file read by their own loaders: [fe] finite-element settings,
[shoulder3d] the 3D model of Terrier et al. 2010 (its own scalars and [shoulder3d.muscles.NAME] tables)."""


def parameters_from_mapping(data: dict, base=None, where: str = ""):
    """Apply a mapping (as read from TOML) on top of ``base`` (default: Table A1), field by
    field; works for any parameter dataclass with a ``muscles`` table."""
    base = base if base is not None else ShoulderParameters()
    if not isinstance(data, dict):
        raise InputError(where or "config", "expected a table of parameters")
    scalars = [f.name for f in dataclasses.fields(base) if f.name != "muscles"]
    changes = {}
    for key, value in data.items():
        if key in SECTIONS and not where:
            continue                                   # read by their own loaders
        if key == "muscles":
            changes["muscles"] = _muscles_from_mapping(value, base.muscles, where)
        elif key in scalars:
            changes[key] = value
        else:
            raise InputError(f"{where}{key}", f"unknown parameter; allowed: muscles, {', '.join(scalars)}")
    return dataclasses.replace(base, **changes)


def _muscles_from_mapping(data, base: dict, where: str = "") -> dict:
    if not isinstance(data, dict):
        raise InputError(f"{where}muscles", f"expected tables [muscles.NAME] with NAME in {', '.join(MUSCLES)}")
    allowed = [f.name for f in dataclasses.fields(next(iter(base.values())))]
    muscles = dict(base)
    for name, fields in data.items():
        if name not in MUSCLES:
            raise InputError(f"{where}muscles.{name}", f"unknown muscle; allowed: {', '.join(MUSCLES)}")
        if not isinstance(fields, dict):
            raise InputError(f"{where}muscles.{name}", f"expected a table with keys {', '.join(allowed)}")
        for key in fields:
            if key not in allowed:
                raise InputError(f"{where}muscles.{name}.{key}", f"unknown field; allowed: {', '.join(allowed)}")
        fields = dict(fields)
        if fields.get("wrap_radius_mm") == "none":
            fields["wrap_radius_mm"] = None
        muscles[name] = dataclasses.replace(base[name], **fields)
    return muscles


def load_3d_parameters(path):
    """The [shoulder3d] table of a config file on top of Terrier et al. 2010's Table 1."""
    from ..shoulder3d.parameters import Shoulder3DParameters

    data = read_toml(path)
    try:
        return parameters_from_mapping(data.get("shoulder3d", {}), Shoulder3DParameters(), where="shoulder3d.")
    except InputError as err:
        field = err.field if err.field.startswith("shoulder3d.") else f"shoulder3d.{err.field}"
        raise InputError(f"{path}: {field}", err.problem) from None


def fe_parameters_from_mapping(data) -> FEParameters:
    """The ``[fe]`` table: fields of FEParameters, each validated."""
    if not isinstance(data, dict):
        raise InputError("fe", "expected a table [fe]")
    allowed = [f.name for f in dataclasses.fields(FEParameters)]
    for key in data:
        if key not in allowed:
            raise InputError(f"fe.{key}", f"unknown field; allowed: {', '.join(allowed)}")
    try:
        return FEParameters(**data)
    except InputError as err:
        raise InputError(f"fe.{err.field}", err.problem) from None


def load_fe_parameters(path) -> FEParameters:
    data = read_toml(path)
    try:
        return fe_parameters_from_mapping(data.get("fe", {}))
    except InputError as err:
        raise InputError(f"{path}: {err.field}", err.problem) from None


def read_toml(path) -> dict:
    """Read a TOML file; a missing or malformed file raises InputError naming it."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise InputError("config", f"{path}: no such file") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError("config", f"{path}: not valid TOML ({err})") from None
    except OSError as err:
        raise InputError("config", f"{path}: cannot be read ({err.strerror})") from None


def load_parameters(path, base: ShoulderParameters | None = None) -> ShoulderParameters:
    """Parameters from a TOML file, on top of ``base``; errors name the file and field."""
    data = read_toml(path)
    try:
        return parameters_from_mapping(data, base)
    except InputError as err:
        raise InputError(f"{path}: {err.field}", err.problem) from None


def save_parameters(params: ShoulderParameters, path, fe: FEParameters | None = None) -> None:
    """Write every parameter (and, given ``fe``, the ``[fe]`` table) to a TOML file
    (atomically)."""
    path = Path(path)
    data = parameters_to_mapping(params)
    if fe is not None:
        data["fe"] = dataclasses.asdict(fe)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        tomli_w.dump(data, fh)
    os.replace(tmp, path)
