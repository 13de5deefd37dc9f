"""The 2D section solver against independent references: direct quadrature of the Green
function, Ursell's multipole solution, the far-field energy balance, Green's reciprocity, the
long-wave limit, the irregular frequencies of a rectangle, and panel convergence."""
import numpy as np
import pytest
from scipy import integrate

from database_builder.hull import Station, waterline_beam
from database_builder.green import green_function, log_panel_integrals, wave_panel_integrals
from database_builder.section import SectionGeometryError, solve_section
from references.ursell import semicircle_heave

G = 9.81


def semicircle(a=1.0, n=801):
    th = np.linspace(-np.pi / 2, np.pi / 2, n)
    return a * np.sin(th), a - a * np.cos(th)          # keel at the baseline, waterline at z = a


def wigley_midship(B=0.3, T=0.1875, top=0.15, n=60):
    zp = np.linspace(-T, top, n)
    yo = np.where(zp < 0, 0.5 * B * (1 - (zp / T) ** 2), 0.5 * B)
    return np.r_[-yo[::-1], yo[1:]], np.r_[zp[::-1], zp[1:]] + T


def rectangle(B=2.0, T=1.0, top=1.5):
    return np.array([-B / 2, -B / 2, B / 2, B / 2]), np.array([top, 0.0, 0.0, top])


# ---------------------------------------------------------------------------------------------
# Green function
# ---------------------------------------------------------------------------------------------
def green_by_quadrature(y, z, xi, eta, K):
    """Wehausen & Laitone's integral form, principal value by QUADPACK's Cauchy weight."""
    Y, Z = y - xi, z + eta
    f = lambda k: np.exp(k * Z) * np.cos(k * Y)
    pv = integrate.quad(f, 0, 2 * K, weight="cauchy", wvar=K, limit=400)[0]
    tail = integrate.quad(lambda k: f(k) / (k - K), 2 * K, np.inf, limit=800)[0]
    return (np.log(np.hypot(Y, z - eta)) - np.log(np.hypot(Y, z + eta)) - 2 * (pv + tail)
            - 2j * np.pi * np.exp(K * Z) * np.cos(K * Y))


@pytest.mark.parametrize("y,z,xi,eta,K", [
    (0.3, -0.2, 0.1, -0.5, 2.0), (1.5, -0.1, -0.4, -0.3, 1.0), (0.0, -0.7, 0.0, -0.2, 3.0),
    (-0.3, -0.4, 0.5, -0.1, 0.5), (0.9, -0.6, 0.2, -0.8, 0.2)])
def test_green_function_closed_form_equals_integral_form(y, z, xi, eta, K):
    assert abs(green_function(y, z, xi, eta, K) - green_by_quadrature(y, z, xi, eta, K)) < 1e-9


def test_green_function_satisfies_free_surface_condition_and_radiates():
    K, xi, eta, h = 1.7, 0.2, -0.4, 1e-5
    for y in (-2.0, 0.5, 3.0):
        d_dz = (green_function(y, -h, xi, eta, K) - green_function(y, -3 * h, xi, eta, K)) / (2 * h)
        g0 = green_function(y, -2 * h, xi, eta, K)
        assert abs(d_dz - K * g0) < 1e-4 * abs(g0)
    # far away G → −2πi e^{Kz} e^{iK|y−ξ|}: outgoing waves for e^{−iωt}
    y = xi + 60 * 2 * np.pi / K
    far = green_function(y, -0.1, xi, eta, K)
    assert abs(far - (-2j * np.pi * np.exp(K * (-0.1 + eta)) * np.exp(1j * K * (y - xi)))) < 1e-3


