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
``--emulate``: from the true values at every k/8 point, databases with a refined axis (69,
107, 213 w_e) and fits with another basis spacing or without the a(0) cap, each held to the
issue's check on its own axis (also at points off the fit's rows) and to the true RAO
(:func:`emulate`).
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
    fit, sim.radiation.fit = sim.radiation.fit, coef
    try:
        return memory_raos(sim, w0, coefficients="fit")
    finally:
        sim.radiation.fit = fit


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


# --- --emulate: refined databases and other fits, from the true coefficients at k/8 ---------
EMULATIONS = (("54", {}), ("54", {"spacing": 0.05}), ("54", {"cap_weight": 0.0}),
              ("54", {"cap_weight": 1.0}), ("69", {}), ("107", {}), ("213", {}),
              ("213", {"cap_weight": 0.0}))


def emulated_fit(D, aD, bD, a_inf, spacing=None, cap_weight=None):
    """memory_radiation.passive_fit of every station at the design draught on the axis ``D``
    (values aD, bD (n_x, n_D)), with the basis spacing and the a(0)-cap row's weight optionally
    changed: (weights (n_x, P), poles (P,))."""
    from fmu_src import memory_radiation as mr
    poles = mr.basis_poles(float(D[-1]), mr.BASIS_SPACING if spacing is None else spacing)
    tr = mr.elementary_transforms(mr.fit_rows(D), poles)
    W = np.zeros((aD.shape[0], poles.size))
    keep = mr.CAP_WEIGHT
    mr.CAP_WEIGHT = keep if cap_weight is None else cap_weight
    try:
        for i in range(aD.shape[0]):
            if np.any(bD[i]):
                W[i] = mr.passive_fit(D, aD[i], bD[i], poles, float(a_inf[i]), tr)[0]
    finally:
        mr.CAP_WEIGHT = keep
    return W, poles


class LevelCoefficients:
    """sim.radiation.fit's coefficients with the design-draught level (padded index j + 1)
    replaced by a
    fit (W, poles, a_inf) or by the linear interpolant of (D, aD, bD)."""
    def __init__(self, sim, j, fit=None, table=None):
        self.f0, self.j, self.fit, self.table = sim.radiation.fit, j, fit, table

    def coefficients(self, we):
        from fmu_src.memory_radiation import elementary_transforms
        a, b = self.f0.coefficients(we)
        if self.fit is not None:
            W, poles, a_inf = self.fit
            bk, Sk = elementary_transforms(we, poles)
            a[:, self.j + 1], b[:, self.j + 1] = a_inf[:, None] - (W @ Sk.T) / we, W @ bk.T
        else:
            D, aD, bD = self.table
            a[:, self.j + 1] = np.stack([np.interp(we, D, r) for r in aD])
            b[:, self.j + 1] = np.stack([np.interp(we, D, r) for r in bD])
        return a, b


def emulate(db, sims, j, T8, a8, b8, configs=EMULATIONS):
    """Per axis (54: shipped; 69: + the midpoints up to 12.2 rad/s; 107: + every midpoint; 213:
    + the points k/4) and fit: the issue's check on that axis (fit against its linear
    reference at its samples "s", at 1/4, 1/2, 3/4 between them "q" = the fit's rows, and at
    the odd k/8 "off" (off the rows: ripple)) and both against the true RAO at every k/8 point
    of the shipped axis; max % of the peak, heave / pitch."""
    w = np.asarray(db.omega, float)
    a_inf = np.asarray(db.added_mass_infinite, float)[:, j]

    def on(grid):
        k = np.abs(T8[:, None] - grid[None, :]).argmin(0)
        assert np.allclose(T8[k], grid)
        return a8[:, k], b8[:, k]

    def rao(sim, pts, src):
        U = sim.forward_speed
        lo, hi = wave_frequency_range(db, U)
        w0 = w0_of(pts, U, db.g)
        ok = (w0 >= lo) & (w0 <= hi)
        return raos(sim, w0[ok], src)

    low = w[w <= 12.2]
    axes = {"54": w, "69": np.sort(np.concatenate((w, 0.5 * (low[:-1] + low[1:])))),
            "107": subdivided(w, 2), "213": subdivided(w, 4)}
    for name, opts in configs:
        D = axes[name]
        aD, bD = on(D)
        t0 = time.perf_counter()
        W, poles = emulated_fit(D, aD, bD, a_inf, **opts)
        sec = time.perf_counter() - t0
        q = np.setdiff1d(subdivided(D, 4), D)
        off = np.setdiff1d(np.round(subdivided(D, 8), 10), np.round(subdivided(D, 4), 10))
        print(f"axis {name} ({D.size} w_e), fit {opts or 'as shipped'}: "
              f"{int((W.max(0) > 0).sum())} kernels at the design draught, {sec:.1f} s")
        for fn, sim in sims.items():
            fit = LevelCoefficients(sim, j, fit=(W, poles, a_inf))
            lin = LevelCoefficients(sim, j, table=(D, aD, bD))
            res = {k: (rao(sim, p, fit), rao(sim, p, lin)) for k, p in
                   (("s", D), ("q", q), ("off", off))}
            pk = [max(np.abs(res[k][1][m]).max() for k in res) for m in (0, 1)]
            cells = [f"{k} " + " / ".join(f"{100 * np.abs(F[m] - L[m]).max() / pk[m]:.2f}"
                                         for m in (0, 1)) for k, (F, L) in res.items()]
            tru = rao(sim, T8, LevelCoefficients(sim, j, table=(T8, a8, b8)))
            pt = [np.abs(tru[m]).max() for m in (0, 1)]
            for lab, src in (("fit", fit), ("linear", lin)):
                h = rao(sim, T8, src)
                cells.append(f"{lab}-true " + " / ".join(
                    f"{100 * np.abs(h[m] - tru[m]).max() / pt[m]:.2f}" for m in (0, 1)))
            print(f"  Fn {fn:<5}: " + " | ".join(cells), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--fd-interpolants", action="store_true")
    ap.add_argument("--subdivide", type=int, default=4,
                    help="true coefficients at the points k/N between the samples (N = 4: the "
                         "check's 1/4, 1/2, 3/4; N = 8: also the points between the fit's rows)")
    ap.add_argument("--emulate", action="store_true",
                    help="also refined axes and other fits, from the true values at k/8")
    ap.add_argument("--omega-axis", choices=("graded", "uniform"), default="graded",
                    help="the database's omega axis (build.py --omega-axis; uniform: the axis "
                         "shipped before issue 18 s. 3)")
    args = ap.parse_args(argv)
    build = load_build_script()
    path = build.build_or_reuse_database(build.DEFAULT_HULL, build.grid_options(
        build.parse_args(["--omega-axis", args.omega_axis])))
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
    if args.emulate:
        T8 = subdivided(db.omega, 8)
        a8, b8, sec = true_coefficients(db, build.DEFAULT_HULL, T8, args.workers,
                                        build.CACHE_DIR / f"{path.stem}-true-between-8.npz")
        emulate(db, {fn: sim_of(fn) for fn in (0.0, 0.226, 0.677)}, j, T8, a8, b8)


if __name__ == "__main__":
    main()
