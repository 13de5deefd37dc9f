"""Issue 18 s. 3, between samples: which curve is wrong there, the memory fit or the reference?

    python benchmarks/bench_between_truth.py [--workers 2] [--fd-interpolants]

The decisive measurement.  The database's section solver (database_builder.section.solve_section,
the same hull, stations, panels and gap_damping as the database ``python build.py`` ships) is run
at the design draught (the at-rest draught of linear mode, a database level) at every sample
w_e of the shipped axis AND at the points 1/4, 1/2, 3/4 between each pair (the rows of
fmu_src.memory_radiation.fit_rows): the TRUE 2D a33, b33 between the samples (cached in
.cache/databases/, keyed by the database's sha256).  Then, per speed (Fn 0, 0.226, 0.677, form
"convected", linear mode, the wave-frequency range at that speed), three frequency-domain RAOs
of the same eqs. 6-20 (fmu_src.memory_speed.memory_raos; the same mass, restoring and exciting
force in all three, so only a33, b33 differ):

* (a) "linear": the database's coefficients, linear in w_e between the samples (today's
  reference, what radiation_model = frequency uses);
* (b) "true": the solver's coefficients at the design draught at every point (the truth);
* (c) "fit": the memory fit's a33, b33 (its transfer function: the regular-wave steady state of
  the memory model, tests/test_memory_speed.py), the fit the FMUs ship.

Printed per speed, heave / pitch, max over the points in % of the peak of (b) (and the w_e):
|a - b|, |c - b|, |c - a|, at the samples and between them.  If |c - b| < |a - b| between the
samples, the reference's linear interpolation is the error, not the memory model.
``--fd-interpolants``: also the cubic-spline and PCHIP interpolants of the samples against (b).
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from build_script import load_build_script  # noqa: E402
from fmu_src.database import load_database  # noqa: E402
from fmu_src.memory_speed import memory_raos  # noqa: E402
from fmu_src.model import wave_frequency_range  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402


def _solve(args):
    from database_builder.section import solve_section
    y, z, draught, separation, omega, rho, g, n_panels, gap_damping = args
    r = solve_section(y, z, draught, separation, omega, (), rho=rho, g=g, n_panels=n_panels,
                      gap_damping=gap_damping)
    return r.added_mass, r.radiation_damping


def true_coefficients(db, hull_file, omega, workers, cache):
    """The solver's a33, b33 (n_x, n_w) of every station at the design draught at ``omega``."""
    if cache.is_file():
        z = np.load(cache)
        if np.array_equal(z["omega"], omega):
            return z["a"], z["b"], float(z["seconds"])
    from concurrent.futures import ProcessPoolExecutor
    from database_builder.hull import load_hull
    hull = load_hull(hull_file)
    att = db.attrs
    assert np.allclose([st.x for st in hull.stations], db.x)
    tasks = [(st.y, st.z, hull.design_draught, hull.separation, omega, hull.rho, hull.g,
              int(att["n_panels"]), float(att["gap_damping"])) for st in hull.stations]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(workers) as ex:
        res = list(ex.map(_solve, tasks))
    sec = time.perf_counter() - t0
    a, b = (np.array([r[i] for r in res]) for i in (0, 1))
    np.savez(cache, omega=omega, a=a, b=b, seconds=sec)
    return a, b, sec


class Coefficients:
    """a33, b33 on w_e as a RadiationFit.coefficients would give them (n_x, n_lev, n_w): the
    database's linear interpolant on every level but the design draught's, where ``kind``:
    "true" the solver's values (``rows``, ``a_t``, ``b_t``: exact at those w_e), "cubic" /
    "pchip" a smooth interpolant of the samples."""
    def __init__(self, sim, j, kind, rows=None, a_t=None, b_t=None):
        self.sim, self.j, self.kind = sim, j, kind
        self.rows, self.a_t, self.b_t = rows, a_t, b_t

    def coefficients(self, we):
        sim, om = self.sim, self.sim.db.omega
        out = []
        for name, tv in (("added_mass", self.a_t), ("radiation_damping", self.b_t)):
            v = np.asarray(getattr(sim.db, name), float)
            c = np.stack([np.interp(we, om, r) for r in v.reshape(-1, om.size)]).reshape(
                v.shape[:2] + (we.size,))
            if self.kind == "true":
                k = np.abs(self.rows[:, None] - we[None, :]).argmin(0)   # the w_e round trip
                if not np.allclose(self.rows[k], we, rtol=1e-9, atol=0):
                    raise ValueError("a w_e without a true solution")
                c[:, self.j] = tv[:, k]
            else:
                from scipy.interpolate import CubicSpline, PchipInterpolator
                cls = CubicSpline if self.kind == "cubic" else PchipInterpolator
                c[:, self.j] = cls(om, v[:, self.j], axis=-1)(we)
            out.append(sim.hull._pad(c))
        return tuple(out)


