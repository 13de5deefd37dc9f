"""The conditioning of the section systems and what a round-off change of them does (issue 21,
docs/database.md "Conditioning").

    PYTHONPATH=$PWD python benchmarks/database_conditioning.py [--samples 20]

1. κ (2-norm condition number, `database.condition_numbers`) of every system of the reference
   build of tests/make_database_reference.py (3 hulls, 4 draughts, 6 frequencies to 60 rad/s),
   the largest per frequency.
2. The perturbation experiment: the section of the largest κ (the round-bilge catamaran's twin
   section at its top draught) and a well-conditioned one are solved --samples times with every
   element of each system matrix A multiplied by (1 + δ), δ uniform in ±ε/2 on the real and
   imaginary parts independently (ε = 2.2e-16: the rounding of A itself), and the spread of
   a33, b33 and f_D (the largest |perturbed − unperturbed|) is compared with κ·ε·M, M the
   entry's magnitude (|a33 + i b33/ω| for a33, ω times it for b33, |f_D| for f_D). Printed:
   the ratio spread / (κ ε M), per frequency and its maximum: the constant c of the reference
   check's round-off allowance comes from here.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from database_builder import section  # noqa: E402
from database_builder.database import condition_numbers  # noqa: E402
from database_builder.hull import load_hull  # noqa: E402
from make_database_reference import HULLS, reference_grid  # noqa: E402

EPS = np.finfo(float).eps


def magnitudes(r):
    """M of each a33, b33 (F,) and f_D (F, Nk) entry (see the module docstring)."""
    c3 = np.hypot(r.added_mass, r.radiation_damping / r.omega)
    return c3, r.omega * c3, np.abs(r.diffraction)


def perturbation_spread(st, draught, hull, grid, samples, rng):
    args = dict(rho=hull.rho, g=hull.g, n_panels=grid.n_panels, gap_damping=grid.gap_damping)
    base = section.solve_section(st.y, st.z, draught, hull.separation, grid.omega,
                                 grid.wavenumber, **args)
    real_system = section._system

    def perturbed(inf, K, gap_damping=0.0):
        pot, A = real_system(inf, K, gap_damping)
        d = rng.uniform(-0.5, 0.5, A.shape) + 1j * rng.uniform(-0.5, 0.5, A.shape)
        return pot, A.real * (1 + EPS * d.real) + 1j * A.imag * (1 + EPS * d.imag)

    spread = [np.zeros(grid.omega.size), np.zeros(grid.omega.size),
              np.zeros((grid.omega.size, grid.wavenumber.size))]
    section._system = perturbed
    try:
        for _ in range(samples):
            r = section.solve_section(st.y, st.z, draught, hull.separation, grid.omega,
                                      grid.wavenumber, **args)
            for s, a, b in zip(spread, (r.added_mass, r.radiation_damping, r.diffraction),
                               (base.added_mass, base.radiation_damping, base.diffraction)):
                np.maximum(s, np.abs(a - b), out=s)
    finally:
        section._system = real_system
    return base, spread


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=20)
    opt = ap.parse_args()
    rng = np.random.default_rng(21)
    print("1. kappa of every system of the reference build (largest per frequency)")
    kappas = {}
    for name in HULLS:
        hull = load_hull(ROOT / "examples" / f"{name}.toml")
        grid = reference_grid(hull)
        kappas[name] = (hull, grid, condition_numbers(hull, grid))
        for part, k in kappas[name][2].items():
            print(f"  {name:22s} {part:8s} omega {grid.omega} max kappa "
                  + " ".join(f"{v:.2g}" for v in k.max(axis=(0, 1)))
                  + f"; median {np.median(k[k > 0]):.3g}")
    print(f"2. perturbation of A by relative +-eps/2 ({opt.samples} samples): "
          "spread / (kappa eps M) per frequency")
    hull, grid, k = kappas["round_bilge_catamaran"]
    worst = np.unravel_index(k["twin"].argmax(), k["twin"].shape)
    cases = [("round_bilge_catamaran worst", worst[0], worst[1])]
    i_mid = len(hull.stations) // 2
    cases.append(("round_bilge_catamaran midship, lowest draught", i_mid, 0))
    c_max = 0.0
    for label, i, j in cases:
        base, spread = perturbation_spread(hull.stations[i], grid.draught[j], hull, grid,
                                           opt.samples, rng)
        kap = k["twin"][i, j]
        print(f"  {label} (station {i}, draught {grid.draught[j]:.4g} m): kappa "
              + " ".join(f"{v:.2g}" for v in kap))
        for var, s, m in zip(("a33", "b33", "f_D"), spread, magnitudes(base)):
            kk = kap if s.ndim == 1 else kap[:, None]
            ratio = s / (kk * EPS * m)
            per_w = ratio if ratio.ndim == 1 else ratio.max(axis=1)
            c_max = max(c_max, float(ratio.max()))
            print(f"    {var}: spread/max|var| " + " ".join(f"{v:.1e}" for v in
                  (s if s.ndim == 1 else s.max(axis=1)) / np.abs(getattr(
                      base, {"a33": "added_mass", "b33": "radiation_damping",
                             "f_D": "diffraction"}[var])).max())
                  + "; ratio " + " ".join(f"{v:.2g}" for v in per_w))
    print(f"  largest ratio spread / (kappa eps M): {c_max:.3g}")
    # the example database's grid (build.py): its worst system, station 10 at the top draught
    import build
    hull = load_hull(build.DEFAULT_HULL)
    grid = build.database_grid(hull, build.grid_options(build.parse_args([])))
    i, j = 10, grid.draught.size - 1
    st = hull.stations[i]
    kap = section.system_condition(st.y, st.z, grid.draught[j], hull.separation, grid.omega,
                                   g=hull.g, n_panels=grid.n_panels,
                                   gap_damping=grid.gap_damping)
    base, spread = perturbation_spread(st, grid.draught[j], hull, grid, opt.samples, rng)
    w = int(np.argmax(kap))
    print(f"3. the example database's grid, station {i}, draught {grid.draught[j]:.4g} m: "
          f"largest kappa {kap[w]:.3g} at omega {grid.omega[w]:.4g} rad/s")
    for var, s, m in zip(("a33", "b33", "f_D"), spread, magnitudes(base)):
        kk = kap if s.ndim == 1 else kap[:, None]
        ratio = s / (kk * EPS * m)
        sw = s[w] if s.ndim == 1 else s[w].max()
        print(f"    {var}: at that omega spread {sw:.3g}, ratio spread/(kappa eps M) "
              f"{(ratio[w] if s.ndim == 1 else ratio[w].max()):.3g}; all omega max ratio "
              f"{ratio.max():.3g}")


if __name__ == "__main__":
    main()
