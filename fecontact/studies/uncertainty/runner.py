"""Samples as Dask tasks: one sample is one task, its result handed to the caller as soon
as it is done (the caller stores it; nothing waits in memory for the end).

A worker that dies mid-task has its task rerun on another worker by the scheduler; since a
result is stored under its sample id, a rerun replaces, never duplicates. On an existing
cluster (``--scheduler``) the workers need fecontact installed, as on the client.
"""

from __future__ import annotations

import contextlib
import os
import socket
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from ...errors import InputError, SolverError
from .adapters import SampleOutput
from .ranges import apply


@dataclass
class SampleResult:
    """One evaluated sample: its id and sampled variables, the model's output, whether it
    failed (``message`` says why), the wall time and the worker that ran it.

    Parameters
    ----------
    sample_id : int
        The sample's row in the design.
    values : list
        Its sampled variables (float).
    output : SampleOutput
        The model's output (empty for a sample that raised).
    failed : bool
        Whether it raised or did not converge.
    message : str
        Why it failed.
    wall_s : float
        The wall time of the evaluation (s).
    worker : str
        ``host:pid`` of the process that ran it.
    """

    sample_id: int
    values: list
    output: SampleOutput = field(default_factory=SampleOutput)
    failed: bool = False
    message: str = ""
    wall_s: float = 0.0
    worker: str = ""


def evaluate_sample(adapter, base: dict, ranges, sample_id: int, row) -> SampleResult:
    """Run the model on one sample (on a worker). A sample that raises is kept as failed,
    with the reason.

    Parameters
    ----------
    adapter : Adapter
        The model.
    base : dict
        The base parameter mapping.
    ranges : list of Range
        The inputs.
    sample_id : int
        The sample's id.
    row : array_like
        Its sampled variables.

    Returns
    -------
    SampleResult
        The output, or failed with the exception's type and message.
    """
    t0 = time.perf_counter()
    where = f"{socket.gethostname()}:{os.getpid()}"
    values = [float(v) for v in row]
    try:
        out = adapter.evaluate(apply(base, ranges, row))
    except Exception as err:  # noqa: BLE001 - one sample's failure is data, not the study's end
        return SampleResult(sample_id, values, SampleOutput(converged=False), True, f"{type(err).__name__}: {err}",
                            time.perf_counter() - t0, where)
    return SampleResult(sample_id, values, out, not out.converged, out.message, time.perf_counter() - t0, where)


def local_cluster(workers: int):
    """A LocalCluster of ``workers`` single-threaded processes (BLAS single-threaded too).

    Parameters
    ----------
    workers : int
        The number of worker processes.

    Returns
    -------
    distributed.Client
        A Dask client of the new cluster (``stop`` closes both).
    """
    import logging

    from distributed import Client, LocalCluster

    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("MKL_NUM_THREADS", "1")
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster)


SCHEMES = ("tcp://",)
"""The addresses ``--scheduler`` takes: TLS and UCX clusters need a security or transport
configuration that fecontact does not pass."""


def connect(address: str, timeout_s: float = 10.0):
    """A client of the scheduler at ``address``; one line naming it if it is not a Dask
    scheduler that answers (nothing there, a wrong scheme, or a server speaking another
    protocol, whose bytes Dask would read as an impossible message length).

    Parameters
    ----------
    address : str
        ``tcp://HOST:PORT``.
    timeout_s : float
        How long to wait for the scheduler (s).

    Returns
    -------
    distributed.Client
        A Dask client of that scheduler.

    Raises
    ------
    InputError
        For another scheme or no answering scheduler.
    """
    from distributed import Client

    if not address.startswith(SCHEMES) or not address[len("tcp://"):].strip():
        raise InputError("scheduler", f"{address!r}: give a Dask scheduler's address as tcp://HOST:PORT "
                         "(tls:// and ucx:// are not supported)")
    try:
        return Client(address, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError, ValueError, MemoryError, TypeError, EOFError) as err:
        raise InputError("scheduler", f"no Dask scheduler answered at {address!r} within {timeout_s:g} s "
                         f"({type(err).__name__}); start one with `dask scheduler`") from None


def stop(client) -> None:
    """Close ``client`` and the local cluster fecontact started, quietly (Dask's own logs
    and the errors of tasks cut short are not the user's business on the way out).

    Parameters
    ----------
    client : distributed.Client
        The client (``local_cluster`` or ``connect``).
    """
    import logging

    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)
    cluster = getattr(client, "cluster", None)
    with contextlib.suppress(Exception):
        client.close(timeout=10)
    if cluster is not None:
        with contextlib.suppress(Exception):
            cluster.close(timeout=10)


def lost_work_errors() -> tuple[type[BaseException], ...]:
    """The exceptions a task's result raises when the cluster lost it (its worker died or
    was removed, with it the scattered model): not the sample's failure, the cluster's.

    Returns
    -------
    tuple of type
        ``CancelledError`` and, where this ``distributed`` has them,
        ``FutureCancelledError`` and ``KilledWorker``.
    """
    from concurrent.futures import CancelledError

    lost: list[type[BaseException]] = [CancelledError]
    try:
        from distributed.client import FutureCancelledError

        lost.append(FutureCancelledError)
    except ImportError:                       # older distributed: CancelledError only
        pass
    try:
        from distributed.scheduler import KilledWorker

        lost.append(KilledWorker)
    except ImportError:
        pass
    return tuple(lost)


def result_of(future) -> SampleResult:
    """A task's sample, or, where the cluster lost the task, a ``SolverError`` saying so.

    Parameters
    ----------
    future : distributed.Future
        A finished task of ``run_samples``.

    Returns
    -------
    SampleResult
        The sample (a failed sample is a result, not an error).

    Raises
    ------
    SolverError
        Where the task was lost with its worker: every stored sample is kept, and
        ``--resume`` runs the rest.
    """
    try:
        return future.result()
    except lost_work_errors() as err:
        raise SolverError(f"a Dask worker was lost and its task with it ({type(err).__name__}: {err}); every "
                          "stored sample is kept, and --resume runs the rest") from None


def run_samples(client, adapter, base: dict, ranges, rows: np.ndarray, todo: Iterable[int],
                on_result: Callable[[SampleResult], object], progress=None, token: str = "study") -> int:
    """Submit the samples ``todo`` (ids into ``rows``) and pass each result to
    ``on_result`` as it completes; ``token`` names the study's tasks on the cluster.

    Parameters
    ----------
    client : distributed.Client
        The Dask client.
    adapter : Adapter
        The model (scattered to every worker with ``base`` and ``ranges``).
    base : dict
        The base parameter mapping.
    ranges : list of Range
        The inputs.
    rows : numpy.ndarray, shape (n, num_vars)
        The design's sampled variables.
    todo : iterable of int
        The sample ids to run (the rest are done already).
    on_result : callable
        ``on_result(result)`` with each ``SampleResult`` as it completes (it stores it).
    progress : callable, optional
        ``progress(result, failed)`` after each result.
    token : str
        The prefix of the tasks' keys.

    Returns
    -------
    int
        The number of failed samples.
    """
    from distributed import as_completed

    shared = client.scatter([adapter, base, ranges], broadcast=True)
    futures = [client.submit(evaluate_sample, *shared, int(i), rows[int(i)], key=f"{token}-sample-{int(i)}",
                             pure=False)
               for i in todo]
    failed = 0
    for future in as_completed(futures):
        result = result_of(future)
        failed += int(result.failed)
        on_result(result)
        future.release()
        if progress is not None:
            progress(result, failed)
    return failed