def subdivided(omega, n):
    """The samples and the n - 1 points k/n between each pair (sorted)."""
    w = np.asarray(omega, float)
    f = np.arange(1, n) / n
    return np.sort(np.concatenate((w, (w[:-1, None] + f[None, :] * np.diff(w)[:, None]).ravel())))


def w0_of(we, U, g):
    return (np.sqrt(1 + 4 * U * we / g) - 1) * g / (2 * U) if U > 0 else np.asarray(we)


def raos(sim, w0, coef):
    if isinstance(coef, str):
        return memory_raos(sim, w0, coefficients=coef)
    fit, sim.fit = sim.fit, coef
    try:
        return memory_raos(sim, w0, coefficients="fit")
    finally:
        sim.fit = fit


def compare(db, sim_of, j, rows, a_t, b_t, fns, extra=()):
    """Per speed: the differences of the curves at the samples and between them [% of peak]."""
    w = np.asarray(db.omega, float)
    between = np.setdiff1d(rows, w)
    results = {}
    for fn in fns:
        sim = sim_of(fn)
        U, g = sim.forward_speed, db.g
        lo, hi = wave_frequency_range(db, U)
        curves = {}
        for label, pts in (("samples", w), ("between", between)):
            w0 = w0_of(pts, U, g)
            ok = (w0 >= lo) & (w0 <= hi)
            c = {"linear": raos(sim, w0[ok], "database"), "fit": raos(sim, w0[ok], "fit"),
                 "true": raos(sim, w0[ok], Coefficients(sim, j, "true", rows, a_t, b_t))}
            for kind in extra:
                c[kind] = raos(sim, w0[ok], Coefficients(sim, j, kind))
            curves[label] = (pts[ok], c)
        # the peak of the true RAO over all points
        peak = [max(np.abs(curves[s][1]["true"][m]).max() for s in curves) for m in (0, 1)]
        out = {}
        for label, (pts, c) in curves.items():
            for x, y in [("linear", "true"), ("fit", "true"), ("fit", "linear")] + \
                    [(k, "true") for k in extra]:
                cell = []
                for m in (0, 1):
                    e = np.abs(c[x][m] - c[y][m]) / peak[m]
                    k = int(np.argmax(e))
                    cell.append((100 * e[k], pts[k]))
                out[label, x, y] = cell
        results[fn] = out
    return results


def print_results(results, title):
    print(title)
    for fn, out in results.items():
        for (label, x, y), cell in out.items():
            txt = " / ".join(f"{e:5.2f} % ({wq:5.2f})" for e, wq in cell)
            print(f"  Fn {fn:<5} {label:8s} |{x} - {y}|: {txt}")
    sys.stdout.flush()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--fd-interpolants", action="store_true")
    ap.add_argument("--subdivide", type=int, default=4,
                    help="true coefficients at the points k/N between the samples (N = 4: the "
                         "check's 1/4, 1/2, 3/4; N = 8: also the points between the fit's rows)")
    args = ap.parse_args(argv)
    build = load_build_script()
    path = build.build_or_reuse_database(build.DEFAULT_HULL,
                                         build.grid_options(build.parse_args([])))
    db = load_database(path)
    rows = subdivided(db.omega, args.subdivide)
    cache = build.CACHE_DIR / f"{path.stem}-true-between-{args.subdivide}.npz"
    a_t, b_t, sec = true_coefficients(db, build.DEFAULT_HULL, rows, args.workers, cache)
    j = int(np.flatnonzero(np.isclose(db.draught, db.attrs["design_draught"]))[0])
    print(f"true a33, b33 at {rows.size} w_e, design draught (level {j}), 21 stations: "
          f"{sec:.1f} s (wall, {args.workers} workers)")
    ks = np.searchsorted(rows, db.omega)
    for name, tv, v in (("a33", a_t, db.added_mass), ("b33", b_t, db.radiation_damping)):
        d = np.abs(tv[:, ks] - np.asarray(v)[:, j]).max() / np.abs(np.asarray(v)[:, j]).max()
        print(f"  solver at the samples against the database's {name}: max {d:.1e} of its max")

    def sim_of(fn):
        return SeaSimulator(db, wave_amplitude=0.0, mode="linear", memory_speed_terms="convected",
                            forward_speed=fn * math.sqrt(db.g * db.length))
    extra = ("cubic", "pchip") if args.fd_interpolants else ()
    print_results(compare(db, sim_of, j, rows, a_t, b_t, (0.0, 0.226, 0.677), extra),
                  "RAO differences, heave / pitch, % of the peak of the true RAO (at w_e):")


if __name__ == "__main__":
    main()
