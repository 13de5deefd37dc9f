"""Memory-effect radiation and irregular seas (fmu_src/memory_radiation.py, sea_simulator.py).

References: the frequency-domain strip theory of the same equations (eqs. 6-20) evaluated with
the fitted a33, b33 (the derivation of the time-domain forward-speed form), the database itself
(the fit error), the Fourier pair of Cummins/Ogilvie, the energy balance of a passive system, and
spectral analysis (variance = int |RAO|^2 S, Welch spectrum)."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.interpolate import interp1d
from scipy.signal import welch

from fmu_src.frequency_domain import linear_raos
from fmu_src.memory_radiation import kernel_transforms, retardation_kernel
from fmu_src.model import HullModel, wave_frequency_range
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.sea_state import jonswap_spectrum


def w0_for_encounter(we, U, g):
    """Absolute frequency whose head-sea encounter frequency is ``we``."""
    return we if U == 0 else (math.sqrt(1 + 4 * U * we / g) - 1) * g / (2 * U)


def fitted_database(db, sim, omega=None):
    """The database with a33, b33 replaced by the memory fit (optionally on a denser omega
    axis, the other coefficients linearly interpolated as the frequency domain does)."""
    w = db.omega if omega is None else np.asarray(omega, float)
    a, b = sim.fit.coefficients(w)
    lv = 1 if sim.hull.prepended_zero else 0
    kw = dict(omega=w, added_mass=a[:, lv:], radiation_damping=b[:, lv:])
    if omega is not None:            # every other array with an omega axis: interpolated
        for f in dataclasses.fields(db):
            v = getattr(db, f.name)
            if (f.name not in kw and isinstance(v, np.ndarray) and v.ndim >= 3
                    and v.shape[2] == db.omega.size):
                kw[f.name] = interp1d(db.omega, v, axis=2)(w)
    return dataclasses.replace(db, **kw)


def steady_response(sim, n_periods=45, n_fit=5, per_period=40):
    """First-harmonic complex amplitudes (heave, pitch) per unit wave amplitude."""
    T = 2 * math.pi / sim.we[0]
    dt = T / per_period
    rows = []
    for i in range(n_periods * per_period):
        sim.step(dt)
        if i >= (n_periods - n_fit) * per_period:
            rows.append((sim.time, *sim.state[:2]))
    r = np.array(rows)
    th = sim.we[0] * r[:, 0]
    X = np.stack([np.cos(th), np.sin(th), np.ones_like(th)], 1)
    c = np.linalg.lstsq(X, r[:, 1:], rcond=None)[0]
    return (c[0] + 1j * c[1]) / sim.sea.amplitude[0]


def welch_expectation(w, S, dt, nseg):
    """E[Welch estimate] of a spectrum S(w) (uniform w): S convolved with the Hann window's
    normalised spectral power kernel (the estimator's known smoothing)."""
    from scipy.signal import get_window
    win = get_window("hann", nseg)
    pad = 64 * nseg
    Wk = np.abs(np.fft.fft(win, pad)) ** 2
    dw = 2 * math.pi / (dt * pad)
    half = pad // 2
    kw = np.fft.fftshift(Wk)
    ow = (np.arange(pad) - half) * dw
    keep = np.abs(ow) < 12 * 2 * math.pi / (dt * nseg)
    kw, ow = kw[keep], ow[keep]
    kw /= kw.sum()
    return np.array([np.dot(kw, np.interp(wi - ow, w, S, left=0.0, right=0.0)) for wi in w])


# ------------------------------------------------------------------------------ the fit
def test_fit_is_passive_and_kramers_kronig_consistent(wigley_db):
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    f = sim.fit
    assert np.all(f.weights >= 0) and np.all(f.poles.real < 0)     # b >= 0 at every omega
    w = np.linspace(0.01, 60, 3000)
    a, b = f.coefficients(w)
    assert b.min() >= 0.0
    # b_fit(0) = 0 as the 2D b33: b ~ w^2 at w -> 0, and the integrator's read-out (which makes
    # mu = int r exactly) is -b_fit(0) = 0 to round-off
    b0 = f.coefficients([1e-4])[1][..., 0]
    assert np.all(b0 <= 1e-6 * f.coefficients()[1].max(axis=-1) + 1e-300)
    assert np.abs(f.readout()[1][..., -1]).max() < 1e-12 * f.weights.max()
    # the fit's kernel and (a - a_inf, b) are one Fourier pair (Ogilvie 1964)
    t = np.linspace(0, 80, 16001)
    K = f.kernel(t)[10, 6]
    bt, at = kernel_transforms(t, K, w[100::100])
    np.testing.assert_allclose(bt, b[10, 6, 100::100], atol=2e-3 * b[10, 6].max())
    np.testing.assert_allclose(at, a[10, 6, 100::100] - f.a_inf[10, 6],
                               atol=2e-3 * np.abs(a[10, 6] - f.a_inf[10, 6]).max())


def test_kernel_of_the_database_gives_back_b33_and_a33(wigley_db):
    """K(t) = (2/pi) int b cos from the database's b33; its transforms give back b33 and, by
    Ogilvie's relation, a33 - a_inf (a Kramers-Kronig check of the database).  Measured
    (docs/time_domain.md): b33 within 1 % of its maximum everywhere; a33 - a_inf: median 0.5 %,
    90th percentile < 5 % of its maximum away from the unresolved 2D gap-resonance samples
    (fit.used False) and their neighbours, up to ~70 % next to them."""
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    f = sim.fit
    w = wigley_db.omega
    t = np.linspace(0.0, 200.0, 40001)
    worst_b, errs_a = 0.0, []
    for i in (3, 7, 10):
        for j in (2, 5, 8):            # database draught index (level j + 1)
            b = wigley_db.radiation_damping[i, j]
            a = wigley_db.added_mass[i, j]
            K = retardation_kernel(w, b, t)
            bt, at = kernel_transforms(t, K, w[1:-1])
            worst_b = max(worst_b, np.abs(bt - b[1:-1]).max() / b.max())
            ainf = f.a_inf[i, j + 1]
            spike = ~f.used[i, j + 1]
            near = spike | np.roll(spike, 1) | np.roll(spike, -1)
            ok = ~near[1:-1]
            errs_a.extend(np.abs((at - (a[1:-1] - ainf))[ok]) / np.abs(a - ainf).max())
    assert worst_b < 0.01
    assert np.median(errs_a) < 0.01 and np.percentile(errs_a, 90) < 0.05


# ------------------------------------------------------------------------------ harmonic
@pytest.mark.parametrize("fn, k_omega", [(0.0, 9), (0.0, 13), (0.1, 13), (0.226, 13),
                                         (0.4, 13)])
def test_time_domain_equals_strip_theory_of_the_fitted_coefficients(wigley_db, fn, k_omega):
    """The derivation: the memory model (mu = int r exactly) in a regular wave has the steady
    state of eqs. 6-20 (strip_theory_coefficients) with the fitted a33(w_e), b33(w_e) (w_e on a
    database sample: no interpolation), at zero and forward speed."""
    g = wigley_db.g
    U = fn * math.sqrt(g * wigley_db.length)
    w0 = w0_for_encounter(float(wigley_db.omega[k_omega]), U, g)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.01, wave_frequency=w0, forward_speed=U,
                       mode="linear", ramp_periods=3, max_step_fraction=0.05)
    H = steady_response(sim)
    fd = linear_raos(fitted_database(wigley_db, sim), [w0], U)
    ref = np.array([fd.heave[0], fd.pitch[0]])
    err = np.abs(H - ref) / np.abs(ref)
    assert err.max() < 0.005, (H, ref)


