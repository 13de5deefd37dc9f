"""Tests of the independent references in tests/references/ (Ursell multipoles, capytaine 3D).

These check the references themselves; the solver's own tests compare against them.
"""
import math
import time

import numpy as np
import pytest
from scipy import integrate
from scipy.interpolate import CubicSpline

from references import ursell as U

G = 9.81


# ---------------------------------------------------------------------------------------------
# wave source, dipole and multipoles
# ---------------------------------------------------------------------------------------------

def test_references_do_not_import_the_solver():
    import pathlib
    here = pathlib.Path(__file__).parent / "references"
    for f in here.glob("*.py"):
        text = f.read_text()
        for banned in ("database_builder", "fmu_src"):
            assert f"import {banned}" not in text and f"from {banned}" not in text, f


@pytest.mark.parametrize("K", [1e-4, 0.05, 0.3, 1.0, 5.0, 200.0])
def test_source_quadrature_matches_mpmath_closed_form(K):
    """The quadrature (QAWC/QAWO/QAWF) against -e^{-K zeta} Ei(K zeta), zeta = y - iX,
    evaluated in high precision by mpmath (test-only cross-check)."""
    mp = pytest.importorskip("mpmath")
    for X, y in [(1.0, 0.0), (0.3, 0.9), (0.0, 1.0), (-2.5, 0.01), (4.0, 1.0), (0.05, 0.999),
                 (10.0, 0.0), (1e-3, 1.0), (-0.7, 0.7)]:
        P, Q = U.source_pv_integrals(X, y, K)
        zeta = mp.mpc(y, -X)
        F = complex(-mp.exp(-K * zeta) * mp.ei(K * zeta))
        assert abs(F - (P + 1j * Q)) <= 1e-10 * max(1.0, abs(F)), (X, y, K, P, Q, F)


def _fd_check(field_fn, X, y, h=1e-4):
    """Finite-difference gradient and Laplacian of field_fn(X, y).phi at (X, y)."""
    f = lambda xx, yy: complex(np.atleast_1d(field_fn(np.array([xx]), np.array([yy])).phi)[0])
    fx = (f(X + h, y) - f(X - h, y)) / (2 * h)
    fy = (f(X, y + h) - f(X, y - h)) / (2 * h)
    lap = (f(X + h, y) + f(X - h, y) + f(X, y + h) + f(X, y - h) - 4 * f(X, y)) / h**2
    return fx, fy, lap


def _fs_residual(field_fn, X, K, h=1e-3):
    """K phi + d(phi)/dy at y = 0 with a one-sided 4th-order difference (y >= 0 only)."""
    f = lambda yy: complex(np.atleast_1d(field_fn(np.array([X]), np.array([yy])).phi)[0])
    d = (-25 * f(0) + 48 * f(h) - 36 * f(2 * h) + 16 * f(3 * h) - 3 * f(4 * h)) / (12 * h)
    return K * f(0.0) + d, abs(K * f(0.0)) + abs(d)


@pytest.mark.parametrize("K", [0.2, 1.0, 3.0])
def test_source_and_dipole_free_surface_laplace_and_gradients(K):
    src = lambda X, y: U.source_field(X, y, K)
    dip = lambda X, y: U.dipole_field(X, y, K)
    for fn in (src, dip):
        for X in (0.4, 1.3, -2.2):
            res, scale = _fs_residual(fn, X, K)
            assert abs(res) < 1e-6 * max(scale, 1.0), (fn, X, res)
        for X, y in [(0.5, 0.8), (-1.1, 0.3), (2.0, 1.5)]:
            fx, fy, lap = _fd_check(fn, X, y)
            F = fn(np.array([X]), np.array([y]))
            assert abs(fx - F.dx[0]) < 1e-6 * max(1, abs(fx))
            assert abs(fy - F.dy[0]) < 1e-6 * max(1, abs(fy))
            assert abs(lap) < 1e-3 * max(1, abs(F.phi[0]))


@pytest.mark.parametrize("kind,n", [("cos", 2), ("cos", 4), ("cos", 10), ("sin", 3),
                                    ("sin", 5), ("sin", 11)])
