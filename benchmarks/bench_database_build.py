"""Wall time and peak memory of the Wigley-catamaran database build at the default grid,
beside capytaine's 3D BEM for the same hull at the same encounter frequencies (zero speed:
heave radiation + head-sea diffraction), measured in the same run.

    python benchmarks/bench_database_build.py [--runs 3] [--no-capytaine] [--baseline DIR]

``--baseline DIR``: also time the build of another checkout (e.g. the main branch) in a
subprocess, alternating with ours run by run, and print the ratio of the medians.
``--tails``: time the grid ``python build.py`` writes (default_grid with the irregular-sea tails
of build.extend_axis) alternately with the plain default_grid, and print the ratio.

Prints the median of several runs of our build (2 worker processes) and the ratio
capytaine / ours. Peak memory is the largest resident set of the main process and of the
workers.
"""
from __future__ import annotations

import argparse
import resource
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from database_builder.database import build_database, default_grid  # noqa: E402
from database_builder.hull import wigley_catamaran  # noqa: E402


def build_py_grid(hull):
    """The grid of ``python build.py`` (default options): default_grid and the tails."""
    import build
    return build.database_grid(hull, build.grid_options(build.parse_args([])))


def ours(runs, tails=False):
    hull = wigley_catamaran()
    grid = build_py_grid(hull) if tails else default_grid(hull)
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        build_database(hull, grid, workers=2, progress=False)
        times.append(time.perf_counter() - t0)
    return hull, grid, times


def capytaine_time(hull, omegas, n_x=40, n_girth=10):
    """capytaine 3D: Wigley catamaran mesh (two demi-hulls, lid for irregular frequencies)."""
    import capytaine as cpt
    from tests.references.capytaine_wigley import wigley_catamaran_body
    body = wigley_catamaran_body(n_x=n_x, n_girth=n_girth)
    solver = cpt.BEMSolver()
    problems = [cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=w, rho=hull.rho)
                for w in omegas]
    problems += [cpt.DiffractionProblem(body=body, wave_direction=np.pi, omega=w, rho=hull.rho)
                 for w in omegas]
    t0 = time.perf_counter()
    solver.solve_all(problems, progress_bar=False, n_jobs=2)
    return time.perf_counter() - t0, body.mesh.nb_faces


_BASELINE_SNIPPET = """
import sys, time
sys.path.insert(0, sys.argv[1])
from database_builder.database import build_database, default_grid
from database_builder.hull import wigley_catamaran
hull = wigley_catamaran()
t0 = time.perf_counter()
build_database(hull, default_grid(hull), workers=2, progress=False)
print(time.perf_counter() - t0)
"""


def baseline_time(path):
    import os
    import subprocess
    env = dict(os.environ, PYTHONPATH=str(path))
    r = subprocess.run([sys.executable, "-c", _BASELINE_SNIPPET, str(path)], env=env,
                       capture_output=True, text=True, check=True)
    return float(r.stdout.strip().splitlines()[-1])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--no-capytaine", action="store_true")
    p.add_argument("--baseline", default=None, help="another checkout to time alternately")
    p.add_argument("--tails", action="store_true",
                   help="build.py's grid (with the tails) against the plain default_grid")
    a = p.parse_args()
    if a.tails:
        times, plain = [], []
        for _ in range(a.runs):
            plain += ours(1)[2]
            hull, grid, t = ours(1, tails=True)
            times += t
        mp = statistics.median(plain)
        print(f"plain default_grid ({default_grid(hull).omega.size} frequencies x "
              f"{default_grid(hull).wavenumber.size} wave numbers): median {mp:.2f} s "
              f"({', '.join(f'{t:.2f}' for t in plain)}); ratio tails / plain "
              f"{statistics.median(times) / mp:.2f}")
    elif a.baseline:
        times, base = [], []
        for _ in range(a.runs):
            base.append(baseline_time(a.baseline))
            hull, grid, t = ours(1)
            times += t
    else:
        hull, grid, times = ours(a.runs)
    med = statistics.median(times)
    print(f"grid: {len(hull.stations)} stations x {grid.draught.size} draughts x "
          f"{grid.omega.size} frequencies x {grid.wavenumber.size} wave numbers, "
          f"{grid.n_panels} panels per side")
    print(f"our build (2 workers): median {med:.2f} s of {a.runs} runs "
          f"({', '.join(f'{t:.2f}' for t in times)})")
    if a.baseline:
        mb = statistics.median(base)
        print(f"baseline {a.baseline}: median {mb:.2f} s ({', '.join(f'{t:.2f}' for t in base)})"
              f"; ratio ours / baseline {med / mb:.2f}")
    peak_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    peak_children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"peak memory: main {peak_self:.0f} MiB, largest worker {peak_children:.0f} MiB")
    if not a.no_capytaine:
        t_cpt, n_faces = capytaine_time(hull, grid.omega)
        print(f"capytaine 3D, same {grid.omega.size} frequencies, heave radiation + head-sea "
              f"diffraction, one draught, {n_faces} panels, 2 jobs: {t_cpt:.2f} s")
        print(f"ratio capytaine (1 draught) / ours (all {grid.draught.size} draughts): "
              f"{t_cpt / med:.2f}")
        print(f"ratio per draught level: {t_cpt / (med / grid.draught.size):.1f}")


if __name__ == "__main__":
    main()
