"""Forward-speed formulation of the memory model (fmu_src/memory_speed.py, issue 18 item 2).

References: the frequency-domain strip theory (eqs. 6-13, fmu_src.model.strip_theory_coefficients)
of the same sectional coefficients, the U = 0 limit (every form the zero-speed model), the full
state matrix (its unstable eigenvalue is the growth of the simulated free motion), the energy of
a free decay, and spectral analysis (variance = int |RAO|^2 S)."""
import math

import numpy as np
import pytest

from fmu_src.memory_speed import MEMORY_SPEED_TERMS, memory_raos, radiation_impedance
from fmu_src.model import forward_speed_range, strip_theory_coefficients, wave_frequency_range
from fmu_src.sea_simulator import SeaSimulator
from test_memory_radiation import steady_response, w0_for_encounter


def fn_speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def speeds(db):
    return [0.0, 0.226, 0.4, 0.677, forward_speed_range(db)[1] / math.sqrt(db.g * db.length)]


# ------------------------------------------------------------------------------ formulation
def test_every_form_is_the_zero_speed_model_at_u_0(wigley_db):
    """At U = 0 every form is the same model (w = V, no convection): bit-identical steps."""
    runs = []
    for form in MEMORY_SPEED_TERMS:
        sim = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=0.04,
                           peak_period=1.4, mode="quasi_nonlinear", max_step_fraction=0.15,
                           ramp_periods=1, memory_speed_terms=form)
        for _ in range(20):
            sim.step(0.05)
        runs.append((sim.state, sim.radiation.memory_state))
    for st, X in runs[1:]:
        assert np.array_equal(st, runs[0][0]) and np.array_equal(X, runs[0][1])


def _integrals(wb, x, a, b):
    w, wx, e, ex = wb
    out = {}
    for k, v in (("a", a), ("b", b)):
        out.update({f"{k}:w": w @ v, f"{k}:wx": wx @ v, f"{k}:wxx": (wx * x) @ v,
                    f"{k}:e": e @ v, f"{k}:ex": ex @ v, f"{k}:exx": (ex * x) @ v})
    return out


@pytest.mark.parametrize("fn, omega", [(0.226, 4.0), (0.677, 7.3)])
def test_impedance_of_the_forms_against_eqs_6_13(wigley_db, fn, omega):
    """"stf" is eqs. 6-13 of the sectional a, b; "infinite_frequency" is eqs. 6-13 at U = 0
    plus the speed terms of eqs. 6-13 of a_inf alone (b(inf) = 0): the STF terms in the limit
    w -> inf (Fonseca & Guedes Soares 1998)."""
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    rng = np.random.default_rng(3)
    x, wb = sim.radiation.x, sim.radiation._wb
    a = 50 + 30 * rng.random(x.size)
    b = 40 * rng.random(x.size)
    ainf = 0.8 * a
    U = fn_speed(wigley_db, fn)

    def AB(c):
        return (np.array([[c["A33"], c["A35"]], [c["A53"], c["A55"]]]),
                np.array([[c["B33"], c["B35"]], [c["B53"], c["B55"]]]))

    def Z(form):
        z = radiation_impedance(form, wb, x, a, b, ainf, U, omega)
        return z.real / omega ** 2, z.imag / omega
    I, I0 = _integrals(wb, x, a, b), _integrals(wb, x, ainf, 0 * b)
    A, B = AB(strip_theory_coefficients(I, U, omega))
    np.testing.assert_allclose(Z("stf")[0], A, rtol=1e-12, atol=1e-12 * np.abs(A).max())
    np.testing.assert_allclose(Z("stf")[1], B, rtol=1e-12, atol=1e-12 * np.abs(B).max())
    A0, B0 = AB(strip_theory_coefficients(I, 0.0, omega))
    Ai, Bi = AB(strip_theory_coefficients(I0, U, omega))
    Ai0, Bi0 = AB(strip_theory_coefficients(I0, 0.0, omega))
    Aref, Bref = A0 + Ai - Ai0, B0 + Bi - Bi0
    Af, Bf = Z("infinite_frequency")
    np.testing.assert_allclose(Af, Aref, rtol=1e-12, atol=1e-12 * np.abs(Aref).max())
    np.testing.assert_allclose(Bf, Bref, rtol=1e-12, atol=1e-12 * np.abs(Bref).max())


