"""Forward-speed formulations of the memory model side by side (docs/time_domain.md 13.2, issue 18
item 2): stability at every speed and the regular-wave RAO against the paper's frequency domain.

    python benchmarks/bench_memory_speed.py [DATABASE.nc] [--fn 0 0.226 0.677] [--points 160]

Default database: the one ``python build.py`` ships (build.build_or_reuse_database, its cache
key), else the tests' one.

Candidates (fmu_src/memory_speed.py; (b) is built here only):
* stf                  the issue-9 model: memory on V = w + U xi5, STF operator (eqs. 6-13)
* infinite_frequency   (a) speed terms with a_inf, zero-speed memory (Fonseca & Guedes Soares
                       1998; Fossen & Smogeli 2004)
* convected            (c) STF operator, the U xi5 part of the momentum with a_inf only
* bounded_lf           (b) "stf" on a fit of b33 continued below w_c = 2.6 rad/s (the wave 3 L
                       long) by b (w/w_c)^3: a bounded (3D-like) low-frequency a(0)
* stf_highpassN        "stf" with the U xi5 memory input through the high-pass s/(s + N)
                       (N rad/s): no static memory response; measured only

Columns:
* growth      largest real part of the frozen linear system's eigenvalues [1/s] (linear mode;
              the quasi-non-linear model about calm water linearises to the same system) at
              Fn 0, 0.226, 0.4, 0.677 and the database's maximum
* RAO vs FD   max |RAO_form - RAO_paper| / max |RAO_paper| [% of the peak] and the w0 where,
              heave / pitch, over the wave-frequency range of the database at that speed
              (``--points`` w0); RAO_form = eqs. 6-20 of the fitted coefficients with the form's
              radiation (fmu_src.memory_speed.memory_raos: the memory model's steady state,
              tests/test_memory_speed.py); RAO_paper = linear_raos of the database (eqs. 6-20 at
              w_e, the regular model's radiation_model = frequency)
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

from fmu_src.database import load_database  # noqa: E402
from fmu_src.frequency_domain import linear_raos  # noqa: E402
from fmu_src.memory_radiation import fit_database  # noqa: E402
from fmu_src.memory_speed import memory_raos  # noqa: E402
from fmu_src.model import forward_speed_range, wave_frequency_range  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402

FORMS = ("stf", "infinite_frequency", "convected", "bounded_lf", "stf_highpass5",
         "stf_highpass6")
W_CUT = 2.6


def bounded_fit(db, sim):
    """The smooth fit of b33 continued below W_CUT by b (w/W_CUT)^3 (a33 as in the database)."""
    w = db.omega
    taper = np.minimum(1.0, (w / W_CUT) ** 3)
    return fit_database(db, sim.hull.levels, sim.hull._pad, added_mass=db.added_mass,
                        radiation_damping=db.radiation_damping * taper,
                        added_mass_infinite=db.added_mass_infinite)


def highpass(form):
    """Corner [rad/s] of the candidate "stf_highpassN": "stf" with the U xi5 memory input
    through s/(s + N) (no static response; measured here only, not a model option)."""
    return float(form.rsplit("highpass", 1)[1]) if "highpass" in form else 0.0


def growth(sim, wc):
    """Growth rate of sim ("stf"), with the xi5 input of the memory states high-passed at wc:
    the reduced realisation plus the low-pass state l' = wc (xi5 - l), the input xi5 - l."""
    A, _ = sim.radiation.reduced_state_matrix()
    if wc <= 0:
        return float(max(np.linalg.eigvals(A).real.max(), np.real(sim.radiation._poles).max()))
    n = A.shape[0]
    B = np.zeros((n + 1, n + 1))
    B[:n, :n] = A
    rows = 4 + np.arange(sim.radiation._poles.size)  # Re Y_a, driven by U xi5 (column 1), xi3'
    B[rows, n] = -B[rows, 1]
    B[n, 1], B[n, n] = wc, -wc
    return float(max(np.linalg.eigvals(B).real.max(), np.real(sim.radiation._poles).max()))


