"""Cost of one quasi-non-linear RK4 step in an irregular sea with memory radiation (issue 9 goal:
<= 150 us with 150 components), its split (waves, radiation, rest), and the same cost at
t = 10 and t = 1000 peak periods.  Baseline in the same run: the regular-wave, frequency-domain
radiation Simulator.step of fmu_src.model (the paper's model).

    python benchmarks/bench_irregular.py [DATABASE.nc] [--steps N] [--runs R] [--components C]

Without a database the 21-station Wigley catamaran database of the tests is built (cached in
.cache/bench/).  The clock is moved to 1000 peak periods through get_state/set_state (the
memory states and the sea are kept; a real 1000-period run takes ~10 minutes): the per-step
work has no term that grows with t (state-space memory, fixed-size tables).
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from fmu_src.database import load_database  # noqa: E402
from fmu_src.model import Simulator  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402


def get_database(path=None):
    if path:
        return load_database(path)
    from synthetic_database import wigley_database_path
    return load_database(wigley_database_path(ROOT / ".cache" / "bench"))


def per_call(fn, n, runs):
    """Median over ``runs`` of the mean time of ``n`` calls [us]."""
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        out.append((time.perf_counter() - t0) / n * 1e6)
    return statistics.median(out)


def split(sim, n, runs):
    """Per-stage cost [us] of the parts of the fused stage (MemoryRadiation._rhs_fast): waves (the
    time terms at a new time, the level indices, the station rows and their product with the
    time vector), radiation (memory read-out and state derivatives, a_inf sums) and the
    hydrostatic lookup; the rest of a step is RK4 bookkeeping, the 2x2 solve and validity."""
    t = sim.time
    y3, y5, v3, v5 = sim._y
    X = sim.radiation._Y                              # the memory states per distinct pole (2, n_u)
    sim.radiation._rhs_fast(t, y3, y5, v3, v5, X)
    tt2 = sim.radiation._tt2
    cs, dz, _ = sim.radiation._time_terms(t)

    def waves():
        sim.radiation._cache_t = None                 # a new time: cos, elevation, the wave product
        c, z, _ = sim.radiation._time_terms(t)
        d = sim.radiation.x * y5
        d += z
        d -= y3
        u = np.interp(d, sim.radiation._levels, sim.radiation._lev_index)
        j = np.minimum(u.astype(np.intp), sim.radiation._levels.size - 2)
        np.subtract(u, j, out=tt2[1::2])
        R, _ = sim.radiation._station_rows(j, c, t)
        tt2.dot(R.reshape(tt2.size, 2)).tolist()

    def radiation():
        _, G2 = sim.radiation._station_rows(np.array(sim.radiation._jc), cs, t)
        tt = sim.radiation._tt
        np.multiply(tt2, sim.radiation._xneg2, out=tt[1])
        c = tt.dot(G2)
        c[0, :7].tolist()
        (c[:, 7:].reshape(2, 2, -1).transpose(1, 0, 2).reshape(2, -1)
         .dot(X.view(float).reshape(-1)).tolist())
        N = np.array(((v3 + sim.forward_speed * y5,), (v5,)))
        Xd = sim.radiation._poles * X
        Xd += N

    def hydrostatics():
        sim.radiation._hydrostatic_terms(y3, y5)
    out = (per_call(waves, n, runs), per_call(radiation, n, runs),
           per_call(hydrostatics, n, runs))
    sim.radiation._invalidate_caches()
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("database", nargs="?")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--components", type=int, default=150)
    a = ap.parse_args()
    warnings.simplefilter("ignore")      # validity = 'warn' (the FMU default) stays on
    db = get_database(a.database)
    U = 0.226 * math.sqrt(db.g * db.length)
    tp = 2 * math.pi / 4.5
    t0 = time.perf_counter()
    sim = SeaSimulator(db, sea_state="jonswap", significant_wave_height=0.06, peak_period=tp,
                       wave_components=a.components, forward_speed=U, mode="quasi_nonlinear",
                       max_step_fraction=0.15, ramp_periods=2)
    setup = time.perf_counter() - t0
    h = sim.radiation._hmax
    print(f"database: {db.x.size} stations x {sim.hull.levels.size} draught levels, "
          f"{a.components} components, memory states {sim.radiation._Y.shape} complex (per pole), "
          f"fit {sim.radiation.fit.seconds:.2f} s (at load), setup {setup:.2f} s, "
          f"internal step {h:.4f} s")
    while sim.time < 10 * tp:
        sim.step(h)
    at10 = sim.get_state()
    at1000 = dict(at10, time=at10["time"] + 990 * tp)
    base = Simulator(db, wave_amplitude=0.03, wave_frequency=4.5, forward_speed=U,
                     mode="quasi_nonlinear")
    hb = base.max_step_fraction * base.encounter_period
    c10, c1000, cref, cb = [], [], [], []
    for _ in range(a.rounds):             # interleaved: machine noise hits all alike
        cb.append(per_call(lambda: base.step(hb), a.steps, a.runs))
        sim.set_state(at10)
        c10.append(per_call(lambda: sim.step(h), a.steps, a.runs))
        sim.set_state(at1000)
        c1000.append(per_call(lambda: sim.step(h), a.steps, a.runs))
        sim.set_state(at10)
        sim.radiation.fused_stage = False           # the reference stage (the equations as written)
        cref.append(per_call(lambda: sim.step(h), a.steps, a.runs))
        sim.radiation.fused_stage = True
    ratio = statistics.median(x / b for x, b in zip(c10, cb))
    ratio_ref = statistics.median(r / x for x, r in zip(c10, cref))
    c10, c1000, cref, cb = (statistics.median(v) for v in (c10, c1000, cref, cb))
    sim.set_state(at10)
    w, r, hy = split(sim, 4 * a.steps, a.runs)
    rest = c10 / 4 - w / 2 - r - hy
    print(f"one QNL RK4 step, irregular + memory, t = 10 Tp:   {c10:8.1f} us  "
          f"(goal 150 us; {ratio:.2f} x the regular frequency-domain step, median of "
          f"{a.rounds} interleaved ratios)")
    print(f"one QNL RK4 step, irregular + memory, t = 1000 Tp: {c1000:8.1f} us  "
          f"(ratio t=1000/t=10: {c1000 / c10:.3f})")
    print(f"the same step with the reference stage (MemoryRadiation._rhs): {cref:8.1f} us "
          f"(fused stage {ratio_ref:.2f} x faster)")
    print(f"baseline: regular wave, frequency-domain radiation step:     {cb:8.1f} us")
    print(f"split per stage (4 per step): waves {w:.1f} us at a new time (2 of the 4 stages; "
          f"the other 2 reuse it), radiation {r:.1f} us, hydrostatics {hy:.1f} us, rest "
          f"{rest:.1f} us per stage")


if __name__ == "__main__":
    main()
