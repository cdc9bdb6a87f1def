"""Throughput of an uncertainty study of the articular-contact model (10 to 170 degrees at
5 degrees, the example ranges, plain Monte Carlo) on a local Dask cluster of 1 and 2
workers: samples per second (cluster start-up excluded) and the time a 3600-sample study
(Belli et al. 2023's trial count) would take here.

Run: python benchmarks/bench_uncertainty.py [--samples 48]
"""

import argparse
import time
import tomllib

import numpy as np

from fecontact.studies.uncertainty import design
from fecontact.studies.uncertainty.adapters import Shoulder2D
from fecontact.studies.uncertainty.ranges import EXAMPLE, parse_ranges, problem
from fecontact.studies.uncertainty.runner import local_cluster, run_samples


def throughput(workers: int, samples: int) -> tuple[float, int]:
    model = Shoulder2D("ac", np.arange(10.0, 171.0, 5.0))
    ranges = parse_ranges(tomllib.loads(EXAMPLE), model.base())
    rows = design.samples("mc", problem(ranges), samples, seed=7)
    client = local_cluster(workers)
    try:
        client.submit(sum, [1]).result()                   # the cluster is up
        failed = []
        t0 = time.perf_counter()
        run_samples(client, model, model.base(), ranges, rows, range(samples), lambda r: failed.append(r.failed),
                    token=f"bench{workers}")
        wall = time.perf_counter() - t0
    finally:
        client.close()
    return samples / wall, sum(failed)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=48)
    args = ap.parse_args()
    for workers in (1, 2):
        rate, failed = throughput(workers, args.samples)
        print(f"{workers} worker(s): {rate:.2f} samples/s ({args.samples} samples, {failed} failed); "
              f"3600 samples: {3600 / rate / 60:.0f} min")


if __name__ == "__main__":
    main()
