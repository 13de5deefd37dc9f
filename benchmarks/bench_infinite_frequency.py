"""Cost of the infinite-frequency added mass a33inf in the database build.

    python benchmarks/bench_infinite_frequency.py [--runs 5] [--baseline DIR]

In this process: the median time of the K -> infinity solve (`infinite_frequency_added_mass`,
one real N_body x N_body system) against the whole section solve (`solve_section`, all
frequencies and wave numbers) of the Wigley midship twin section at the design draught, and
their ratio.  With ``--baseline DIR`` (a checkout without a33inf, e.g. ``git archive main``):
one database task (`_solve_task`: twin section and isolated demi-hull, 40 omega x 24 k, as the
default grid) timed in a fresh subprocess of each checkout, alternately, ``--runs`` times; prints
the medians, the paired ratios and their median (a whole-database build on this shared machine
varies by 2x between runs, a single task much less).
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

_TASK_SNIPPET = r"""
import sys, time, statistics
sys.path.insert(0, sys.argv[1])
from threadpoolctl import threadpool_limits
threadpool_limits(1)
from database_builder.database import _solve_task, default_grid
from database_builder.hull import wigley_catamaran
hull = wigley_catamaran()
grid = default_grid(hull)
st = hull.stations[len(hull.stations) // 2]
args = (st.y, st.z, hull.design_draught, hull.separation, grid.omega, grid.wavenumber, hull.rho,
        hull.g, grid.n_panels)
_solve_task(args)
ts = []
for _ in range(15):
    t0 = time.perf_counter()
    _solve_task(args)
    ts.append(time.perf_counter() - t0)
print(statistics.median(ts))
"""


def task_time(path):
    env = dict(os.environ, PYTHONPATH=str(path))
    r = subprocess.run([sys.executable, "-c", _TASK_SNIPPET, str(path)], env=env, cwd="/tmp",
                       capture_output=True, text=True, check=True)
    return float(r.stdout.strip().splitlines()[-1])


def in_process(repeats=20):
    from threadpoolctl import threadpool_limits
    from database_builder import section as S
    from database_builder.database import default_grid
    from database_builder.hull import wigley_catamaran
    threadpool_limits(1)
    hull = wigley_catamaran()
    grid = default_grid(hull)
    st = hull.stations[len(hull.stations) // 2]
    panels = S.panel_section(st.y, st.z, hull.design_draught, hull.separation,
                             n_body=2 * grid.n_panels)
    inf = S._influence(panels)
    t_inf, t_all, t_rankine = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        S._influence(panels)
        t_rankine.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        S.infinite_frequency_added_mass(inf, hull.rho)
        t_inf.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        S.solve_section(st.y, st.z, hull.design_draught, hull.separation, grid.omega,
                        grid.wavenumber, rho=hull.rho, g=hull.g, n_panels=grid.n_panels)
        t_all.append(time.perf_counter() - t0)
    a, b, c = (statistics.median(t) for t in (t_inf, t_all, t_rankine))
    print(f"Wigley midship twin section, {panels.n_body} body panels, {grid.omega.size} omega x "
          f"{grid.wavenumber.size} k: a33inf solve {1e3 * a:.3f} ms, whole solve_section "
          f"{1e3 * b:.1f} ms (fine + coarse densities); two a33inf solves per solve_section: "
          f"{2 * a / b:.2%} of it; the Rankine influence matrices (which also give the a33inf "
          f"normal derivatives, one array line of their loop) {1e3 * c:.2f} ms per density, "
          f"{2 * c / b:.2%} of solve_section: an upper bound of the rest of the a33inf cost")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--baseline", default=None, help="a checkout without a33inf")
    a = p.parse_args()
    in_process()
    if a.baseline:
        ours, base = [], []
        for _ in range(a.runs):
            base.append(task_time(a.baseline))
            ours.append(task_time(ROOT))
        paired = [o / b for o, b in zip(ours, base)]
        print(f"one database task (twin + isolated demi-hull), medians of {a.runs} alternating "
              f"subprocesses: ours {1e3 * statistics.median(ours):.1f} ms, baseline "
              f"{1e3 * statistics.median(base):.1f} ms; paired ratios "
              f"{', '.join(f'{r:.3f}' for r in paired)}; median {statistics.median(paired):.3f}")


if __name__ == "__main__":
    main()