def test_memory_rao_against_the_database_rao_at_zero_speed(wigley_db):
    """Fit error seen in the RAOs (frequency domain of the fitted coefficients on a fine omega
    axis vs the database's): measured 2.4 % (heave) and 8.3 % (pitch, at the lightly damped
    pitch resonance) of the RAO peak at Fn 0; at Fn 0.226 and 0.677 the differences (up to
    ~80 %) sit at encounter frequencies of the 2D gap-resonance spikes (docs/time_domain.md)."""
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    wd = np.linspace(wigley_db.omega[0], wigley_db.omega[-1], 300)
    ref_db = fitted_database(wigley_db, sim, wd)
    lin_db = dataclasses.replace(
        ref_db, added_mass=interp1d(wigley_db.omega, wigley_db.added_mass, axis=2)(wd),
        radiation_damping=interp1d(wigley_db.omega, wigley_db.radiation_damping, axis=2)(wd))
    lo, hi = wave_frequency_range(wigley_db, 0.0)
    w0 = np.linspace(lo, hi, 200)
    r1, r2 = linear_raos(lin_db, w0, 0.0), linear_raos(ref_db, w0, 0.0)
    e3 = np.abs(r1.heave - r2.heave).max() / np.abs(r1.heave).max()
    e5 = np.abs(r1.pitch - r2.pitch).max() / np.abs(r1.pitch).max()
    assert e3 < 0.03 and e5 < 0.09, (e3, e5)