@pytest.mark.parametrize("form, fn, k", [("convected", 0.226, 8), ("convected", 0.677, 12),
                                         ("convected", 0.677, 30),
                                         ("infinite_frequency", 0.677, 12),
                                         ("stf", 0.226, 8)])
def test_time_domain_steady_state_equals_the_frequency_domain_of_the_form(wigley_db, form, fn,
                                                                         k):
    """The memory model in a regular wave (linear) stays on the harmonic motion of
    memory_raos (eqs. 6-20 of the fitted coefficients with the form's radiation) for 12
    periods within 0.5 % (w_e on a database sample).  Fn 0.677 has no such steady state with
    "stf" (test_static_pitch_divergence_...)."""
    g = wigley_db.g
    U = fn_speed(wigley_db, fn)
    w0 = w0_for_encounter(float(wigley_db.omega[k]), U, g)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.01, wave_frequency=w0, forward_speed=U,
                       mode="linear", ramp_periods=0, max_step_fraction=0.05,
                       memory_speed_terms=form)
    ref = np.array([v[0] for v in memory_raos(sim, [w0])])
    H = steady_response(sim, n_periods=12, start=ref)
    assert np.abs(H - ref).max() / np.abs(ref).max() < 0.005, (H, ref)


# ------------------------------------------------------------------------------ stability
def test_state_matrix_eigenvalue_is_the_growth_of_the_simulated_free_motion(wigley_db):
    """growth_rate uses the state matrix of the memory states per distinct pole (two per pole,
    issue 21): its unstable eigenvalue ("stf", Fn 0.677, real) is the growth rate of a free
    motion the time integration gives (log slope of pitch over 6-8 s from a 1e-6 rad start,
    within 0.5 %), the matrix's analytic memory columns equal the right-hand side's response
    to a unit memory state, and T maps a state to the per-station states of memory_state."""
    U = fn_speed(wigley_db, 0.677)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, forward_speed=U, mode="linear",
                       memory_speed_terms="stf", validity="ignore")
    A, T = sim.radiation.reduced_state_matrix()
    F = sim.radiation.state_matrix()
    assert A.shape == F.shape == (4 + 4 * sim.radiation._poles.size,) * 2
    ev = np.linalg.eigvals(F)
    top = ev[int(np.argmax(ev.real))]
    assert top.real > 0.1 and abs(top.imag) < 1e-9
    sim.state = [0.0, 1e-6, 0.0, 0.0]
    pitch = {}
    for i in range(1, 401):
        sim.step(0.02)
        if i in (300, 400):
            pitch[i] = sim.state[1]
    slope = math.log(pitch[400] / pitch[300]) / 2.0
    assert slope == pytest.approx(top.real, rel=5e-3)
    cols = list(np.random.default_rng(1).choice(np.arange(4, F.shape[0]), 12, replace=False))
    F2 = sim.radiation.state_matrix(columns=cols)
    np.testing.assert_allclose(F2[:, cols], F[:, cols], rtol=0, atol=1e-12 * np.abs(F).max())
    Y = sim.radiation.memory_pole_state
    z = np.concatenate((sim.state, Y.real.ravel(), Y.imag.ravel()))
    X = sim.radiation.memory_state
    full = T @ z
    nx = X.size
    np.testing.assert_allclose(full[4:4 + nx] + 1j * full[4 + nx:], X.ravel(), rtol=1e-14,
                               atol=1e-14 * np.abs(X).max())


@pytest.mark.parametrize("which", ["test", "shipped"])
def test_convected_form_has_no_growing_eigenvalue_at_any_speed(wigley_db, shipped_db, which):
    """Issue 18 item 2: the frozen linear memory system of "convected" (the linear mode; the
    quasi-non-linear mode linearises to it about calm water, test_quasi_nonlinear_free_decay_...)
    has no eigenvalue with a real part above 1e-9 1/s at Fn 0, 0.226, 0.4, 0.677 and the
    database's maximum (0.7), on the tests' and the shipped database; "stf" (the default)
    diverges at 0.677."""
    db = wigley_db if which == "test" else shipped_db
    for fn in speeds(db):
        sim = SeaSimulator(db, wave_amplitude=0.0, forward_speed=fn_speed(db, fn),
                           mode="linear", memory_speed_terms="convected")
        assert sim.growth_rate <= 1e-9, (fn, sim.growth_rate)
    stf = SeaSimulator(db, wave_amplitude=0.0, forward_speed=fn_speed(db, 0.677),
                       mode="linear", memory_speed_terms="stf")
    assert stf.growth_rate > 0.5


