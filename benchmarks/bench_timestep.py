"""Per-step cost of the quasi-non-linear RK4 step (issue 3 speed goal: <= 100 us per step,
>= 5x faster than a straightforward per-section implementation measured in the same run).

    python benchmarks/bench_timestep.py [DATABASE.nc] [--steps N] [--runs R]

Without a database argument the 21-station Wigley catamaran database is built with
database_builder (cached in .cache/bench/) or, if the builder is unavailable, the 21-station
synthetic database of tests/synthetic_database.py is used.

* fast: fmu_src.model.Simulator.step with one RK4 step per call (4 stages; per stage one draught
  matrix-vector product, index arithmetic, ONE gather of the prepared table, one interpolation
  and ONE small matrix product giving every coefficient and force; scalar 2x2 algebra in Python).
* baseline: the same physics written the straightforward way: a Python loop over the sections
  with np.interp for every sectional quantity, np.dot quadratures and the equation-group
  functions on dicts, numpy 2x2 solve.  Its states are checked against the fast path.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from fmu_src.database import load_database  # noqa: E402
from fmu_src.model import (COLUMNS, Simulator, exciting_force_coefficients,  # noqa: E402
                           horizontal_froude_krylov_moment, hydrostatic_force_terms,
                           radiation_inertia_split,
                           strip_theory_coefficients, weight_rows, _COL, _Q)


def get_database(path=None):
    if path:
        return load_database(path), str(path)
    from synthetic_database import wigley_database_path, write_synthetic_database
    cache = ROOT / ".cache" / "bench"
    p = wigley_database_path(cache)
    if p is None:
        cache.mkdir(parents=True, exist_ok=True)
        p = write_synthetic_database(cache / "synthetic_wigley_21.nc")
    return load_database(p), str(p)


class BaselineStepper:
    """Straightforward implementation of the same quasi-non-linear model (same prepared tables:
    node values on the fine draught grid), for timing and cross-checking."""

    def __init__(self, sim: Simulator):
        self.sim = sim
        hull = sim.hull
        prep = sim.radiation._prep
        self.x = hull.x
        self.n = hull.n_x
        self.grid = prep.grid
        nf = self.grid.size
        tab = prep.values[:, :_Q].reshape(self.n, nf, _Q)      # node values per station
        self.node = {c: np.ascontiguousarray(tab[:, :, _COL[c]]) for c in COLUMNS}
        self.d0 = hull.d_rest
        self.k = prep.k
        self.U = prep.forward_speed
        self.w = prep.omega_e
        self.rows = weight_rows(self.x, self.k)
        self.hull = hull
        y = dict(zip(("h3", "h5"), (sim.radiation._h3_rest, sim.radiation._h5_rest)))
        self.h3_rest, self.h5_rest = y["h3"], y["h5"]

    def rhs(self, t, theta, s):
        sim = self.sim
        zr = sim.wave_amplitude * sim._ramp(t)
        a, b = zr * math.cos(theta), zr * math.sin(theta)
        y3, y5, v3, v5 = s
        vals = {c: np.zeros(self.n) for c in COLUMNS}
        top = self.grid[-1]
        for i in range(self.n):                       # loop over the sections
            xi = self.x[i]
            zeta = a * math.cos(self.k * xi) - b * math.sin(self.k * xi)
            d = self.d0[i] + zeta - (y3 - xi * y5)    # eq. (3)
            ds = self.d0[i] - (y3 - xi * y5)
            for c in ("a", "b", "fk", "fdre", "fdim", "fkm"):
                vals[c][i] = np.interp(d, self.grid, self.node[c][i])
            for c in ("S", "M1"):
                vals[c][i] = np.interp(ds, self.grid, self.node[c][i])
            for c in ("SP", "M1P"):
                j = int(np.searchsorted(self.grid, min(max(ds, 0.0), top), side="right")) - 1
                vals[c][i] = self.node[c][i][min(j, self.grid.size - 1)]
        I = {}
        for c in COLUMNS:
            for r, wr in self.rows.items():
                I[f"{c}:{r}"] = float(np.dot(wr, vals[c]))
        rad = strip_theory_coefficients(I, self.U, self.w)
        rad0 = strip_theory_coefficients(I, 0.0, self.w)
        exc = exciting_force_coefficients(I, self.U, self.w)
        exc["F5_FK"] += horizontal_froude_krylov_moment(I, self.k)   # froude_krylov_form complete
        hyd = hydrostatic_force_terms(I, self.hull.rho, self.hull.g, self.hull.n_hulls,
                                      self.hull.zg)
        e = np.exp(-1j * theta)
        F = np.array([((exc["F3_FK"] + exc["F3_D"]) * zr * e).real,
                      ((exc["F5_FK"] + exc["F5_D"]) * zr * e).real])
        h = np.array([hyd["h3"] - self.h3_rest + hyd["hq3"] * y5 ** 2,
                      hyd["h5"] - self.h5_rest + (hyd["hl"] + hyd["hq5"] * y5) * y5])
        M, I55 = sim.mass, sim.pitch_inertia
        m11, m12, m21, m22, r11, r12, r21, r22 = radiation_inertia_split(
            M, I55, rad["A33"], rad["A35"], rad["A53"], rad["A55"], rad0["A33"], rad0["A35"],
            rad0["A55"])
        Mt = np.array([[m11, m12], [m21, m22]])
        Bm = np.array([[rad["B33"], rad["B35"]], [rad["B53"], rad["B55"]]])
        Rm = np.array([[r11, r12], [r21, r22]])
        xi = np.array([y3, y5])
        v = np.array([v3, v5])
        acc = np.linalg.solve(Mt, F + h - Bm @ v + self.w ** 2 * Rm @ xi)
        return np.array([v3, v5, acc[0], acc[1]])

    def step(self, t, theta, s, h):
        w = self.w
        k1 = self.rhs(t, theta, s)
        k2 = self.rhs(t + h / 2, theta + w * h / 2, s + h / 2 * k1)
        k3 = self.rhs(t + h / 2, theta + w * h / 2, s + h / 2 * k2)
        k4 = self.rhs(t + h, theta + w * h, s + h * k3)
        return s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def time_fast(sim, h, steps, runs, clock=time.perf_counter):
    out = []
    for _ in range(runs):
        t0 = clock()
        for _ in range(steps):
            sim.step(h)
        out.append((clock() - t0) / steps)
    return out


def count_calls_per_stage(sim):
    """C-level function/method calls (numpy and builtins) of one stage evaluation; numpy
    arithmetic operators (+, *, -) on arrays are slot calls and not seen by the profiler."""
    calls = []

    def prof(frame, event, arg):
        if event == "c_call":
            calls.append(getattr(arg, "__qualname__", str(arg)))
    y3, y5, v3, v5 = sim.state
    sys.setprofile(prof)
    try:
        sim.radiation._rhs(sim.time, sim.radiation._phase, y3, y5, v3, v5)
    finally:
        sys.setprofile(None)
    return calls


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("database", nargs="?")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--baseline-steps", type=int, default=40)
    a = ap.parse_args(argv)
    db, src = get_database(a.database)
    U = 0.226 * math.sqrt(db.g * db.length)
    w0, amp = 4.6, 0.03
    print(f"database: {src} ({db.x.size} stations x {db.draught.size} draughts x "
          f"{db.omega.size} omega x {db.wavenumber.size} wavenumbers)")
    print(f"condition: Fn 0.226 (U = {U:.3f} m/s), w0 = {w0} rad/s, zeta0 = {amp} m")

    sim = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U,
                    mode="quasi_nonlinear", ramp_periods=2)
    Te = sim.encounter_period
    h = Te / 100.0                              # 100 steps per encounter period
    sim.step(3 * Te)                            # past the ramp, motions developed
    fast = time_fast(sim, h, a.steps, a.runs)
    fast_cpu = time_fast(sim, h, a.steps, a.runs, time.process_time)
    lin = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U, mode="linear")
    lin_t = time_fast(lin, h, a.steps, a.runs)
    # validity checks (fmu_src/validity.py, once per step): interleaved on / off, same state
    checked, unchecked = [], []
    for _ in range(a.runs):
        sim.validity.mode = "warn"
        checked += time_fast(sim, h, a.steps // 2, 1)
        sim.validity.mode = "ignore"
        unchecked += time_fast(sim, h, a.steps // 2, 1)
    sim.validity.mode = "warn"
    visc = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U,
                     mode="quasi_nonlinear", ramp_periods=2, viscous_damping="on")
    visc.step(3 * Te)
    visc_t = time_fast(visc, h, a.steps, a.runs)

    # baseline from the same state, cross-checked against the fast path
    ref = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U,
                    mode="quasi_nonlinear", ramp_periods=2)
    ref.step(3 * Te)
    base = BaselineStepper(ref)
    s = ref.state.copy()
    t, th = ref.time, ref.radiation._phase
    bt = []
    for _ in range(max(1, a.runs // 2)):
        t0 = time.perf_counter()
        for _ in range(a.baseline_steps):
            s = base.step(t, th, s, h)
            t += h
            th += base.w * h
        bt.append((time.perf_counter() - t0) / a.baseline_steps)
    nb = a.baseline_steps * max(1, a.runs // 2)
    for _ in range(nb):
        ref.step(h)
    dev = float(np.max(np.abs(ref.state - s) / (np.abs(ref.state) + 1e-12)))

    f_med = statistics.median(fast)
    b_med = statistics.median(bt)
    calls = count_calls_per_stage(sim)
    print(f"fast quasi-non-linear RK4 step: median {f_med * 1e6:.1f} us "
          f"(runs: {', '.join(f'{v * 1e6:.1f}' for v in fast)} us)  goal <= 100 us")
    print(f"  (process CPU time: median {statistics.median(fast_cpu) * 1e6:.1f} us; wall "
          f"time includes other processes' load on the cores)")
    print(f"fast linear-mode RK4 step:      median {statistics.median(lin_t) * 1e6:.1f} us")
    c_med, u_med = statistics.median(checked), statistics.median(unchecked)
    print(f"validity checks: {c_med * 1e6:.1f} us per step with, {u_med * 1e6:.1f} us without: "
          f"+{(c_med - u_med) * 1e6:.1f} us ({(c_med / u_med - 1) * 100:+.0f} %)")
    print(f"quasi-non-linear with viscous_damping on: median "
          f"{statistics.median(visc_t) * 1e6:.1f} us ({statistics.median(visc_t) / f_med:.2f}x "
          f"the step without)")
    print(f"baseline (loop over sections, np.interp): median {b_med * 1e6:.0f} us per step")
    print(f"speed-up fast / baseline: {b_med / f_med:.1f}x  (goal >= 5x); baseline state "
          f"matches the fast path to {dev:.1e} (relative) after {nb} steps")
    print(f"steps per second: {1 / f_med:.0f}; real-time factor at model scale with 100 steps "
          f"per encounter period (Te = {Te:.3f} s, h = {h * 1e3:.2f} ms): "
          f"{h / f_med:.1f}x faster than real time")
    calls = [c for c in calls if c != "setprofile"]
    print(f"C-level calls per stage: {len(calls)} ({', '.join(calls)}) + 3 ufunc calls "
          f"(np.minimum, np.maximum, np.subtract with out=): {len(calls) + 3} in all, "
          f"of which numpy: one draught mat-vec, one gather (take), one small mat-vec")
    return 0


if __name__ == "__main__":
    sys.exit(main())
