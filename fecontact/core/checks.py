"""Field validators shared by every parameter object: each raises an InputError that
names the field and the allowed range."""

from __future__ import annotations

import math
import os
from numbers import Integral, Real

from ..errors import InputError


def number(field: str, value, *, low=-math.inf, high=math.inf, low_open=False,
           high_open=False) -> float:
    """A finite real in the given interval (closed unless ``*_open``).

    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    value : object
        The value to check.
    low, high : float
        The interval's ends (default: unbounded).
    low_open, high_open : bool
        Whether an end is excluded.

    Returns
    -------
    float
        The value as a float.

    Raises
    ------
    InputError
        Naming the field and what is allowed.
    """
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputError(field, f"expected a number, got {value!r}")
    v = float(value)
    lo_ok = v > low if low_open else v >= low
    hi_ok = v < high if high_open else v <= high
    if not math.isfinite(v) or not (lo_ok and hi_ok):
        raise InputError(field, f"{v:g} is outside the allowed range {_interval(low, high, low_open, high_open)}")
    return v


def integer(field: str, value, *, low: int, high: int) -> int:
    """A whole number in [low, high]: a float with a fractional part (``2.5`` in a TOML
    file) is refused, never cut; a whole float (``4.0``) is taken as the integer it is.

    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    value : object
        The value to check (an int, a float, a numpy scalar; not a bool or a string).
    low, high : int
        The interval's ends, included (every integer field has both: an upper end is part
        of what is allowed).

    Returns
    -------
    int
        The value as an int.

    Raises
    ------
    InputError
        Naming the field and the allowed range.
    """
    allowed = f"[{low}, {high}]"
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputError(field, f"expected a whole number in {allowed}, got {value!r}")
    if not isinstance(value, Integral):
        v = float(value)
        if not math.isfinite(v) or v != round(v):
            raise InputError(field, f"{value!r} is not a whole number; allowed: a whole number in {allowed}")
        value = int(v)
    if not low <= value <= high:                # an int compared as an int: 10**400 does not overflow
        raise InputError(field, f"{value} is outside the allowed range {allowed}")
    return int(value)


COORDINATE_LIMIT_MM = 1000.0
"""No point of a shoulder model lies a metre from the joint."""
HAND_MASS_LIMIT_KG = 50.0
"""The heaviest handheld load the models are asked about (their studies go to 10 kg)."""
RATIO_LIMIT = 10.0
"""r_K = F_K / F_MD; the published ratios are at most 1."""


def point(field: str, value, dim: int = 2) -> tuple[float, ...]:
    """A point given as ``dim`` finite numbers (mm), each within +-1 m of the joint.

    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    value : sequence of float
        The coordinates, in mm.
    dim : {2, 3}
        The number of coordinates.

    Returns
    -------
    tuple of float
        The checked coordinates, in mm.

    Raises
    ------
    InputError
        Naming the field and what is allowed.
    """
    names = {2: "two coordinates [x, y]", 3: "three coordinates [x, y, z]"}[dim]
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != dim:
        raise InputError(field, f"expected {names} in mm, got {value!r}")
    lim = COORDINATE_LIMIT_MM
    return tuple(number(f"{field}[{k}]", value[k], low=-lim, high=lim) for k in range(dim))


def distinct(field: str, a, b) -> None:
    """Two points of one muscle must differ: a muscle of zero length has no line of action.

    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    a, b : sequence of float
        The muscle's two ends, in mm.

    Raises
    ------
    InputError
        Where they lie within 1e-6 mm.
    """
    if math.dist(a, b) < 1e-6:
        raise InputError(field, f"{list(b)} is the muscle's other end: a muscle needs a length > 0")


def physical_memory_bytes() -> int:
    """This machine's memory (8 GiB where it cannot be read).

    Returns
    -------
    int
        In bytes.
    """
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 8 << 30