def test_free_decay_at_zero_speed_never_gains_energy(wigley_db):
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear", max_step_fraction=0.05)
    sim.state = [0.01, 0.005, 0.0, 0.0]
    ainf = sim._rad_rest[0]
    wb = sim._wb
    Mt = np.array([[sim.mass + wb[0] @ ainf, -(wb[1] @ ainf)],
                   [-(wb[1] @ ainf), sim.pitch_inertia + (wb[0] * sim.x ** 2) @ ainf]])
    C = sim.hull.restoring_matrix()

    def energy():
        y = sim.state
        return 0.5 * y[2:] @ Mt @ y[2:] + 0.5 * y[:2] @ C @ y[:2]
    E0 = energy()
    E = [energy() for _ in range(600) if sim.step(0.02) is None]
    assert max(E) <= E0 * (1 + 1e-9)
    assert E[-1] < 0.05 * E0                                # and it decays


def test_static_pitch_divergence_at_high_speed(wigley_db):
    """Departure (docs/time_domain.md): at Fn 0.677 the exact time-domain form is unstable (a
    real positive eigenvalue: the Munk-type moment U^2 int (a_inf + H(0)) dx of the 2D
    low-frequency added mass exceeds the pitch restoring); at Fn 0.226 it is stable."""
    g, L = wigley_db.g, wigley_db.length
    rates = {}
    for fn in (0.226, 0.677):             # Fn 0: test_free_decay_at_zero_speed_never_gains_energy
        sim = SeaSimulator(wigley_db, wave_amplitude=0.0, forward_speed=fn * math.sqrt(g * L),
                           mode="linear")
        ev = np.linalg.eigvals(sim.state_matrix())
        rates[fn] = ev[np.argmax(ev.real)]
    assert rates[0.226].real <= 1e-9
    assert rates[0.677].real > 0.1 and abs(rates[0.677].imag) < 1e-9


# ------------------------------------------------------------------------------ irregular
@pytest.fixture(scope="module")
def irregular_linear(wigley_db):
    """500 peak periods of a linear JONSWAP sea at Fn 0 (coarse internal step)."""
    tp = 2 * math.pi / 4.5
    sim = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=0.05,
                       peak_period=tp, wave_components=150, wave_seed=11, mode="linear",
                       ramp_periods=5, max_step_fraction=0.15)
    dt = 0.05
    n = int(round(520 * tp / dt))
    rows = np.empty((n, 3))
    for i in range(n):
        sim.step(dt)
        rows[i] = (sim.time, *sim.state[:2])
    keep = rows[:, 0] > 20 * tp
    return sim, rows[keep], dt


