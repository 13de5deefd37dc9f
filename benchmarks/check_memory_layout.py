"""The memory states per distinct pole (issue 21 item 1) against an older revision's per-station
states at the same state: for seven JONSWAP cases (QNL and linear, the three memory_speed_terms,
hull_interaction none / speed_dependent, viscous drag; Fn 0.226, the shipped database) the
tree's simulator is run, its per-station states (memory_state) are put into the older
revision's simulator (a state of version 1), and the station forces, the outputs and one more
step are compared (largest relative difference per quantity, to the quantity's largest
magnitude over the stations).

    python benchmarks/check_memory_layout.py --before REV     (e.g. d66045a: main before)
"""
from __future__ import annotations

import argparse
import math
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_sea_step import package_at, shipped_database_path  # noqa: E402

CASES = {"qnl_stf": {}, "lin_stf": dict(mode="linear"),
         "qnl_convected": dict(memory_speed_terms="convected"),
         "lin_infinite_frequency": dict(mode="linear", memory_speed_terms="infinite_frequency"),
         "qnl_hull_none": dict(hull_interaction="none"),
         "qnl_speed_dependent": dict(hull_interaction="speed_dependent"),
         "qnl_viscous": dict(viscous_damping="on")}


def relative(a, b):
    sc = float(np.max(np.abs(b)))
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)))) / sc if sc > 0 else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--before", required=True, help="git revision with per-station states")
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    import fmu_src.sea_simulator as new
    tmp = tempfile.TemporaryDirectory()
    old = package_at(a.before, tmp.name)
    path = shipped_database_path()
    dbn, dbo = new.load_database(path), old.load_database(path)
    U = 0.226 * math.sqrt(dbn.g * dbn.length)
    base = dict(sea_state="jonswap", significant_wave_height=0.06, peak_period=1.4,
                wave_components=150, max_step_fraction=0.1, ramp_periods=1.0,
                validity="ignore", forward_speed=U)
    for name, kw in CASES.items():
        sim, ref = new.SeaSimulator(dbn, **base, **kw), old.SeaSimulator(dbo, **base, **kw)
        worst = {}
        for _ in range(5):
            for _ in range(12):
                sim.step(0.05)
            st = sim.get_state()
            X = sim.radiation.memory_state
            st.update(version=1, memory_re=X.real.ravel().tolist(),
                      memory_im=X.imag.ravel().tolist())
            ref.set_state(st)
            fa, fb = sim.station_forces(), ref.station_forces()
            for kind in ("q", "m", "P"):
                for part, v in getattr(fb, kind).items():
                    k = f"station {kind} {part}"
                    worst[k] = max(worst.get(k, 0.0), relative(getattr(fa, kind)[part], v))
            oa, ob = sim.outputs(), ref.outputs()
            worst["outputs"] = max(worst.get("outputs", 0.0),
                                   max(relative(oa[k], ob[k]) for k in ob))
            nxt = new.SeaSimulator(dbn, **base, **kw)
            nxt.set_state(sim.get_state())
            nxt.step(0.05)
            ref.step(0.05)
            worst["one step: state"] = max(worst.get("one step: state", 0.0),
                                           max(abs(p - q) / abs(q) for p, q in
                                               zip(nxt._y, ref._y)))
            worst["one step: memory states"] = max(worst.get("one step: memory states", 0.0),
                                                   relative(nxt.radiation.memory_state, ref._X))
        top = sorted(worst.items(), key=lambda kv: -kv[1])[:3]
        print(f"{name:24s} " + ", ".join(f"{k} {v:.2g}" for k, v in top), flush=True)


if __name__ == "__main__":
    main()
