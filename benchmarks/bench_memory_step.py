"""The memory model's internal RK4 step against its accuracy (issue 21, "choose the internal step
of the memory model from its accuracy"): for JONSWAP seas on the shipped database, the error of
the heave and pitch time series at a given internal step h against the same run with h/4 (max
abs and sigma of the difference, in % of the record's sigma), the cost of one RK4 step and of
the run: the rule before (classical RK4, "before"), the exponential memory integrator at that
step ("expo"), the rule of fmu_src/step_rule.py ("rule", exponential) and given steps.

    python benchmarks/bench_memory_step.py [DATABASE.nc] [--duration T] [--h 0.03,0.039]
        [--fraction 0.15] [--cases 1.4@0.226,...] [--cost] [--native BEFORE.fmu AFTER.fmu]

Without a database the one `python build.py` cached (.cache/databases/, the newest) is used.
The internal step is set by overriding MemoryRadiation._hmax after construction, the communication
step equals h (one sub-step) for the run and h for the reference (four sub-steps of h/4), so
both records are sampled at the same times.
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

from fmu_src.database import load_database  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402


def shipped_database():
    files = sorted((ROOT / ".cache" / "databases").glob("*.nc"), key=lambda p: p.stat().st_mtime)
    if not files:
        raise SystemExit("no database: run python build.py first")
    return load_database(files[-1])


def step_before(sim):
    """The rule before issue 21 (classical RK4 on every state): max_step_fraction 2 pi /
    max(the highest omega_e of the forced components, |p|max / 2)."""
    rad = sim.radiation
    wmax = max(float(rad.we[rad._forced].max(initial=0.0)), float(np.abs(rad._poles).max()) / 2)
    return sim.params["max_step_fraction"] * 2.0 * math.pi / wmax


def run(db, h, sub, duration, exponential=True, **kw):
    """(heave, pitch records at t = h, 2h, ..., CPU seconds) with internal step h/sub."""
    sim = SeaSimulator(db, **kw)
    sim.radiation.exponential_memory = exponential
    sim.radiation._hmax = h / sub * (1 + 1e-12)
    n = int(round(duration / h))
    out = np.empty((n, 2))
    t0 = time.process_time()
    for i in range(n):
        sim.step(h)
        out[i] = sim._y[0], sim._y[1]
    return out, time.process_time() - t0, sim


def error(a, ref):
    """(max abs, sigma) of a - ref in % of ref's sigma, per column (heave, pitch)."""
    d = a - ref
    s = ref.std(axis=0)
    return 100 * np.abs(d).max(axis=0) / s, 100 * d.std(axis=0) / s


def step_cost(db, runs=7, steps=200):
    """Median cost [us] of one RK4 step (QNL, Tp 1.4 s, Fn 0.226, h 0.02 s: stable for both)
    with the exponential and with the classical RK4 on the memory states, alternating runs."""
    kw = dict(sea_state="jonswap", significant_wave_height=0.02, peak_period=1.4, wave_seed=1,
              wave_components=150, ramp_periods=3.0, max_step_fraction=0.15,
              forward_speed=0.226 * math.sqrt(db.g * db.length))
    sims = {}
    for expo in (True, False):
        sims[expo] = SeaSimulator(db, **kw)
        sims[expo].radiation.exponential_memory = expo
        sims[expo].radiation._hmax = 0.02 * (1 + 1e-12)
        for _ in range(50):
            sims[expo].step(0.02)
    t = {True: [], False: []}
    for _ in range(runs):
        for expo in (True, False):
            t0 = time.perf_counter()
            for _ in range(steps):
                sims[expo].step(0.02)
            t[expo].append((time.perf_counter() - t0) / steps * 1e6)
    return statistics.median(t[True]), statistics.median(t[False])