def make_sim(db, form, U, fits):
    name = "stf" if form == "bounded_lf" or "highpass" in form else form
    sim = SeaSimulator(db, wave_amplitude=0.0, forward_speed=U, mode="linear",
                       memory_speed_terms=name)
    if form == "bounded_lf":
        if "b" not in fits:
            fits["b"] = bounded_fit(db, sim)
        sim.radiation.fit = fits["b"]
        sim.radiation._radiation_tables()
        sim.radiation._prepare_speed()
        sim.radiation._Y = np.zeros((2, sim.radiation._poles.size), dtype=complex)
    return sim


def shipped_database_path():
    """The database ``python build.py`` ships (its default options and cache key), or None."""
    try:
        import build
        return str(build.build_or_reuse_database(build.DEFAULT_HULL,
                                                 build.grid_options(build.parse_args([]))))
    except ImportError:                        # database_builder missing
        return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("database", nargs="?")
    ap.add_argument("--fn", type=float, nargs="+", default=[0.0, 0.226, 0.677])
    ap.add_argument("--points", type=int, default=160)
    ap.add_argument("--checks-only", action="store_true", help="only the item-3 checks")
    args = ap.parse_args(argv)
    path = args.database or shipped_database_path()
    if path is None:
        from bench_irregular import get_database
        db = get_database()
    else:
        db = load_database(path)
    g, L = db.g, db.length
    fn_max = forward_speed_range(db)[1] / math.sqrt(g * L)
    print(f"database {path}: {db.omega.size} w_e from {db.omega[0]:.3g} to {db.omega[-1]:.3g} "
          f"rad/s, Fn max {fn_max:.3f}")
    fits = {}
    if args.checks_only:
        checks(db)
        return
    speeds = [0.0, 0.226, 0.4, 0.677, fn_max]
    print("\ngrowth rate [1/s] (frozen linear system)")
    print("form".ljust(20) + "".join(f"Fn {f:<8.3f}" for f in speeds))
    for form in FORMS:
        row = []
        for fn in speeds:
            sim = make_sim(db, form, fn * math.sqrt(g * L), fits)
            row.append(growth(sim, highpass(form)))
        print(form.ljust(20) + "".join(f"{v:<11.3g}" for v in row), flush=True)
    print("\nRAO of the form vs the paper's frequency domain, max % of the peak (at w0 rad/s), "
          "heave | pitch")
    for fn in args.fn:
        U = fn * math.sqrt(g * L)
        lo, hi = wave_frequency_range(db, U)
        w0 = np.linspace(lo, hi, args.points)
        ref = linear_raos(db, w0, U)
        for form in FORMS:
            t0 = time.perf_counter()
            sim = make_sim(db, form, U, fits)
            h = memory_raos(sim, w0, sim.params["memory_speed_terms"],
                            highpass=highpass(form))
            cells = []
            for H, R in zip(h, (ref.heave, ref.pitch)):
                e = np.abs(H - R) / np.abs(R).max()
                k = int(np.argmax(e))
                cells.append(f"{100 * e[k]:6.2f} % ({w0[k]:.2f})")
            print(f"Fn {fn:<6.3f} {form:<20}" + " | ".join(cells)
                  + f"   [{time.perf_counter() - t0:.1f} s]", flush=True)




def rao_differences(sim, U, lo, hi, coefficients):
    """max |RAO(coefficients) - RAO(database)| / max |RAO(database)| [%] (and the w_e where),
    heave / pitch, of the form of ``sim`` at the database samples and at three points between
    each pair (w_e inside the wave-frequency range [lo, hi] at U); ``coefficients`` "fit" or an
    object whose coefficients(w_e) gives other (a, b) (the reference interpolants)."""
    g = sim.db.g
    we = sim.db.omega
    mid = np.concatenate([we[:-1] + f * np.diff(we) for f in (0.25, 0.5, 0.75)])
    out = []
    for pts in (we, np.sort(mid)):
        w0 = (np.sqrt(1 + 4 * U * pts / g) - 1) * g / (2 * U) if U > 0 else pts
        ok = (w0 >= lo) & (w0 <= hi)
        w0, wq = w0[ok], pts[ok]
        if coefficients == "fit":
            hf = memory_raos(sim, w0, coefficients="fit")
        else:
            fit, sim.radiation.fit = sim.radiation.fit, coefficients
            try:
                hf = memory_raos(sim, w0, coefficients="fit")
            finally:
                sim.radiation.fit = fit
        hd = memory_raos(sim, w0, coefficients="database")
        cell = []
        for a, b in zip(hf, hd):
            e = np.abs(a - b) / np.abs(b).max()
            k = int(np.argmax(e))
            cell.append(f"{100 * e[k]:.2f} % ({wq[k]:.2f})")
        out.append(" / ".join(cell))
    return out


