"""radiation_speed_terms = "gerritsma_beukelman" (fmu_src.radiation_speed) and
excitation_form = "relative_motion" (fmu_src.excitation): zero-speed limits, a second method
(the sectional relative-motion momentum force evaluated numerically), the long-wave limit
of the relative-motion exciting force against the 2D BEM diffraction, and bad input."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fmu_src.model import HullModel, Simulator
from fmu_src.radiation_speed import gerritsma_beukelman_coefficients


def _coefficients(s):
    return np.concatenate((s.A.ravel(), s.B.ravel()))


@pytest.mark.parametrize("dbname", ["syn_db", "transom_db"])
def test_gerritsma_beukelman_equals_stf_at_zero_speed(request, dbname):
    db = request.getfixturevalue(dbname)
    stf, gb = HullModel(db), HullModel(db, radiation_speed_terms="gerritsma_beukelman")
    for w0 in (2.0, 5.0, 8.0):
        a, b = stf.linear_system(w0, 0.0), gb.linear_system(w0, 0.0)
        scale = np.abs(_coefficients(a)).max()
        assert np.abs(_coefficients(a) - _coefficients(b)).max() <= 1e-12 * scale
        assert np.allclose(a.F_D, b.F_D, rtol=1e-12)
    # and at speed it differs from STF (the Timman-Newman U/w^2 B33 term of A53)
    a, b = stf.linear_system(5.0, 1.0), gb.linear_system(5.0, 1.0)
    assert abs(a.A[1, 0] - b.A[1, 0]) > 1e-3 * abs(a.A[1, 0])


@pytest.mark.parametrize("dbname", ["syn_db", "transom_db"])
@pytest.mark.parametrize("U", [0.8, 1.6])
def test_gerritsma_beukelman_against_the_momentum_force_per_section(request, dbname, U):
    """Second method: per section f = -D/Dt(a33 w) - b33 w, D/Dt = -i w_e - U d/dx, with the
    section's vertical velocity w for unit harmonic heave (w = -i w_e) and pitch
    (w = i w_e x + U), the x-derivative of a33 w taken numerically on a refined grid of the
    piecewise-linear sectional coefficients and integrated there: F3 = int f, F5 = -int x f
    must equal w_e^2 A_j + i w_e B_j of the closed-form coefficients (transom end terms
    included: the hull of transom_db has a transom)."""
    db = request.getfixturevalue(dbname)
    hull = HullModel(db, radiation_speed_terms="gerritsma_beukelman")
    w0 = 5.0
    prep = hull.prepare(w0, U)
    s = hull.linear_system(w0, U, prep)
    w = prep.omega_e
    v = hull.section_values(prep)
    x = hull.x
    xf = np.linspace(x[0], x[-1], 200 * (x.size - 1) + 1)
    a, b = np.interp(xf, x, v["a"]), np.interp(xf, x, v["b"])
    I = hull.section_integrals(prep)
    zero = gerritsma_beukelman_coefficients(I, 0.0, w)      # the same integrals at U = 0

    def numerical(u):
        out = np.zeros((2, 2), complex)
        for j, vel in ((0, -1j * w * np.ones_like(xf)), (1, 1j * w * xf + u)):
            mom = a * vel
            f = -(-1j * w * mom - u * np.gradient(mom, xf)) - b * vel
            out[0, j] = np.trapezoid(f, xf)
            out[1, j] = -np.trapezoid(xf * f, xf)
        return out

    # the speed-dependent parts (the fine-grid quadrature of the zero-speed part differs
    # from the stations' trapezoidal rule by O(dx^2), which is not what is tested here)
    dnum = numerical(U) - numerical(0.0)
    for i in range(2):
        for j in range(2):
            n = "35" if (i, j) == (0, 1) else "53" if (i, j) == (1, 0) else ("33", "55")[i]
            want = (w * w * (s.A[i, j] - zero["A" + n]) + 1j * w * (s.B[i, j] - zero["B" + n]))
            scale = w * w * abs(s.A[i, i]) + w * abs(s.B[i, i])
            assert abs(dnum[i, j] - want) < 1e-3 * scale, (i, j, dnum[i, j], want)
            if (i, j) != (0, 0):
                assert abs(want) > 1e-3 * scale     # a real speed effect is compared


def test_relative_motion_equals_paper_diffraction_in_long_waves(wigley_mono_db):
    """Long-wave limit (U = 0): the 2D BEM diffraction force tends to the relative-motion
    force (-w^2 a33 - i w b33) zeta* (the flow of a long wave is locally a uniform vertical
    flow, to which the section reacts as to its own motion).  At the database's lowest
    frequency (a node of both the omega and the wavenumber axes, so no interpolation enters)
    the two F_D agree within 1 % and the total exciting forces within 0.01 %; in shorter
    waves (w0 sqrt(L/g) = 3) the approximation is visibly worse."""
    db = wigley_mono_db
    paper, rm = HullModel(db), HullModel(db, excitation_form="relative_motion")
    w_long = float(db.omega[0])
    assert w_long ** 2 / db.g == pytest.approx(float(db.wavenumber[0]), rel=1e-6)
    p, r = paper.linear_system(w_long, 0.0), rm.linear_system(w_long, 0.0)
    assert np.allclose(p.F_FK, r.F_FK, rtol=1e-12)          # Froude-Krylov unchanged
    err = np.abs(r.F_D - p.F_D) / np.abs(p.F_D)
    assert np.all(err < 0.01), err
    assert np.all(np.abs(r.F - p.F) < 1e-4 * np.abs(p.F))
    w_short = 3.0 * math.sqrt(db.g / db.length)
    ps, rs = paper.linear_system(w_short, 0.0), rm.linear_system(w_short, 0.0)
    assert np.all(np.abs(rs.F_D - ps.F_D) / np.abs(ps.F_D) > 2 * err)


def test_relative_motion_against_the_section_formula(syn_db):
    """Second evaluation of F_D of "relative_motion": the brief's sectional force
    (-w0^2 a33 - i w0 (b33 - U da33/dx)) zeta*, zeta* = f_FK/(rho g B), from the at-rest
    per-station values looked up by the time-domain table (a33, b33 at w_e, f_FK at k, and
    the waterline beam as dS/dd of the static table), integrated with e^{-ikx} over the
    stations.  The U da33/dx term is checked to matter (> 1 % of F_D)."""
    db = syn_db
    U, w0 = 1.0, 4.0
    hull = HullModel(db, excitation_form="relative_motion")
    prep = hull.prepare(w0, U)
    s = hull.linear_system(w0, U, prep)
    v = hull.section_values(prep)
    x, k, we = hull.x, prep.k, prep.omega_e
    Bw = v["SP"]
    zeta = np.divide(v["fk"], db.rho * db.g * db.n_hulls * Bw, out=np.zeros_like(x),
                     where=Bw > 1e-9 * Bw.max())
    f = (-w0 ** 2 * v["a"] - 1j * w0 * (v["b"] - U * np.gradient(v["a"], x))) * zeta
    e = np.exp(-1j * k * x)
    F3 = np.trapezoid(f * e, x)
    F5 = -np.trapezoid(x * f * e, x)
    assert abs(s.F_D[0] - F3) < 1e-2 * abs(F3) and abs(s.F_D[1] - F5) < 1e-2 * abs(F5)
    f0 = (-w0 ** 2 * v["a"] - 1j * w0 * v["b"]) * zeta
    assert abs(np.trapezoid(x * f0 * e, x) + F5) > 1e-2 * abs(F5)


def test_radiation_speed_terms_bad_input_and_state(syn_db):
    with pytest.raises(ValueError, match="radiation_speed_terms = 'gb' is not one of"):
        Simulator(syn_db, radiation_speed_terms="gb")
    a = Simulator(syn_db, forward_speed=1.0, radiation_speed_terms="gerritsma_beukelman",
                  excitation_form="relative_motion")
    b = Simulator(syn_db, forward_speed=1.0)
    b.set_state(a.serialize_state())
    assert b.radiation.radiation_speed_terms == "gerritsma_beukelman"
    assert np.allclose(b.radiation.linear_system.A, a.radiation.linear_system.A, rtol=1e-14)
    assert np.allclose(b.radiation.linear_system.F_D, a.radiation.linear_system.F_D, rtol=1e-14)


@pytest.mark.parametrize("mode, amp, n_periods, tol", [("linear", 0.03, 6, 1e-4),
                                                       ("quasi_nonlinear", 0.002, 12, 0.02)])
def test_time_domain_with_both_options_matches_the_frequency_domain(syn_db, mode, amp,
                                                                    n_periods, tol):
    """The options reach the time domain: linear mode (started on the linear solution) keeps
    the frequency-domain amplitude of the same equations; the quasi-non-linear mode (draught-
    dependent relative-motion force per section) tends to it for a small wave."""
    from synthetic_database import complex_ratio_errors, steady_state
    from fmu_src.frequency_domain import linear_raos
    opts = dict(excitation_form="relative_motion", radiation_speed_terms="gerritsma_beukelman")
    U, w0 = 1.0, 5.0
    fd = linear_raos(syn_db, [w0], U, **opts)
    sim = Simulator(syn_db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U, mode=mode,
                    start_from_linear=True, **opts)
    H = steady_state(sim, n_periods, n_fit=3, steps_per_period=60) / amp
    for q, ref in enumerate((fd.heave[0], fd.pitch[0])):
        ea, ep = complex_ratio_errors(H[q], ref)
        assert abs(ea) < tol and abs(ep) < 100 * tol, (mode, q, ea, ep)