def test_multipoles_free_surface_laplace_and_gradients(kind, n):
    a = 1.0
    for K in (0.3, 1.0, 2.5):
        fn = lambda X, y: U.multipole_field(X, y, K, a, n, kind)
        for X in (1.2, 2.0, -1.7):
            res, scale = _fs_residual(fn, X, K, h=1e-3)
            assert abs(res) < 1e-6 * max(scale, 1.0), (K, X, res)
            # and exactly, at the surface (analytic gradient)
            F = fn(np.array([X]), np.array([0.0]))
            assert abs(K * F.phi[0] + F.dy[0]) < 1e-12 * max(1, abs(K * F.phi[0]))
        for X, y in [(0.9, 0.8), (-1.1, 0.6), (2.0, 1.5)]:
            fx, fy, lap = _fd_check(fn, X, y, h=1e-4)
            F = fn(np.array([X]), np.array([y]))
            assert abs(fx - F.dx[0]) < 1e-6 * max(1, abs(fx))
            assert abs(fy - F.dy[0]) < 1e-6 * max(1, abs(fy))
            assert abs(lap) < 1e-3


@pytest.mark.parametrize("K", [0.3, 1.0])
def test_source_radiation_condition(K):
    """phi_s -> i pi e^{-K y} e^{i K |X|} (outgoing for e^{-i omega t}), error O((KX)^-2)."""
    for X in (200.0 / K, -350.0 / K):
        for y in (0.0, 0.5 / K):
            phi = U.source_field(np.array([X]), np.array([y]), K).phi[0]
            far = 1j * np.pi * math.exp(-K * y) * np.exp(1j * K * abs(X))
            assert abs(phi - far) < 1e-3 * abs(far)


# ---------------------------------------------------------------------------------------------
# heaving semicircle
# ---------------------------------------------------------------------------------------------

KA_TABLE = (0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0)


@pytest.mark.parametrize("K_a", KA_TABLE)
def test_semicircle_converges_with_number_of_multipoles(K_a):
    s10 = U.semicircle_heave_full(K_a, n_multipoles=10)
    s16 = U.semicircle_heave_full(K_a, n_multipoles=16)
    s32 = U.semicircle_heave_full(K_a, n_multipoles=32)
    for q in ("a33", "b33", "amplitude_ratio"):
        v10, v16, v32 = getattr(s10, q), getattr(s16, q), getattr(s32, q)
        assert abs(v10 / v32 - 1) < 1e-4, (q, v10, v32)
        assert abs(v16 / v32 - 1) < 3e-5, (q, v16, v32)


def test_semicircle_reference_table_and_units():
    rho, a = 1025.0, 2.5
    for ka, ca, cb, cbv, abar in U.REFERENCE_TABLE:
        s = U.semicircle_heave_full(ka, rho=rho, a=a, n_multipoles=16)
        omega = math.sqrt(ka / a * G)
        assert s.a33 == pytest.approx(ca * rho * math.pi * a**2 / 2, rel=3e-5)
        assert s.b33 == pytest.approx(cb * rho * omega * math.pi * a**2 / 2, rel=3e-5)
        assert U.vugts_damping_coefficient(s.b33, rho, a, G) == pytest.approx(cbv, rel=3e-5)
        assert s.amplitude_ratio == pytest.approx(abar, rel=3e-5)
        a33, b33 = U.semicircle_heave(ka, rho=rho, a=a)
        assert (a33, b33) == (pytest.approx(s.a33), pytest.approx(s.b33))
        assert b33 > 0


@pytest.mark.parametrize("K_a", (0.01,) + KA_TABLE + (5.0,))
def test_semicircle_energy_balance_and_far_field(K_a):
    rho, a = 1000.0, 1.3
    s = U.semicircle_heave_full(K_a, rho=rho, a=a)
    # b33 = rho g^2 |A|^2 / (omega^3 |xi3|^2)
    assert s.b33 == pytest.approx(rho * G**2 * s.amplitude_ratio**2 / s.omega**3, rel=1e-4)
    # |A|/|xi3| from the potential evaluated far out on the free surface: eta = K xi3 phi3
    K = K_a / a
    x_far = 3000.0 * a * max(1.0, 1.0 / K_a)     # K x >= 3000 and x/a >= 3000
    phi = U.potential(s, np.array([x_far, -x_far]), 0.0)
    assert K * abs(phi[0]) == pytest.approx(s.amplitude_ratio, rel=1e-4)
    assert K * abs(phi[1]) == pytest.approx(s.amplitude_ratio, rel=1e-4)


