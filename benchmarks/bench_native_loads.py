"""The cost of the load outputs (issue 20: native/loads.c, the station forces of the two
radiation strategies) in the native FMU's doStep: the same cases driven through an FMU without
them ("before", e.g. the main branch's dist/CatamaranMotionsNative.fmu) and this tree's FMU
("after", built here from the same database), interleaved in one run.

    python benchmarks/bench_native_loads.py --before /path/to/CatamaranMotionsNative.fmu
        [--after X.fmu] [--database X.nc] [--runs 7] [--steps 2000]

Cases (the example Wigley catamaran, Fn 0.226, quasi-non-linear):

* frequency, 10 RK4 steps per doStep (w0 6.5 rad/s, zeta0 3 cm: benchmarks/bench_native_fmu.py's
  case): the loads are made once per doStep, after the 40 stage lookups
* frequency, 1 RK4 step per doStep (the worst case: 4 stage lookups per output)
* memory, JONSWAP Hs 6 cm, Tp 2 pi/4.5 s, 150 components, 1 RK4 step per doStep
  (bench_native_fmu.py's sea case)

Bare ctypes fmi2DoStep, CPU time of this process (time.process_time), medians over --runs
interleaved runs; the ratio after / before of each case is measured in the same run.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_native_fmu import FN, W0, ZETA0, Bench, _load_build  # noqa: E402
from fmu_tools import hosts  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", required=True, help="a native FMU without the load outputs")
    ap.add_argument("--after", default=None, help="default: built here from --database")
    ap.add_argument("--database", default=None, help="default: build.py's database")
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--steps", type=int, default=2000)
    a = ap.parse_args(argv)
    build = _load_build()
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import Simulator  # noqa: PLC0415
    from fmu_src.sea_simulator import SeaSimulator  # noqa: PLC0415
    database = Path(a.database) if a.database else build.build_or_reuse_database(
        build.DEFAULT_HULL, build.grid_options(build.parse_args([])))
    db = load_database(database)
    U = FN * math.sqrt(db.g * db.length)
    freq = {"wave_amplitude": ZETA0, "wave_frequency": W0, "forward_speed": U}
    h_f = Simulator(db, **freq).encounter_period * 0.01 * (1 - 1e-9)     # one RK4 step
    tp = 2 * math.pi / 4.5
    sea = {"sea_state": "jonswap", "significant_wave_height": 0.06, "peak_period": tp,
           "wave_components": 150, "max_step_fraction": 0.15, "ramp_periods": 2.0}
    h_s = SeaSimulator(db, forward_speed=U, mode="quasi_nonlinear",
                       **sea).radiation._hmax * (1 - 1e-6)
    cases = {"frequency, 10 RK4 steps / doStep": (freq, 10 * h_f, 1),
             "frequency, 1 RK4 step / doStep": (freq, h_f, 1),
             "memory JONSWAP 150 comp., 1 RK4 step / doStep":
                 (dict(sea, radiation_model="memory", forward_speed=U), h_s, 4)}
    res = {(c, w): [] for c in cases for w in ("before", "after")}
    with tempfile.TemporaryDirectory(prefix="bench_native_loads_") as tmp:
        tmp = Path(tmp)
        fmus = {"before": Path(a.before),
                "after": Path(a.after) if a.after else build.build_native_fmu(database,
                                                                              tmp / "dist")}
        unz = {w: hosts.extract_fmu(f, tmp / w) for w, f in fmus.items()}
        inst = {}
        for c, (params, dt, div) in cases.items():
            for w in fmus:
                b = Bench(fmus[w], unz[w], params)
                s = b.open(f"{w}{len(inst)}")
                b.init(s)
                for _ in range(int(10 * tp / dt) + 1):      # past the ramp
                    s.doStep(s.t, dt)
                    s.t += dt
                inst[(c, w)] = (b, s, dt, div)
        has = {w: "vertical_bending_moment" in Bench(f, unz[w], {}).vr for w, f in fmus.items()}
        print(f"load outputs: before {has['before']}, after {has['after']}; {a.runs} runs of "
              f"{a.steps} doSteps (memory: / 4)", flush=True)
        for run in range(a.runs):
            for key, (b, s, dt, div) in inst.items():
                res[key].append(b.do_step(s, dt, a.steps // div, raw=True))
            print(f"  run {run + 1}/{a.runs} done", flush=True)
        for b, s, _, _ in inst.values():
            s.terminate()
            s.freeInstance()
    print(f"\n{'bare ctypes fmi2DoStep':50s} {'before':>10s} {'after':>10s} {'ratio':>7s}")
    for c in cases:
        before = statistics.median(res[(c, "before")]) * 1e6
        after = statistics.median(res[(c, "after")]) * 1e6
        print(f"{c:50s} {before:7.2f} us {after:7.2f} us {after / before:7.3f}")


if __name__ == "__main__":
    main()