def test_panel_integrals_equal_gauss_quadrature_of_the_point_function():
    xg, wg = np.polynomial.legendre.leggauss(200)
    K, h = 2.0, 1e-6

    def quad(fy, fz, ay, az, by, bz):
        s = (xg + 1) / 2
        return np.sum(green_function(fy, fz, ay + s * (by - ay), az + s * (bz - az), K) * wg / 2) \
            * np.hypot(by - ay, bz - az)

    def ours(fy, fz, ay, az, by, bz):
        one = lambda v: np.array([[v]])
        i_r, gy_r, gz_r = log_panel_integrals(one(fy), one(fz), one(ay), one(az), one(by), one(bz))
        i_i, gy_i, gz_i = log_panel_integrals(one(fy), one(fz), one(ay), one(-az), one(by), one(-bz))
        i_w, j_y, j_z = wave_panel_integrals(np.array([K]), np.array([fy]), np.array([fz]),
                                             np.array([ay, by]), np.array([az, bz]),
                                             np.array([0]), np.array([1]))
        return ((i_r - i_i + i_w)[0, 0, 0], (gy_r + gy_i + j_y)[0, 0, 0],
                (gz_r + gz_i + j_z)[0, 0, 0])

    # field points beside, above (panel split where y = ξ) and below panels, sources on z = 0
    for c in [(0.5, -0.3, 0.1, -0.2, 0.4, -0.6), (0.3, -0.3, 0.1, -0.2, 0.6, -0.5),
              (0.2, -0.1, 0.6, 0.0, 0.1, 0.0), (0.8, -0.05, 0.6, 0.0, 0.1, 0.0)]:
        p, gy, gz = ours(*c)
        assert abs(p - quad(*c)) < 1e-10
        assert abs(gy - (quad(c[0] + h, *c[1:]) - quad(c[0] - h, *c[1:])) / (2 * h)) < 1e-7
        assert abs(gz - (quad(c[0], c[1] + h, *c[2:]) - quad(c[0], c[1] - h, *c[2:])) / (2 * h)) < 1e-7


# ---------------------------------------------------------------------------------------------
# heaving semicircle: Ursell's multipole solution, energy balance, reciprocity
# ---------------------------------------------------------------------------------------------
KA = np.array([0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5])


@pytest.fixture(scope="module")
def semicircle_result():
    y, z = semicircle()
    omega = np.sqrt(KA * G)
    return solve_section(y, z, 1.0, 0.0, omega, [0.05, 0.5, 1.0, 2.0], rho=1.0, g=G,
                         far_field=True)


def test_semicircle_added_mass_and_damping_match_ursell_within_2_percent(semicircle_result):
    r = semicircle_result
    ref = np.array([semicircle_heave(ka, rho=1.0, a=1.0, g=G) for ka in KA])
    np.testing.assert_allclose(r.added_mass, ref[:, 0], rtol=0.02)
    np.testing.assert_allclose(r.radiation_damping, ref[:, 1], rtol=0.02)
    # and in fact much closer at the default density
    assert np.max(np.abs(r.added_mass / ref[:, 0] - 1)) < 0.005


def test_damping_equals_far_field_wave_energy_flux(semicircle_result):
    r = semicircle_result
    np.testing.assert_allclose(r.far_field_damping, r.radiation_damping, rtol=0.01)


def test_twin_hull_damping_equals_far_field_energy_flux():
    y, z = wigley_midship()
    omega = np.linspace(2.0, 12.0, 9)
    r = solve_section(y, z, 0.1875, 0.9, omega, [], rho=1000.0, far_field=True)
    np.testing.assert_allclose(r.far_field_damping, r.radiation_damping, rtol=0.01,
                               atol=1e-3 * r.radiation_damping.max())


def test_diffraction_direct_equals_haskind_reciprocity(semicircle_result):
    r = semicircle_result
    np.testing.assert_allclose(r.diffraction, r.diffraction_haskind, rtol=0.01)
    y, z = wigley_midship()
    t = solve_section(y, z, 0.1875, 0.9, [3.0, 6.0, 9.0], [1.0, 3.0, 6.0], rho=1000.0)
    np.testing.assert_allclose(t.diffraction, t.diffraction_haskind, rtol=0.01)


def test_long_wave_limit_excitation_tends_to_hydrostatic_beam():
    """f_FK + f_D → ρg·(total waterline beam) as k → 0 (and ωe = ω0 → 0 at zero speed)."""
    y, z = wigley_midship()
    rho = 1000.0
    beam = 2 * waterline_beam(Station(0.0, y, z), 0.1875)      # both demi-hulls, the polyline's
    errors = []
    for k in (1e-2, 1e-3, 1e-4):
        w = np.sqrt(G * k)
        r = solve_section(y, z, 0.1875, 0.9, [w], [k], rho=rho)
        errors.append(abs((r.froude_krylov[0] + r.diffraction[0, 0]) / (rho * G * beam) - 1))
    assert errors[-1] < 1e-3
    assert errors[0] > errors[1] > errors[2]            # and the error shrinks with k
    # and the Froude–Krylov force of a flat-bottomed box is exactly ρ g B e^{−kT}
    yb, zb = rectangle(B=2.0, T=1.0)
    r = solve_section(yb, zb, 1.0, 0.0, [1.0], [0.3, 1.0], rho=rho)
    np.testing.assert_allclose(r.froude_krylov, rho * G * 2.0 * np.exp(-np.array([0.3, 1.0])),
                               rtol=1e-12)


