"""Parameter dataclasses from mappings (as read from TOML), field by field.

Top-level keys are the scalar fields of the dataclass; ``muscles`` holds one table per
muscle overriding fields of that muscle. A muscle without wrapping has no
``wrap_radius_mm`` key in a saved file; ``wrap_radius_mm = "none"`` removes a default wrap
circle.
"""

from __future__ import annotations

import dataclasses

from ..errors import InputError
from .muscles import MUSCLES

SECTIONS = ("fe", "shoulder3d")
"""Tables of a config file read by their own loaders: [fe] finite-element settings,
[shoulder3d] the 3D model of Terrier et al. 2010 (its own scalars and [shoulder3d.muscles.NAME] tables)."""


def apply_mapping(data: dict, base, where: str = ""):
    """Apply a mapping (as read from TOML) on top of the parameters ``base``, field by field;
    works for any parameter dataclass with a ``muscles`` table."""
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