def test_irregular_linear_variance_and_spectrum(wigley_db, irregular_linear):
    sim, r, dt = irregular_linear
    wd = np.linspace(wigley_db.omega[0], wigley_db.omega[-1], 400)
    lo, hi = wave_frequency_range(wigley_db, 0.0)
    w = np.linspace(lo, hi, 400)
    rao = linear_raos(fitted_database(wigley_db, sim, wd), w, 0.0)
    p = sim.params
    S = jonswap_spectrum(w, p["significant_wave_height"], p["peak_period"],
                         p["peak_enhancement"])
    for col, H in ((1, rao.heave), (2, rao.pitch)):
        var_ref = np.trapezoid(np.abs(H) ** 2 * S, w)
        assert np.var(r[:, col]) == pytest.approx(var_ref, rel=0.03)
        nseg = 512
        f, P = welch(r[:, col] - r[:, col].mean(), fs=1 / dt, nperseg=nseg)
        Pw = np.interp(w, 2 * math.pi * f, P / (2 * math.pi))       # per rad/s
        ref = welch_expectation(w, np.abs(H) ** 2 * S, dt, nseg)
        band = S > 0.1 * S.max()
        assert np.abs(Pw[band] - ref[band]).max() < 0.10 * ref[band].max()


def test_same_seed_bit_identical_other_seed_differs(wigley_db):
    def run(seed):
        sim = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=0.05,
                           peak_period=1.4, wave_seed=seed, mode="quasi_nonlinear",
                           max_step_fraction=0.15, ramp_periods=1)
        out = []
        for _ in range(40):
            sim.step(0.05)
            out.append(sim.state)
        return np.array(out)
    a, b, c = run(5), run(5), run(6)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_state_save_restore_is_bit_identical(wigley_db):
    kw = dict(sea_state="jonswap", significant_wave_height=0.06, peak_period=1.4,
              mode="quasi_nonlinear", max_step_fraction=0.15, ramp_periods=1)
    sim = SeaSimulator(wigley_db, **kw)
    for _ in range(30):
        sim.step(0.05)
    blob = sim.serialize_state()
    for _ in range(30):
        sim.step(0.05)
    ref = (sim.state, sim.memory_state, sim.outputs())
    other = SeaSimulator(wigley_db, sea_state="regular", mode="linear")
    other.set_state(blob)
    for _ in range(30):
        other.step(0.05)
    assert np.array_equal(other.state, ref[0]) and np.array_equal(other.memory_state, ref[1])
    assert other.outputs() == ref[2]


def _stats(sim, n, dt=0.05):
    rows = []
    for _ in range(n):
        sim.step(dt)
        rows.append(sim.state[:2])
    return np.array(rows)


def test_quasi_nonlinear_small_hs_equals_linear_and_calm_sea_stays_at_rest(wigley_db):
    kw = dict(sea_state="jonswap", significant_wave_height=0.002, peak_period=1.4,
              max_step_fraction=0.15, ramp_periods=3)
    n = int(60 * 1.4 / 0.05)
    lin = _stats(SeaSimulator(wigley_db, mode="linear", **kw), n)
    qnl = _stats(SeaSimulator(wigley_db, mode="quasi_nonlinear", **kw), n)
    for c in (0, 1):
        assert np.abs(qnl[:, c] - lin[:, c]).max() < 0.01 * np.abs(lin[:, c]).max()
    kw["significant_wave_height"] = 0.0
    calm = SeaSimulator(wigley_db, mode="quasi_nonlinear", **kw)
    _stats(calm, 100)
    assert np.all(calm.state == 0.0) and np.all(calm.memory_state == 0.0)


