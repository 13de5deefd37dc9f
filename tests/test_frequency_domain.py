"""Frequency-domain solver and the strip-theory coefficients (fmu_src.frequency_domain, model):
long-wave limits, symmetry and Timman-Newman relations, independent derivations of the
forward-speed radiation terms and of the exciting-force phases, frozen-system stability."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fmu_src.frequency_domain import linear_raos, linear_system, phase_lead_deg
from fmu_src.model import (HullModel, SimulationError, Simulator, exciting_force_coefficients,
                           strip_theory_coefficients)
from synthetic_database import complex_ratio_errors, steady_state


def speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def _mat(d, p):
    return np.array([[d[p + "33"], d[p + "35"]], [d[p + "53"], d[p + "55"]]])


# ----------------------------------------------------------------------------------------------
# Long waves
# ----------------------------------------------------------------------------------------------

def _strip_limit_of_paper_form(db, hull):
    """|pitch|/(k zeta0) of eq. (16) as written in long waves: C55_wp / C55 =
    1 + rho g V (z_G - z_b) / C55 (eq. 23 has the V (z_b - z_G) term, eq. 16 no moment of the
    horizontal Froude-Krylov force to balance it)."""
    C = hull.restoring_matrix()
    rgn = db.rho * db.g * db.n_hulls
    Bw = hull._interp_rows(hull.Bw_levels, hull.d_rest)
    return rgn * float(np.dot(hull.weights * hull.x ** 2, Bw)) / C[1, 1]


@pytest.mark.parametrize("which", ["wigley_db", "wigley_mono_db", "syn_db"])
def test_long_wave_limit_zero_speed(which, request):
    """Heave RAO -> 1 in phase with the wave; pitch -> the wave slope k zeta0, lagging 90 deg
    (a body in a very long wave follows the wave surface).  With the moment of the horizontal
    Froude-Krylov force (froude_krylov_form="complete", default) pitch/(k zeta0) -> 1 within
    0.3 %; with eq. (16) as written ("paper") it tends to the strip-theory limit C55_wp/C55
    (1.020 for the Wigley catamaran)."""
    db = request.getfixturevalue(which)
    hull = HullModel(db)
    r = linear_raos(db, [0.51, 0.7, 1.0], 0.0, hull=hull)
    h = np.abs(r.heave)
    assert abs(h[0] - 1) < 3e-3 and abs(h[0] - 1) <= abs(h[-1] - 1)
    assert np.all(np.abs(phase_lead_deg(r.heave)) < 0.5)
    p = r.pitch_over_wave_slope
    assert abs(p[0] - 1) < 3e-3
    assert np.all(np.abs(phase_lead_deg(r.pitch) + 90.0) < 0.5)
    paper_hull = HullModel(db, froude_krylov_form="paper")
    limit = _strip_limit_of_paper_form(db, paper_hull)
    rp = linear_raos(db, [0.51], 0.0, hull=paper_hull)
    assert rp.pitch_over_wave_slope[0] == pytest.approx(limit, rel=2e-3)
    assert limit - 1 > 5e-3          # the term matters: the paper form misses the limit
    print(f"{db.hull_name}: |H3| = {np.round(h, 4)}, |H5|/k = {np.round(p, 4)} (complete), "
          f"{rp.pitch_over_wave_slope[0]:.4f} (paper; strip-theory limit {limit:.4f})")


@pytest.mark.parametrize("fn", [0.226, 0.677])
def test_long_wave_heave_at_speed(wigley_db, fn):
    r = linear_raos(wigley_db, [0.51], speed(wigley_db, fn))
    assert abs(abs(r.heave[0]) - 1) < 5e-3
    assert abs(phase_lead_deg(r.heave[0])) < 1.0


@pytest.mark.parametrize("fn", [0.226, 0.677])
def test_diffraction_speed_terms_cancel_radiation_for_a_wave_following_hull(wigley_db, fn):
    """Sign check of the speed terms of eqs. 18-19 in the exp(-i w t) convention: in long
    waves a hull that follows the wave (xi = (1, ik) zeta0) has no relative motion, so the
    diffraction force nearly cancels the radiation force (omega^2 A + i omega B) xi, speed terms
    included.  With the opposite sign of the (U / i w) terms it does not."""
    db = wigley_db
    U = speed(db, fn)
    hull = HullModel(db)
    prep = hull.prepare(0.51, U)
    I = hull.section_integrals(prep)
    w, k = prep.omega_e, prep.k
    xi = np.array([1.0, 1j * k])
    A = _mat(strip_theory_coefficients(I, U, w), "A")
    B = _mat(strip_theory_coefficients(I, U, w), "B")
    rad = (w * w * A + 1j * w * B) @ xi
    for sign, ok in ((1.0, True), (-1.0, False)):
        e = exciting_force_coefficients(I, sign * U, w)
        FD = np.array([e["F3_D"], e["F5_D"]])
        resid = np.abs(FD + rad) / np.abs(FD)
        print(f"Fn {fn}, speed-term sign {sign:+.0f}: |F_D + F_rad| / |F_D| = {np.round(resid, 3)}")
        if ok:
            assert np.all(resid < 0.2)
        else:
            assert resid[1] > 1.0


# ----------------------------------------------------------------------------------------------
# Symmetry relations
# ----------------------------------------------------------------------------------------------

def test_zero_speed_symmetry(wigley_db, transom_db):
    for db in (wigley_db, transom_db):
        hull = HullModel(db)
        for w0 in (2.0, 4.0, 6.0):
            s = hull.linear_system(w0, 0.0)
            assert s.A[0, 1] == pytest.approx(s.A[1, 0], rel=1e-12, abs=1e-12 * abs(s.A[0, 0]))
            assert s.B[0, 1] == pytest.approx(s.B[1, 0], rel=1e-12, abs=1e-12 * abs(s.B[0, 0]))
            assert s.C[0, 1] == s.C[1, 0]


@pytest.mark.parametrize("fn", [0.226, 0.677])
def test_timman_newman_relations(wigley_db, transom_db, fn):
    """A35(U) = A53(-U), B35(U) = B53(-U) for a hull without transom; with a transom the
    strip theory gives A35(U) - A53(-U) = (U/w)^2 [a33]_L - 2 U/w^2 [x b33]_L and
    B35(U) - B53(-U) = 2 U [x a33]_L + (U/w)^2 [b33]_L."""
    for db, transom in ((wigley_db, False), (transom_db, True)):
        hull = HullModel(db)
        U = speed(db, fn)
        prep = hull.prepare(3.5, U)
        I = hull.section_integrals(prep)
        w = prep.omega_e
        p = strip_theory_coefficients(I, U, w)
        m = strip_theory_coefficients(I, -U, w)
        dA = p["A35"] - m["A53"]
        dB = p["B35"] - m["B53"]
        scaleA = abs(p["A33"]) + abs(p["A55"])
        scaleB = abs(p["B33"]) + abs(p["B55"])
        if not transom:
            assert abs(dA) < 1e-12 * scaleA and abs(dB) < 1e-12 * scaleB
            assert abs(I["a:e"]) < 1e-12 * abs(I["a:w"])      # pointed ends
        else:
            assert abs(I["a:e"]) > 0.05 * abs(I["a:w"]) / db.length   # a real transom
            eA = (U / w) ** 2 * I["a:e"] - 2 * U / w ** 2 * I["b:ex"]
            eB = 2 * U * I["a:ex"] + (U / w) ** 2 * I["b:e"]
            assert dA == pytest.approx(eA, rel=1e-12)
            assert dB == pytest.approx(eB, rel=1e-12)
            assert abs(eA) > 1e-3 * scaleA


@pytest.mark.parametrize("fn", [0.0, 0.226, 0.677])
def test_radiation_coefficients_from_first_principles(wigley_db, transom_db, fn):
    """Independent derivation of eqs. 6-13: sectional force f = i w m V + U d/dx(m V)
    (m = a33 + i b33/w, exp(-i w t), pressure -rho(d/dt - U d/dx)phi), V = -i w (heave) or
    i w x + U (pitch: -x xi5' + U xi5), F3 = int f dx, F5 = -int x f dx; then
    omega^2 A + i omega B = F (complex arithmetic, trapezoidal rule, end terms)."""
    for db in (wigley_db, transom_db):
        hull = HullModel(db)
        U = speed(db, fn)
        prep = hull.prepare(3.2, U)
        w = prep.omega_e
        v = hull.section_values(prep)
        x, wt = hull.x, hull.weights
        m = v["a"] + 1j * v["b"] / w
        F = np.zeros((2, 2), complex)
        for j, V in enumerate((-1j * w * np.ones_like(x), 1j * w * x + U)):
            mV = m * V
            end = lambda f: f[-1] - f[0]  # noqa: E731
            F[0, j] = np.dot(wt, 1j * w * mV) + U * end(mV)
            # -int x (i w mV + U (mV)') dx = -int x i w mV dx - U [x mV]_L + U int mV dx
            F[1, j] = -np.dot(wt, x * 1j * w * mV) - U * end(x * mV) + U * np.dot(wt, mV)
        A_ref = F.real / w ** 2
        B_ref = F.imag / w
        s = hull.linear_system(3.2, U, prep)
        assert s.A == pytest.approx(A_ref, rel=1e-10, abs=1e-10 * np.abs(A_ref).max())
        assert s.B == pytest.approx(B_ref, rel=1e-10, abs=1e-10 * np.abs(B_ref).max())


def test_exciting_force_phase_convention(wigley_db):
    """Time-domain check of F = Re[F_hat zeta0 exp(-i w t)]: the Froude-Krylov force from
    int f_FK zeta(x, t) dx with zeta = zeta0 cos(w t + k x) (the elevation at each station),
    its pitch moment plus that of the horizontal force -int int dp/dx dA at the lever z - z_G
    (p = rho g zeta0 e^{k(z-d)} cos(w t + k x): -dp/dx = k rho g e^{k(z-d)} sin(w t + k x),
    i.e. + int k m_FK sin(w t + k x) dx with m_FK the database's froude_krylov_moment),
    and the diffraction force from -rho int (d/dt - U d/dx) Phi dx with the sectional potential
    integral Phi(x, t) = Re[f_D e^{-ikx} / (i w rho) e^{-i w t}] differentiated numerically."""
    db = wigley_db
    U = speed(db, 0.4)
    hull = HullModel(db)
    prep = hull.prepare(3.0, U)
    w, k, rho = prep.omega_e, prep.k, db.rho
    v = hull.section_values(prep)
    s = hull.linear_system(3.0, U, prep)
    x, wt = hull.x, hull.weights
    xf = np.linspace(x[0], x[-1], 20 * (x.size - 1) + 1)     # station grid refined
    fk = v["fk"]
    fd = v["fdre"] + 1j * v["fdim"]
    t = np.linspace(0, 2 * math.pi / w, 64, endpoint=False)
    F3 = np.zeros_like(t)
    F5 = np.zeros_like(t)
    D3 = np.zeros_like(t)
    D5 = np.zeros_like(t)
    ht = 1e-5

    def phi(tt):   # sectional potential integral at the stations, real, time tt
        return (fd * np.exp(-1j * k * x) / (1j * w * rho) * np.exp(-1j * w * tt)).real
    for i, ti in enumerate(t):
        zeta = np.cos(w * ti + k * x)
        F3[i] = np.dot(wt, fk * zeta)
        F5[i] = -np.dot(wt, x * fk * zeta) + np.dot(wt, k * v["fkm"] * np.sin(w * ti + k * x))
        dphidt = (phi(ti + ht) - phi(ti - ht)) / (2 * ht)
        # the convective part -rho (-U dPhi/dx) on the refined grid (Phi piecewise linear)
        pf = np.interp(xf, x, phi(ti))
        dpf = np.diff(pf) / np.diff(xf)
        xm = 0.5 * (xf[1:] + xf[:-1])
        D3[i] = np.dot(wt, -rho * dphidt) + rho * U * np.sum(dpf * np.diff(xf))
        D5[i] = -np.dot(wt, -rho * x * dphidt) - rho * U * np.sum(xm * dpf * np.diff(xf))
    X = np.stack([np.cos(w * t), np.sin(w * t)], 1)

    def amp(y):
        c, *_ = np.linalg.lstsq(X, y, rcond=None)
        return c[0] + 1j * c[1]
    for got, ref, name in ((amp(F3), s.F_FK[0], "F3_FK"), (amp(F5), s.F_FK[1], "F5_FK"),
                           (amp(D3), s.F_D[0], "F3_D"), (amp(D5), s.F_D[1], "F5_D")):
        ea, ep = complex_ratio_errors(got, ref)
        assert abs(ea) < 2e-3 and abs(ep) < 0.2, (name, ea, ep)


# ----------------------------------------------------------------------------------------------
# API and stability of the frozen-coefficient time-domain system
# ----------------------------------------------------------------------------------------------

def test_frequency_response_api(wigley_db, tmp_path):
    r = linear_raos(wigley_db, np.array([3.0, 4.0]), 1.0)
    assert r.heave.shape == (2,) and r.pitch.dtype == complex
    assert np.allclose(r.encounter_frequency, r.wave_frequency + r.wavenumber * 1.0)
    s = linear_system(wigley_db, 4.0, 1.0)
    assert np.allclose(s.response(), [r.heave[1], r.pitch[1]])
    with pytest.raises(ValueError, match="wave_frequency.*allowed range"):
        linear_raos(wigley_db, [3.0, 50.0], 1.0)
    with pytest.raises(ValueError, match="forward_speed.*allowed range"):
        linear_raos(wigley_db, [3.0], 20.0)


def test_stabilised_form_is_stable_where_the_paper_form_is_not(wigley_db):
    """The frozen-coefficient system of eq. (1) as written (radiation_form='paper') has growing
    free motions at low encounter frequencies at speed (large skew added mass (U/w^2) B33) and
    where M + A33 < 0 (negative 2D added mass near the twin-hull gap resonance); the
    'stabilised' form (same impedance at w_e) is stable over w0 = 1.0-7.4 rad/s."""
    db = wigley_db
    hull = HullModel(db)
    unstable_paper = 0
    for fn in (0.0, 0.226, 0.677):
        U = speed(db, fn)
        for w0 in np.arange(1.0, 7.41, 0.2):
            s = hull.linear_system(float(w0), U)
            assert s.growth_rate("stabilised") < 0.0, (fn, w0)
            unstable_paper += s.growth_rate("paper") > 0.0
    print(f"paper form unstable at {unstable_paper} of {3 * 33} conditions")
    assert unstable_paper > 0
    # Fn 0.226, w0 = 2: the paper form diverges, the stabilised form reaches the FD solution
    U = speed(db, 0.226)
    sim = Simulator(db, wave_amplitude=0.01, wave_frequency=2.0, forward_speed=U, mode="linear",
                    radiation_form="paper")
    assert sim.growth_rate > 0.5
    with pytest.raises(SimulationError):
        for _ in range(400):
            sim.step(sim.encounter_period)
    sim = Simulator(db, wave_amplitude=0.01, wave_frequency=2.0, forward_speed=U, mode="linear")
    H = steady_state(sim, 40) / 0.01
    for j in range(2):
        ea, ep = complex_ratio_errors(H[j], sim.radiation.linear_system.response()[j])
        assert abs(ea) < 5e-3 and abs(ep) < 2.0