def fits_in_memory(field: str, count: float, bytes_each: float, what: str, allowed=None,
                   fraction: float = 0.5) -> None:
    """Refuse, before allocating, a request whose memory would exceed ``fraction`` of the
    machine's, with the estimate in the message; ``allowed(most)`` says what the largest
    count that fits means for the field (default: the count itself).

    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    count : float
        How many items the request makes.
    bytes_each : float
        The memory of one item, in bytes.
    what : str
        What the items are, for the message.
    allowed : callable, optional
        ``allowed(most) -> str``: what the largest count that fits means for the field.
    fraction : float
        The share of the machine's memory allowed (0 to 1).

    Raises
    ------
    InputError
        Where the request would not fit.
    """
    need, have = count * bytes_each, physical_memory_bytes()
    if not math.isfinite(need) or need > fraction * have:
        most = int(fraction * have / bytes_each)
        limit = allowed(most) if allowed else f"at most {most:.3g}"
        raise InputError(field, f"{what}: {count:.3g} of them would need about {_size(need)}, more than "
                         f"{fraction:.0%} of this machine's {_size(have)}; allowed: {limit}")


def fits_in_memory_total(field: str, need_bytes: float, what: str, allowed: str, fraction: float = 0.5) -> None:
    """Refuse, before allocating, a request whose estimated memory ``need_bytes`` exceeds
    ``fraction`` of the machine's (for costs that do not grow linearly, as a 3D
    factorisation's); ``allowed`` says what is.

    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    need_bytes : float
        The estimated memory, in bytes.
    what : str
        What needs it, for the message.
    allowed : str
        What is allowed, for the message.
    fraction : float
        The share of the machine's memory allowed (0 to 1).

    Raises
    ------
    InputError
        Where the request would not fit.
    """
    have = physical_memory_bytes()
    if not math.isfinite(need_bytes) or need_bytes > fraction * have:
        raise InputError(field, f"{what} would need about {_size(need_bytes)}, more than {fraction:.0%} of this "
                         f"machine's {_size(have)}; allowed: {allowed}")


def _size(n: float) -> str:
    if not math.isfinite(n):
        return "unbounded memory"
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} EiB"


def choice(field: str, value, allowed):
    """A value that is one of ``allowed``.


    Parameters
    ----------
    field : str
        The field's dotted name, for the error.
    value : object
        The value to check.
    allowed : sequence
        The allowed values.

    Returns
    -------
    object
        The value.

    Raises
    ------
    InputError
        Naming the field and what is allowed.
    """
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
    """Every one of ``names`` present, no other, each checked by its own ``checked(name)``.

    Parameters
    ----------
    muscles : dict
        Name -> muscle parameters (each with ``checked(name)``).
    names : sequence of str
        The muscle names required.

    Returns
    -------
    dict
        Name -> checked muscle, in the order of ``names``.

    Raises
    ------
    InputError
        Naming the field and what is allowed.
    """
    unknown = [k for k in muscles if k not in names]
    if unknown:
        raise InputError(f"muscles.{unknown[0]}", f"unknown muscle; allowed: {', '.join(names)}")
    missing = [k for k in names if k not in muscles]
    if missing:
        raise InputError(f"muscles.{missing[0]}", f"missing; all of {', '.join(names)} are required")
    return {k: muscles[k].checked(k) for k in names}


def frozen_numbers(obj, spec: dict, integers=()) -> None:
    """Validate the number fields ``spec`` (name -> interval keywords of :func:`number`) of a
    frozen dataclass in place.

    Parameters
    ----------
    obj : object
        A frozen dataclass.
    spec : dict
        Field name -> keywords of ``number`` (``low``, ``high``, ``low_open``, ``high_open``).
    integers : sequence of str
        The fields that are whole numbers (checked by :func:`integer` against ``low`` and
        ``high`` of their ``spec``, both required: a fractional value is refused, not cut).

    Raises
    ------
    InputError
        Naming the first field out of its range.
    """
    for name, kw in spec.items():
        value = getattr(obj, name)
        v = integer(name, value, low=kw["low"], high=kw["high"]) if name in integers else number(name, value, **kw)
        object.__setattr__(obj, name, v)
