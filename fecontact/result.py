"""The one result type of every model, run and study, in the style of
``scipy.optimize.OptimizeResult``: ``success``, ``message``, ``nit`` (iterations), timings,
and ``table()``, the columns a writer puts in a file."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class Result:
    """What every computation returns.

    Attributes
    ----------
    success : bool
        Whether the computation did all it was asked (every angle, frame or case solved).
    message : str
        Where and why it stopped, or a short word on success.
    nit : int
        Iterations spent (Newton, interior-point or SQP, as the model says).
    timings : dict
        Wall times in seconds, by name (``solve``, ``write`` ...).
    """

    success: bool = True
    message: str = ""
    nit: int = 0
    timings: dict[str, float] = field(default_factory=dict)

    def table(self) -> dict[str, np.ndarray]:
        """Columns (name -> 1-D array, one row per angle, frame or case)."""
        raise NotImplementedError(f"{type(self).__name__} has no table")


@dataclass
class StudyResult(Result):
    """A run or study: its main table, its named parts (per-case tables, curves, measured
    data) for reports and figures, metadata and a few summary lines."""

    name: str = ""
    columns: dict[str, Any] = field(default_factory=dict)
    parts: dict[str, Any] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)
    lines: list[str] = field(default_factory=list)

    def table(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(v) for k, v in self.columns.items()}
