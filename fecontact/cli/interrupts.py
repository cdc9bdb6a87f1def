"""The signals that stop a run: SIGINT raises ``KeyboardInterrupt`` and SIGTERM
``Interrupted``, so that every staging folder is removed on the way out (``handled``).

While OpenSim works (``deferred``: the maps of a motion being built), both only mark
themselves and the run stops at the next ``check``, between two frames, never inside an
OpenSim call: an exception raised there (the Python half of a wrapped call such as
``Model.addForce``, after OpenSim took the object and before Python let go of it) leaves an
object owned twice, and the process ends in a segmentation fault when it is freed.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Callable, Iterator

from ..errors import Interrupted
from .options import EXIT_TERMINATED

STOPPING = (signal.SIGINT, signal.SIGTERM)


def stop(signum: int) -> None:
    """Stop the run for the signal ``signum``.

    Parameters
    ----------
    signum : int
        ``signal.SIGINT`` or ``signal.SIGTERM``.

    Raises
    ------
    KeyboardInterrupt
        For SIGINT (exit 130).
    Interrupted
        For SIGTERM (exit 143).
    """
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Interrupted("SIGTERM", EXIT_TERMINATED)


def _terminate(signum, frame):
    stop(signal.SIGTERM)


@contextlib.contextmanager
def handled() -> Iterator[None]:
    """SIGTERM raises ``Interrupted`` within the block (SIGINT raises KeyboardInterrupt by
    Python's default); the previous handler comes back after. Outside the main thread,
    signals are left alone.

    Returns
    -------
    contextmanager
        The block.
    """
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:                       # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def deferred() -> Iterator[Callable[[], None]]:
    """SIGINT and SIGTERM held back within the block: each only marks itself; the block's
    ``check()`` (call it between two OpenSim calls) stops the run for the first one marked,
    and so does the block's end. The previous handlers come back after.

    Returns
    -------
    contextmanager
        The block, giving ``check``.
    """
    pending: list[int] = []

    def mark(signum, frame):
        pending.append(signum)

    def check() -> None:
        if pending:
            stop(pending[0])

    try:
        previous = {s: signal.signal(s, mark) for s in STOPPING}
    except ValueError:                       # not the main thread: leave signals alone
        yield check
        return
    try:
        yield check
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    check()                                  # a signal during the last call, or after the last check
