"""The memory model's internal step from its accuracy (issue 21; fmu_src/step_rule.py,
docs/time_domain.md 13.5).  References: the exact solution of a forced linear state equation
(the exponential RK4 of the memory states), classical RK4 (its limit at p = 0), the same run
with a 4x finer step (the error the rule costs) and classical RK4's stability bound (why the
memory states need the exponential integrator at the rule's step)."""
import math

import numpy as np
import pytest

from fmu_src.model import SimulationError
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.step_rule import etd_coefficients


def etd_solve(p, w, h, n):
    """x' = p x + cos(w t), x(0) = 0, n steps of the exponential RK4 (the stage scheme of
    SeaSimulator.step, N = cos(w t))."""
    E2, E, Q, f1, f2, f3 = (complex(c[0]) for c in etd_coefficients(np.array([p]), h))
    x = 0j
    for i in range(n):
        t = i * h
        n1, n23, n4 = math.cos(w * t), math.cos(w * (t + h / 2)), math.cos(w * (t + h))
        x = E * x + f1 * n1 + f2 * (n23 + n23) + f3 * n4
    return x


def exact(p, w, t):
    """The solution of x' = p x + cos(w t), x(0) = 0."""
    a = 0.5 / (1j * w - p) * (np.exp(1j * w * t) - np.exp(p * t))
    b = 0.5 / (-1j * w - p) * (np.exp(-1j * w * t) - np.exp(p * t))
    return a + b


def test_etd_coefficients_limit_is_classical_rk4():
    """At p = 0 (and to O(z), z = p h, with a coefficient below 1 near it) the coefficients
    are classical RK4's 1, 1, h/2, h/6, h/3, h/6; across the switch |z| = 1 between the Taylor sum and the recurrence they are
    continuous to round-off."""
    h, p = 0.05, 1e-9
    c = etd_coefficients(np.array([0j, p + 0j]), h)
    for v, ref in zip(c, (1, 1, h / 2, h / 6, h / 3, h / 6)):
        assert abs(v[0] - ref) < 1e-17 and abs(v[1] - ref) < 2 * p * h * ref
    z = np.array([1.0 - 1e-12, 1.0 + 1e-12]) * np.exp(2.2j)
    a, b = (np.array(c) for c in zip(*etd_coefficients(z / h, h)))
    assert np.abs(a - b)[2:].max() < 1e-12 * h        # the phi-based Q, f1, f2, f3


@pytest.mark.parametrize("p", [-1.8 + 64j, -40.0, -0.3 + 5j])
def test_exponential_rk4_is_fourth_order(p):
    """Against the exact solution of x' = p x + cos(6 t): the error falls >= 12x (16x for 4th
    order) as h halves (h = 0.05, 0.025, 0.0125 s)."""
    w, T = 6.0, 3.0
    errs = [abs(etd_solve(p, w, T / n, n) - exact(p, w, T)) for n in (60, 120, 240)]
    assert errs[2] < errs[0] / 12


@pytest.mark.parametrize("p", [-1.8 + 64j, -40.0])
def test_exponential_rk4_beyond_the_rk4_bound(p):
    """|p| h = 4 (classical RK4 diverges above 2.6), the forcing resolved (omega h <= 0.6):
    within 2 % of the exact solution's amplitude after 3 s; classical RK4 grows."""
    w, T = 6.0, 3.0
    h = 4.0 / abs(p)
    n = int(T / h)
    ref = exact(p, w, np.arange(1, n + 1) * h)
    assert abs(etd_solve(p, w, h, n) - ref[-1]) < 0.02 * np.abs(ref).max()
    z = p * h
    assert abs(1 + z + z * z / 2 + z ** 3 / 6 + z ** 4 / 24) > 1.0


def run(db, frac, sub, duration, exponential=True, **kw):
    sim = SeaSimulator(db, **kw, max_step_fraction=frac)
    sim.radiation.exponential_memory = exponential
    h = sim.radiation._hmax
    sim.radiation._hmax = h / sub * (1 + 1e-12)
    out = []
    for _ in range(int(round(duration / h))):
        sim.step(h)
        out.append(sim._y[:2])
    return np.array(out), h


SEA = dict(sea_state="jonswap", significant_wave_height=0.02, peak_period=1.4, wave_seed=1,
           wave_components=150, ramp_periods=3.0)


@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
def test_rule_step_error_against_a_4x_finer_step(wigley_db, mode):
    """max_step_fraction 0.08 (docs/time_domain.md 13.5): the heave and pitch records of 10 s
    (JONSWAP Tp 1.4 s, Fn 0.226) within 0.5 % of their sigma of the same run with a 4x finer
    internal step (measured 0.4 % and less, benchmarks/bench_memory_step.py)."""
    U = 0.226 * math.sqrt(wigley_db.g * wigley_db.length)
    a, h = run(wigley_db, 0.08, 1, 10.0, mode=mode, forward_speed=U, **SEA)
    ref, _ = run(wigley_db, 0.08, 4, 10.0, mode=mode, forward_speed=U, **SEA)
    err = np.abs(a - ref).max(axis=0) / ref.std(axis=0)
    assert np.all(err < 0.005), err


def test_rule_step_on_the_shipped_database(shipped_db):
    """On the database `python build.py` ships (54 omega to 60 rad/s, poles to |p| = 64): the
    rule's step at max_step_fraction 0.15 is no shorter than the 0.0593 s of the rule before
    the whole sea on the previous database (Tp 1.4 s, Fn 0 and 0.226); there classical RK4 on
    the memory states is unstable (|p| h > 2.6), the exponential RK4 runs, and both agree at
    a step classical RK4 takes (0.02 s)."""
    db = shipped_db
    U = 0.226 * math.sqrt(db.g * db.length)
    for speed in (0.0, U):
        sim = SeaSimulator(db, **SEA, mode="linear", forward_speed=speed,
                           max_step_fraction=0.15)
        assert sim.radiation._hmax >= 0.0593
        assert float(np.abs(sim.radiation._poles).max()) * sim.radiation._hmax > 2.62
    kw = dict(SEA, mode="linear", forward_speed=U)
    with pytest.raises(SimulationError):
        run(db, 0.15, 1, 60.0, exponential=False, **kw)
    a, _ = run(db, 0.15, 1, 10.0, **kw)
    assert np.all(np.isfinite(a))
    sim = [SeaSimulator(db, **kw, max_step_fraction=0.15) for _ in range(2)]
    sim[1].radiation.exponential_memory = False
    for s in sim:
        s.radiation._hmax = 0.02
        for _ in range(100):
            s.step(0.04)
    d = np.abs(np.subtract(sim[0]._y[:2], sim[1]._y[:2]))
    assert np.all(d < 1e-3 * np.abs(sim[1]._y[:2]).max() + 1e-9)


def test_fit_without_integrator_state_is_refused(wigley_db):
    """The exponential RK4 reads each station's forcing from its integrator state (pole 0, the
    last state): a fit without one is refused with a message, not integrated wrongly."""
    from fmu_src.sea_simulator import MEMORY_INTEGRATOR_MISSING
    sim = SeaSimulator(wigley_db, **SEA, mode="linear")

    class Shifted:                     # the same fit, every pole moved off 0
        def __init__(self, f):
            self._f = f

        def __getattr__(self, name):
            return getattr(self._f, name)

        @property
        def state_poles(self):
            return self._f.state_poles - 1.0

    sim.radiation.fit = Shifted(sim.radiation.fit)
    with pytest.raises(ValueError, match="no integrator state"):
        sim.radiation._radiation_tables()
    assert "pole 0" in MEMORY_INTEGRATOR_MISSING