class SmoothInterpolant:
    """The database's a33, b33 through the same samples with a smooth interpolant instead of
    the frequency-domain model's linear one (scipy CubicSpline / PchipInterpolator): between
    the samples, how much the coefficients (and so the RAO) are not determined by the data."""
    def __init__(self, sim, kind):
        from scipy.interpolate import CubicSpline, PchipInterpolator
        cls = CubicSpline if kind == "cubic" else PchipInterpolator
        pad, w = sim.hull._pad, sim.db.omega
        self.a = cls(w, pad(np.asarray(sim.db.added_mass, float)), axis=-1)
        self.b = cls(w, pad(np.asarray(sim.db.radiation_damping, float)), axis=-1)

    def coefficients(self, omega):
        return self.a(omega), self.b(omega)


def checks(db, fns=(0.0, 0.226, 0.677), seeds=range(1, 11), n_comp=150):
    """Issue 18 item 3 for the form "convected" (stable at every speed): memory RAO (fit) vs the
    frequency-domain RAO of the same form (database coefficients, linear between samples) at
    the database samples and three points between; the same for the frequency domain with a
    cubic-spline and a PCHIP interpolant of the database's coefficients instead of the linear
    one (no fit: the spread of the reference itself between samples); the 150-component
    variance sum vs int |RAO|^2 S (linear)."""
    from fmu_src.sea_state import jonswap_spectrum, make_sea
    g, L = db.g, db.length
    print("\nitem 3 (convected): RAO vs FD of the same form (linear coefficients) [% of the peak]"
          " at the samples | between (w_e), heave / pitch; variance sum/integral over seeds, "
          "heave | pitch")
    for fn in fns:
        U = fn * math.sqrt(g * L)
        lo, hi = wave_frequency_range(db, U)
        sim = SeaSimulator(db, wave_amplitude=0.0, forward_speed=U, mode="linear",
                           memory_speed_terms="convected")
        out = rao_differences(sim, U, lo, hi, "fit")
        w = np.linspace(lo, hi, 2000)
        Hh, Hp = memory_raos(sim, w)
        S = jonswap_spectrum(w, 0.05, 1.4, 3.3)
        ratios = []
        for seed in seeds:
            sea = make_sea("jonswap", (lo, hi), 0.0, 5.0, 0.05, 1.4, 3.3, seed, n_comp, "")
            inside = (sea.frequency >= lo) & (sea.frequency <= hi)   # the whole sea's tails
            hj, pj = memory_raos(sim, sea.frequency[inside])         # exert no force
            a2 = sea.amplitude[inside] ** 2 / 2
            ratios.append((np.sum(np.abs(hj) ** 2 * a2) / np.trapezoid(np.abs(Hh) ** 2 * S, w),
                           np.sum(np.abs(pj) ** 2 * a2) / np.trapezoid(np.abs(Hp) ** 2 * S, w)))
        r = np.array(ratios)
        print(f"Fn {fn:<6.3f} fit    samples {out[0]} | between {out[1]} ; variance "
              f"{r[:, 0].min():.3f}-{r[:, 0].max():.3f} | {r[:, 1].min():.3f}-{r[:, 1].max():.3f}",
              flush=True)
        for kind in ("cubic", "pchip"):
            ref = rao_differences(sim, U, lo, hi, SmoothInterpolant(sim, kind))
            print(f"Fn {fn:<6.3f} {kind:<6} samples {ref[0]} | between {ref[1]}  (FD, no fit)",
                  flush=True)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        f = fit_database(db, sim.hull.levels, sim.hull._pad)
        times.append(time.perf_counter() - t0)
    wet = np.array([[np.any(db_row) for db_row in lev] for lev in sim.hull._pad(
        np.asarray(db.radiation_damping, float))])
    print(f"fit at load {np.median(times):.2f} s (median of 3; {f.poles.shape[1]} kernels per "
          f"station at most); kernel memory 1/sigma_min = {1 / (-f.poles.real).min():.1f} s; "
          f"samples left out {(~f.used[wet]).sum()}")


if __name__ == "__main__":
    main()
