"""Cost of one quasi-non-linear RK4 step of the Python SeaSimulator (issue 21 goal 2: <= 80 us;
150-component JONSWAP, memory radiation, Fn 0.226, the shipped Wigley example database), against
the same step of an older revision of fmu_src/ in the same run (interleaved rounds, medians), the
regular-wave step of the frequency-model Simulator (fmu_src.model, the paper's model) as the
machine's yardstick (30-34 us on the quiet machine, docs/time_domain.md 13.7), and the split of the current code (line-level timers around the stage's equation groups).

    python benchmarks/bench_sea_step.py [--before REV] [--steps N] [--runs R] [--rounds K]
        [--no-split]

``--before REV`` (a git revision, e.g. integ): its fmu_src/ is exported to a temporary directory
as the package ``fmu_src_before`` and timed alongside (bit-identity of the two runs is checked
too); ``--before-database PATH``: it steps that database instead (a database or memory-fit
change: the revision's own build.py database); ``--mode linear``: the linear step.  Without a
database argument the newest one ``python build.py`` cached is used.
"""
from __future__ import annotations

import argparse
import importlib
import math
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
import warnings
from collections import defaultdict
from io import BytesIO
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def shipped_database_path():
    files = sorted((ROOT / ".cache" / "databases").glob("*.nc"), key=lambda p: p.stat().st_mtime)
    if not files:
        raise SystemExit("no database: run python build.py first")
    return files[-1]


def package_at(rev, tmp):
    """The module fmu_src_before.sea_simulator of revision ``rev`` (exported into tmp)."""
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "fmu_src"], check=True,
                          capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(tmp, filter="data")
    Path(tmp, "fmu_src").rename(Path(tmp, "fmu_src_before"))
    sys.path.insert(0, str(tmp))
    return importlib.import_module("fmu_src_before.sea_simulator")


CASE = dict(sea_state="jonswap", significant_wave_height=0.06, peak_period=2 * math.pi / 4.5,
            wave_components=150, mode="quasi_nonlinear", max_step_fraction=0.15,
            ramp_periods=2)


def strategy(sim):
    """The radiation strategy of ``sim`` (issue 19: ``sim.radiation``; older trees: sim)."""
    return getattr(sim, "radiation", sim)


def make(module, path):
    db = module.load_database(path)
    sim = module.SeaSimulator(db, forward_speed=0.226 * math.sqrt(db.g * db.length), **CASE)
    tp = CASE["peak_period"]
    h = strategy(sim)._hmax
    while sim.time < 10 * tp:
        sim.step(h)
    return sim, h, sim.get_state()


def per_step(sim, h, state, n, runs):
    """Median over ``runs`` of the mean CPU time of n steps of h from ``state`` [us] (CPU time:
    the machine is shared)."""
    out = []
    for _ in range(runs):
        sim.set_state(state)
        t0 = time.process_time()
        for _ in range(n):
            sim.step(h)
        out.append((time.process_time() - t0) / n * 1e6)
    return statistics.median(out)


