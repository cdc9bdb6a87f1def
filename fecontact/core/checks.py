"""Field validators shared by every parameter object: each raises an InputError that
names the field and the allowed range."""

from __future__ import annotations

import math
from numbers import Real

from ..errors import InputError


def number(field: str, value, *, low=-math.inf, high=math.inf, low_open=False,
           high_open=False) -> float:
    """A finite real in the given interval (closed unless ``*_open``)."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputError(field, f"expected a number, got {value!r}")
    v = float(value)
    lo_ok = v > low if low_open else v >= low
    hi_ok = v < high if high_open else v <= high
    if not math.isfinite(v) or not (lo_ok and hi_ok):
        raise InputError(field, f"{v:g} is outside the allowed range {_interval(low, high, low_open, high_open)}")
    return v


def point(field: str, value) -> tuple[float, float]:
    """A plane point given as two finite numbers."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise InputError(field, f"expected two coordinates [x, y] in mm, got {value!r}")
    return (number(f"{field}[0]", value[0]), number(f"{field}[1]", value[1]))


def choice(field: str, value, allowed):
    if value not in allowed:
        raise InputError(field, f"{value!r} is not one of {', '.join(map(str, allowed))}")
    return value


def _interval(low, high, low_open, high_open) -> str:
    def fmt(x):
        return "inf" if x == math.inf else "-inf" if x == -math.inf else f"{x:g}"
    left = "(" if low_open or low == -math.inf else "["
    right = ")" if high_open or high == math.inf else "]"
    return f"{left}{fmt(low)}, {fmt(high)}{right}"



def muscle_set(muscles: dict, names) -> dict:
    """Every one of ``names`` present, no other, each checked by its own ``checked(name)``."""
    unknown = [k for k in muscles if k not in names]
    if unknown:
        raise InputError(f"muscles.{unknown[0]}", f"unknown muscle; allowed: {', '.join(names)}")
    missing = [k for k in names if k not in muscles]
    if missing:
        raise InputError(f"muscles.{missing[0]}", f"missing; all of {', '.join(names)} are required")
    return {k: muscles[k].checked(k) for k in names}


def frozen_numbers(obj, spec: dict, integers=()) -> None:
    """Validate the number fields ``spec`` (name -> interval keywords of :func:`number`) of a
    frozen dataclass in place."""
    for name, kw in spec.items():
        v = number(name, getattr(obj, name), **kw)
        object.__setattr__(obj, name, int(v) if name in integers else v)
