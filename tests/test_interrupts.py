"""A SIGINT or SIGTERM while OpenSim builds a motion's maps stops the run between two frames,
never inside an OpenSim call (an exception raised in the Python half of a wrapped call, as
``Model.addForce``, left an object owned twice and the process ended in a segmentation fault):
exit 130 or 143, one line on stderr, nothing cached, nothing written."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from fecontact.errors import Interrupted

STOPPING = (signal.SIGINT, signal.SIGTERM)


@pytest.mark.parametrize("signum, raised", [(signal.SIGINT, KeyboardInterrupt), (signal.SIGTERM, Interrupted)])
def test_a_signal_in_the_deferred_block_waits_for_the_check(signum, raised):
    from fecontact.cli import interrupts

    before = {s: signal.getsignal(s) for s in STOPPING}
    done = []
    with pytest.raises(raised) as err, interrupts.deferred() as check:
        os.kill(os.getpid(), signum)           # delivered at once (a signal to this very thread)
        done.append("the call went on to its end")
        check()
        done.append("not reached")
    assert done == ["the call went on to its end"]
    if raised is Interrupted:
        assert err.value.code == 143 and err.value.signal_name == "SIGTERM"
    assert {s: signal.getsignal(s) for s in STOPPING} == before


def test_a_signal_after_the_last_check_stops_the_run_at_the_end_of_the_block():
    from fecontact.cli import interrupts

    done = []
    with pytest.raises(KeyboardInterrupt), interrupts.deferred() as check:
        check()
        os.kill(os.getpid(), signal.SIGINT)
        done.append("the block went on to its end")
    assert done == ["the block went on to its end"]


def test_without_a_signal_the_block_runs_through():
    from fecontact.cli import interrupts

    with interrupts.deferred() as check:
        check()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_the_maps_build_is_stopped_between_frames_and_nothing_is_cached(tmp_path, monkeypatch):
    """A build that receives a SIGINT in the middle of its first frame's OpenSim calls: the
    frame completes, the run stops before the second, and no cache file is written."""
    pytest.importorskip("opensim")
    import fecontact.osim.linear_maps as linear_maps
    from fecontact.cli.recruit_osim import motion_maps
    from fecontact.osim.tasks import model_path, motion_path

    calls = []

    def build(model, motion, on_frame=None, **kw):
        for k in (1, 2, 3):
            calls.append(f"frame {k} started")
            os.kill(os.getpid(), signal.SIGINT)        # inside the frame's OpenSim calls
            calls.append(f"frame {k} done")
            on_frame(k, 3)
        raise AssertionError("the build was not stopped")

    monkeypatch.setattr(linear_maps, "build_maps", build)
    with pytest.raises(KeyboardInterrupt):
        motion_maps(model_path("posterior"), motion_path("posterior"), tmp_path / "cache", True)
    assert calls == ["frame 1 started", "frame 1 done"]
    assert not (tmp_path / "cache").exists() or not list((tmp_path / "cache").rglob("*"))
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def _opensim_loaded(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/maps") as f:
            return any("osimSimulation" in line for line in f)
    except OSError:
        return False


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="reads /proc to see OpenSim loaded")
@pytest.mark.parametrize("signum, code, name, delay", [(signal.SIGINT, 130, "SIGINT", 0.3),
                                                       (signal.SIGINT, 130, "SIGINT", 1.2),
                                                       (signal.SIGTERM, 143, "SIGTERM", 0.8)])
def test_a_signal_during_a_real_maps_build(tmp_path, signum, code, name, delay):
    """The command in a process of its own, signalled ``delay`` s after OpenSim is loaded
    (the model loading, the path actuators being added, or the frames)."""
    pytest.importorskip("opensim")
    cache, out = tmp_path / "cache", tmp_path / "out"
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "MPLBACKEND": "Agg", "PYTHONFAULTHANDLER": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "fecontact", "recruit", "--model", "thoracoscapular", "--task",
                             "lateral", "--cache", str(cache), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    t0 = time.monotonic()
    while not _opensim_loaded(proc.pid) and proc.poll() is None and time.monotonic() - t0 < 60:
        time.sleep(0.02)
    time.sleep(delay)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    lines = err.strip().splitlines()
    assert proc.returncode == code, err
    assert len(lines) == 1 and lines[0] == f"fecontact: interrupted ({name}); nothing was written", err
    assert not out.exists() and not list(tmp_path.glob(".out*"))
    assert not cache.exists() or not list(cache.rglob("*.npz")), list(cache.rglob("*"))
