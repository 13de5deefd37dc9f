"""native/loads.c, the C twin of fmu_src/section_loads.py LoadOperator ((L1)-(L3), docs/loads.md):
on random station grids, weight curves and densities, with cuts aft of the stern, on stations,
inside segments, at the centre of gravity and forward of the bow, its (Q, M) equal the Python
operator's to 1e-13 of the loads' scale; and its bad-input messages name the problem."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmu_src.section_loads import LoadOperator  # noqa: E402


@pytest.fixture(scope="module")
def driver(tmp_path_factory):
    exe = tmp_path_factory.mktemp("loads") / "loads_driver"
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Werror", "-I", str(ROOT / "native"),
                    str(ROOT / "tests" / "native_loads_driver.c"), str(ROOT / "native" / "loads.c"),
                    str(ROOT / "native" / "model.c"), str(ROOT / "native" / "section_values.c"),
                    "-o", str(exe), "-lm"], check=True)
    return exe


def run(exe, x, x0, m, x_cg, evals):
    def text(v):
        return " ".join(format(float(a), ".17g") for a in np.atleast_1d(v))
    lines = [f"{x.size} {len(x0)} {len(evals)} {text(x_cg)}", text(x), text(x0), text(m)]
    lines += [text(np.concatenate((f, G, mu, rest))) for f, G, mu, rest in evals]
    out = subprocess.run([str(exe)], input="\n".join(lines) + "\n", capture_output=True,
                         text=True, check=True).stdout
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_c_load_operator_equals_the_python_one(driver, seed):
    rng = np.random.default_rng(seed)
    n = 11 + 10 * seed
    x = np.sort(rng.uniform(-1.6, 1.4, n))
    m = rng.uniform(5.0, 40.0, n)
    x_cg = 0.0 if seed != 2 else float(x[n // 2])           # the CG on a station too
    cuts = [x[0] - 0.3, x[0], 0.5 * (x[2] + x[3]), x[n // 2], x_cg, -0.013, x[-1] - 1e-3, x[-1],
            x[-1] + 0.2]
    op = LoadOperator(x, cuts, m, x_cg=x_cg)
    evals, ref = [], []
    for _ in range(4):
        f = rng.normal(0.0, 300.0, n)
        G = rng.normal(0.0, 50.0, n)
        mu = rng.normal(0.0, 80.0, n)
        rest = np.array([rng.normal(0, 2.0), rng.normal(0, 3.0), 9.81, rng.normal(0, 200.0),
                         rng.normal(0, 60.0)])
        evals.append((f, G, mu, rest))
        Q, M = op.evaluate(f, G, mu, *rest)
        ref.append(np.concatenate((Q, M)))
    out = run(driver, x, cuts, m, x_cg, evals)
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    ref = np.array(ref)
    assert got.shape == ref.shape, out
    nc = len(cuts)
    for part, scale in ((slice(0, nc), np.abs(ref[:, :nc]).max()),
                        (slice(nc, None), np.abs(ref[:, nc:]).max())):
        err = np.abs(got[:, part] - ref[:, part]).max()
        print(f"seed {seed}: max |C - Python| = {err:.3g} of scale {scale:.4g}")
        assert scale > 1.0
        assert err <= 1e-13 * scale
    # the forward part is empty at and forward of the bow: Q = M = 0 exactly there (a
    # reference independent of the Python operator)
    assert np.all(got[:, nc - 1] == 0.0) and np.all(got[:, 2 * nc - 1] == 0.0)


def test_c_load_operator_refuses_bad_stations(driver):
    x = np.array([0.0, 1.0, 1.0, 2.0])
    out = run(driver, x, [0.5], np.ones(4), 0.0, [])
    assert out.startswith("ERROR station positions x must be finite and strictly increasing")
