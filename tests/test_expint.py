"""Accuracy and behaviour of database_builder.expint (Q = e^z E1(z), P = Q + ln z).

Reference: mpmath at 30 digits (independent of scipy); scipy.special.exp1 for dense cross-checks.
Requirement: relative error ≤ 1e-12 for Q, and ≤ max(1e-12 |P|, 1e-13) for P, in the closed
second quadrant Re z ≤ 0, Im z ≥ 0, |z| ≤ 150 (the implementation achieves ~1e-15, and the tests
use a 10× tighter bound than required so that a regression shows up before it matters).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import special

mp = pytest.importorskip("mpmath")

from database_builder.expint import (  # noqa: E402
    EULER_GAMMA,
    exp_e1,
    exp_e1_and_plus_log,
    exp_e1_plus_log,
)

RTOL_Q = 1e-13
RTOL_P = 1e-13
ATOL_P = 1e-14


# ---------------------------------------------------------------------------------------------
# reference
# ---------------------------------------------------------------------------------------------
def _mp_ref(z):
    """(Q, P) at one point with mpmath, branch from Im z → +0 on the negative real axis."""
    with mp.workdps(30):
        zz = mp.mpc(z.real, z.imag)
        if z.imag == 0 and z.real < 0:
            x = -zz.real
            e1 = -mp.ei(x) - 1j * mp.pi
            lg = mp.log(x) + 1j * mp.pi
        else:
            e1 = mp.e1(zz)
            lg = mp.log(zz)
        q = mp.exp(zz) * e1
        return complex(q), complex(q + lg)


def mp_ref(z):
    z = np.asarray(z, dtype=complex).ravel()
    out = np.array([_mp_ref(v) for v in z])
    return out[:, 0], out[:, 1]


def rel_err_q(q, ref):
    return np.abs(q - ref) / np.abs(ref)


def err_p(p, ref):
    """Error of P in units of the allowed error max(RTOL_P |P|, ATOL_P)."""
    return np.abs(p - ref) / np.maximum(RTOL_P * np.abs(ref), ATOL_P)


def check_against_mpmath(z, label):
    z = np.asarray(z, dtype=complex).ravel()
    rq, rp = mp_ref(z)
    q = exp_e1(z)
    p = exp_e1_plus_log(z)
    eq = rel_err_q(q, rq)
    ep = err_p(p, rp)
    iq, ip = int(np.argmax(eq)), int(np.argmax(ep))
    assert eq[iq] <= RTOL_Q, f"{label}: Q rel err {eq[iq]:.3g} at z={z[iq]!r}"
    assert ep[ip] <= 1.0, f"{label}: P err {ep[ip]:.3g}×tol at z={z[ip]!r}"
    return eq.max(), (np.abs(p - rp) / np.maximum(np.abs(rp), 1.0)).max()


# ---------------------------------------------------------------------------------------------
# accuracy against mpmath in the second quadrant
# ---------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_dense_cartesian_grid_of_the_region():
    re = np.linspace(-60.0, 0.0, 49)
    im = np.concatenate([[0.0], np.geomspace(1e-9, 1.0, 10), np.linspace(1.25, 150.0, 30)])
    z = (re[:, None] + 1j * im[None, :]).ravel()
    z = z[z != 0]
    check_against_mpmath(z, "cartesian grid")


@pytest.mark.slow
def test_dense_polar_grid_of_the_region():
    r = np.geomspace(1e-3, 150.0, 44)
    th = np.linspace(np.pi / 2, np.pi, 25)
    z = (r[:, None] * np.exp(1j * th[None, :])).ravel()
    z = z.real + 1j * np.abs(z.imag)            # exp(iπ) has Im = 1.2e-16 > 0: keep it
    z = np.concatenate([z, -r + 0j, 1j * r])    # exactly on both axes as well
    check_against_mpmath(z, "polar grid")


def test_negative_real_axis_is_the_limit_from_above():
    x = np.concatenate([np.geomspace(1e-12, 150.0, 120), np.linspace(0.4, 60.0, 80)])
    z = -x + 0j
    assert not np.signbit(z.imag).any()
    check_against_mpmath(z, "negative real axis")
    # explicit form: Q(−x + i0) = −e^{−x} Ei(x) − iπ e^{−x}
    q = exp_e1(z)
    expected = -np.exp(-x) * special.expi(x) - 1j * np.pi * np.exp(-x)
    np.testing.assert_allclose(q, expected, rtol=1e-13, atol=0)
    # ... and the same as scipy with +0.0
    np.testing.assert_allclose(q, np.exp(z) * special.exp1(z), rtol=1e-13, atol=0)
    p = exp_e1_plus_log(z)
    np.testing.assert_allclose(p, q + np.log(x) + 1j * np.pi, rtol=1e-13, atol=1e-14)


def test_negative_zero_imaginary_part_also_means_from_above():
    x = np.linspace(0.25, 150.0, 97)
    plus = -x + 0j
    minus = -(x + 0j)                        # negation gives Im = −0.0
    assert np.signbit(minus.imag).all()
    np.testing.assert_array_equal(exp_e1(minus), exp_e1(plus))
    np.testing.assert_array_equal(exp_e1_plus_log(minus), exp_e1_plus_log(plus))
    assert exp_e1(complex(-0.0, -0.0)) == exp_e1(0j)


def test_continuity_across_im_zero_from_above():
    x = np.linspace(0.3, 60.0, 41)
    on = exp_e1(-x + 0j)
    above = exp_e1(-x + 1e-9j)
    np.testing.assert_allclose(above, on, rtol=1e-8)
    pon = exp_e1_plus_log(-x + 0j)
    pabove = exp_e1_plus_log(-x + 1e-9j)
    np.testing.assert_allclose(pabove, pon, rtol=1e-8)


def test_z_zero_exact():
    for z0 in (0j, 0.0, complex(-0.0, 0.0), complex(0.0, -0.0), 0):
        p = exp_e1_plus_log(z0)
        assert p == complex(-EULER_GAMMA, 0.0), z0
        assert exp_e1(z0) == complex(np.inf, 0.0)
    assert EULER_GAMMA == float(np.euler_gamma)
    arr = exp_e1_plus_log(np.array([0j, 1e-3j, 0j]))
    assert arr[0] == arr[2] == -EULER_GAMMA


def test_tiny_modulus_smooth_and_accurate():
    r = np.geomspace(1e-300, 0.7, 60)
    th = np.linspace(np.pi / 2, np.pi, 7)
    z = (r[:, None] * np.exp(1j * th[None, :])).ravel()
    z = np.concatenate([z.real + 1j * np.abs(z.imag), -r + 0j, 1j * r])
    check_against_mpmath(z, "tiny |z|")
    # P = e^z H + (1 − e^z) ln z = −γ + z (1 − γ − ln z) + O(z² ln z): continuous at 0 and
    # free of cancellation (the −ln z of Q and the +ln z cancel analytically, not numerically)
    zt = z[np.abs(z) < 1e-6]
    p = exp_e1_plus_log(zt)
    lz = np.log(zt)
    first_order = -EULER_GAMMA + zt * (1 - EULER_GAMMA - lz)
    assert np.all(np.abs(p - first_order) <= np.abs(zt) ** 2 * (np.abs(lz) + 2) + 2e-16)


def test_imaginary_axis():
    y = np.concatenate([np.geomspace(1e-12, 150.0, 150), np.linspace(0.45, 0.55, 11)])
    check_against_mpmath(1j * y, "imaginary axis")
    check_against_mpmath(-1e-12 + 1j * y, "just left of the imaginary axis")


def test_large_modulus():
    rng = np.random.default_rng(3)
    r = np.geomspace(60.0, 400.0, 40)
    th = rng.uniform(np.pi / 2, np.pi, 40)
    z = r * np.exp(1j * th)
    z = np.concatenate([z, -r + 0j, 1j * r, -60.0 + 1j * r, -r + 1e-3j])
    check_against_mpmath(z, "large |z|")


def test_method_boundaries():
    # max(|Re z|, Im z) = 2^e separates the power series (< 1/2), the table levels and the
    # asymptotic series (>= 256): check both sides of every boundary
    rng = np.random.default_rng(4)
    pts = []
    for e in range(-1, 9):
        b = 2.0 ** e
        for s in (np.nextafter(b, 0), b, np.nextafter(b, np.inf), b * (1 - 1e-9), b * (1 + 1e-9)):
            t = rng.uniform(0, s, 4)
            pts += list(-s + 1j * t) + list(-t + 1j * s) + [-s + 1j * s, -s + 0j, 1j * s]
    check_against_mpmath(np.array(pts), "method boundaries")


def test_random_points_of_the_region():
    rng = np.random.default_rng(5)
    n = 1500
    z = -60.0 * rng.random(n) + 1j * 150.0 * rng.random(n)
    zn = -60.0 * rng.random(n // 3) + 1j * 10.0 ** rng.uniform(-12, 1, n // 3)   # near the axis
    check_against_mpmath(np.concatenate([z, zn]), "random")


# ---------------------------------------------------------------------------------------------
# agreement with scipy.special.exp1 (dense), inside and outside the BEM domain
# ---------------------------------------------------------------------------------------------
def scipy_q(z):
    with np.errstate(all="ignore"):
        return np.exp(z) * special.exp1(z)


def test_agrees_with_scipy_dense_second_quadrant():
    re = np.linspace(-60.0, 0.0, 301)
    im = np.linspace(0.0, 150.0, 301)
    z = (re[:, None] + 1j * im[None, :]).ravel()
    z = z[z != 0]
    q = exp_e1(z)
    np.testing.assert_allclose(q, scipy_q(z), rtol=3e-14, atol=0)   # scipy itself: ~5e-15
    p = exp_e1_plus_log(z)
    np.testing.assert_allclose(p, scipy_q(z) + np.log(z), rtol=3e-14, atol=1e-14)


def test_lower_half_plane_by_conjugate_symmetry():
    rng = np.random.default_rng(6)
    z = -150.0 * rng.random(4000) - 1j * 150.0 * rng.random(4000)
    z = np.concatenate([z, -rng.random(200) - 1j * rng.random(200)])
    np.testing.assert_allclose(exp_e1(z), scipy_q(z), rtol=3e-14, atol=0)
    np.testing.assert_allclose(exp_e1_plus_log(z), scipy_q(z) + np.log(z), rtol=3e-14, atol=1e-14)
    np.testing.assert_array_equal(exp_e1(z), np.conj(exp_e1(np.conj(z))))


def test_right_half_plane():
    rng = np.random.default_rng(7)
    z = 300.0 * rng.random(4000) + 1j * 300.0 * (rng.random(4000) - 0.5)
    z = np.concatenate([z, 3.0 * rng.random(500) + 3j * (rng.random(500) - 0.5)])
    # scipy's own series loses up to ~1.5e-12 for 1 < |z| < 5 in the right half-plane ...
    np.testing.assert_allclose(exp_e1(z), scipy_q(z), rtol=5e-12, atol=0)
    # ... so the tight check is against mpmath
    rng2 = np.random.default_rng(8)
    zr = 10.0 ** rng2.uniform(-4, np.log10(300.0), 300) * np.exp(1j * rng2.uniform(0, np.pi / 2, 300))
    check_against_mpmath(np.concatenate([zr, np.geomspace(1e-5, 300, 40) + 0j]), "right half-plane")


# ---------------------------------------------------------------------------------------------
# interface
# ---------------------------------------------------------------------------------------------
def test_pair_equals_single_calls():
    rng = np.random.default_rng(9)
    z = np.concatenate([-60.0 * rng.random(500) + 1j * 150.0 * rng.random(500),
                        [0j, 0.1j, -0.3 + 0j, 300j, -1000.0 + 0j, complex(-2, -0.0), 1 - 1j]])
    q, p = exp_e1_and_plus_log(z)
    np.testing.assert_array_equal(q, exp_e1(z))
    np.testing.assert_array_equal(p, exp_e1_plus_log(z))
    fin = z != 0
    zu = z[fin].real + 1j * np.abs(z[fin].imag)       # −0.0 is read as +0.0
    lg = np.log(zu)
    lg = np.where(z[fin].imag < 0, np.conj(lg), lg)
    np.testing.assert_allclose(p[fin] - q[fin], lg, rtol=1e-12, atol=1e-13)


def test_results_do_not_depend_on_the_array_they_come_in():
    """The three dispatch paths (all-table, mostly-table, mostly-other) and scalars agree.

    Only to rounding: numpy's SIMD complex loops (FMA) may round differently from the scalar
    loop, so bitwise equality across array lengths is not something numpy itself guarantees.
    """
    rng = np.random.default_rng(10)
    table = -60.0 * rng.random(300) + 1j * 150.0 * rng.random(300)
    other = np.concatenate([0.3 * (-rng.random(50) + 1j * rng.random(50)), -300.0 + 1j * rng.random(50)])
    same = dict(rtol=1e-15, atol=1e-16)
    for f in (exp_e1, exp_e1_plus_log):
        ref_t = f(table)
        ref_o = f(other)
        mostly_table = f(np.concatenate([table, other[:10]]))
        mostly_other = f(np.concatenate([table[:10], other]))
        np.testing.assert_allclose(mostly_table[:300], ref_t, **same)
        np.testing.assert_allclose(mostly_table[300:], ref_o[:10], **same)
        np.testing.assert_allclose(mostly_other[:10], ref_t[:10], **same)
        np.testing.assert_allclose(mostly_other[10:], ref_o, **same)
        scal = np.array([f(v) for v in np.concatenate([table[:20], other[::10]])])
        np.testing.assert_allclose(scal, np.concatenate([ref_t[:20], ref_o[::10]]), **same)


def test_long_arrays_equal_their_chunks_evaluated_alone():
    """Arrays of more than two chunks (the builder's case) decide the tables' range once for the
    whole array and overwrite the few elements outside it afterwards: element by element the
    same values as the same elements in short arrays (all-table, mixed near 0 and beyond the
    tables, NaN, mostly outside the tables), bitwise where the same kernel runs."""
    rng = np.random.default_rng(11)
    n = 3 * 8192 + 17
    table = -60.0 * rng.random(n) + 1j * 150.0 * rng.random(n)
    tiny = 1e-3 * (-rng.random(40) + 1j * rng.random(40))
    huge = -300.0 + 1j * rng.random(40)
    cases = {"all table": table,
             "mixed": np.concatenate([table[:9000], tiny, table[9000:], huge, [np.nan, 0j]]),
             "mostly outside": np.concatenate([np.resize(tiny, n), table[:100]])}
    for f in (exp_e1, exp_e1_plus_log):
        for name, z in cases.items():
            with np.errstate(all="raise"):       # no floating-point warnings escape
                got = f(z)
            alone = np.concatenate([f(z[a:a + 500]) for a in range(0, z.size, 500)])
            np.testing.assert_array_equal(got, alone, err_msg=name)


def test_shapes_dtypes_and_inputs_untouched():
    z = -3.0 + 2.0j
    assert isinstance(exp_e1(z), np.complex128)
    assert isinstance(exp_e1_plus_log(z), np.complex128)
    assert np.ndim(exp_e1(np.asarray(z))) == 0
    a = (-np.arange(1.0, 13.0) + 1j * np.arange(12.0)).reshape(3, 4)
    a_copy = a.copy()
    assert exp_e1(a).shape == (3, 4)
    assert exp_e1_plus_log(a).shape == (3, 4)
    np.testing.assert_array_equal(a, a_copy)
    np.testing.assert_array_equal(exp_e1(a[:, ::2]), exp_e1(a)[:, ::2])      # non-contiguous
    np.testing.assert_array_equal(exp_e1(a.T), exp_e1(a).T)
    assert exp_e1(np.zeros((2, 0))).shape == (2, 0)
    assert exp_e1([]).shape == (0,)
    np.testing.assert_array_equal(exp_e1([-1.0, -2.0]), exp_e1(np.array([-1 + 0j, -2 + 0j])))
    np.testing.assert_array_equal(exp_e1(np.complex64(-1 + 1j)), exp_e1(complex(np.complex64(-1 + 1j))))
    m = -(np.arange(1.0, 5.0) + 0j)            # Im = −0.0 must not be modified in the caller's array
    exp_e1(m)
    assert np.signbit(m.imag).all()


def test_non_finite_inputs():
    with np.errstate(all="raise"):             # no floating-point warnings escape either
        q = exp_e1(np.array([np.nan, complex(np.nan, 1.0), complex(-1.0, np.nan), -2 + 1j]))
        assert np.isnan(q[:3]).all() and np.isfinite(q[3])
        assert exp_e1(complex(np.inf, 0.0)) == 0
        assert np.isfinite(exp_e1(np.array([complex(-np.inf, 0.0), complex(0.0, np.inf)]))).all()
        assert exp_e1_plus_log(np.inf) == complex(np.inf, 0.0)
        assert np.isnan(exp_e1_plus_log(np.nan))