@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
def test_free_decay_at_fn_0_677_and_the_maximum_speed(shipped_db, mode):
    """Calm water, released from heave 1 cm and pitch 10 mrad at Fn 0.677 and 0.7: the motion
    decays in both modes (after 30 s below 5 % of the start), while "stf" diverges."""
    for fn, form, grows in ((0.677, "convected", False), (0.7, "convected", False),
                            (0.677, "stf", True)):
        sim = SeaSimulator(shipped_db, wave_amplitude=0.0, mode=mode, max_step_fraction=0.15,
                           forward_speed=fn_speed(shipped_db, fn), memory_speed_terms=form)
        sim.state = [0.01, 0.01, 0.0, 0.0]
        peak = 0.0
        for i in range(300):
            sim.step(0.1)
            big = max(abs(sim.state[0]), abs(sim.state[1])) / 0.01
            if i >= 270 or big > 10.0:
                peak = max(peak, big)
            if big > 10.0:                   # diverging: stop before the tables' range ends
                break
        assert (peak > 1.0) if grows else (peak < 0.05), (fn, form, peak)


@pytest.mark.parametrize("mode, hs", [("linear", 0.02), ("quasi_nonlinear", 0.08)])
def test_jonswap_at_fn_0_677_is_finite_and_stationary(shipped_db, mode, hs):
    """Issue 18 item 2 (short version of benchmarks/bench_memory_speed_jonswap.py, 1000 Tp):
    200 peak periods of JONSWAP (Tp 1.4 s) at Fn 0.677 stay finite and stationary (the standard
    deviations of the two halves after the ramp within 10 %); linear: the variance equals the
    component sum sum |RAO(w_j)|^2 a_j^2 / 2 of the form's frequency domain (memory_raos) within
    10 % (the sampling scatter of 200 periods)."""
    sim = SeaSimulator(shipped_db, sea_state="jonswap", significant_wave_height=hs,
                       peak_period=1.4, forward_speed=fn_speed(shipped_db, 0.677), mode=mode,
                       ramp_periods=5, max_step_fraction=0.15, validity="ignore",
                       memory_speed_terms="convected")
    dt = 0.05
    n = int(round(200 * 1.4 / dt))
    r = np.empty((n, 2))
    for i in range(n):
        sim.step(dt)
        r[i] = sim.state[:2]
    keep = r[int(20 * 1.4 / dt):]
    assert np.isfinite(r).all()
    a, b = np.array_split(keep, 2)
    np.testing.assert_allclose(a.std(axis=0), b.std(axis=0), rtol=0.10)
    if mode == "linear":
        forced = sim.radiation._forced  # the components that exert a force (the whole sea's tails
        H = memory_raos(sim, sim.radiation.sea.frequency[forced])  # outside the database: none)
        a2 = sim.radiation.sea.amplitude[forced] ** 2 / 2
        ref = [np.sum(np.abs(h) ** 2 * a2) for h in H]
        np.testing.assert_allclose(keep.var(axis=0), ref, rtol=0.10)


