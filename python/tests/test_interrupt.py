"""Ctrl-C stops every long call: SIGINT to a process in the middle of
``simulate``, ``study`` (with and without a progress callable), ``sweep`` or ``diagnose`` (locally, and ``study``/``sweep`` on a
LocalCluster client) raises KeyboardInterrupt there within 0.5 s of the
signal, also when the call is the process's first gearpair call, and
leaves no output folder behind.

Each child prints the CLOCK_MONOTONIC time (shared by the processes on
Linux) at which it caught KeyboardInterrupt; the test sends the signal
1.5 s into a call of several seconds and compares.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

# The contract: KeyboardInterrupt within 0.5 s of the signal.
WITHIN = 0.5
# Into the call when the signal is sent [s]; each call takes several times as long.
AFTER = 1.5

CALLS = {
    "simulate": "gearpair.simulate(120.0, 1e-2, outputs=['mesh.dte'])",
    "study": "gearpair.study(cases=['A'], realisations=48, min_realisations=48, step_study=False, calibration=False, "
    "ablation=False, te_sigma_scan=[], progress=False, out=OUT, client=CLIENT)",
    # The default progress=True takes the same path as a callable: batches reported as they finish.
    "study-progress": "gearpair.study(cases=['A'], realisations=48, min_realisations=48, step_study=False, calibration=False, "
    "ablation=False, te_sigma_scan=[], progress=lambda *a: None, out=OUT, client=CLIENT)",
    "sweep": "gearpair.sweep(points=128, realisations=2, progress=False, out=OUT, client=CLIENT)",
    "diagnose": "gearpair.diagnose('te.pitch_sigma', [0.0, 1e-6, 2e-6, 5e-6, 2e-5], realisations=199, progress=False, out=OUT)",
}

CHILD = """
import os, sys, time
import gearpair
OUT = sys.argv[2]
CLIENT = None
if sys.argv[3] == "dask":
    from distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=":0")
    CLIENT = Client(cluster)
if sys.argv[4] == "warm":
    gearpair.simulate(0.01, 1e-3)
print("ready", flush=True)
try:
    {call}
    print("finished", flush=True)
except KeyboardInterrupt:
    caught = time.clock_gettime(time.CLOCK_MONOTONIC)
    left = -1
    if CLIENT is not None:  # the futures are cancelled: the scheduler forgets them
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and any(CLIENT.processing().values()):
            time.sleep(0.02)
        left = sum(len(v) for v in CLIENT.processing().values())
    print("caught", caught, left, flush=True)
    os._exit(0)
"""


def interrupt(call: str, tmp_path, where: str = "local", warm: str = "first"):
    """Runs `call` in a child, SIGINTs it AFTER s in; returns (seconds from
    the signal to KeyboardInterrupt, the output folder, the tasks the Dask
    scheduler still had 5 s later, -1 without Dask)."""
    out = tmp_path / "out"
    code = textwrap.dedent(CHILD).replace("{call}", CALLS[call])
    child = subprocess.Popen(
        [sys.executable, "-c", code, call, str(out), where, warm], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout.readline().strip() == "ready", child.stderr.read()
        time.sleep(AFTER)
        sent = time.clock_gettime(time.CLOCK_MONOTONIC)
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    words = stdout.split()
    assert words[:1] == ["caught"], f"no KeyboardInterrupt caught: {stdout!r} {stderr[-2000:]}"
    assert "PanicException" not in stderr and "panicked" not in stderr, stderr
    return float(words[1]) - sent, out, int(words[2])


@pytest.mark.parametrize("call", list(CALLS))
@pytest.mark.parametrize("warm", ["first", "warm"])
def test_ctrl_c_raises_keyboard_interrupt_within_half_a_second(call, warm, tmp_path):
    delay, out, _ = interrupt(call, tmp_path, warm=warm)
    assert 0.0 < delay < WITHIN, f"{call}: KeyboardInterrupt {delay:.3f} s after the signal"
    assert not out.exists(), f"{call} wrote {sorted(os.listdir(out))} though interrupted"


@pytest.mark.parametrize("call", ["study", "sweep"])
def test_ctrl_c_cancels_a_dask_run(call, tmp_path):
    pytest.importorskip("distributed")
    delay, out, left = interrupt(call, tmp_path, where="dask")
    assert 0.0 < delay < WITHIN, f"{call} on Dask: KeyboardInterrupt {delay:.3f} s after the signal"
    assert left == 0, f"{left} tasks still on the scheduler: the futures were not cancelled"
    assert not out.exists()


def test_other_threads_run_while_a_call_integrates():
    """The GIL is released: a Python thread counts while simulate runs."""
    import threading

    import gearpair

    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    try:
        gearpair.simulate(20.0, 1e-2, outputs=["mesh.dte"])
    finally:
        end = time.monotonic()
        stop.set()
        t.join()
    during = [x for x in ticks if start < x < end]
    # The call takes about a second or more; the thread ticks every 10 ms through it.
    assert end - start > 0.2 and len(during) > 0.5 * (end - start) / 0.01, (end - start, len(during))
