"""Issue 18 s. 3, between samples: a prototype of the shipped database with extra encounter
frequencies where the coefficients turn, its build time and the memory model's RAO between the
samples against today's database (no shipped change: the database is built into .cache/).

    python benchmarks/bench_omega_refinement.py [--halve 0 12] [--workers 2] [--skip-build]

* the curvature indicator of the database build.py ships: per interval of its omega axis, the
  largest slope change of a33 and b33 at the interval's ends (each section's coefficient divided
  by its range over omega, every station and draught level) times h / 4 (about the linear
  interpolant's miss at the interval's middle): printed, the intervals ranked;
* the refined axis: the midpoints of the intervals ``--halve FIRST LAST`` (indices of the
  shipped axis) added to it, the rest of the grid as build.py's (its default options); built
  with database_builder.build_database (timed, wall clock) into .cache/databases/;
* the build-time ratio (``--task-runs N``): database_builder's task (one section at one draught,
  every omega and k) of the station nearest midships at the design draught, on the shipped and
  the refined axes alternately in this process (one BLAS thread, as the build's workers),
  medians of N; the build is the sum of such tasks, so its time scales alike;
* the check of bench_memory_speed.checks (rao_differences: the fit's RAO against the frequency
  domain of the same form, form "convected", at the samples and at three points between each
  pair) on both databases at Fn 0, 0.226, 0.677, and the fit's time.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_memory_speed import rao_differences  # noqa: E402
from build_script import load_build_script  # noqa: E402
from fmu_src.database import load_database  # noqa: E402
from fmu_src.memory_radiation import fit_database  # noqa: E402
from fmu_src.model import wave_frequency_range  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402


def curvature_indicator(db):
    """Per interval of db.omega: max over sections of |slope change| at its ends x h / 4, of
    a33 and b33 each divided by its range over omega (a, b)."""
    w = np.asarray(db.omega, float)
    h = np.diff(w)
    res = []
    for name in ("added_mass", "radiation_damping"):
        c = np.asarray(getattr(db, name), float)
        span = np.ptp(c, axis=-1, keepdims=True)
        c = np.divide(c, span, out=np.zeros_like(c), where=span > 0)
        d2 = np.abs(np.diff(np.diff(c, axis=-1) / h, axis=-1))
        pad = np.zeros(c.shape[:2] + (1,))
        ends = np.maximum(np.concatenate((pad, d2), -1), np.concatenate((d2, pad), -1))
        res.append(ends.max(axis=(0, 1)) * h / 4)
    return res


def refined_database(build, first, last, workers):
    """build.py's default grid with the midpoints of omega intervals first..last added."""
    from database_builder.database import build_database, write_database
    from database_builder.hull import load_hull
    opts = build.grid_options(build.parse_args([]))
    hull = load_hull(build.DEFAULT_HULL)
    grid = build.database_grid(hull, opts)
    omega = grid.omega
    mids = 0.5 * (omega[first:last + 1] + omega[first + 1:last + 2])
    grid = dataclasses.replace(grid, omega=np.sort(np.concatenate((omega, mids))))
    key = build.database_key(build.DEFAULT_HULL, opts)
    path = build.CACHE_DIR / f"{hull.name}-{key}-halved{first}-{last}.nc"
    return hull, grid, path, build_database, write_database


def task_timing(hull, grid, shipped, runs):
    """Medians of ``runs`` alternating timings of one build task on the shipped and the
    refined omega axes; prints them and their ratio."""
    from threadpoolctl import threadpool_limits
    from database_builder.database import _solve_task
    i = int(np.argmin([abs(st.x - hull.lcg) for st in hull.stations]))
    st = hull.stations[i]
    times = {"shipped": [], "refined": []}
    with threadpool_limits(1):
        for _ in range(runs):
            for label, omega in (("shipped", np.asarray(shipped.omega)), ("refined", grid.omega)):
                args = (st.y, st.z, hull.design_draught, hull.separation, omega,
                        grid.wavenumber, hull.rho, hull.g, grid.n_panels, grid.gap_damping)
                t0 = time.perf_counter()
                _solve_task(args)
                times[label].append(time.perf_counter() - t0)
    a, b = (float(np.median(times[k])) for k in ("shipped", "refined"))
    print(f"build task (station {i}, design draught): shipped axis {a:.2f} s, refined {b:.2f} s "
          f"(medians of {runs}, alternating): ratio {b / a:.3f}; runs {times}", flush=True)


def check(db, label):
    g, L = db.g, db.length
    for fn in (0.0, 0.226, 0.677):
        U = fn * math.sqrt(g * L)
        lo, hi = wave_frequency_range(db, U)
        sim = SeaSimulator(db, wave_amplitude=0.0, forward_speed=U, mode="linear",
                           memory_speed_terms="convected")
        out = rao_differences(sim, U, lo, hi, "fit")
        print(f"{label}: Fn {fn:<6.3f} samples {out[0]} | between {out[1]}", flush=True)
    t0 = time.perf_counter()
    f = fit_database(db, sim.hull.levels, sim.hull._pad)
    print(f"{label}: fit {time.perf_counter() - t0:.2f} s, {f.poles.shape[1]} kernels per "
          f"station at most, 1/sigma_min {1 / (-f.poles.real).min():.1f} s", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--halve", type=int, nargs=2, default=[0, 12], metavar=("FIRST", "LAST"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-build", action="store_true", help="only the shipped database")
    ap.add_argument("--task-runs", type=int, default=3, help="0: no task timing")
    ap.add_argument("--skip-shipped", action="store_true", help="no check of the shipped one")
    args = ap.parse_args(argv)
    build = load_build_script()
    shipped = load_database(build.build_or_reuse_database(
        build.DEFAULT_HULL, build.grid_options(build.parse_args([]))))
    a, b = curvature_indicator(shipped)
    w = shipped.omega
    print("omega intervals ranked by the curvature indicator (a33, b33; x h/4 of the range):")
    for i in np.argsort(np.maximum(a, b))[::-1][:16]:
        print(f"  {i:2d} [{w[i]:7.3f}, {w[i + 1]:7.3f}] a {a[i]:.4f} b {b[i]:.4f}")
    if not args.skip_shipped:
        check(shipped, f"shipped ({w.size} w_e)")
    if args.skip_build:
        return
    hull, grid, path, build_database, write_database = refined_database(
        build, *args.halve, args.workers)
    print(f"refined axis: {grid.omega.size} w_e (+{grid.omega.size - w.size}: the midpoints of "
          f"intervals {args.halve[0]}-{args.halve[1]}, {w[args.halve[0]]:.3f}-"
          f"{w[args.halve[1] + 1]:.3f} rad/s)", flush=True)
    if args.task_runs:
        task_timing(hull, grid, shipped, args.task_runs)
    if not path.is_file():
        t0 = time.perf_counter()
        data = build_database(hull, grid, workers=args.workers, progress=False)
        write_database(data, path)
        print(f"refined database built in {time.perf_counter() - t0:.1f} s (wall): {path}",
              flush=True)
    check(load_database(path), f"refined ({grid.omega.size} w_e)")


if __name__ == "__main__":
    main()