def split(sim, h, state, n):
    """Cost per step [us] of the stage's equation groups (MemoryRadiation._stage_fused, before
    issue 21 item 2 _rhs_fast with the memory-state derivatives; timed
    group by group with CPU-time timers around its own calls) and of the rest of the step."""
    T = defaultdict(int)
    pc = time.thread_time_ns     # CPU time of this thread (the machine is shared)
    rad = strategy(sim)
    orig = {name: getattr(rad, name) for name in
            ("_time_terms", "_station_rows", "_hydrostatic_terms")}

    def timed(name, label):
        f = orig[name]

        def g(*a):
            t0 = pc()
            r = f(*a)
            T[label] += pc() - t0
            return r
        return g
    name = "_stage_fused" if hasattr(rad, "_stage_fused") else "_rhs_fast"   # older trees
    fused = getattr(rad, name)
    rad._time_terms = timed("_time_terms", "wave phases + elevations (2 new times per step)")
    rad._station_rows = timed("_station_rows", "station rows: gather + wave product")
    rad._hydrostatic_terms = timed("_hydrostatic_terms", "hydrostatics")

    def stage(*a):
        t0 = pc()
        r = fused(*a)
        T["stage total"] += pc() - t0
        return r
    setattr(rad, name, stage)
    sim.set_state(state)
    t0 = pc()
    for _ in range(n):
        sim.step(h)
    total = (pc() - t0) / n / 1e3
    for k in list(orig) + [name]:
        delattr(rad, k)
    out = {k: v / n / 1e3 for k, v in T.items()}
    inner = sum(v for k, v in out.items() if k != "stage total")
    out["stage: level index, memory force, a_inf sums, 2x2 solve"] = out.pop("stage total") - inner
    out["step: RK4, exponential RK4 of the memory states, checks"] = total - inner - out[
        "stage: level index, memory force, a_inf sums, 2x2 solve"]
    return total, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("database", nargs="?")
    ap.add_argument("--before", help="git revision whose fmu_src/ is timed alongside")
    ap.add_argument("--before-database", help="the database the --before revision steps "
                    "(default: the same as the current code; a database or fit change: that "
                    "revision's own build.py database)")
    ap.add_argument("--mode", default=CASE["mode"], choices=("quasi_nonlinear", "linear"))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--no-split", action="store_true")
    a = ap.parse_args()
    warnings.simplefilter("ignore")      # validity = 'warn' (the FMU default) stays on
    path = a.database or shipped_database_path()
    CASE["mode"] = a.mode
    import fmu_src.sea_simulator as now
    sims = {"after": make(now, path)}
    tmp = tempfile.TemporaryDirectory()
    if a.before:
        sims["before"] = make(package_at(a.before, tmp.name), a.before_database or path)
        print(f"internal step: before {sims['before'][1]:.4f} s, after {sims['after'][1]:.4f} s")
        s0, s1 = sims["after"][0], sims["before"][0]
        X0, X1 = strategy(s0).memory_state, strategy(s1).memory_state   # per station, both layouts
        if a.before_database or X0.shape != X1.shape:     # another database or fit
            print(f"memory states: before {X1.shape}, after {X0.shape} (not compared)")
        else:
            same = s0._y == s1._y and np.array_equal(X0, X1)
            dy = max(abs(p - q) / max(abs(q), 1e-300) for p, q in zip(s0._y, s1._y))
            dX = np.abs(X0 - X1).max() / np.abs(X1).max()
            print(f"state after 10 Tp: {'bit-identical' if same else 'different'} (largest "
                  f"relative change: rigid-body state {dy:.3g}, memory states {dX:.3g})")
    sim, h, st = sims["after"]
    rad = strategy(sim)
    print(f"{path.name if hasattr(path, 'name') else path}: {rad.x.size} stations x "
          f"{sim.hull.levels.size} levels, {rad.we.size} components, memory states "
          f"{getattr(rad, '_Y', getattr(rad, '_X', None)).shape}, internal step {h:.4f} s")
    from fmu_src.model import Simulator
    base = Simulator(sim.db, wave_amplitude=0.03, wave_frequency=4.5,
                         forward_speed=sim.forward_speed, mode="quasi_nonlinear")
    sims["regular"] = (base, base.max_step_fraction * base.encounter_period, base.get_state())
    cost = defaultdict(list)
    for _ in range(a.rounds):             # interleaved: machine noise hits all alike
        for k, (s, hk, stk) in sims.items():
            cost[k].append(per_step(s, hk, stk, a.steps, a.runs))
    for k, v in cost.items():
        label = "QNL" if k == "regular" or CASE["mode"] == "quasi_nonlinear" else "linear"
        print(f"{k:7s}: one {label} RK4 step {statistics.median(v):7.1f} us (median of {a.rounds} "
              f"rounds; min {min(v):.1f})" + ("" if k == "regular" else
              f", {statistics.median(x / b for x, b in zip(v, cost['regular'])):.2f} x the "
              f"regular-wave frequency-model step"))
    if a.before:
        r = statistics.median(b / x for b, x in zip(cost["before"], cost["after"]))
        print(f"before / after: {r:.2f} (median of the interleaved ratios)")
    if not a.no_split:
        for k in ("before", "after"):
            if k not in sims:
                continue
            s, hk, stk = sims[k]
            total, parts = split(s, hk, stk, a.steps * a.runs)
            print(f"split of one step ({k}; timers on, CPU time: {total:.1f} us per step):")
            for name, v in parts.items():
                print(f"  {name:58s} {v:7.1f} us  ({100 * v / total:4.1f} %)")


if __name__ == "__main__":
    main()