def native_step_cost(fmus, db, runs=7, steps=2000):
    """Median CPU cost [us] of one native doStep of 0.01 s (one internal RK4 step in both: the
    step is below either rule's h_max) of each given CatamaranMotionsNative FMU (e.g. one built
    before this change and one after), JONSWAP Tp 1.4 s, QNL, memory radiation, Fn 0.226,
    alternating runs: the cost of the exponential RK4 of the memory states in C."""
    import tempfile  # noqa: PLC0415
    from fmpy import read_model_description  # noqa: PLC0415
    from fmpy.fmi2 import FMU2Slave  # noqa: PLC0415
    from fmu_tools import hosts  # noqa: PLC0415
    params = {"sea_state": "jonswap", "significant_wave_height": 0.02, "peak_period": 1.4,
              "wave_components": 150, "max_step_fraction": 0.15, "ramp_periods": 3.0,
              "radiation_model": "memory", "forward_speed": 0.226 * math.sqrt(db.g * db.length)}
    dt = 0.01
    res, slaves = {}, {}
    with tempfile.TemporaryDirectory(prefix="bench_memory_step_") as tmp:
        for i, f in enumerate(fmus):
            md = read_model_description(str(f))
            vr = {v.name: v.valueReference for v in md.modelVariables}
            s = FMU2Slave(guid=md.guid, unzipDirectory=str(hosts.extract_fmu(f, Path(tmp) / str(i))),
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"b{i}")
            s.instantiate(loggingOn=False)
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            hosts.set_values(s, vr, params)
            s.exitInitializationMode()
            s.t = 0.0
            for _ in range(500):
                s.doStep(s.t, dt)
                s.t += dt
            slaves[f], res[f] = s, []
        for _ in range(runs):
            for f, s in slaves.items():
                t0 = time.process_time()
                for _ in range(steps):
                    s.doStep(s.t, dt)
                    s.t += dt
                res[f].append((time.process_time() - t0) / steps * 1e6)
        for s in slaves.values():
            s.terminate()
            s.freeInstance()
    return {f: statistics.median(v) for f, v in res.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("database", nargs="?")
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--h", default="", help="comma-separated internal steps to try [s]")
    ap.add_argument("--cases", default="", help="Tp@Fn,... (default: Tp 1.4 s and the heave "
                    "resonance's 0.846 s at Fn 0 and 0.226, 1.833 s at Fn 0.677)")
    ap.add_argument("--native", nargs="+", default=None, metavar="FMU",
                    help="native FMUs to time (the first is the baseline of the ratios)")
    ap.add_argument("--cost", action="store_true", help="only the step cost, both integrators")
    ap.add_argument("--fraction", type=float, default=0.15, help="max_step_fraction")
    args = ap.parse_args(argv)
    db = load_database(args.database) if args.database else shipped_database()
    warnings.simplefilter("ignore")
    vs = math.sqrt(db.g * db.length)
    cases = [(1.4, 0.0), (1.4, 0.226), (0.846, 0.0), (0.846, 0.226), (1.833, 0.677)]
    if args.cases:
        cases = [tuple(float(v) for v in c.split("@")) for c in args.cases.split(",")]
    extra = [float(v) for v in args.h.split(",") if v]
    if args.native:
        c = native_step_cost(args.native, db)
        base = c[args.native[0]]
        for f, v in c.items():
            print(f"native doStep (one RK4 step, median CPU): {v:7.2f} us  ratio {v / base:.3f}"
                  f"  {f}")
        return
    if args.cost:
        e, c = step_cost(db)
        print(f"one QNL RK4 step (medians, alternating): exponential {e:.1f} us, classical "
              f"{c:.1f} us, ratio {e / c:.3f}")
        return
    print(f"database {db.omega.size} omega to {db.omega[-1]:.1f} rad/s; run {args.duration} s; "
          f"max_step_fraction {args.fraction}; "
          "error vs h/4 in % of sigma (max abs / sigma), heave | pitch")
    print(f"{'Tp':>6} {'Fn':>6} {'mode':>6} {'rule':>10} {'h [s]':>8} {'heave max':>9} "
          f"{'sigma':>7} {'pitch max':>9} {'sigma':>7} {'us/RK4':>8} {'run s':>7}")
    for tp, fn in cases:
        for mode in ("quasi_nonlinear", "linear"):
            kw = dict(sea_state="jonswap", significant_wave_height=0.02, peak_period=tp,
                      wave_seed=1, wave_components=150, mode=mode, ramp_periods=3.0,
                      max_step_fraction=args.fraction, forward_speed=fn * vs)
            sim0 = SeaSimulator(db, **kw)
            rules = ([("before", step_before(sim0), False), ("expo", step_before(sim0), True),
                      ("rule", sim0.radiation._hmax, True)] + [("given", h, True) for h in extra])
            for name, h, expo in rules:
                try:
                    a, ca, _ = run(db, h, 1, args.duration, expo, **kw)
                    ref, _, _ = run(db, h, 4, args.duration, expo, **kw)
                except Exception as exc:          # noqa: BLE001  (an unstable step)
                    print(f"{tp:6.3f} {fn:6.3f} {mode[:6]:>6} {name:>10} {h:8.4f}  failed: "
                          f"{str(exc)[:60]}")
                    continue
                mx, sd = error(a, ref)
                us = ca / len(a) * 1e6
                print(f"{tp:6.3f} {fn:6.3f} {mode[:6]:>6} {name:>10} {h:8.4f} {mx[0]:9.3f} "
                      f"{sd[0]:7.3f} {mx[1]:9.3f} {sd[1]:7.3f} {us:8.1f} {ca:7.2f}", flush=True)


if __name__ == "__main__":
    main()
