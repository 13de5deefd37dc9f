"""The native FMU (CatamaranMotionsNative, C99) side by side with the pythonfmu FMU
(CatamaranMotions): one doStep, a change of forward speed, instantiation.

    python benchmarks/bench_native_fmu.py [--runs 7] [--steps 2000] [--database X.nc]

Case: the example Wigley catamaran (database of build.py, built or taken from its cache:
21 stations x 12 draughts x 40 frequencies x 24 wave numbers), Fn 0.226, w0 6.5 rad/s,
zeta0 3 cm, quasi_nonlinear, communication step chosen so that each doStep makes exactly 10
internal RK4 steps (40 sectional lookups + 1 for the outputs).  Both FMUs are driven through
fmpy's FMU2Slave (ctypes) in this process; for the native FMU also through a bare ctypes call
of fmi2DoStep (the smallest overhead a Python host can have).

* doStep          median cost of doStep(t, dt) (10 internal steps), goal <= 20 us
* speed change    cost of setReal(forward_speed) + doStep alternating between two speeds minus
                  the cost of doStep at a constant speed: the table re-preparation, goal <= 200 us
* instantiate     instantiate + setupExperiment + enter/exitInitializationMode (database read,
                  static equilibrium, tables), goal <= 50 ms; and instantiate alone

Irregular sea with memory radiation (issue 9 item 5, ported in issue 11): JONSWAP Hs 6 cm,
Tp = 2 pi / 4.5 s, 150 components, radiation_model = 'memory', quasi_nonlinear, Fn 0.226,
max_step_fraction 0.15 (the case of benchmarks/bench_irregular.py), communication step = one
internal RK4 step (4 stages + the outputs):

* sea doStep      at t = 10 and at t = 1000 peak periods (the native FMU simulated there for
                  real, doSteps of 50 s), goal <= 150 us; the pythonfmu FMU at t = 10 Tp and the
                  Python SeaSimulator.step (no FMU layer) at 10 and 1000 Tp (its clock moved
                  by get_state/set_state as in bench_irregular.py) side by side
* sea speed change  setReal(forward_speed) + doStep alternating minus doStep: the excitation
                  tables of the 150 components re-prepared in C
* ``--sea-options``  the native sea doStep (bare ctypes, t = 10 Tp) with the memory model's
                  options (validity = ignore, the default warn, viscous_damping = on,
                  hull_interaction = none, excitation_form = relative_motion), each against
                  validity = ignore measured in the same run

Every figure is the median over ``--runs`` interleaved runs of the CPU time of this process
(``time.process_time``: independent of other load on the machine); ratios pythonfmu / native
are measured in the same run.
"""
from __future__ import annotations

import argparse
import ctypes
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fmu_tools import hosts  # noqa: E402

FN, W0, ZETA0 = 0.226, 6.5, 0.03
#: the pythonfmu FMU's doStep of 10 RK4 steps quoted in issue 11 ("about 330 us today")
ISSUE_PYTHONFMU_STEP = 330e-6
#: CPU time of this process (all threads): the figures do not depend on how many other
#: processes share the cores (wall time on a loaded machine would count their time slices)
CLOCK = time.process_time


