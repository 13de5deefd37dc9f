"""Throughput of the irregular-sea study (cases per minute) with the python and the native
engine (catamaran_study/runners.py), on 1 and 2 local processes and on a local Dask cluster.

    python benchmarks/bench_study_throughput.py [--database X.nc] [--repeats 3] [--cases 8]

The cases: JONSWAP Tp 1.4 s, Hs 4 cm, Fn 0.226, both modes x ``--cases``/2 seeds, each 60 s of
simulated time (ramp 5 and settling 10 peak encounter periods included), the study's other
settings (IrregularSettings defaults: 150 components, samples every 0.05 s, max_step_fraction
0.15, memory_speed_terms auto).  Configurations: python on 1 and 2 processes, native on 1 and 2
processes, native on a LocalCluster of 2 worker processes (1 thread each).  Each configuration
has its executor started and warmed once (imports, the database, the FMU loaded in every
worker; the start-up times are printed apart), then runs the cases ``--repeats`` times from
scratch (a fresh results directory: nothing reused), the configurations interleaved per
repeat.  Prints the median cases per minute and its ratio to the python 1-process baseline of
the same run, the medians of the cases' own wall times, and the part of a case that is no
stepping: the frequency-domain references of ``spectral_std`` (linear_raos and memory_raos at
200 + the components' frequencies), which both engines compute in Python.
The database: the shipped one (build.py's, .cache/databases/) unless given.
"""
from __future__ import annotations

import argparse
import math
import multiprocessing as mp
import os
import shutil
import statistics
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from catamaran_study.irregular import (IrregularCase, IrregularSettings,  # noqa: E402
                                       IrregularSweep, shipped_database, spectral_std)
from catamaran_study.runners import irregular_runner  # noqa: E402
from catamaran_study.sweep import STATUS, _load_database  # noqa: E402

TP, HS, FN, DURATION = 1.4, 0.04, 0.226, 60.0


def settings_for(db, duration=DURATION):
    """IrregularSettings whose whole run (ramp + settling + record) lasts ``duration`` s."""
    base = IrregularSettings()
    wp = 2 * math.pi / TP
    te = 2 * math.pi / (wp + wp * wp / db.g * FN * math.sqrt(db.g * db.length))
    return IrregularSettings(record_periods=duration / te - base.ramp_periods
                             - base.settle_periods)


def sweep(database, settings, seeds, results_dir, engine):
    run_case, runner_id = engine
    return IrregularSweep(database, froude_number=[FN], significant_wave_height=[HS],
                          peak_period=[TP], mode=["linear", "quasi_nonlinear"],
                          wave_seed=seeds, settings=settings, results_dir=results_dir,
                          run_case=run_case, runner_id=runner_id)