def test_large_hs_crest_trough_asymmetry(wigley_db):
    """Large Hs (Hs/lambda_p ~ 1/40): quasi-non-linear heave crests and troughs differ, the
    linear ones agree (the record and its negative have the same statistics)."""
    kw = dict(sea_state="jonswap", significant_wave_height=0.08, peak_period=1.4,
              max_step_fraction=0.15, ramp_periods=3, wave_seed=3)
    n = int(120 * 1.4 / 0.05)

    def asym(mode):
        z = _stats(SeaSimulator(wigley_db, mode=mode, **kw), n)[n // 6:, 0]
        return (z.max() + z.min()) / (z.max() - z.min()), np.mean(z) / np.std(z)
    lin, qnl = asym("linear"), asym("quasi_nonlinear")
    assert abs(qnl[1]) > 5 * abs(lin[1]) and abs(qnl[1]) > 0.02, (lin, qnl)


# ------------------------------------------------------------------------------ a_inf
def test_infinite_frequency_added_mass_against_exact_and_the_2d_solver(wigley_db):
    """a_inf of the causal passive fit against (1) the exact semicircle value rho pi R^2/2
    (phi = 0 on the free surface: half a circle in unbounded fluid), (2) the 2D solver itself
    at a very high frequency (KR = 1600; K d = 1000 for the Wigley midship twin section)."""
    from database_builder.section import solve_section
    from fmu_src.memory_radiation import basis_poles, passive_fit
    from test_section_solver import G, semicircle, wigley_midship
    y, z = semicircle()
    w = np.linspace(0.3, 12, 60) * np.sqrt(G)
    r = solve_section(y, z, 1.0, 0.0, w, [], rho=1.0, g=G, n_panels=40)
    _, ainf, _ = passive_fit(w, r.added_mass, r.radiation_damping, basis_poles(w[-1]))
    exact = math.pi / 2
    high = solve_section(y, z, 1.0, 0.0, np.array([40.0 * math.sqrt(G)]), [], rho=1.0, g=G,
                         n_panels=40).added_mass[0]
    assert ainf == pytest.approx(exact, rel=0.005)
    assert high == pytest.approx(exact, rel=0.02)
    # Wigley catamaran midship section at the design draught (the database's station 10)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    jT = int(np.argmin(np.abs(sim.hull.levels - wigley_db.design_draught)))
    yw, zw = wigley_midship()
    T = wigley_db.design_draught
    hw = solve_section(yw, zw, T, 0.9, np.array([math.sqrt(1000 * G / T)]), [],
                       rho=wigley_db.rho, g=G).added_mass[0]
    assert sim.fit.a_inf[10, jT] == pytest.approx(hw, rel=0.03)


@pytest.mark.parametrize("form", ["complete", "paper"])
def test_summed_exciting_force_equals_eqs_14_20_of_the_regular_model(wigley_db, form):
    """One component through irregular_excitation = exciting_force_coefficients (eqs. 14-20,
    with the horizontal FK moment for 'complete') of the regular model, Fn 0 and 0.226."""
    from fmu_src.irregular_excitation import exciting_forces
    for U in (0.0, 0.226 * math.sqrt(wigley_db.g * wigley_db.length)):
        sim = SeaSimulator(wigley_db, wave_amplitude=1.0, wave_frequency=4.5, forward_speed=U,
                           mode="linear", ramp_periods=0, froude_krylov_form=form)
        L = HullModel(wigley_db, froude_krylov_form=form).linear_system(4.5, U)
        q = U / sim.we[0]
        c = exciting_forces(sim._Y_rest, np.array([1.0, 0.0]), np.array([0.0, q]))
        s = exciting_forces(sim._Y_rest, np.array([0.0, 1.0]), np.array([-q, 0.0]))
        F = np.array(c) + 1j * np.array(s)                  # Re F cos + Im F sin
        ref = np.array([L.F_FK[0], L.F_D[0], L.F_FK[1], L.F_D[1]])
        np.testing.assert_allclose(F, ref, rtol=1e-10, atol=1e-9 * np.abs(ref).max())
