"""What the benchmark scripts share: the best wall time of repeated runs."""

import time


def best_of(fn, repeat: int) -> float:
    """The shortest of ``repeat`` wall times of ``fn()`` (s): the least disturbed run."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)
