"""Cost of one co-simulation step through the FMU (fmpy) against the direct Python API, and the
real-time factor of the FMU at model scale.

    python benchmarks/bench_fmu.py [--runs 7] [--steps 300] [--database X.nc]

Case: the example Wigley catamaran (database of build.py, built or taken from its cache),
Fn 0.226, w0 6.5 rad/s, zeta0 3 cm, quasi_nonlinear (and linear), internal RK4 step
max_step_fraction * Te, communication step chosen so that each doStep makes exactly
``--substeps`` (10) internal steps.  Per communication step:

* direct      Simulator.set_external_force + step(dt) + outputs()   (the direct Python API)
* physics     Simulator.step(dt) alone
* slave       the slave object in Python: set_real(inputs) + do_step + get_real(all outputs)
              (GuardedSlave checks, rollback snapshot, output copy; no C layer)
* fmpy        FMU2Slave.setReal(inputs) + doStep + getReal(all Real outputs): what a host pays
              (ctypes, status shim, pythonfmu's C++ runtime, the slave)

Overhead = (fmpy - direct) / direct, and (fmpy - physics) / physics.  Each figure is the median
over ``--runs`` interleaved runs of ``--steps`` steps.  Real-time factor: simulated time / wall
time of fmpy's simulate_fmu over 20 s with the DefaultExperiment step (0.01 s) and with the
10-sub-step communication step.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

FN, W0, ZETA0 = 0.226, 6.5, 0.03


def _load_build():
    import importlib.util  # noqa: PLC0415
    spec = importlib.util.spec_from_file_location("catamaran_build_script", ROOT / "build.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def per_step_times(fmu, unzipped, db, params, dt, steps, runs):
    from fmpy import read_model_description  # noqa: PLC0415
    from fmpy.fmi2 import FMU2Slave  # noqa: PLC0415

    from fmu_src.catamaran_slave import REAL_OUTPUTS, CatamaranMotions  # noqa: PLC0415
    from fmu_src.model import Simulator  # noqa: PLC0415

    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    in_vrs = [vr["heave_force_external"], vr["pitch_moment_external"]]
    out_vrs = [vr[n] for n in REAL_OUTPUTS]
    sim_kw = {k: v for k, v in params.items()}

    def direct():
        sim = Simulator(db, **sim_kw)
        t0 = time.perf_counter()
        for k in range(steps):
            sim.set_external_force(0.1 * k, 0.0)
            sim.step(dt)
            sim.outputs()
        return (time.perf_counter() - t0) / steps

    def physics():
        sim = Simulator(db, **sim_kw)
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step(dt)
        return (time.perf_counter() - t0) / steps

    def slave():
        s = CatamaranMotions(instance_name="bench", resources=str(unzipped / "resources"))
        s.setup_experiment(0.0)
        s.enter_initialization_mode()
        s.set_real([vr[k] for k in ("forward_speed", "wave_frequency", "wave_amplitude")],
                   [params["forward_speed"], params["wave_frequency"],
                    params["wave_amplitude"]])
        s.set_string([vr["mode"]], [params["mode"]])
        s.exit_initialization_mode()
        t = 0.0
        t0 = time.perf_counter()
        for k in range(steps):
            s.set_real(in_vrs, [0.1 * k, 0.0])
            s.do_step(t, dt)
            s.get_real(out_vrs)
            t += dt
        return (time.perf_counter() - t0) / steps

    inside = [0.0]

    def timed(method):
        def wrapper(self, *args):
            t0 = time.perf_counter()
            try:
                return method(self, *args)
            finally:
                inside[0] += time.perf_counter() - t0
        return wrapper

    def through_fmpy():
        """Also returns the time spent in the Simulator inside the FMU during the same loop
        (the FMU runs in this process and imports this fmu_src: its Simulator methods are
        wrapped with timers), so that overhead = total - physics is measured in one run."""
        originals = {m: getattr(Simulator, m) for m in ("step", "outputs",
                                                         "set_external_force")}
        s = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
        s.instantiate(loggingOn=False)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr[k] for k in ("forward_speed", "wave_frequency", "wave_amplitude")],
                  [params["forward_speed"], params["wave_frequency"], params["wave_amplitude"]])
        s.setString([vr["mode"]], [params["mode"]])
        s.exitInitializationMode()
        t = 0.0
        inside[0] = 0.0
        for name, method in originals.items():
            setattr(Simulator, name, timed(method))
        try:
            t0 = time.perf_counter()
            for k in range(steps):
                s.setReal(in_vrs, [0.1 * k, 0.0])
                s.doStep(t, dt)
                s.getReal(out_vrs)
                t += dt
            cost = (time.perf_counter() - t0) / steps
        finally:
            for name, method in originals.items():
                setattr(Simulator, name, method)
        s.terminate()
        s.freeInstance()
        return cost, inside[0] / steps

    results = {"direct": [], "physics": [], "slave": [], "fmpy": [], "fmpy_inside": [],
               "fmpy_overhead": [], "fmpy_ratio": []}
    for _ in range(runs):                       # interleaved: the same machine load for all
        results["direct"].append(direct())
        results["physics"].append(physics())
        results["slave"].append(slave())
        total, phys = through_fmpy()
        results["fmpy"].append(total)
        results["fmpy_inside"].append(phys)
        results["fmpy_overhead"].append(total - phys)
        results["fmpy_ratio"].append((total - phys) / phys)
    return {k: statistics.median(v) for k, v in results.items()}


def real_time_factor(fmu, params, step, duration=20.0, runs=3):
    from fmpy import simulate_fmu  # noqa: PLC0415
    walls = []
    for _ in range(runs):
        t0 = time.perf_counter()
        simulate_fmu(str(fmu), stop_time=duration, output_interval=step, start_values=params)
        walls.append(time.perf_counter() - t0)
    return duration / statistics.median(walls)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=7)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--substeps", type=int, default=10, help="internal steps per doStep")
    p.add_argument("--database", default=None, help="database (default: build.py's cache)")
    a = p.parse_args(argv)

    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import Simulator  # noqa: PLC0415
    from fmu_tools.hosts import extract_fmu  # noqa: PLC0415

    build = _load_build()
    if a.database:
        database = Path(a.database)
    else:
        database = build.build_or_reuse_database(
            build.DEFAULT_HULL, build.grid_options(build.parse_args([])))
    db = load_database(database)
    U = FN * math.sqrt(db.g * db.length)
    with tempfile.TemporaryDirectory(prefix="bench_fmu_") as tmp:
        tmp = Path(tmp)
        fmu = build.build_catamaran_fmu(database, tmp / "dist")
        unzipped = extract_fmu(fmu, tmp / "unzipped")
        print(f"FMU {fmu.name}: {db.hull_name}, {db.x.size} stations, Fn {FN} "
              f"(U = {U:.3f} m/s), w0 = {W0} rad/s, zeta0 = {ZETA0} m; median of {a.runs} runs "
              f"x {a.steps} steps")
        print(f"{'mode':16s} {'dt [ms]':>8s} {'sub':>4s} {'physics':>9s} {'direct':>9s} "
              f"{'slave':>9s} {'fmpy':>9s}  {'fmpy-direct':>12s} {'fmpy-physics':>13s}"
              f"  {'in-run overhead':>16s}")
        summary = {}
        for mode in ("quasi_nonlinear", "linear"):
            params = {"forward_speed": U, "wave_frequency": W0, "wave_amplitude": ZETA0,
                      "mode": mode}
            sim = Simulator(db, **params)
            hmax = sim.max_step_fraction * sim.encounter_period
            dt = (a.substeps - 0.01) * hmax          # exactly `substeps` RK4 steps per doStep
            assert math.ceil(dt / hmax - 1e-9) == a.substeps
            r = per_step_times(fmu, unzipped, db, params, dt, a.steps, a.runs)
            over_direct = (r["fmpy"] - r["direct"]) / r["direct"]
            over_physics = (r["fmpy"] - r["physics"]) / r["physics"]
            summary[mode] = (r, over_direct, over_physics, dt)
            us = {k: v * 1e6 for k, v in r.items()}
            print(f"{mode:16s} {dt * 1e3:8.3f} {a.substeps:4d} {us['physics']:7.0f}us "
                  f"{us['direct']:7.0f}us {us['slave']:7.0f}us {us['fmpy']:7.0f}us  "
                  f"{over_direct:+11.1%} {over_physics:+12.1%}  "
                  f"{us['fmpy_overhead']:6.0f}us {r['fmpy_ratio']:6.1%}")
        print("\nFMI overhead per doStep, measured inside the fmpy run (host call time minus the "
              "time spent in Simulator.set_external_force/step/outputs in the same calls):\n  "
              + "\n  ".join(f"{m}: {s[0]['fmpy_overhead'] * 1e6:.0f} us = "
                             f"{s[0]['fmpy_ratio']:.1%} of the step's physics "
                             f"({s[0]['fmpy_inside'] * 1e6:.0f} us)"
                             for m, s in summary.items())
              + f"\n  (goal <= 20 % at {a.substeps} internal steps per communication step; "
                "columns fmpy-direct / fmpy-physics compare separate runs and carry the "
                "machine's noise)")
        params = {"forward_speed": U, "wave_frequency": W0, "wave_amplitude": ZETA0,
                  "mode": "quasi_nonlinear"}
        rtf_default = real_time_factor(fmu, params, 0.01)
        dt10 = summary["quasi_nonlinear"][3]
        rtf_10 = real_time_factor(fmu, params, dt10)
        print(f"real-time factor (fmpy simulate_fmu, 20 s at model scale, quasi_nonlinear): "
              f"{rtf_default:.0f} x real time with the default step 0.01 s, "
              f"{rtf_10:.0f} x with {dt10 * 1e3:.1f} ms steps ({a.substeps} internal steps each)")


if __name__ == "__main__":
    main()