def test_semicircle_kramers_kronig():
    """a33(w) - a33(inf) = (2/pi) PV int b33(w')/(w'^2 - w^2) dw', with a33(inf) = rho pi a^2/2;
    checks the added mass independently of the far-field amplitude."""
    rho, a = 1.0, 1.0
    ka = np.geomspace(2e-4, 150.0, 160)
    om = np.sqrt(ka * G / a)
    b = np.array([U.semicircle_heave_full(k, rho=rho, a=a, n_multipoles=8).b33 for k in ka])
    lb = CubicSpline(np.log(om), np.log(b))
    for k0 in (0.1, 0.5, 1.0, 2.0):
        w0 = math.sqrt(k0 * G / a)
        v = integrate.quad(lambda w: math.exp(lb(math.log(w))) / (w + w0), om[0], om[-1],
                           weight="cauchy", wvar=w0, limit=400)[0]
        ca_kk = 1.0 + (2 / math.pi) * v / (rho * math.pi * a**2 / 2)
        ca = U.semicircle_heave_full(k0).added_mass_coefficient
        assert ca_kk == pytest.approx(ca, rel=1.5e-3), k0


def test_semicircle_limits():
    # high frequency: Ca -> 1 (phi = 0 on z = 0), b33 -> 0, Abar -> 0
    hi = U.semicircle_heave_full(100.0)
    assert hi.added_mass_coefficient == pytest.approx(1.0, abs=0.01)
    assert hi.damping_coefficient < 1e-5 and hi.amplitude_ratio < 0.05
    # low frequency: logarithmic divergence Ca ~ (8/pi^2) ln(1/Ka), Abar ~ 2 Ka, Cb -> 8/pi
    s1, s2 = U.semicircle_heave_full(1e-5), U.semicircle_heave_full(1e-4)
    slope = (s1.added_mass_coefficient - s2.added_mass_coefficient) / math.log(10.0)
    assert slope == pytest.approx(8 / math.pi**2, rel=0.01)
    assert s1.amplitude_ratio / (2e-5) == pytest.approx(1.0, rel=2e-3)
    assert s1.damping_coefficient == pytest.approx(8 / math.pi, rel=1e-3)
    # the added mass coefficient has a minimum below 1 near K a ~ 0.8 (Ursell 1949, Vugts 1968)
    cas = {k: U.semicircle_heave_full(k).added_mass_coefficient for k in (0.5, 0.8, 1.2)}
    assert cas[0.8] < cas[0.5] and cas[0.8] < cas[1.2] and 0.55 < cas[0.8] < 0.65


# ---------------------------------------------------------------------------------------------
# twin semicircles (2D multipoles)
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("sep", [3.0, 5.0])
def test_twin_semicircles_energy_convergence_and_gap_resonance(sep):
    kas = np.round(np.arange(0.25, 2.01, 0.05), 2)
    ca, cb = [], []
    for ka in kas:
        s = U.twin_semicircle_heave_full(ka, sep)
        ca.append(s.added_mass_coefficient)
        cb.append(s.damping_coefficient)
        assert s.b33 > 0
        # energy balance, relative to the local scale of b33 (b33 ~ 0 at some frequencies)
        scale = max(s.b33, 0.02 * s.rho * s.omega * math.pi * s.a**2)
        assert abs(s.energy_b33 - s.b33) < 2e-3 * scale, ka
    ca, cb = np.array(ca), np.array(cb)
    # a gap resonance with negative added mass exists (s/a = 3: K a ~ 0.65-1.0;
    # s/a = 5: K a ~ 0.35-0.5) and the damping peaks just below it
    neg = kas[ca < 0]
    assert len(neg) >= 2
    expected = {3.0: (0.6, 1.05), 5.0: (0.3, 0.6)}[sep]
    assert expected[0] <= neg.min() and neg.max() <= expected[1]
    assert expected[0] - 0.1 <= kas[np.argmax(cb)] <= neg.min()
    # convergence near the resonance (the hardest point): N = 16 vs 24 within 0.5 %
    k_res = float(neg.min())
    s16 = U.twin_semicircle_heave_full(k_res, sep, n_multipoles=16)
    s24 = U.twin_semicircle_heave_full(k_res, sep, n_multipoles=24)
    assert s16.a33 == pytest.approx(s24.a33, rel=5e-3)
    assert s16.b33 == pytest.approx(s24.b33, rel=5e-3)