def _load_build():
    import importlib.util  # noqa: PLC0415
    spec = importlib.util.spec_from_file_location("catamaran_build_script", ROOT / "build.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class Bench:
    def __init__(self, fmu, unzipped, params):
        from fmpy import read_model_description  # noqa: PLC0415
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.unzipped = unzipped
        self.params = params

    def open(self, name="bench"):
        from fmpy.fmi2 import FMU2Slave  # noqa: PLC0415
        s = FMU2Slave(guid=self.md.guid, unzipDirectory=str(self.unzipped),
                      modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        return s

    def init(self, s):
        s.instantiate(loggingOn=False)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        hosts.set_values(s, self.vr, self.params)
        s.exitInitializationMode()
        s.t = 0.0

    def instantiate(self, s):
        t0 = CLOCK()
        s.instantiate(loggingOn=False)
        t1 = CLOCK()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([self.vr[k] for k in self.params], list(self.params.values()))
        s.exitInitializationMode()
        t2 = CLOCK()
        s.terminate()
        s.freeInstance()
        return t1 - t0, t2 - t0

    def do_step(self, s, dt, steps, raw=False):
        t = s.t
        if raw:                                    # bare ctypes: fmi2DoStep(c, t, h, 1)
            fn = s.dll.fmi2DoStep
            fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
            fn.restype = ctypes.c_int
            c = s.component
            t0 = CLOCK()
            for k in range(steps):
                if fn(c, t, dt, 1) > 1:          # fmi2Warning (a validity episode): a step
                    raise RuntimeError("fmi2DoStep failed")
                t += dt
            cost = (CLOCK() - t0) / steps
            s.t = t
            return cost
        t0 = CLOCK()
        for k in range(steps):
            s.doStep(t, dt)
            t += dt
        cost = (CLOCK() - t0) / steps
        s.t = t
        return cost

    def speed_steps(self, s, dt, steps, speeds):
        """setReal(forward_speed) + doStep, the speed alternating between ``speeds``."""
        vr = [self.vr["forward_speed"]]
        t = s.t
        t0 = CLOCK()
        for k in range(steps):
            s.setReal(vr, [speeds[k % 2]])
            s.doStep(t, dt)
            t += dt
        cost = (CLOCK() - t0) / steps
        s.t = t
        return cost


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=7)
    p.add_argument("--steps", type=int, default=2000, help="native doSteps per run")
    p.add_argument("--database", default=None)
    p.add_argument("--no-sea", action="store_true", help="skip the irregular-sea part")
    p.add_argument("--sea-options", action="store_true",
                   help="also the cost of the memory model's options in the native FMU")
    a = p.parse_args(argv)

    build = _load_build()
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import Simulator  # noqa: PLC0415
    if a.database:
        database = Path(a.database)
    else:
        database = build.build_or_reuse_database(build.DEFAULT_HULL,
                                                 build.grid_options(build.parse_args([])))
    db = load_database(database)
    U = FN * math.sqrt(db.g * db.length)
    sim = Simulator(db, wave_frequency=W0, forward_speed=U, wave_amplitude=ZETA0)
    hmax = sim.max_step_fraction * sim.encounter_period
    dt = 10 * hmax * (1 - 1e-6)                       # exactly 10 internal RK4 steps
    params = {"forward_speed": U, "wave_frequency": W0, "wave_amplitude": ZETA0}
    speeds = (U, 0.9 * U)

    with tempfile.TemporaryDirectory(prefix="bench_native_") as tmp:
        tmp = Path(tmp)
        fmus = {"python": build.build_catamaran_fmu(database, tmp / "dist"),
                "native": build.build_native_fmu(database, tmp / "dist")}
        benches = {k: Bench(f, hosts.extract_fmu(f, tmp / k), params) for k, f in fmus.items()}
        steps = {"native": a.steps, "python": max(50, a.steps // 20)}
        res = {k: {"step": [], "speed": [], "const": [], "inst": [], "inst_only": []}
               for k in fmus}
        res["native"]["raw"] = []
        print(f"database {database.name}: {db.x.size} stations x {db.draught.size} draughts x "
              f"{db.omega.size} frequencies x {db.wavenumber.size} wave numbers; Fn {FN}, w0 "
              f"{W0} rad/s, zeta0 {ZETA0} m, dt = {dt:.5g} s = 10 internal RK4 steps; "
              f"{a.runs} runs", flush=True)
        for run in range(a.runs):
            for k, b in benches.items():
                n = steps[k]
                s = b.open()
                b.init(s)
                res[k]["step"].append(b.do_step(s, dt, n))
                if k == "native":
                    res[k]["raw"].append(b.do_step(s, dt, n, raw=True))
                res[k]["const"].append(b.speed_steps(s, dt, n // 4, speeds[:1] * 2))
                res[k]["speed"].append(b.speed_steps(s, dt, n // 4, speeds))
                s.terminate()
                s.freeInstance()
                inst_only, inst = b.instantiate(b.open(f"i{run}"))
                res[k]["inst"].append(inst)
                res[k]["inst_only"].append(inst_only)
            print(f"  run {run + 1}/{a.runs} done", flush=True)

    med = {k: {m: statistics.median(v) for m, v in r.items()} for k, r in res.items()}
    for k in med:
        med[k]["change"] = max(med[k]["speed"] - med[k]["const"], 0.0)
    py, na = med["python"], med["native"]
    rows = [
        ("doStep, 10 internal RK4 steps (fmpy)", "step", 1e6, "us", 20.0),
        ("change of forward speed (setReal + doStep - doStep)", "change", 1e6, "us", 200.0),
        ("instantiate + initialise", "inst", 1e3, "ms", 50.0),
        ("instantiate alone", "inst_only", 1e3, "ms", None),
    ]
    print(f"\n{'':54s} {'pythonfmu':>12s} {'native':>12s} {'ratio':>8s} {'goal':>10s}")
    for label, key, f, unit, goal in rows:
        g = f"<= {goal:g} {unit}" if goal else ""
        ok = "" if goal is None else ("  ok" if na[key] * f <= goal else "  MISSED")
        print(f"{label:54s} {py[key] * f:9.1f} {unit:2s} {na[key] * f:9.2f} {unit:2s} "
              f"{py[key] / na[key]:7.0f}x {g:>10s}{ok}")
    print(f"{'doStep, bare ctypes fmi2DoStep (native)':54s} {'':12s} "
          f"{na['raw'] * 1e6:9.2f} us")
    print(f"\nreal-time factor of the native FMU at this step: {dt / na['step']:.0f}")
    # the machine's load changes both FMUs' figures alike (the ratio is stable): the native
    # doStep at the machine speed where the pythonfmu doStep takes the issue's 330 us
    print(f"native doStep scaled to a pythonfmu doStep of {ISSUE_PYTHONFMU_STEP * 1e6:.0f} us "
          f"(the issue's figure): {na['step'] * ISSUE_PYTHONFMU_STEP / py['step'] * 1e6:.1f} us")
    if not a.no_sea:
        sea_benchmark(build, database, db, U, a.runs, a.steps)
    if a.sea_options:
        sea_options_benchmark(build, database, db, U, a.runs, a.steps)
    return 0


def sea_benchmark(build, database, db, U, runs, steps):
    """One QNL RK4 step in an irregular sea with memory radiation, at t = 10 and 1000 Tp, and a
    change of forward speed (module docstring)."""
    from fmu_src.sea_simulator import SeaSimulator  # noqa: PLC0415
    tp = 2 * math.pi / 4.5
    sea = {"sea_state": "jonswap", "significant_wave_height": 0.06, "peak_period": tp,
           "wave_components": 150, "max_step_fraction": 0.15, "ramp_periods": 2.0}
    sim = SeaSimulator(db, forward_speed=U, mode="quasi_nonlinear", **sea)
    h = sim.radiation._hmax * (1 - 1e-6)                        # exactly one internal RK4 step
    params = dict(sea, radiation_model="memory", forward_speed=U)
    speeds = (U, 0.9 * U)
    res = {k: [] for k in ("n10", "n1000", "raw10", "raw1000", "nconst", "nspeed", "p10",
                           "pconst", "pspeed", "s10", "s1000")}
    with tempfile.TemporaryDirectory(prefix="bench_native_sea_") as tmp:
        tmp = Path(tmp)
        fmus = {"python": build.build_catamaran_fmu(database, tmp / "dist"),
                "native": build.build_native_fmu(database, tmp / "dist")}
        b = {k: Bench(f, hosts.extract_fmu(f, tmp / k), params) for k, f in fmus.items()}
        print(f"\nirregular sea: JONSWAP Hs 0.06 m, Tp {tp:.4g} s, 150 components, memory "
              f"radiation ({sim.radiation.memory_state.shape[0]} stations x "
              f"{sim.radiation.memory_state.shape[1]} "
              f"states, {sim.radiation._Y.size} per pole in Python), QNL, Fn "
              f"{FN}; doStep = one RK4 step of {h:.4g} s; {runs} runs", flush=True)
        nat = b["native"].open("sea")
        b["native"].init(nat)
        while nat.t < 10 * tp:                        # t = 10 Tp
            nat.doStep(nat.t, h)
            nat.t += h
        at10 = nat.getFMUstate()
        t10 = nat.t
        t0 = CLOCK()
        while nat.t < 1000 * tp:                       # simulated to t = 1000 Tp
            dt = min(50.0, 1000 * tp - nat.t) + h
            nat.doStep(nat.t, dt)
            nat.t += dt
        to_1000 = CLOCK() - t0
        at1000, t1000 = nat.getFMUstate(), nat.t
        pyf = b["python"].open("sea_py")
        b["python"].init(pyf)
        while pyf.t < 10 * tp:
            pyf.doStep(pyf.t, h)
            pyf.t += h
        while sim.time < 10 * tp:
            sim.step(h)
        s10 = sim.get_state()
        s1000 = dict(s10, time=s10["time"] + 990 * tp)
        n_py = max(20, steps // 40)
        for run in range(runs):
            for key, state, t in (("10", at10, t10), ("1000", at1000, t1000)):
                nat.setFMUstate(state)
                nat.t = t
                res["n" + key].append(b["native"].do_step(nat, h, steps))
                nat.setFMUstate(state)
                nat.t = t
                res["raw" + key].append(b["native"].do_step(nat, h, steps, raw=True))
            nat.setFMUstate(at10)
            nat.t = t10
            res["nconst"].append(b["native"].speed_steps(nat, h, steps // 4, speeds[:1] * 2))
            res["nspeed"].append(b["native"].speed_steps(nat, h, steps // 4, speeds))
            res["p10"].append(b["python"].do_step(pyf, h, n_py))
            res["pconst"].append(b["python"].speed_steps(pyf, h, n_py, speeds[:1] * 2))
            res["pspeed"].append(b["python"].speed_steps(pyf, h, n_py, speeds))
            for key, state in (("10", s10), ("1000", s1000)):
                sim.set_state(state)
                t0 = CLOCK()
                for _ in range(n_py):
                    sim.step(h)
                res["s" + key].append((CLOCK() - t0) / n_py)
            print(f"  run {run + 1}/{runs} done", flush=True)
        for s, st in ((nat, (at10, at1000)), (pyf, ())):
            for x in st:
                s.freeFMUstate(x)
            s.terminate()
            s.freeInstance()
    m = {k: statistics.median(v) * 1e6 for k, v in res.items()}
    n_change = max(m["nspeed"] - m["nconst"], 0.0)
    p_change = max(m["pspeed"] - m["pconst"], 0.0)
    print(f"native FMU simulated from 10 Tp to 1000 Tp ({t1000 - t10:.0f} s, "
          f"{(t1000 - t10) / h:.0f} RK4 steps) in {to_1000:.2f} s CPU")
    print(f"\n{'':58s} {'Python':>11s} {'native':>10s} {'ratio':>7s}  goal")
    rows = (("doStep = 1 QNL RK4 step, t = 10 Tp (fmpy; Python: pythonfmu)", m["p10"],
             m["n10"], "<= 150 us"),
            ("doStep = 1 QNL RK4 step, t = 1000 Tp (fmpy)", None, m["n1000"], "<= 150 us"),
            ("  bare ctypes fmi2DoStep, t = 10 Tp", None, m["raw10"], ""),
            ("  bare ctypes fmi2DoStep, t = 1000 Tp", None, m["raw1000"], ""),
            ("SeaSimulator.step (Python, no FMU), t = 10 Tp", m["s10"], None, ""),
            ("SeaSimulator.step (Python, no FMU), t = 1000 Tp", m["s1000"], None, ""),
            ("change of forward speed, 150 components", p_change, n_change, ""))
    for label, pv, nv, goal in rows:
        ps = f"{pv:8.1f} us" if pv is not None else " " * 11
        ns = f"{nv:7.2f} us" if nv is not None else " " * 10
        ratio = f"{pv / nv:6.0f}x" if pv is not None and nv else " " * 7
        print(f"{label:58s} {ps} {ns} {ratio}  {goal}")
    print(f"native t = 1000 Tp / t = 10 Tp: {m['n1000'] / m['n10']:.3f}; Python SeaSimulator "
          f"step / native doStep at 10 Tp: {m['s10'] / m['n10']:.0f}x")


def sea_options_benchmark(build, database, db, U, runs, steps):
    """The native sea doStep with the memory model's options (module docstring)."""
    from fmu_src.sea_simulator import SeaSimulator  # noqa: PLC0415
    tp = 2 * math.pi / 4.5
    sea = {"sea_state": "jonswap", "significant_wave_height": 0.06, "peak_period": tp,
           "wave_components": 150, "max_step_fraction": 0.15, "ramp_periods": 2.0}
    h = SeaSimulator(db, forward_speed=U, **sea).radiation._hmax * (1 - 1e-6)  # one RK4 step
    cases = {"validity ignore": {"validity": "ignore"}, "validity warn (default)": {},
             "viscous_damping on": {"validity": "ignore", "viscous_damping": "on"},
             "hull_interaction none": {"validity": "ignore", "hull_interaction": "none"},
             "excitation_form relative_motion": {"validity": "ignore",
                                                 "excitation_form": "relative_motion"}}
    res = {k: [] for k in cases}
    with tempfile.TemporaryDirectory(prefix="bench_native_opt_") as tmp:
        tmp = Path(tmp)
        fmu = build.build_native_fmu(database, tmp / "dist")
        unz = hosts.extract_fmu(fmu, tmp / "native")
        inst = {}
        for k, opt in cases.items():
            b = Bench(fmu, unz, dict(sea, radiation_model="memory", forward_speed=U, **opt))
            s = b.open(k.replace(" ", "_"))
            b.init(s)
            while s.t < 10 * tp:
                s.doStep(s.t, h)
                s.t += h
            inst[k] = (b, s, s.getFMUstate(), s.t)
        print(f"\nnative sea doStep with the memory model's options (JONSWAP, 150 components, "
              f"QNL, Fn {FN}, t = 10 Tp, bare ctypes); {runs} runs", flush=True)
        for _ in range(runs):
            for k, (b, s, state, t) in inst.items():
                s.setFMUstate(state)
                s.t = t
                try:
                    res[k].append(b.do_step(s, h, steps, raw=True))
                except RuntimeError as exc:
                    raise RuntimeError(f"{k}: {exc} at t = {s.t}") from None
        for b, s, state, _ in inst.values():
            s.freeFMUstate(state)
            s.terminate()
            s.freeInstance()
    m = {k: statistics.median(v) * 1e6 for k, v in res.items()}
    base = m["validity ignore"]
    for k, v in m.items():
        print(f"  {k:34s} {v:8.1f} us  x {v / base:.3f}")


if __name__ == "__main__":
    sys.exit(main())
