"""Issue 18 s. 3: which omega axis samples a33, b33 well enough between its samples?

    python benchmarks/bench_omega_axis.py [--workers 2] [--axes uniform:40 graded:44:0.8 ...]

The truth: the database's own section solver (database_builder.section.solve_section, the
stations, panels and gap_damping of the database ``python build.py`` ships) at the design
draught (linear mode's at-rest draught) on a fine axis: every 0.025 rad/s from 1.5 to
12.5 rad/s, 0.1 to 29.4, 0.5 to 60 (~720 w_e; ~80 s on 2 workers, cached in .cache/databases/),
continued between those points by a cubic spline (the spline of the fine truth reproduces the
solver's values at the points k/8 between the uniform 0.71 rad/s samples: the figures of
docs/validation/between_samples.md).  A candidate axis ``kind:n[:knee]`` is
database_builder.database.omega_axis(w_min, w_top, n, kind, knee x w0_max) continued by
build.py's tail (extend_axis to 60 rad/s), its values the truth's.  For each, at Fn 0, 0.226,
0.677 (linear mode, "convected", the wave-frequency range at that speed), max over the points
in % of the peak, heave / pitch:

* ``lin-true``: the frequency-domain reference (a33, b33 linear between the axis's samples)
  against the RAO of the true coefficients at every point k/8 between the samples;
* with ``--fit``: the memory fit of the design draught on that axis (memory_radiation's
  passive_fit, as the FMU fits) against its linear reference at the samples "s", at 1/4, 1/2,
  3/4 between them "q" (the fit's rows) and at the odd k/8 "off", and against the truth
  ("fit-true", every k/8).

Only a33, b33 of the design draught differ between the curves (the same mass, restoring and
exciting force), as in bench_between_truth.py, whose machinery this uses.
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
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_between_truth import (LevelCoefficients, emulated_fit, raos, subdivided,  # noqa: E402
                                 true_coefficients, w0_of)
from build_script import load_build_script  # noqa: E402
from fmu_src.database import load_database  # noqa: E402
from fmu_src.model import wave_frequency_range  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402

DEFAULT_AXES = ("uniform:40", "graded:40:1.0", "graded:40:1.6", "graded:44:0.8",
                "graded:46:0.8", "graded:50:0.8")


def fine_axis(db):
    return np.unique(np.round(np.concatenate((
        np.arange(1.5, 12.5, 0.025), np.arange(12.5, 29.4, 0.1), np.arange(29.5, 60.01, 0.5),
        db.omega)), 10))


def candidate(spec, db, build):
    """``kind:n[:knee]`` -> the axis (knee in units of the top wave frequency w0_max)."""
    from database_builder.database import omega_axis
    parts = spec.split(":")
    kind, n = parts[0], int(parts[1])
    knee = float(parts[2]) if len(parts) > 2 else None
    defaults = build.grid_options(build.parse_args([]))
    lo, hi = (float(v) for v in defaults["wave_frequency_range"])
    u_max = float(db.attrs["max_froude_number"]) * math.sqrt(db.g * db.length)
    top = hi + hi * hi / db.g * u_max
    w = omega_axis(lo, top, n, kind, None if knee is None else knee * hi)
    return build.extend_axis(w, defaults["tail_encounter_frequency"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--axes", nargs="+", default=DEFAULT_AXES)
    ap.add_argument("--fit", action="store_true", help="also the memory fit on each axis")
    args = ap.parse_args(argv)
    build = load_build_script()
    path = build.build_or_reuse_database(build.DEFAULT_HULL,
                                         build.grid_options(build.parse_args([])))
    db = load_database(path)
    om = fine_axis(db)
    cache = build.CACHE_DIR / f"{path.stem}-true-fine.npz"
    A, B, sec = true_coefficients(db, build.DEFAULT_HULL, om, args.workers, cache)
    print(f"true a33, b33 at {om.size} w_e, design draught, 21 stations: {sec:.1f} s")
    from scipy.interpolate import CubicSpline
    sa, sb = CubicSpline(om, A, axis=-1), CubicSpline(om, B, axis=-1)
    j = int(np.flatnonzero(np.isclose(db.draught, db.attrs["design_draught"]))[0])
    a_inf = np.asarray(db.added_mass_infinite, float)[:, j]
    sims = {fn: SeaSimulator(db, wave_amplitude=0.0, mode="linear",
                             memory_speed_terms="convected",
                             forward_speed=fn * math.sqrt(db.g * db.length))
            for fn in (0.0, 0.226, 0.677)}

    def rao(sim, pts, src):
        U = sim.forward_speed
        lo, hi = wave_frequency_range(db, U)
        w0 = w0_of(pts, U, db.g)
        return raos(sim, w0[(w0 >= lo) & (w0 <= hi)], src)

    def pct(F, G, peak):
        return "/".join(f"{100 * np.abs(F[m] - G[m]).max() / peak[m]:.2f}" for m in (0, 1))

    for spec in args.axes:
        D = candidate(spec, db, build)
        aD, bD = sa(D), sb(D)
        T8 = subdivided(D, 8)
        line = f"{spec}: {D.size} w_e, first spacing {D[1] - D[0]:.3f} rad/s"
        if args.fit:
            t0 = time.perf_counter()
            W, poles = emulated_fit(D, aD, bD, a_inf)
            line += (f", fit of the design draught {time.perf_counter() - t0:.2f} s, "
                     f"{int((W.max(0) > 0).sum())} kernels")
        print(line, flush=True)
        q = np.setdiff1d(np.round(subdivided(D, 4), 10), np.round(D, 10))
        off = np.setdiff1d(np.round(T8, 10), np.round(subdivided(D, 4), 10))
        for fn, sim in sims.items():
            lin = LevelCoefficients(sim, j, table=(D, aD, bD))
            Ht = rao(sim, T8, LevelCoefficients(sim, j, table=(T8, sa(T8), sb(T8))))
            pt = [np.abs(h).max() for h in Ht]
            Hl = rao(sim, T8, lin)
            cells = ["lin-true " + pct(Hl, Ht, pt)]
            if args.fit:
                fit = LevelCoefficients(sim, j, fit=(W, poles, a_inf))
                pl = [np.abs(h).max() for h in Hl]
                for k, p in (("s", D), ("q", q), ("off", off)):
                    cells.append(f"{k} " + pct(rao(sim, p, fit), rao(sim, p, lin), pl))
                cells.append("fit-true " + pct(rao(sim, T8, fit), Ht, pt))
            print(f"  Fn {fn:<5} " + " | ".join(cells), flush=True)


if __name__ == "__main__":
    main()
