"""The cartilage on the thoracoscapular raises, from the cached maps: the one-way coupling
(the Circle formulation's force under the cap, 1 mm mesh: seconds per frame held) and the
two-way coupling (the cap as the formulation, 2 mm mesh: the first frame cold, the median
warm frame, the slowest, linearisations per frame and the whole raise), against the targets
0.5 s per one-way frame, 2 s cold and 1 s warm per two-way frame, 4 min per 201-frame raise.

Run: OPENBLAS_NUM_THREADS=1 python benchmarks/bench_osim_contact.py [--task lateral] [--frames N]
     [--coupling one-way|two-way|both]
(needs the maps of the task in the cache: ``fecontact recruit --model thoracoscapular --task T``
builds them)
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fecontact.io.maps_cache import cached_maps
from fecontact.osim.glenoid import head_radius_mm
from fecontact.osim.tasks import RESERVE_RULE, model_path, motion_path
from fecontact.shoulder3d.orthoload import BODY_WEIGHT_N
from fecontact.stability.formulations import Stability
from fecontact.studies.osim_contact import cartilage_response
from fecontact.studies.osim_contact_two_way import recruit_with_cartilage
from fecontact.studies.osim_recruit import recruit
from fecontact.studies.osim_stability import thoracoscapular_stability


def maps_of(task: str, frames: int | None):
    def missing():
        raise SystemExit(f"no cached maps of {task}: run fecontact recruit --model thoracoscapular --task {task}")
    maps = cached_maps(model_path(task), motion_path(task), missing)[0]
    return maps if frames is None else maps.subset(np.arange(min(frames, maps.frames)))


def ticker():
    """(times, tick): ``tick(anything)`` appends the seconds since the last tick."""
    times: list[float] = []
    last = [time.perf_counter()]

    def tick(_):
        now = time.perf_counter()
        times.append(now - last[0])
        last[0] = now
    return times, tick


def one_way(maps, radius: float) -> None:
    table = recruit(maps, thoracoscapular_stability(Stability("circle")), BODY_WEIGHT_N, RESERVE_RULE).table()
    times, tick = ticker()
    t0 = time.perf_counter()
    res = cartilage_response(table, radius, on_frame=tick)
    wall = time.perf_counter() - t0
    held = int(np.sum(res.columns["contact_converged"]))
    print(f"one-way (circle, 1 mm): {held} of {maps.frames} frames held in {wall:.1f} s; a held frame "
          f"{np.median(times[1:]):.2f} s median (target 0.5 s), the first (seated) {times[0]:.2f} s")


def two_way(maps, radius: float) -> None:
    times, tick = ticker()
    t0 = time.perf_counter()
    res = recruit_with_cartilage(maps, Stability("none"), BODY_WEIGHT_N, radius, RESERVE_RULE, on_frame=tick)
    wall = time.perf_counter() - t0
    lin = np.array(res.meta["linearisations"])
    solved = len(lin) - len(res.meta["failed_frames"])
    target = 4 * 60 * maps.frames / 201
    print(f"two-way (2 mm): {solved} of {maps.frames} frames in {wall:.1f} s (target {target:.0f} s for this many "
          f"frames); cold first frame {times[0]:.2f} s (target 2 s), warm median "
          f"{np.median(times[1:]):.2f} s (target 1 s), slowest {max(times):.2f} s; linearisations median "
          f"{np.median(lin):.0f}, largest {lin.max()}; force gap {res.meta['force_gap_max']:.1e}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--task", default="lateral")
    ap.add_argument("--frames", type=int, default=None, help="the first N frames only")
    ap.add_argument("--coupling", choices=("one-way", "two-way", "both"), default="both")
    args = ap.parse_args()
    maps = maps_of(args.task, args.frames)
    radius = head_radius_mm(model_path(args.task))
    if args.coupling != "one-way":
        two_way(maps, radius)
    if args.coupling != "two-way":
        one_way(maps, radius)


if __name__ == "__main__":
    main()
