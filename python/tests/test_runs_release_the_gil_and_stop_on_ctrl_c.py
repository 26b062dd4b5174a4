"""Runs release the GIL (two threads run two simulations at once), Ctrl-C stops a long run
with KeyboardInterrupt in under a second and leaves no temporary file."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

import xcheck

HERE = Path(__file__).resolve().parent


def _one(scenario):
    return xcheck.simulate(scenario, model="rapier", stage="II", substeps=2)


def _ratio(s):
    t0 = time.perf_counter()
    _one(s)
    _one(s)
    sequential = time.perf_counter() - t0
    results = []
    threads = [threading.Thread(target=lambda: results.append(_one(s))) for _ in range(2)]
    t0 = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    parallel = time.perf_counter() - t0
    assert len(results) == 2 and results[0].to_csv() == results[1].to_csv()
    return parallel / sequential


def test_two_threads_run_two_simulations_in_less_time_than_one_after_the_other():
    """On two cores; the best of three tries, as other work on the machine can take a core."""
    s = xcheck.Scenario.paper()
    _one(s)  # warm
    ratios = []
    for _ in range(3):
        ratios.append(_ratio(s))
        if ratios[-1] < 0.85:
            break
    assert min(ratios) < 0.85, f"two threads took {ratios} of the time one after the other"


def test_python_code_runs_while_a_simulation_runs():
    """The GIL is released: the main thread counts on while another thread simulates."""
    s = xcheck.Scenario.paper()
    done = threading.Event()
    th = threading.Thread(target=lambda: (_one(s), done.set()))
    ticks = 0
    t0 = time.perf_counter()
    th.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    th.join()
    elapsed = time.perf_counter() - t0
    assert elapsed > 0.1 and ticks > 0.3 * elapsed / 0.0011, (ticks, elapsed)


CHILD = textwrap.dedent(
    """
    import sys, time, xcheck
    what, out = sys.argv[1], sys.argv[2]
    print("started", flush=True)
    try:
        if what == "simulate":
            xcheck.simulate(None, model="rigid", stage="I", integrator="rk4", dt=2e-6, limits={"steps": 10**9})
        elif what == "audit":
            # The attack's file: the base leaping +-999 km every 1 ms, searched between its
            # samples (leaps allowed past the default coarse-span limit): seconds of search.
            import numpy as np
            n = 60_001
            base = np.zeros((n, 3))
            base[:, 0] = np.where(np.arange(n) % 2 == 1, 9.99e5, -9.99e5)
            q = np.tile(np.radians([10.0, 30.0, 30.0, -30.0, -30.0, -30.0]), (n, 1))
            xcheck.audit(None, np.arange(n) * 1e-3, base, q, limits={"leap": 10**7})
        elif what == "compare":
            xcheck.compare(None, models=["rigid", "bondgraph"], integrator="rk4", dt=2e-6, limits={"steps": 10**9})
        else:
            xcheck.sweep(sys.argv[3], out, threads=2)
    except KeyboardInterrupt:
        print(f"interrupted {time.monotonic()}", flush=True)
        sys.exit(42)
    print("finished", flush=True)
    """
)


@pytest.mark.parametrize("what", ["simulate", "compare", "sweep", "audit"])
def test_ctrl_c_stops_a_long_run_within_a_second_leaving_no_temporary_file(what, tmp_path):
    root = HERE.parents[1]
    out = tmp_path / "campaign"
    p = subprocess.Popen(
        [sys.executable, "-c", CHILD, what, str(out), str(root / "examples" / "hexagon-grid.toml")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    assert p.stdout.readline().strip() == "started"
    time.sleep(2.0)  # well into the run (a whole run takes minutes) or the campaign's first cases
    assert p.poll() is None, p.stderr.read()
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    line = p.stdout.readline().strip()
    p.wait(timeout=30)
    assert p.returncode == 42 and line.startswith("interrupted"), (line, p.stderr.read())
    # The audit's search checks the flag at every evaluation: half a second at most.
    assert float(line.split()[1]) - sent < (0.5 if what == "audit" else 1.0)
    left = [q for q in tmp_path.rglob("*") if q.name.startswith(".partial-")]
    assert not left, left