@pytest.mark.slow
def test_twin_semicircles_kramers_kronig_through_the_gap_resonance():
    """Added mass from the damping curve (differences of the Kramers-Kronig integral between
    K a and K a = 1.5) reproduces the directly computed twin added mass, resonance included."""
    sep, rho, a = 3.0, 1.0, 1.0
    band = np.arange(0.3, 1.3, 0.005)
    ka = np.unique(np.concatenate([np.geomspace(2e-4, 0.3, 40), band,
                                   np.geomspace(1.3, 60.0, 60)]))
    om = np.sqrt(ka * G / a)
    b = np.array([U.twin_semicircle_heave_full(k, sep, n_multipoles=12 if 0.3 <= k <= 1.3
                                               else 8).b33 for k in ka])
    sp = CubicSpline(om, b)

    def kk(w0):
        return (2 / np.pi) * integrate.quad(lambda w: sp(w) / (w + w0), om[0], om[-1],
                                            weight="cauchy", wvar=w0, limit=4000)[0]

    S = 2 * np.pi * a**2 / 2
    k_ref = 1.5
    ca_ref = U.twin_semicircle_heave_full(k_ref, sep).added_mass_coefficient
    kk_ref = kk(math.sqrt(k_ref * G / a))
    for k in (0.3, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 1.0, 2.0):
        ca_kk = ca_ref + (kk(math.sqrt(k * G / a)) - kk_ref) / (rho * S)
        ca = U.twin_semicircle_heave_full(k, sep).added_mass_coefficient
        assert abs(ca_kk - ca) < 0.02 + 0.01 * abs(ca), (k, ca_kk, ca)


# ---------------------------------------------------------------------------------------------
# capytaine: 3D long cylinders reduced to 2D by differencing two lengths
# ---------------------------------------------------------------------------------------------

RHO = 1000.0

# frequency grid of the twin comparison (K a), denser through the gap resonances
TWIN_KA = np.array([0.3, 0.4, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0, 1.5, 2.0])
# grid points where the 3D differencing is valid (outside the gap-resonance bands)
TWIN_VALID = {3.0: (0.3, 0.4, 0.5, 1.5, 2.0), 5.0: (0.9, 1.0, 1.5)}


@pytest.fixture(scope="module")
def capytaine_twin():
    pytest.importorskip("capytaine")
    from references import capytaine_twin as C
    return C


@pytest.mark.slow
def test_capytaine_mesh_is_closed_and_outward(capytaine_twin):
    C = capytaine_twin
    a, L, s = 1.3, 10.0, 4.0
    for sep, n_hulls in ((None, 1), (s, 2)):
        body = C.cylinders_body(a, L, sep, n_theta=20, dx_over_a=0.8)
        m = body.mesh.merged()
        c, n, area = m.faces_centers, m.faces_normals, m.faces_areas
        # wetted area: n_hulls x (half cylinder + two half-disks), polygonal within 1 %
        assert area.sum() == pytest.approx(n_hulls * (np.pi * a * L + np.pi * a**2), rel=0.01)
        # normals out of the body: sum n dS = 0 over the closed (hull + waterplane) surface,
        # i.e. -sum n_z dS = waterplane area, and divergence theorem volume = sum z n_z dS
        assert -np.sum(n[:, 2] * area) == pytest.approx(n_hulls * 2 * a * L, rel=1e-9)
        assert np.sum(c[:, 2] * n[:, 2] * area) == pytest.approx(
            n_hulls * np.pi * a**2 / 2 * L, rel=0.02)
        lid = body.lid_mesh.merged()
        assert lid.faces_areas.sum() == pytest.approx(n_hulls * 2 * a * L, rel=1e-9)
        assert np.all(lid.faces_normals[:, 2] < 0)


@pytest.mark.slow
def test_capytaine_single_cylinder_difference_matches_ursell(capytaine_twin):
    """Validates the 3D-differencing approach: one long half-immersed cylinder vs Ursell."""
    C = capytaine_twin
    a = 1.0
    ka = np.array([0.25, 0.5, 1.0, 1.5, 2.0])
    om = np.sqrt(ka * G / a)
    t0 = time.perf_counter()
    out = C.single_cylinder_2d_from_3d(a, om, rho=RHO)
    runtime = time.perf_counter() - t0
    S = np.pi * a**2 / 2
    ref = [U.semicircle_heave_full(k, rho=RHO, a=a) for k in ka]
    ca = out["a33_2d"] / (RHO * S)
    cb = out["b33_2d"] / (RHO * om * S)
    ca_ref = np.array([r.added_mass_coefficient for r in ref])
    cb_ref = np.array([r.damping_coefficient for r in ref])
    print("\nsingle cylinder 3D-difference vs Ursell (%.1f s)" % runtime)
    for k, x, xr, y, yr in zip(ka, ca, ca_ref, cb, cb_ref):
        print("  K a=%.2f  Ca %.4f / %.4f (%+.2f %%)  Cb %.4f / %.4f (%+.2f %%)"
              % (k, x, xr, 100 * (x / xr - 1), y, yr, 100 * (y / yr - 1)))
    np.testing.assert_allclose(ca, ca_ref, rtol=0.025)
    np.testing.assert_allclose(cb, cb_ref, rtol=0.03)