@pytest.mark.parametrize("fn, form", [(0.0, "stf"), (0.226, "stf"), (0.677, "convected")])
def test_component_variance_equals_the_spectral_integral_for_seeds_1_to_10(shipped_db, fn, form):
    """Issue 18 item 3 (linear, shipped database; at Fn 0.677 the form that is stable there):
    the variance a long 150-component JONSWAP run (Tp 1.4 s) converges to,
    sum_j |RAO(w_j)|^2 a_j^2 / 2, equals int |RAO|^2 S dw within 3 % for each of seeds 1-10
    (RAO = memory_raos, the steady state of the memory model; the integral by trapezoids on 400
    points and the components' own frequencies, within 0.2 % of one on 2800 points).  Measured
    with the sea's square-root bins (docs/time_domain.md 13.1), heave / pitch: 0.9994 / 0.9999
    (Fn 0), 1.0002 / 0.9998 (0.226), 0.990 / 0.993 (0.677; the heave peak there is 0.19 rad/s
    wide), the same for every seed (the seed draws the phases); before, with a random frequency
    inside equal-energy bins: 0.995-1.004 / 0.998-1.002, 0.997-1.002 / 0.998-1.002 and
    0.916-1.149 / 0.925-1.096 at Fn 0.677 over the seeds."""
    from fmu_src.sea_state import jonswap_spectrum, make_sea
    U = fn_speed(shipped_db, fn)
    lo, hi = wave_frequency_range(shipped_db, U)
    sim = SeaSimulator(shipped_db, wave_amplitude=0.0, forward_speed=U, mode="linear",
                       memory_speed_terms=form)
    seas = [make_sea("jonswap", (lo, hi), 0.0, 5.0, 0.05, 1.4, 3.3, seed, 150, "")
            for seed in range(1, 11)]   # the components SeaSimulator(sea_state="jonswap") uses
    inside = [(s.frequency >= lo) & (s.frequency <= hi) for s in seas]  # the whole sea's
    fj = np.unique(np.concatenate([s.frequency[k] for s, k in zip(seas, inside)]))  # tails: no
    w = np.union1d(np.linspace(lo, hi, 400), fj)                               # force
    H2 = [np.abs(H) ** 2 for H in memory_raos(sim, w)]
    ref = [np.trapezoid(h * jonswap_spectrum(w, 0.05, 1.4, 3.3), w) for h in H2]
    for seed, sea, k in zip(range(1, 11), seas, inside):
        a2 = sea.amplitude[k] ** 2 / 2
        got = [np.sum(np.interp(sea.frequency[k], w, h) * a2) for h in H2]   # exact: on w
        print(f"Fn {fn} seed {seed}: sum / integral heave {got[0] / ref[0]:.4f}, pitch "
              f"{got[1] / ref[1]:.4f}")
        np.testing.assert_allclose(got, ref, rtol=0.03, err_msg=f"seed {seed}")


@pytest.mark.parametrize("fn", [0.677, 0.7])
def test_quasi_nonlinear_linearises_to_the_linear_state_matrix(shipped_db, fn):
    """Both modes: the quasi-non-linear right-hand side (the fused stage) about calm water,
    differentiated by central differences, equals the linear mode's state matrix (rigid-body
    columns and a sample of memory columns) within 2e-4 of the column's largest entry: the one
    difference is the heave stiffness, 8e-5 relative (the exact buoyancy integral of the
    quasi-non-linear hydrostatics against C of eqs. 21-23), far inside the stability margin of
    the linear system (its least damped non-zero eigenvalues: -0.14 +- 7.97i 1/s at Fn 0.677,
    -0.139 +- 7.98i at 0.7), so the growth rates of
    test_convected_form_has_no_growing_eigenvalue_at_any_speed hold for it too."""
    U = fn_speed(shipped_db, fn)
    kw = dict(wave_amplitude=0.0, forward_speed=U, ramp_periods=0)
    lin = SeaSimulator(shipped_db, mode="linear", **kw)
    qnl = SeaSimulator(shipped_db, mode="quasi_nonlinear", **kw)
    nX = lin.radiation.memory_pole_state.size
    cols = [0, 1, 2, 3] + list(np.random.default_rng(2).choice(np.arange(4, 4 + 2 * nX), 6,
                                                               replace=False))
    F = lin.radiation.state_matrix(columns=cols)
    shape = lin.radiation.memory_pole_state.shape

    def f(z):
        X = (z[4:4 + nX] + 1j * z[4 + nX:]).reshape(shape)
        qnl.radiation._invalidate_caches()
        a3, a5, Xd = qnl.radiation._rhs_fast(0.0, z[0], z[1], z[2], z[3], X)
        return np.concatenate(([z[2], z[3], a3, a5], Xd.real.ravel(), Xd.imag.ravel()))
    n = 4 + 2 * nX
    for c in cols:
        e = np.zeros(n)
        h = 1e-6
        e[c] = h
        d = (f(e) - f(-e)) / (2 * h)
        np.testing.assert_allclose(d, F[:, c], rtol=0, atol=2e-4 * np.abs(F[:, c]).max())


