"""Cost of the load outputs (issue 20) per communication step: the Python simulators and the
pythonfmu FMU, with the loads against without them, in the same run.

    python benchmarks/bench_loads_step.py [--runs 7] [--steps 200] [--baseline-fmu X.fmu]

Case: the example Wigley catamaran (build.py's database), Fn 0.226, w0 6.5 rad/s, zeta0 3 cm,
quasi_nonlinear, the FMU's DefaultExperiment step 0.01 s (2 internal RK4 steps at
max_step_fraction 0.01), radiation_model "frequency" and "memory" (regular wave).  Per
communication step:

* sim with loads      Simulator.step(dt) + outputs()           (outputs() computes the loads:
                      station_forces + LoadOperator, once per communication step)
* sim without loads   the same with the loads left out of outputs() (the cost before issue 20)
* loads alone         station_forces(detail) + TimeDomainLoads.outputs at a fixed state
* fmpy                FMU2Slave.setReal(inputs) + doStep + getReal(all Real outputs) of this
                      tree's CatamaranMotions.fmu (loads = true and false), and of ``--baseline-fmu`` (an FMU built from
                      the code before the loads, e.g. main's) when given: each FMU in its own
                      subprocess without this tree on sys.path (pythonfmu FMUs share the
                      interpreter: in one process both would run the fmu_src imported first),
                      the two alternated ``--runs`` times

Each figure is the median over ``--runs`` interleaved runs of ``--steps`` steps.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

FN, W0, ZETA0, DT = 0.226, 6.5, 0.03, 0.01


def _simulators(db, model):
    from fmu_src.simulator import make_simulator  # noqa: PLC0415
    U = FN * (db.g * db.length) ** 0.5
    kw = dict(radiation_model=model, wave_amplitude=ZETA0, wave_frequency=W0, forward_speed=U)
    with_loads = make_simulator(db, **kw)
    without = make_simulator(db, **kw)
    without._time_domain_loads = lambda: None           # outputs() without the loads
    return with_loads, without


def _run(sim, steps):
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step(DT)
        sim.outputs()
    return (time.perf_counter() - t0) / steps


def _loads_alone(sim, steps):
    loads = sim._time_domain_loads()
    d = sim.radiation._detail()
    y3, y5 = sim._y[:2]
    t0 = time.perf_counter()
    for _ in range(steps):
        loads.outputs(sim.station_forces(d), d["heave_acceleration"], d["pitch_acceleration"],
                      0.0, 0.0, y3, y5, 0.0, 0.0)
    return (time.perf_counter() - t0) / steps


def _fmpy_step(fmu, steps, model, loads=True):
    from fmpy import extract, read_model_description  # noqa: PLC0415
    from fmpy.fmi2 import FMU2Slave  # noqa: PLC0415
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.valueReference for v in md.modelVariables
            if v.causality == "output" and v.type == "Real"]
    unzip = extract(str(fmu), tempfile.mkdtemp(prefix="bench_loads_"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="b")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.setString([vr["radiation_model"]], [model])
    if not loads:
        s.setBoolean([vr["loads"]], [False])
    s.setReal([vr["wave_amplitude"], vr["wave_frequency"], vr["forward_speed"]],
              [ZETA0, W0, FN * (9.81 * 3.0) ** 0.5])
    s.enterInitializationMode()
    s.exitInitializationMode()
    ins = [vr["heave_force_external"], vr["pitch_moment_external"]]
    t = 0.0

    def run():
        nonlocal t
        t0 = time.perf_counter()
        for _ in range(steps):
            s.setReal(ins, [0.0, 0.0])
            s.doStep(t, DT)
            t += DT
            s.getReal(outs)
        return (time.perf_counter() - t0) / steps
    return s, run


def _fmpy_in_subprocess(fmu, steps, model, loads=True):
    """Median [us] of 3 runs of ``steps`` fmpy steps of ``fmu`` in a fresh interpreter."""
    import os  # noqa: PLC0415
    import subprocess  # noqa: PLC0415
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--fmpy-only", str(fmu),
                        "--model", model, "--steps", str(steps)]
                       + ([] if loads else ["--loads-off"]), env=env, check=True,
                       cwd=tempfile.gettempdir(), capture_output=True, text=True)
    return float(r.stdout.split()[-1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=7)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--fmu", default=str(ROOT / "dist" / "CatamaranMotions.fmu"))
    p.add_argument("--baseline-fmu", default=None)
    p.add_argument("--fmpy-only", default=None, help=argparse.SUPPRESS)
    p.add_argument("--model", default="frequency", help=argparse.SUPPRESS)
    p.add_argument("--loads-off", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.fmpy_only:                  # the subprocess: this FMU only, its own fmu_src
        s, run = _fmpy_step(args.fmpy_only, args.steps, args.model, not args.loads_off)
        run()                                                       # warm-up
        print(statistics.median(run() for _ in range(3)) * 1e6)
        s.terminate()
        s.freeInstance()
        return
    sys.path.insert(0, str(ROOT))
    sys.path.insert(0, str(ROOT / "tests"))
    from build_script import load_build_script  # noqa: PLC0415
    from fmu_src.database import load_database  # noqa: PLC0415
    b = load_build_script()
    db = load_database(b.build_or_reuse_database(b.DEFAULT_HULL, b.grid_options(b.parse_args([]))))
    for model in ("frequency", "memory"):
        sw, so = _simulators(db, model)
        for s in (sw, so):
            _run(s, 20)                                         # warm-up, past the start
        fm = [("fmpy", args.fmu, True), ("fmpy loads off", args.fmu, False)] + (
            [("fmpy baseline", args.baseline_fmu, True)] if args.baseline_fmu else [])
        times = {k: [] for k in ("sim with loads", "sim without loads", "loads alone")}
        times.update({name: [] for name, _, _ in fm})
        for _ in range(args.runs):
            times["sim with loads"].append(_run(sw, args.steps))
            times["sim without loads"].append(_run(so, args.steps))
            times["loads alone"].append(_loads_alone(sw, args.steps))
            for name, path, on in fm:
                times[name].append(_fmpy_in_subprocess(path, args.steps, model, on) * 1e-6)
        med = {k: statistics.median(v) * 1e6 for k, v in times.items()}
        print(f"radiation_model = {model!r}, dt = {DT} s, medians of {args.runs} x "
              f"{args.steps} steps [us per communication step]:")
        for k, v in med.items():
            print(f"  {k:20s} {v:9.1f}")
        base = med["sim without loads"]
        print(f"  simulator step + outputs: +{100 * (med['sim with loads'] / base - 1):.1f} % "
              f"with the loads")
        print(f"  fmpy doStep: +{100 * (med['fmpy'] / med['fmpy loads off'] - 1):.1f} % "
              f"with the loads against loads = false")
        if args.baseline_fmu:
            print(f"  fmpy doStep: +{100 * (med['fmpy'] / med['fmpy baseline'] - 1):.1f} % "
                  f"with the loads, "
                  f"{100 * (med['fmpy loads off'] / med['fmpy baseline'] - 1):+.1f} % with "
                  f"loads = false, against the baseline FMU")


if __name__ == "__main__":
    main()
