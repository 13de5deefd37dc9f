"""The example database build of ``python build.py`` (empty cache, 2 workers) before and after
the speed work of issue 21, alternately in the same run, and the profile of its stages.

    python benchmarks/bench_database_speed.py [--runs 3] [--baseline 00885c8]
    python benchmarks/bench_database_speed.py --profile [--sample 4]
    python benchmarks/bench_database_speed.py --tasks [--runs 3] [--baseline 97eb7ce]

Timing: each run builds the database of examples/wigley_catamaran.toml on build.py's grid
(``build.build_or_reuse_database`` with the cache off, so including the NetCDF write) in a
fresh subprocess, once with this checkout and once with the builder of ``--baseline`` (a git
commit; its database_builder/, fmu_src/, build.py and examples/ are extracted into a temporary
directory), alternating.  Printed: the median wall time of each, their ratio, and the CPU
time of the subprocess and its workers (user + system; on a loaded machine the wall time
grows with the load, the CPU time much less).  Then every variable of the two databases of the
last run is compared: the largest |after - before| / max |before| per variable and whether the
arrays are identical to the last bit.

``--tasks``: CPU per section task (one process, BLAS on one thread as in the workers): 9
tasks of the example grid (3 stations x 3 draughts), each solved --runs times by the baseline's
builder and this checkout's alternately (both imported in the one process), the minimum per
task of each.

``--profile [--root DIR]``: where the time of a build goes, in one process (no pool; BLAS on one thread like
the workers), CPU time: the sections solved (the distinct section x draught tasks) split into
the twin section and the isolated demi-hull, and, by cProfile over every ``--sample``-th task,
the Green-function influence matrices (``section._system``; of which the special function
``expint.exp_e1_plus_log``), the linear solves (``section._solve_with_adjoint``), the Rankine parts
(``section._influence``) and the infinite-frequency problem; then one task's four problems (twin
and isolated, fine and coarse) and the stages of the largest one's influence matrices (P(Kw),
the e^{Kw} differences, the rest) and its solve, the pickling of a task's arguments and result; then the
main-process stages timed directly: the Froude-Krylov moments and the hydrostatics, the NetCDF
write, and the start-up of the 2-process pool.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

_BUILD_SNIPPET = """
import json, resource, sys, time
from pathlib import Path
root, out = sys.argv[1], Path(sys.argv[2])
sys.path.insert(0, root)
import build
t0 = time.perf_counter()
opts = build.grid_options(build.parse_args([]))
path = build.build_or_reuse_database(build.DEFAULT_HULL, opts, workers=2, use_cache=False,
                                     cache_dir=out)
wall = time.perf_counter() - t0
cpu = sum(getattr(resource.getrusage(who), f) for who in (resource.RUSAGE_SELF,
          resource.RUSAGE_CHILDREN) for f in ("ru_utime", "ru_stime"))
print(json.dumps({"wall": wall, "cpu": cpu, "path": str(path)}))
"""


def extract_baseline(commit, into):
    """The baseline's builder (and what it imports) from git, into the directory ``into``."""
    tar = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "database_builder",
                          "fmu_src", "build.py", "examples"], capture_output=True, check=True)
    with tarfile.open(fileobj=io.BytesIO(tar.stdout)) as t:
        t.extractall(into, filter="data")


def timed_build(root, out):
    import json
    env = dict(os.environ, PYTHONPATH=str(root))
    r = subprocess.run([sys.executable, "-c", _BUILD_SNIPPET, str(root), str(out)], env=env,
                       capture_output=True, text=True, check=True, cwd=str(root))
    return json.loads(r.stdout.strip().splitlines()[-1])


def compare(path_after, path_before):
    from scipy.io import netcdf_file
    a = netcdf_file(path_after, "r", mmap=False)
    b = netcdf_file(path_before, "r", mmap=False)
    try:
        if set(a.variables) != set(b.variables):
            print(f"variables differ: {sorted(set(a.variables) ^ set(b.variables))}")
        worst = 0.0
        for name in sorted(b.variables):
            va, vb = a.variables[name][:], b.variables[name][:]
            if va.shape != vb.shape:
                print(f"  {name}: shape {va.shape} != {vb.shape}")
                worst = np.inf
                continue
            scale = np.abs(vb).max()
            err = float(np.abs(va - vb).max() / scale) if scale > 0 else float(np.abs(va).max())
            worst = max(worst, err)
            print(f"  {name:30s} max|after-before|/max|before| {err:.1e}  "
                  f"bitwise {'identical' if np.array_equal(va, vb) else 'different'}")
        print(f"largest relative difference over all variables: {worst:.1e}")
    finally:
        a.close()
        b.close()


