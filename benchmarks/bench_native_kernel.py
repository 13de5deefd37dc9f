"""Two builds of the native FMU side by side (a kernel change, before / after): the step cost of
each radiation strategy in the same process, interleaved runs, medians and the ratio.

    python benchmarks/bench_native_kernel.py OLD.fmu NEW.fmu [--runs 9] [--steps 2000]

Both FMUs must be built from the same database (python build.py writes dist/
CatamaranMotionsNative.fmu; keep a copy of the old one) - or, to time a change of the database
or of the memory fit (both in resources/catamaran_database.bin) with one kernel, the same FMU
with the other resource.  Cases (those of
benchmarks/bench_native_fmu.py): the regular wave with frequency radiation (Fn 0.226, w0
6.5 rad/s, zeta0 3 cm, QNL and linear, doStep = 10 internal RK4 steps), a change of forward
speed (setReal + doStep alternating minus doStep), the regular wave with memory radiation,
and JONSWAP Hs 6 cm, Tp 2 pi / 4.5 s, 150 components with memory radiation (QNL, one RK4 step
per doStep; and the same sea in linear mode).  Every figure is the median of ``--runs`` runs
of the CPU time of this process (bare ctypes fmi2DoStep); old and new alternate within each
run.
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

from bench_native_fmu import FN, W0, ZETA0, Bench  # noqa: E402
from fmu_tools import hosts  # noqa: E402

G, LENGTH = 9.81, 3.0      # the example Wigley catamaran (examples/wigley_catamaran.toml)


def cases(U):
    tp = 2 * math.pi / 4.5
    regular = {"forward_speed": U, "wave_frequency": W0, "wave_amplitude": ZETA0}
    # encounter period at W0, Fn 0.226: dt = 10 internal steps of max_step_fraction 0.01
    we = W0 + W0 ** 2 * U / G
    dt10 = 10 * 0.01 * 2 * math.pi / we * (1 - 1e-6)
    sea = {"sea_state": "jonswap", "significant_wave_height": 0.06, "peak_period": tp,
           "wave_components": 150, "max_step_fraction": 0.15, "ramp_periods": 2.0,
           "radiation_model": "memory", "forward_speed": U}
    return {
        "frequency QNL, 10 RK4 steps": (regular, dt10, 1),
        "frequency linear, 10 RK4 steps": ({**regular, "mode": "linear"}, dt10, 1),
        "memory regular QNL, 10 RK4 steps": ({**regular, "radiation_model": "memory"}, dt10,
                                             1),
        "memory JONSWAP 150 QNL, 1 RK4 step": (sea, 0.01, 8),
        "memory JONSWAP 150 linear, 1 RK4 step": ({**sea, "mode": "linear"}, 0.01, 8),
    }


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--steps", type=int, default=2000)
    a = p.parse_args(argv)
    U = FN * math.sqrt(G * LENGTH)
    res = {}
    with tempfile.TemporaryDirectory(prefix="bench_native_kernel_") as tmp:
        tmp = Path(tmp)
        unz = {k: hosts.extract_fmu(Path(f), tmp / k) for k, f in (("old", a.old),
                                                                    ("new", a.new))}
        fmus = {"old": Path(a.old), "new": Path(a.new)}
        for name, (params, dt, div) in cases(U).items():
            res[name] = {"old": [], "new": []}
            benches = {k: Bench(fmus[k], unz[k], params) for k in fmus}
            for run in range(a.runs):
                for k, b in (benches.items() if run % 2 == 0 else reversed(benches.items())):
                    s = b.open(f"{k}{run}")
                    b.init(s)
                    b.do_step(s, dt, 20, raw=True)                 # warm up
                    res[name][k].append(b.do_step(s, dt, a.steps // div, raw=True))
                    s.terminate()
                    s.freeInstance()
        name = "frequency: change of forward speed"
        res[name] = {"old": [], "new": []}
        params, dt, _ = cases(U)["frequency QNL, 10 RK4 steps"]
        benches = {k: Bench(fmus[k], unz[k], params) for k in fmus}
        for run in range(a.runs):
            for k, b in benches.items():
                s = b.open(f"s{k}{run}")
                b.init(s)
                const = b.speed_steps(s, dt, a.steps // 8, (U, U))
                speed = b.speed_steps(s, dt, a.steps // 8, (U, 0.9 * U))
                res[name][k].append(max(speed - const, 0.0))
                s.terminate()
                s.freeInstance()
    print(f"{'case':44s} {'old':>10s} {'new':>10s} {'new/old':>8s}   ({a.runs} runs, medians)")
    for name, r in res.items():
        o, n = statistics.median(r["old"]), statistics.median(r["new"])
        print(f"{name:44s} {o * 1e6:7.2f} us {n * 1e6:7.2f} us {n / o:8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