def run_on(target, sw):
    """(wall time, Dataset) of a sweep on an executor (concurrent.futures) or a Dask Client."""
    t0 = time.perf_counter()
    if isinstance(target, ProcessPoolExecutor):
        ds = sw.run(executor=target, progress=False)
    else:
        ds = sw.run(scheduler=target, progress=False)
    dt = time.perf_counter() - t0
    assert ds.attrs["cases_computed"] == len(sw.cases), "a case was reused"
    assert (ds.status.values == STATUS["ok"]).all(), ds.attrs["messages"]
    return dt, ds


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--database", default=None)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--cases", type=int, default=8, help="an even number (both modes)")
    a = p.parse_args(argv)
    database = os.fspath(a.database or shipped_database(progress=False))
    db = _load_database(database)
    settings = settings_for(db)
    seeds = list(range(1, a.cases // 2 + 1))
    n_cases = 2 * len(seeds)
    python = irregular_runner("python", database)
    native = irregular_runner("native", database)
    print(f"{n_cases} cases of {DURATION:g} s (record {settings.record_periods:.1f} peak "
          f"encounter periods), Tp {TP} s, Hs {HS} m, Fn {FN}, both modes; native FMU "
          f"{native[0].fmu_path}")

    # the part of a case both engines compute in Python: the frequency-domain references
    from fmu_src.sea_simulator import SeaSimulator
    u = FN * math.sqrt(db.g * db.length)
    sim = SeaSimulator(db, sea_state="jonswap", significant_wave_height=HS, peak_period=TP,
                       wave_seed=1, forward_speed=u, mode="linear",
                       max_step_fraction=settings.max_step_fraction)
    t0 = time.perf_counter()
    spectral_std(db, settings, IrregularCase(u, HS, TP, "linear", 1), sim.radiation.sea, sim)
    t_ref = time.perf_counter() - t0

    # the stepping alone, in this process: one case's 60 s at the sample interval
    from catamaran_study.runners import NativeSeaSimulator
    kw = dict(sea_state="jonswap", significant_wave_height=HS, peak_period=TP, wave_seed=1,
              forward_speed=u, mode="quasi_nonlinear",
              max_step_fraction=settings.max_step_fraction)
    n_steps = int(round(DURATION / settings.sample_interval))
    t_step = {}
    for name, make in (("python", SeaSimulator),
                       ("native", lambda d, **k: NativeSeaSimulator(native[0].fmu_path, d,
                                                                    **k))):
        runs = []
        for _ in range(3):
            s = make(db, **kw)
            t0 = time.perf_counter()
            for _ in range(n_steps):
                s.step(settings.sample_interval)
                s.outputs()
            runs.append(time.perf_counter() - t0)
            getattr(s, "close", lambda: None)()
        t_step[name] = statistics.median(runs)
    print(f"stepping {DURATION:g} s of one QNL case (step + outputs every "
          f"{settings.sample_interval} s, median of 3): python {t_step['python']:.2f} s, "
          f"native {t_step['native']:.3f} s ({t_step['python'] / t_step['native']:.0f}x); "
          f"frequency-domain references of one case (spectral_std, Python for both engines): "
          f"{t_ref:.2f} s", flush=True)

    root = Path(tempfile.mkdtemp(prefix="bench_study_"))
    configs = {}
    start = {}
    try:
        ctx = mp.get_context("spawn")
        for name, workers, engine in (("python, 1 process", 1, python),
                                      ("python, 2 processes", 2, python),
                                      ("native, 1 process", 1, native),
                                      ("native, 2 processes", 2, native)):
            t0 = time.perf_counter()
            pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
            configs[name] = (pool, engine)
            warm = IrregularSettings(record_periods=1.0, ramp_periods=0.5, settle_periods=0.5)
            run_on(pool, sweep(database, warm, list(range(100, 100 + workers)),
                               root / f"warm_{len(configs)}", engine))
            start[name] = time.perf_counter() - t0
        cluster = client = None
        try:
            from distributed import Client, LocalCluster
            t0 = time.perf_counter()
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None)
            client = Client(cluster)
            run_on(client, sweep(database, IrregularSettings(record_periods=1.0,
                                                             ramp_periods=0.5,
                                                             settle_periods=0.5),
                                 [100, 101], root / "warm_dask", native))
            configs["native, Dask LocalCluster 2 workers"] = (client, native)
            start["native, Dask LocalCluster 2 workers"] = time.perf_counter() - t0
        except ImportError:
            print("distributed not installed: no Dask configuration")
        for k, v in start.items():
            print(f"start-up and warm-up of {k}: {v:.1f} s")
        times = {k: [] for k in configs}
        case_times = {k: [] for k in configs}
        for r in range(a.repeats):
            for name, (target, engine) in configs.items():
                d = root / f"r{r}_{abs(hash(name))}"
                dt, ds = run_on(target, sweep(database, settings, seeds, d, engine))
                times[name].append(dt)
                case_times[name] += [float(x) for x in ds.wall_time.values.ravel()]
                shutil.rmtree(d)
                print(f"repeat {r + 1}: {name:38s} {dt:7.1f} s = "
                      f"{60 * n_cases / dt:6.2f} cases/min", flush=True)
        base = 60 * n_cases / statistics.median(times["python, 1 process"])
        print(f"\nmedians of {a.repeats} runs ({os.cpu_count()} cores; other processes may "
              f"share them):")
        print(f"{'configuration':40s} {'cases/min':>9s} {'ratio':>6s} {'case wall [s]':>13s}")
        for name in configs:
            cpm = 60 * n_cases / statistics.median(times[name])
            print(f"{name:40s} {cpm:9.2f} {cpm / base:6.2f} "
                  f"{statistics.median(case_times[name]):13.2f}")
        print(f"one case: stepping python {t_step['python']:.2f} s / native "
              f"{t_step['native']:.3f} s; frequency-domain references {t_ref:.2f} s (both)")
        if client is not None:
            client.close()
            cluster.close()
    finally:
        for target, _ in configs.values():
            if isinstance(target, ProcessPoolExecutor):
                target.shutdown(cancel_futures=True)
        shutil.rmtree(root, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
