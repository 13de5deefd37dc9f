"""Viscous cross-flow damping (fmu_src.viscous_damping): the drag-coefficient table and bilge
radius, Lorentz's equal-energy linearisation, the time-domain quadratic drag against the
frequency-domain Lorentz solution (harmonic balance), and the bad-input errors."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fmu_src.frequency_domain import linear_raos
from fmu_src.model import HullModel, Simulator
from fmu_src.viscous_damping import (ViscousDamping, equivalent_bilge_radius,
                                     section_drag_coefficient)
from synthetic_database import complex_ratio_errors, steady_state


def speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def test_drag_coefficient_table_and_bilge_radius():
    """Sharp rectangles (sigma = 1, R = 0) give the table's R/D = 0 column (DNV-RP-C205 Table
    E-1: L/D 0.5 -> 2.5, 1 -> 2.2, 2 -> 1.5); a semicircle (B = 2d, S = pi d^2/2) has the
    equivalent bilge radius R = d exactly (the formula is exact for a rounded rectangle)."""
    for ld, cd in ((0.5, 2.5), (1.0, 2.2), (2.0, 1.5), (6.0, 0.9), (10.0, 0.9)):
        assert section_drag_coefficient(1.0, ld, ld)[0] == pytest.approx(cd)
    d = 0.3
    assert equivalent_bilge_radius(2 * d, d, math.pi * d * d / 2) == pytest.approx(d)
    # a rounded rectangle B x d with bilge radius r: S = B d - (4 - pi)/2 r^2
    B, r = 1.0, 0.2
    assert equivalent_bilge_radius(B, 1.0, B - (4 - math.pi) / 2 * r * r) == pytest.approx(r)
    # rounding lowers the drag (every row of the table decreases with R/D)
    cds = section_drag_coefficient(np.ones(5), np.full(5, 1.0),
                                   1.0 - (4 - math.pi) / 2 * np.linspace(0, 0.4, 5) ** 2)
    assert np.all(np.diff(cds) < 0) and cds[0] == pytest.approx(2.2) and cds[-1] >= 1.0
    assert section_drag_coefficient(0.0, 0.1, 0.0)[0] == 0.0        # zero-beam end station


def test_lorentz_linearisation_dissipates_the_same_energy_per_cycle(wigley_db):
    """At the converged Lorentz solution (Fn 0.677 heave resonance, zeta0 4.5 cm) every section
    dissipates per cycle the same energy with the linear b_eq as with the quadratic drag, both
    integrated numerically over the cycle from the harmonic relative velocity."""
    db = wigley_db
    U = speed(db, 0.677)
    hull = HullModel(db)
    w0, amp = 3.45, 0.045
    s = hull.linear_system(w0, U)
    v = ViscousDamping(hull, w0, U, s.omega_e, s.k)
    beq, bv, cv, fv, it = v.lorentz(s, amp)
    assert it < 200
    from dataclasses import replace
    H = replace(s, B_V=bv, C_V=cv, F_V=fv).response()
    V = v.relative_velocity_amplitude(H, amp)                       # complex per station
    th = np.linspace(0.0, 2 * math.pi, 4001)[:-1]
    vr = (V[None, :] * np.exp(-1j * th[:, None])).real               # (time, station)
    e_quad = (v.c * np.abs(vr) ** 3).mean(axis=0)                    # mean drag power
    e_lin = (beq * vr ** 2).mean(axis=0)
    wet = v.c > 0
    np.testing.assert_allclose(e_lin[wet], e_quad[wet], rtol=1e-6)
    # and the drag matters there: the resonance peak falls
    H0 = s.response()
    print(f"Fn 0.677, w0 {w0}: |H3| {abs(H0[0]):.3f} -> {abs(H[0]):.3f} with viscous damping")
    assert abs(H[0]) < 0.8 * abs(H0[0])


@pytest.mark.parametrize("fn, w0", [(0.0, 6.0), (0.677, 3.45)])
def test_time_domain_quadratic_drag_matches_lorentz_frequency_domain(wigley_db, fn, w0):
    """Harmonic balance: the first harmonic of |v| v for a harmonic v is exactly
    8/(3 pi)|V| v, so the linear equations with the QUADRATIC drag in the time domain have a
    first harmonic close to the Lorentz frequency-domain solution (up to the effect of the
    drag's 3rd harmonic).  This checks the time-domain drag force (relative velocity, the
    U xi5 term, the wave particle velocity and its phase) against the frequency-domain terms."""
    db = wigley_db
    U = speed(db, fn)
    amp = 0.03
    fd = linear_raos(db, [w0], U, viscous_damping="on", wave_amplitude=amp)
    H_fd = np.array([fd.heave[0], fd.pitch[0]])
    # linear mode: the Lorentz-linearised drag -> equals the frequency domain
    sim = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U, mode="linear",
                    start_from_linear=True, viscous_damping="on")
    H = steady_state(sim, 6, n_fit=3, steps_per_period=60) / amp
    for q in range(2):
        ea, ep = complex_ratio_errors(H[q], H_fd[q])
        assert abs(ea) < 1e-4 and abs(ep) < 0.01
    # the same linear hydrodynamics with the exact quadratic drag
    sim = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U, mode="linear",
                    start_from_linear=True, viscous_damping="on")
    sim.radiation._visc.linear = None           # quadratic drag (as in quasi_nonlinear mode)
    H = steady_state(sim, 40, n_fit=5, steps_per_period=60) / amp
    H_off = linear_raos(db, [w0], U)
    for q in range(2):
        ea, ep = complex_ratio_errors(H[q], H_fd[q])
        change = abs(H_fd[q]) / abs((H_off.heave, H_off.pitch)[q][0]) - 1
        print(f"Fn {fn} w0 {w0} dof {q}: quadratic TD vs Lorentz FD {ea:+.2e}, {ep:+.2f} deg; "
              f"drag changes the RAO by {change:+.1%}")
        assert abs(ea) < 0.02 and abs(ep) < 1.5


def test_viscous_parameters_bad_input(syn_db):
    with pytest.raises(ValueError, match="viscous_damping = 'yes' is not one of"):
        Simulator(syn_db, viscous_damping="yes")
    with pytest.raises(ValueError, match=r"viscous_damping_factor = -1.0 is outside the allowed "
                                         r"range \[0, inf\)"):
        Simulator(syn_db, viscous_damping="on", viscous_damping_factor=-1.0)
    with pytest.raises(ValueError, match="viscous_damping_factor = nan is not finite"):
        Simulator(syn_db, viscous_damping="on", viscous_damping_factor=float("nan"))
    with pytest.raises(ValueError, match="needs a positive wave amplitude"):
        linear_raos(syn_db, [4.0], 0.0, viscous_damping="on")
    # factor 0 is the same as off
    a = linear_raos(syn_db, [4.0], 1.0, viscous_damping="on", viscous_damping_factor=0.0,
                    wave_amplitude=0.03)
    b = linear_raos(syn_db, [4.0], 1.0)
    assert a.heave[0] == pytest.approx(b.heave[0], rel=1e-12)