# ------------------------------------------------------------------------------ static test
def test_zero_frequency_added_mass_from_the_readout_equals_the_fit_weights(shipped_db):
    """a(0) the FMUs' static test uses (zero_frequency_readout: a_inf - Re sum m/p of the state
    read-out at the at-rest draught) equals the fit's a_inf + sum w_k/|p_k|^2
    (RadiationFit.zero_frequency_added_mass, from the kernel weights) to 1e-12."""
    from fmu_src.memory_speed import zero_frequency_readout
    sim = SeaSimulator(shipped_db, wave_amplitude=0.0, mode="linear")
    ainf, _, m = sim.radiation._rad_rest
    j, t = sim.radiation._level_index(sim.hull.d_rest)
    z = sim.radiation.fit.zero_frequency_added_mass
    rows = np.arange(z.shape[0])
    ref = (1 - t) * z[rows, j] + t * z[rows, j + 1]
    got = zero_frequency_readout(ainf, m, sim.radiation._poles)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    assert (got > ainf).any()                   # the 2D low-frequency added mass: a(0) > a_inf


@pytest.mark.parametrize("which", ["test", "shipped"])
def test_static_pitch_stiffness_is_the_zero_frequency_limit_and_predicts_the_divergence(
        wigley_db, shipped_db, which):
    """The FMUs' early refusal (memory_speed_terms at a speed where C55 - U^2 int c dx <= 0):
    (1) the stiffness equals C55 - Re Z55(w) of the form's frequency domain (radiation_impedance
    of the fit's a33, b33) at w = 1e-3 rad/s within 1e-4 of C55; (2) its sign is the sign of
    the frozen linear system's growth (eigenvalues, a second method): "stf" is refused exactly
    where it diverges (shipped database, graded axis, the fit's weak a(0) cap of issue 18 s. 3:
    at Fn 0.522, 0.5 and 0.55 asserted; before, with the full cap on the uniform axis, between
    0.56 and 0.57), "convected" and
    "infinite_frequency" are never refused up to the database's maximum speed."""
    db = wigley_db if which == "test" else shipped_db
    fmax = forward_speed_range(db)[1] / math.sqrt(db.g * db.length)
    fns = sorted(set(np.round(np.linspace(0.1, fmax, 12), 3)) | {0.5, 0.55, 0.56, 0.57, 0.677})
    refused = []
    for fn in fns:
        for form in MEMORY_SPEED_TERMS:
            sim = SeaSimulator(db, wave_amplitude=0.0, forward_speed=fn_speed(db, fn),
                               mode="linear", memory_speed_terms=form)
            k, what = sim.radiation.static_pitch_stiffness()
            assert what == ("a(0)" if form == "stf" else "a_inf")
            C55 = sim.hull.restoring_matrix()[1, 1]
            om = 1e-3
            j, t = sim.radiation._level_index(sim.hull.d_rest)
            a_l, b_l = sim.radiation.fit.coefficients(np.array([om]))
            rows = np.arange(sim.radiation.x.size)
            a = (1 - t) * a_l[rows, j, 0] + t * a_l[rows, j + 1, 0]
            b = (1 - t) * b_l[rows, j, 0] + t * b_l[rows, j + 1, 0]
            rad = sim.radiation
            Z = radiation_impedance(form, rad._wb, rad.x, a, b, rad._rad_rest[0],
                                    sim.forward_speed, om)
            assert abs(k - (C55 - Z[1, 1].real)) < 1e-4 * C55, (fn, form, k)
            grows = sim.growth_rate > 1e-9
            problem = sim.static_stiffness_problem()
            assert (k <= 0) == grows == (problem is not None), (fn, form, k, sim.growth_rate)
            if problem:
                refused.append((fn, form))
                assert problem.startswith(f"forward_speed = {sim.forward_speed:.4g} m/s "
                                          f"(Froude number {fn:.3g}) is beyond the stable range "
                                          f"of memory_speed_terms = '{form}': static pitch "
                                          f"stiffness C55 - U^2 int a(0) dx = {k:.3g} N m/rad "
                                          f"<= 0 (docs/time_domain.md 13.3); "
                                          f"memory_speed_terms = 'convected' is stable here")
    print(f"\n{which}: refused (Fn, form): {refused}")
    assert refused and all(form == "stf" for _, form in refused)
    assert (0.677, "stf") in refused
    if which == "shipped":
        assert (0.55, "stf") in refused and (0.5, "stf") not in refused