def run_tasks(runs, baseline):
    """CPU per task, one thread, one process: 9 tasks of the example grid (3 stations x 3
    draughts) solved by the baseline's builder (its database_builder/ imported as the package
    ``database_builder_baseline``) and by this checkout's, alternately, `runs` times each; the
    minimum per task of each (robust against the other jobs' bursts), summed."""
    import importlib
    import shutil
    sys.path.insert(0, str(ROOT))
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)
    import build
    from database_builder import database as D_new
    from database_builder.hull import is_zero_beam, load_hull
    with tempfile.TemporaryDirectory() as tmp:
        extract_baseline(baseline, Path(tmp) / "x")
        shutil.move(Path(tmp) / "x" / "database_builder", Path(tmp) / "database_builder_baseline")
        sys.path.insert(0, tmp)
        D_old = importlib.import_module("database_builder_baseline.database")
        for D in (D_old, D_new):
            getattr(D, "_keep_freed_memory", lambda: None)()
            importlib.import_module(D.__package__ + ".expint")._tables()
        hull = load_hull(build.DEFAULT_HULL)
        o = build.grid_options(build.parse_args([]))
        g = build.database_grid(hull, o)      # the shipped grid, the same for both builders
        sts = [s for s in hull.stations if not is_zero_beam(s)]
        n = g.draught.size
        best = {"before": [], "after": []}
        for i in (2, len(sts) // 2, len(sts) - 3):
            for j in (1, n // 2, n - 1):
                st = sts[i]
                args = (st.y, st.z, g.draught[j], hull.separation, g.omega, g.wavenumber,
                        hull.rho, hull.g, g.n_panels, g.gap_damping)
                ts = {"before": [], "after": []}
                for _ in range(runs):
                    for label, D in (("before", D_old), ("after", D_new)):
                        t = time.process_time()
                        D._solve_task(args)
                        ts[label].append(time.process_time() - t)
                for label in ts:
                    best[label].append(min(ts[label]))
    tb, ta = (1e3 * statistics.mean(best[k]) for k in ("before", "after"))
    print(f"CPU per task (mean over 9 tasks of the minimum of {runs} alternating solves each, "
          f"one thread): before ({baseline}) {tb:.1f} ms, after (this checkout) {ta:.1f} ms; "
          f"after / before {ta / tb:.3f} ({100 * (1 - ta / tb):.1f} % less)")
    print("  per task, before / after ms: " + ", ".join(
        f"{1e3 * b:.0f}/{1e3 * a:.0f}" for b, a in zip(best["before"], best["after"])))


def run_timing(runs, baseline):
    with tempfile.TemporaryDirectory() as tmp:
        base_root = Path(tmp) / "baseline"
        extract_baseline(baseline, base_root)
        after, before = [], []
        for k in range(runs):
            for root, acc in ((base_root, before), (ROOT, after)):
                out = Path(tmp) / f"out-{acc is after}-{k}"
                acc.append(timed_build(root, out))
        for label, acc in ((f"before ({baseline})", before), ("after (this checkout)", after)):
            print(f"{label:24s} wall median {statistics.median(r['wall'] for r in acc):6.2f} s "
                  f"({', '.join(format(r['wall'], '.2f') for r in acc)}); CPU median "
                  f"{statistics.median(r['cpu'] for r in acc):6.2f} s")
        mw = [statistics.median(r[k] for r in acc) for acc in (before, after) for k in ("wall",
                                                                                       "cpu")]
        print(f"ratio before / after: wall {mw[0] / mw[2]:.2f}, CPU {mw[1] / mw[3]:.2f}")
        compare(after[-1]["path"], before[-1]["path"])


def run_profile(sample, root=ROOT):
    sys.path.insert(0, str(root))
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)
    import build
    from database_builder import database as D, section as S
    from database_builder.expint import _tables
    from database_builder.hull import (Station, froude_krylov_moment, isolated_demi_hull_contour,
                                       is_zero_beam, load_hull, section_area,
                                       section_centroid_z, waterline_beam)
    T = time.process_time
    _tables()
    hull = load_hull(build.DEFAULT_HULL)
    o = build.grid_options(build.parse_args([]))
    g = build.database_grid(hull, o)          # the grid build.py builds
    stations = [st for st in hull.stations if not is_zero_beam(st)]
    distinct = {(st.y.tobytes(), st.z.tobytes()): st for st in stations}
    print(f"grid: {len(hull.stations)} stations ({len(stations)} with beam, {len(distinct)} "
          f"distinct contours) x {g.draught.size} draughts x {g.omega.size} frequencies x "
          f"{g.wavenumber.size} wave numbers, {g.n_panels} panels per side, gap_damping "
          f"{g.gap_damping:g}")
    tasks = [(st, d) for st in distinct.values() for d in g.draught]
    kw = dict(rho=hull.rho, g=hull.g, n_panels=g.n_panels)
    t_twin = t_iso = 0.0
    prof = cProfile.Profile(timer=T)
    for k, (st, d) in enumerate(tasks):
        on = k % sample == 0
        if on:
            prof.enable()
        t = T()
        S.solve_section(st.y, st.z, d, hull.separation, g.omega, g.wavenumber,
                        gap_damping=g.gap_damping, **kw)
        t_twin += T() - t
        t = T()
        yi, zi = isolated_demi_hull_contour(Station(0.0, st.y, st.z))
        S.solve_section(yi, zi, d, 0.0, g.omega, g.wavenumber, **kw)
        t_iso += T() - t
        if on:
            prof.disable()
    n = len(tasks)
    total = t_twin + t_iso
    print(f"{n} distinct section x draught tasks (of {len(stations) * g.draught.size}; the "
          f"builder of issue 21 solves each distinct one once, the one before solved all), one "
          f"process: {total:.2f} s CPU, {1e3 * total / n:.0f} ms per task")
    print(f"  twin sections (gap lid, fine + coarse)   {t_twin:6.2f} s  {100 * t_twin / total:4.0f} %")
    print(f"  isolated demi-hulls (fine + coarse)      {t_iso:6.2f} s  {100 * t_iso / total:4.0f} %")
    st = pstats.Stats(prof)
    sampled = sum(v[3] for k, v in st.stats.items() if k[2] == "solve_section")

    def cum(func, file_part=""):
        return sum(v[3] for k, v in st.stats.items() if k[2] == func and file_part in k[0])

    print(f"cProfile of every {sample}th task ({sampled:.2f} s CPU sampled), share of the "
          f"section solves:")
    for label, func, part in (
            ("influence matrices (Green function, _system)", "_system", "section"),
            ("  of which the special function P(Kw)", "exp_e1_plus_log", "expint"),
            ("linear solves (LAPACK getrf/getrs)", "_solve_with_adjoint", "section"),
            ("Rankine parts (_influence)", "_influence", "section"),
            ("infinite-frequency problem", "infinite_frequency_added_mass", "section"),
            ("panelling (panel_section)", "panel_section", "section")):
        c = cum(func, part)
        print(f"  {label:46s} {100 * c / sampled:5.1f} %")
    fine_twin_stages(hull, g, stations[len(stations) // 2], g.draught[g.draught.size // 2])
    t = T()
    for st_ in hull.stations:
        for d in g.draught:
            froude_krylov_moment(st_, d, g.wavenumber, hull.vcg)
    t_fk = T() - t
    t = T()
    for fn in (waterline_beam, section_area, section_centroid_z):
        np.array([fn(st_, g.draught) for st_ in hull.stations])
    t_hs = T() - t
    print(f"main process: Froude-Krylov moments {t_fk:.3f} s, hydrostatics {t_hs:.3f} s")
    ny, nw, nk = len(hull.stations), g.omega.size, g.wavenumber.size
    db = {"x": np.zeros(ny), "draught": g.draught, "omega": g.omega, "wavenumber": g.wavenumber,
          "attrs": D._attributes(hull, g),
          "data": {name: np.zeros(tuple({"x": ny, "draught": g.draught.size, "omega": nw,
                                          "wavenumber": nk}[a] for a in dims))
                   for name, dims in {**D.VARIABLES, **D.OPTIONAL_VARIABLES}.items()
                   if not name.startswith("diffraction")}}
    for name in ("diffraction", "diffraction_isolated"):
        db["data"][name] = np.zeros((ny, g.draught.size, nw, nk), complex)
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        D.write_database(db, Path(tmp) / "db.nc")
        print(f"NetCDF write: {time.perf_counter() - t:.3f} s wall "
              f"({(Path(tmp) / 'db.nc').stat().st_size / 2**20:.0f} MiB)")
    t = time.perf_counter()
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=2, initializer=D._single_threaded_blas) as pool:
        list(pool.map(abs, [1, 2]))
    print(f"pool start-up + one trivial task per worker + shut-down: "
          f"{time.perf_counter() - t:.3f} s wall")


def fine_twin_stages(hull, g, st, draught, reps=5):
    """CPU time of the four problems of one task (twin / isolated, fine / coarse) and, for the
    largest one (the fine twin section), the stages of its influence matrices: the special
    function P(Kw), the e^{Kw} differences, the rest (node differences, panel directions, the sums into the
    matrices), and its solve; then what a task costs in pickling (arguments and result)."""
    import pickle
    from database_builder import database as D, expint as X, section as S
    from database_builder.hull import Station, isolated_demi_hull_contour
    T = time.process_time
    K = g.omega**2 / hull.g
    yi, zi = isolated_demi_hull_contour(Station(0.0, st.y, st.z))

    def best(f):
        ts = []
        for _ in range(reps):
            t = T()
            f()
            ts.append(T() - t)
        return 1e3 * min(ts)

    print(f"one task (station x = {st.x:g} m, draught {draught:.3f} m), CPU ms, best of {reps}:")
    for label, (y, z, sep, nb, ng, eps) in (
            ("twin fine", (st.y, st.z, hull.separation, 2 * g.n_panels, None, g.gap_damping)),
            ("twin coarse", (st.y, st.z, hull.separation, g.n_panels, None, g.gap_damping)),
            ("isolated fine", (yi, zi, 0.0, g.n_panels, 0, 0.0)),
            ("isolated coarse", (yi, zi, 0.0, g.n_panels // 2, 0, 0.0))):
        p = S.panel_section(y, z, draught, sep, n_body=nb, n_gap=ng)
        inf = S._influence(p)
        t_all = best(lambda: S._solve_once(y, z, draught, sep, g.omega, g.wavenumber, hull.rho,
                                           hull.g, nb, None, False, ng, eps))
        t_sys = best(lambda: S._system(inf, K, eps))
        print(f"  {label:16s} N {p.n:3d}, {p.node_y.size:3d} nodes: {t_all:6.1f} ms, of which "
              f"the influence matrices {t_sys:5.1f} ms")
        if label == "twin fine":
            from database_builder import green as G
            pot, A = S._system(inf, K, eps)
            nzb = inf.nz[:p.n_body]
            c = (2.0 * p.length[:p.n_body] * nzb) @ pot[:, :p.n_body]
            t_solve = best(lambda: S._solve_with_adjoint(A.copy(), nzb, c))
            t_p = t_e = 0.0
            Kc = K[:, None, None]
            fy, fz = inf.fy[:, None], inf.fz[:, None]
            for src in inf.sources:
                ny_, nz_, _, _ = G._chain(src.node_y, src.node_z, src.ia, src.ib)
                w = (fz + nz_[None, :]) + 1j * np.abs(fy - ny_[None, :])
                Kw = Kc * w
                t_p += best(lambda: X.exp_e1_plus_log(Kw))

                def e_differences():
                    a, b = G._exp_factors(Kc, fy, fz, ny_, nz_)
                    return a * (b[..., 1:] - b[..., :-1])
                t_e += best(e_differences)
            n_el = 2 * K.size * p.n * ny_.size
            print(f"    influence matrices: P(Kw) {t_p:5.1f} ms, e^(Kw) differences {t_e:5.1f} "
                  f"ms, the rest {t_sys - t_p - t_e:5.1f} ms ({n_el} field point x node x "
                  f"frequency values; {1e6 * t_sys / n_el:.0f} ns each); the solve (heave and "
                  f"adjoint, one LU per frequency) {t_solve:5.1f} ms")
    args = (st.y, st.z, draught, hull.separation, g.omega, g.wavenumber, hull.rho, hull.g,
            g.n_panels, g.gap_damping)
    res = D._solve_task(args)
    t_pk = best(lambda: pickle.loads(pickle.dumps(args)) and pickle.loads(pickle.dumps(res)))
    print(f"  pickling a task's arguments and result (both ways): {t_pk:.2f} ms "
          f"({len(pickle.dumps(args)) + len(pickle.dumps(res))} bytes)")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--baseline", default="00885c8", help="git commit of the 'before' builder")
    p.add_argument("--profile", action="store_true")
    p.add_argument("--tasks", action="store_true",
                   help="CPU per task (one thread, one process), baseline and this checkout "
                        "alternating --runs times")
    p.add_argument("--sample", type=int, default=4, help="cProfile every n-th task")
    p.add_argument("--root", default=str(ROOT),
                   help="--profile: the checkout to profile (e.g. an extracted baseline)")
    a = p.parse_args()
    if a.profile:
        run_profile(a.sample, Path(a.root))
    elif a.tasks:
        run_tasks(a.runs, a.baseline)
    else:
        run_timing(a.runs, a.baseline)


if __name__ == "__main__":
    main()