@pytest.mark.slow
def test_capytaine_single_cylinder_converged_in_length_and_mesh(capytaine_twin):
    """(L1, L2) -> (1.5 L1, 1.5 L2) and a finer mesh change the 2D values by < 2 %."""
    C = capytaine_twin
    a = 1.0
    # lengths (coarse mesh to keep it quick)
    om = np.sqrt(np.array([0.5, 1.0]) * G / a)
    base = C.single_cylinder_2d_from_3d(a, om, resolution=(16, 1.0), rho=RHO)
    longer = C.single_cylinder_2d_from_3d(a, om, lengths=(36 * a, 72 * a),
                                          resolution=(16, 1.0), rho=RHO)
    np.testing.assert_allclose(longer["a33_2d"], base["a33_2d"], rtol=0.02)
    np.testing.assert_allclose(longer["b33_2d"], base["b33_2d"], rtol=0.02)
    # mesh (short cylinders)
    om = np.sqrt(np.array([1.0, 2.0]) * G / a)
    base = C.single_cylinder_2d_from_3d(a, om, lengths=(12 * a, 24 * a), rho=RHO)
    finer = C.single_cylinder_2d_from_3d(a, om, lengths=(12 * a, 24 * a),
                                         resolution=(32, 0.5), rho=RHO)
    np.testing.assert_allclose(finer["a33_2d"], base["a33_2d"], rtol=0.02)
    np.testing.assert_allclose(finer["b33_2d"], base["b33_2d"], rtol=0.02)


@pytest.mark.slow
def test_capytaine_twin_cylinders_vs_2d_multipoles(capytaine_twin):
    """Two half-immersed cylinders, s/a = 3 and 5, 12 frequencies each, in < 2 minutes.

    Away from the gap resonance the 3D differences agree with the 2D multipole solution; in
    the resonance band only the location of the resonance is asserted (see the module doc).
    """
    C = capytaine_twin
    a = 1.0
    om = np.sqrt(TWIN_KA * G / a)
    S = 2 * np.pi * a**2 / 2
    t0 = time.perf_counter()
    results = {sep: C.twin_cylinder_2d_from_3d(a, sep * a, om, rho=RHO) for sep in (3.0, 5.0)}
    runtime = time.perf_counter() - t0
    print("\ntwin cylinders: capytaine 3D difference vs 2D multipoles, %.1f s" % runtime)
    assert runtime < 240.0   # < 2 min measured on an idle 2-core machine; margin for load
    for sep, out in results.items():
        ca = out["a33_2d"] / (RHO * S)
        cb = out["b33_2d"] / (RHO * om * S)
        ref = [U.twin_semicircle_heave_full(k, sep, rho=RHO, a=a) for k in TWIN_KA]
        ca_ref = np.array([r.added_mass_coefficient for r in ref])
        cb_ref = np.array([r.damping_coefficient for r in ref])
        print("  s/a = %g, panels %s" % (sep, out["panels"]))
        for k, x, xr, y, yr in zip(TWIN_KA, ca, ca_ref, cb, cb_ref):
            print("    K a=%.2f  Ca %8.4f / %8.4f   Cb %8.4f / %8.4f" % (k, x, xr, y, yr))
        for k in TWIN_VALID[sep]:
            i = int(np.argmin(abs(TWIN_KA - k)))
            assert abs(ca[i] - ca_ref[i]) <= 0.03 + 0.02 * abs(ca_ref[i]), (sep, k)
            assert abs(cb[i] - cb_ref[i]) <= 0.01 + 0.05 * cb_ref[i], (sep, k)
        # the gap resonance is where the 2D reference puts it: same damping peak on the grid,
        # negative added mass at (at least two) common grid points
        assert TWIN_KA[np.argmax(cb)] == TWIN_KA[np.argmax(cb_ref)]
        assert np.sum((ca < 0) & (ca_ref < 0)) >= 2
