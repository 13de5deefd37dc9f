"""Timing of database_builder.expint against scipy.special.exp1.

    python3 benchmarks/bench_expint.py [--n 100000] [--repeat 7] [--seed 0]

For each input set (one fixed array per set, reused for every run) it prints the median over
``--repeat`` runs of the time per element, for

* scipy.special.exp1(z)                 (the ~1.3 µs/element this module replaces)
* np.exp(z) * scipy.special.exp1(z)     (what Q actually cost before)
* exp_e1(z), exp_e1_plus_log(z), exp_e1_and_plus_log(z)

and the speed-up ratio scipy.special.exp1 / ours (for the pair: 2 × exp1 / ours). The first set,
uniform over the BEM domain, is the headline number; the others exercise the other code paths. The table is built before timing (one-off cost,
printed separately). Keep --n and --repeat small on a shared machine.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np
from scipy import special

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from database_builder import expint  # noqa: E402
from database_builder.expint import exp_e1, exp_e1_and_plus_log, exp_e1_plus_log  # noqa: E402


def median_ns_per_element(f, z, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f(z)
        times.append(time.perf_counter() - t0)
    return 1e9 * float(np.median(times)) / z.size


def input_sets(n, rng):
    return {
        "uniform Re∈[-60,0], Im∈[0,150]": -60.0 * rng.random(n) + 1j * 150.0 * rng.random(n),
        "near the negative axis, Im∈[0,1]": -60.0 * rng.random(n) + 1j * rng.random(n),
        "small |z| < 0.7 (low frequency)": 0.7 * rng.random(n) * np.exp(1j * rng.uniform(np.pi / 2, np.pi, n)),
        "tiny |z| < 0.01 (power series)": 0.01 * rng.random(n) * np.exp(1j * rng.uniform(np.pi / 2, np.pi, n)),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=100_000, help="array size (default 1e5)")
    ap.add_argument("--repeat", type=int, default=7, help="runs per timing, median reported (default 7)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    expint._tables()
    print(f"table build (one-off): {1e3 * (time.perf_counter() - t0):.0f} ms")
    print(f"n = {args.n}, median of {args.repeat} runs, ns per element\n")

    rng = np.random.default_rng(args.seed)
    for name, z in input_sets(args.n, rng).items():
        exp_e1(z[:8])  # warm-up
        with np.errstate(all="ignore"):
            t_scipy = median_ns_per_element(special.exp1, z, max(3, args.repeat // 2))
            t_scipy_q = median_ns_per_element(lambda v: np.exp(v) * special.exp1(v), z, max(3, args.repeat // 2))
        t_q = median_ns_per_element(exp_e1, z, args.repeat)
        t_p = median_ns_per_element(exp_e1_plus_log, z, args.repeat)
        t_qp = median_ns_per_element(exp_e1_and_plus_log, z, args.repeat)
        print(name)
        print(f"  scipy.special.exp1        {t_scipy:8.1f}")
        print(f"  np.exp * scipy exp1       {t_scipy_q:8.1f}")
        print(f"  exp_e1                    {t_q:8.1f}   ratio exp1/ours {t_scipy / t_q:6.1f}")
        print(f"  exp_e1_plus_log           {t_p:8.1f}   ratio exp1/ours {t_scipy / t_p:6.1f}")
        print(f"  exp_e1_and_plus_log (Q,P) {t_qp:8.1f}   ratio 2*exp1/ours {2 * t_scipy / t_qp:6.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
