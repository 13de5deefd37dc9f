"""Speed-up of a sweep on 2 local worker processes over 1 (catamaran_study.sweep).

    python benchmarks/bench_sweep.py [--database X.nc] [--repeats 3]

A small grid of the Wigley catamaran (Fn 0, 0.226, 0.677 x 8 wave frequencies x 2 amplitudes x
both modes = 96 time-domain runs, the report's settings: 80 steps per encounter period, 22 to
262 periods each) is run from
scratch (fresh results directory) with workers=1 and workers=2, ``--repeats`` times each,
interleaved; the wall time of ``Sweep.run`` includes starting the worker processes, as a user
sees it.  Prints the median times, the speed-up and the sum of the per-case times (which grows
with 2 workers when other processes compete for the cores).  The database is built once into
``<tmp>/catamaran_bench/`` when not given (~50 s).
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from catamaran_study.report import QNL_SETTINGS, build_or_reuse_database  # noqa: E402
from catamaran_study.sweep import Sweep  # noqa: E402


def one_run(database, workers, root):
    d = Path(tempfile.mkdtemp(prefix=f"w{workers}_", dir=root))
    sw = Sweep(database, froude_number=[0.0, 0.226, 0.677],
               wave_frequency=[3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5],
               wave_amplitude=[0.01, 0.03],
               mode=["linear", "quasi_nonlinear"], settings=QNL_SETTINGS, results_dir=d)
    t0 = time.perf_counter()
    ds = sw.run(workers=workers, progress=False)
    dt = time.perf_counter() - t0
    assert ds.attrs["cases_computed"] == len(sw.cases)
    shutil.rmtree(d)
    return dt, len(sw.cases), float(ds.wall_time.sum())


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--database", default=None)
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args(argv)
    cache = Path(tempfile.gettempdir()) / "catamaran_bench"
    cache.mkdir(exist_ok=True)
    database = a.database or os.fspath(build_or_reuse_database(cache, progress=False))
    root = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    times = {1: [], 2: []}
    try:
        for r in range(a.repeats):
            for w in (1, 2):
                dt, n, cpu = one_run(database, w, root)
                times[w].append(dt)
                print(f"repeat {r + 1}: workers={w}: {dt:6.2f} s for {n} cases "
                      f"(sum of per-case times {cpu:.2f} s)", flush=True)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    m1, m2 = statistics.median(times[1]), statistics.median(times[2])
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"median: 1 worker {m1:.2f} s, 2 workers {m2:.2f} s -> speed-up {m1 / m2:.2f}x "
          f"on {os.cpu_count()} cores (1-min load average at the end {load:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