# ---------------------------------------------------------------------------------------------
# irregular frequencies and convergence
# ---------------------------------------------------------------------------------------------
def test_lid_removes_the_irregular_frequency_of_a_rectangle():
    """First symmetric irregular frequency of a B×T rectangle: K = (π/B) coth(πT/B)."""
    B, T = 2.0, 1.0
    K_irr = np.pi / B / np.tanh(np.pi * T / B)
    K = K_irr * np.linspace(0.9, 1.1, 41)
    K = np.sort(np.r_[K, K_irr * (1 + 1e-3)])
    omega = np.sqrt(K * G)
    y, z = rectangle(B, T)
    plain = solve_section(y, z, T, 0.0, omega, [], rho=1.0, remove_irregular_frequencies=False)
    ours = solve_section(y, z, T, 0.0, omega, [], rho=1.0)

    def roughness(v):  # largest deviation from the line through the neighbours, relative
        t = (K[1:-1] - K[:-2]) / (K[2:] - K[:-2])
        return np.max(np.abs(v[1:-1] - ((1 - t) * v[:-2] + t * v[2:])) / np.abs(v[1:-1]))

    assert roughness(plain.added_mass) > 0.05          # the plain method spikes...
    assert roughness(ours.added_mass) < 0.002          # ...ours is smooth across K_irr
    assert roughness(ours.radiation_damping) < 0.002
    # away from the irregular frequency both methods agree
    away = np.abs(K / K_irr - 1) > 0.08
    np.testing.assert_allclose(ours.added_mass[away], plain.added_mass[away], rtol=0.01)


def test_coefficients_converge_when_panels_are_doubled():
    y, z = wigley_midship()
    omega = np.linspace(2.0, 14.0, 7)
    k = [1.0, 4.0]
    base = solve_section(y, z, 0.1875, 0.9, omega, k, rho=1000.0, n_panels=20)
    fine = solve_section(y, z, 0.1875, 0.9, omega, k, rho=1000.0, n_panels=40)
    # relative to each coefficient's scale over the range: a33 crosses zero in the gap
    # resonance of the twin section, where a pointwise relative change means nothing
    np.testing.assert_allclose(base.added_mass, fine.added_mass, rtol=0.005,
                               atol=0.005 * np.abs(fine.added_mass).max())
    np.testing.assert_allclose(base.radiation_damping, fine.radiation_damping, rtol=0.005,
                               atol=0.005 * fine.radiation_damping.max())
    np.testing.assert_allclose(base.diffraction, fine.diffraction, rtol=0.005,
                               atol=0.005 * np.abs(fine.diffraction).max())


def test_dry_and_degenerate_sections_give_zero():
    y, z = wigley_midship()
    r = solve_section(y, z, 0.0, 0.9, [3.0], [1.0])
    assert r.added_mass[0] == 0 and r.froude_krylov[0] == 0
    r = solve_section(np.zeros(5), np.linspace(0, 0.3, 5), 0.2, 0.9, [3.0], [1.0])
    assert r.added_mass[0] == 0


def test_bad_contours_are_rejected_with_a_clear_message():
    with pytest.raises(SectionGeometryError, match="intersects itself"):
        solve_section([-0.1, 0.1, -0.1, 0.1], [0.3, 0.0, 0.0, 0.3], 0.1, 0.9, [3.0])
    with pytest.raises(SectionGeometryError, match="not single-valued in z"):
        solve_section([-0.1, -0.1, 0.0, 0.1, 0.1], [0.3, 0.0, 0.1, 0.0, 0.3], 0.1, 0.9, [3.0])
    y, z = semicircle()
    with pytest.raises(SectionGeometryError, match="y increases overall"):    # reversed order
        solve_section(y[::-1], z[::-1], 1.0, 0.0, [1.0])
    with pytest.raises(ValueError, match="draught must be finite"):
        solve_section(y, z, np.nan, 0.0, [1.0])


def test_bad_frequencies_are_rejected_with_a_clear_message():
    y, z = semicircle()
    with pytest.raises(ValueError, match="omega must be positive"):
        solve_section(y, z, 1.0, 0.0, [0.0, 1.0])
    with pytest.raises(ValueError, match="wavenumber must be non-negative"):
        solve_section(y, z, 1.0, 0.0, [1.0], [np.nan])
