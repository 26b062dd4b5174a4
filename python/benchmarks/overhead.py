"""The Python path against the command line, side by side in one run (BENCHMARKS.md).

    python python/benchmarks/overhead.py XCHECK_BINARY [REPEATS]

1. Stage I of the paper, rigid model: `xcheck simulate --model rigid --stage I --out F
   --quiet` (a process per run) against `xcheck.simulate(...).write_csv(F)` in this process,
   interleaved, REPEATS each; the medians and the overhead.
2. The audit of a 1,000,000-row trajectory from NumPy arrays: wall time and the peak
   resident memory above that of the arrays (VmHWM).
"""

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import xcheck


def hwm_kib():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1])
    return 0


def rss_kib():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


def main():
    binary = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    tmp = Path(tempfile.mkdtemp())
    paper = xcheck.Scenario.paper()
    xcheck.simulate(paper, model="rigid", stage="I").write_csv(tmp / "warm.csv")
    cli, py = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([binary, "simulate", "--model", "rigid", "--stage", "I", "--out", str(tmp / "cli.csv"), "--quiet"], check=True)
        cli.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        xcheck.simulate(paper, model="rigid", stage="I").write_csv(tmp / "py.csv")
        py.append(time.perf_counter() - t0)
    assert (tmp / "cli.csv").read_bytes() == (tmp / "py.csv").read_bytes()
    c, p = statistics.median(cli), statistics.median(py)
    print(f"stage I, rigid, {repeats} runs each: CLI median {c:.3f} s (min {min(cli):.3f}), Python median {p:.3f} s (min {min(py):.3f}): {100 * (p / c - 1):+.1f} %")

    # A 1,000,000-row trajectory: the paper's stage I run (6001 rows) resampled at 60 µs.
    tr = xcheck.simulate(paper, model="rigid", stage="I")
    n = 1_000_000
    t = np.linspace(0.0, 60.0, n)
    base = np.stack([np.interp(t, tr.t, tr.base[:, j]) for j in range(3)], axis=1)
    q = np.stack([np.interp(t, tr.t, tr.q[:, j]) for j in range(tr.q.shape[1])], axis=1)
    arrays_mib = (t.nbytes + base.nbytes + q.nbytes) / 2**20
    # Reset the peak (Linux: 5 > clear_refs) so that it is the audit's alone.
    Path("/proc/self/clear_refs").write_text("5")
    before = rss_kib()
    t0 = time.perf_counter()
    report = xcheck.audit(paper, t, base, q)
    wall = time.perf_counter() - t0
    extra = (hwm_kib() - before) / 1024
    print(f"audit of {n} rows from arrays ({arrays_mib:.0f} MiB): {wall:.2f} s, peak resident memory +{extra:.0f} MiB over the process with the arrays; {report}")


if __name__ == "__main__":
    main()
