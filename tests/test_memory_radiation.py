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
    a, b = sim.radiation.fit.coefficients(w)
    lv = 1 if sim.hull.prepended_zero else 0
    kw = dict(omega=w, added_mass=a[:, lv:], radiation_damping=b[:, lv:])
    if omega is not None:            # every other array with an omega axis: interpolated
        for f in dataclasses.fields(db):
            v = getattr(db, f.name)
            if (f.name not in kw and isinstance(v, np.ndarray) and v.ndim >= 3
                    and v.shape[2] == db.omega.size):
                kw[f.name] = interp1d(db.omega, v, axis=2)(w)
    return dataclasses.replace(db, **kw)


def start_harmonic(sim, H):
    """Put ``sim`` (at t = 0, ramp_periods = 0) on the harmonic motion xi = Re(H zeta0 e^{-i w_e t})
    (H the heave, pitch amplitudes per unit wave amplitude, the phase of steady_response): the
    rigid-body state and every memory state Y' = p Y + v on its periodic solution
    Y = v^/(2(-i w - p)) e^{-iwt} + conj(v^)/(2(i w - p)) e^{iwt}, v the two inputs of the
    per-pole states, xi3' + s U xi5 and xi5' (s = 1 for memory_speed_terms "stf", else 0: the
    memory input of the form, fmu_src.memory_speed), whose per-station states are those of
    the section velocities xi3' - x xi5' + s U xi5 (test_memory_state_of_the_harmonic_...).  The memory fit's narrow kernels (sigma down to
    LOCAL_SIGMA_MIN) would otherwise take ~1/sigma = 330 s to forget the start from rest
    (docs/time_domain.md 13.3)."""
    w = sim.radiation.we[0]
    z = sim.radiation.sea.amplitude[0]
    H3, H5 = np.asarray(H, complex) * z
    sim.state = [H3.real, H5.real, (-1j * w * H3).real, (-1j * w * H5).real]
    vh = np.array([-1j * w * H3 + sim.radiation._speed_form.input_speed * sim.forward_speed * H5,
                   -1j * w * H5])
    p = sim.radiation._poles
    X = vh[:, None] / (2 * (-1j * w - p)) + np.conj(vh)[:, None] / (2 * (1j * w - p))
    st = sim.get_state()
    st["radiation"]["memory_re"] = X.real.ravel().tolist()
    st["radiation"]["memory_im"] = X.imag.ravel().tolist()
    sim.set_state(st)


def steady_response(sim, start, n_periods=12, n_fit=5, per_period=40):
    """First-harmonic complex amplitudes (heave, pitch) per unit wave amplitude over the last
    ``n_fit`` of ``n_periods`` periods, begun on the harmonic motion ``start``
    (:func:`start_harmonic`)."""
    start_harmonic(sim, start)
    T = 2 * math.pi / sim.radiation.we[0]
    dt = T / per_period
    rows = []
    for i in range(n_periods * per_period):
        sim.step(dt)
        if i >= (n_periods - n_fit) * per_period:
            rows.append((sim.time, *sim.state[:2]))
    r = np.array(rows)
    th = sim.radiation.we[0] * r[:, 0]
    X = np.stack([np.cos(th), np.sin(th), np.ones_like(th)], 1)
    c = np.linalg.lstsq(X, r[:, 1:], rcond=None)[0]
    return (c[0] + 1j * c[1]) / sim.radiation.sea.amplitude[0]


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
    f = sim.radiation.fit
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
    f = sim.radiation.fit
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
    database sample: no interpolation), at zero and forward speed: started on that motion
    (start_harmonic), it stays on it for 12 periods within 0.5 %."""
    g = wigley_db.g
    U = fn * math.sqrt(g * wigley_db.length)
    w0 = w0_for_encounter(float(wigley_db.omega[k_omega]), U, g)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.01, wave_frequency=w0, forward_speed=U,
                       mode="linear", ramp_periods=0, max_step_fraction=0.05,
                       memory_speed_terms="stf")      # eqs. 6-13 (the default: test_memory_speed)
    fd = linear_raos(fitted_database(wigley_db, sim), [w0], U)
    ref = np.array([fd.heave[0], fd.pitch[0]])
    H = steady_response(sim, n_periods=12, start=ref)
    err = np.abs(H - ref) / np.abs(ref)
    assert err.max() < 0.005, (H, ref)


@pytest.mark.parametrize("fn", [0.0, 0.226, 0.677])
def test_memory_rao_against_the_database_rao(wigley_db, fn):
    """Issue 9 item 4: memory-model RAO (the frequency domain of the fitted a33, b33: equal to
    the time-domain steady state, test_time_domain_equals_strip_theory_...) against the
    database's RAO, at every w0 whose w_e is a database sample (no interpolation; 15 / 28 / 57
    points at Fn 0 / 0.226 / 0.677), in % of the RAO peak.  Measured with a_inf = the 2D
    solver's added_mass_infinite (docs/time_domain.md 13.6): median 1.0 / 0.8 % (heave / pitch)
    at Fn 0, 0.6 / 0.2 % at 0.226, 0.0 / 0.0 % at 0.677; outside 3.5 <= w_e <= 10.5 rad/s (the
    first gap resonance, the lightly damped rigid-body resonances and the sloshing spikes) at
    most 1.52 % (heave, Fn 0, at the lowest sample w_e 0.99, where the a(0) cap of the fit acts);
    inside up to 7.4 % (Fn 0, pitch), 45 % (Fn 0.226, heave at the w_e 9.77 gap spike), 56 %
    (Fn 0.677, pitch at 9.28).  The 1 % of the issue is NOT met inside that band."""
    g = wigley_db.g
    U = fn * math.sqrt(g * wigley_db.length)
    lo, hi = wave_frequency_range(wigley_db, U)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    we = wigley_db.omega
    w0 = np.array([w0_for_encounter(float(v), U, g) for v in we])
    ok = (w0 >= lo) & (w0 <= hi)
    w0, we = w0[ok], we[ok]
    r1, r2 = linear_raos(wigley_db, w0, U), linear_raos(fitted_database(wigley_db, sim), w0, U)
    outside = (we < 3.5) | (we > 10.5)
    for name in ("heave", "pitch"):
        h1, h2 = getattr(r1, name), getattr(r2, name)
        e = np.abs(h1 - h2) / np.abs(h1).max()
        assert np.median(e) < 0.015, (name, e)
        assert e[outside].max() < 0.016, (name, we[outside], e[outside])


def free_decay_energies(sim, steps=600, dt=0.02):
    """Calm-water free decay from heave 1 cm, pitch 5 mrad: the mechanical energy
    1/2 xi'(M + A_inf)xi' + 1/2 xi C xi at the start and after each step."""
    sim.state = [0.01, 0.005, 0.0, 0.0]
    ainf = sim.radiation._rad_rest[0]
    wb = sim.radiation._wb
    Mt = np.array([[sim.mass + wb[0] @ ainf, -(wb[1] @ ainf)],
                   [-(wb[1] @ ainf), sim.pitch_inertia + (wb[0] * sim.radiation.x ** 2) @ ainf]])
    C = sim.hull.restoring_matrix()

    def energy():
        y = sim.state
        return 0.5 * y[2:] @ Mt @ y[2:] + 0.5 * y[:2] @ C @ y[:2]
    E0 = energy()
    return E0, [energy() for _ in range(steps) if sim.step(dt) is None]


def test_free_decay_at_zero_speed_never_gains_energy(wigley_db):
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear", max_step_fraction=0.05)
    E0, E = free_decay_energies(sim)
    assert max(E) <= E0 * (1 + 1e-9)
    assert E[-1] < 0.05 * E0                                # and it decays


def test_frozen_linear_system_stable_to_fn_0_4(wigley_db):
    """Largest real part of the eigenvalues of the frozen linear memory system (exact
    mu = int r) <= 0 to round-off at Fn 0, 0.226 and 0.4 (the old Lorentzian basis had
    b_fit(0) > 0 and diverged at every speed with the exact form)."""
    g, L = wigley_db.g, wigley_db.length
    for fn in (0.0, 0.226, 0.4):
        sim = SeaSimulator(wigley_db, wave_amplitude=0.0, forward_speed=fn * math.sqrt(g * L),
                           mode="linear")
        assert sim.growth_rate <= 1e-9, (fn, sim.growth_rate)


def test_static_pitch_divergence_at_fn_0_677_is_implied_by_the_database(wigley_db):
    """The reason for memory_speed_terms "convected" and the FMUs' static test
    (fmu_src/memory_speed.py; the "stf" form, the default, shown here): at Fn 0.677 every passive causal kernel that
    reproduces the database's b33 on [w_min, w_max] diverges statically.  Kramers-Kronig gives
    a(0) = a_inf + (2/pi) int_0^inf b/w^2 dw >= (2/pi) int_{w_min}^{w_max} b/w^2 dw (a_inf >= 0,
    b >= 0); with b_fit(0) = 0 the static stiffness of the frozen system at speed is
    C - U^2 diag(0, int a(0) dx) (the U^2/w^2 A33^0 term of eq. 12 times w^2), whose
    determinant is then < 0 at Fn 0.677 (measured: U^2 int a(0) dx / C55 >= 1.73).  The
    fitted model shows it as a real positive eigenvalue; the frequency-domain RAO has no
    steady state to compare with in the time domain there."""
    from fmu_src.memory_radiation import zero_frequency_cap
    g, L = wigley_db.g, wigley_db.length
    U = 0.677 * math.sqrt(g * L)
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, forward_speed=U, mode="linear",
                       memory_speed_terms="stf")
    hull = sim.hull
    j, t = sim.radiation._level_index(hull.d_rest)
    a, b = hull._pad(wigley_db.added_mass), hull._pad(wigley_db.radiation_damping)
    rows = np.arange(a.shape[0])
    b_rest = (1 - t)[:, None] * b[rows, j] + t[:, None] * b[rows, j + 1]
    # the Kramers-Kronig part of zero_frequency_cap above w_min (a_inf = 0, no continuation)
    w = wigley_db.omega
    lower = np.array([zero_frequency_cap(w, np.zeros_like(w), bi, 0.0)
                      - bi[0] / (math.pi * w[0]) for bi in b_rest])
    C = hull.restoring_matrix()
    A0 = sim.radiation._wb[0] @ lower
    static = C - U ** 2 * np.array([[0.0, 0.0], [0.0, A0]])
    assert U ** 2 * A0 / C[1, 1] > 1.0 and np.linalg.det(static) < 0
    ev = np.linalg.eigvals(sim.radiation.reduced_state_matrix()[0])  # = the full matrix's (tested)
    top = ev[np.argmax(ev.real)]
    assert top.real > 0.1 and abs(top.imag) < 1e-9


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
    ref = (sim.state, sim.radiation.memory_state, sim.outputs())
    other = SeaSimulator(wigley_db, sea_state="regular", mode="linear")
    other.set_state(blob)
    for _ in range(30):
        other.step(0.05)
    assert (np.array_equal(other.state, ref[0])
            and np.array_equal(other.radiation.memory_state, ref[1]))
    assert other.outputs() == ref[2]


def test_state_of_version_1_is_refused_with_a_message(wigley_db):
    """A state of version 1 (memory states per station, before issue 21) is refused by a message
    that names the version and the layout, not restored into the wrong layout; a state whose
    memory has the wrong size is refused too."""
    sim = SeaSimulator(wigley_db, wave_amplitude=0.03, mode="linear")
    st = sim.get_state()
    flat = {k: v for k, v in st.items() if k not in ("layout", "radiation_model", "radiation")}
    flat.update(st["radiation"])                    # the layout of the SeaSimulator states
    old = dict(flat, version=1, kind="SeaSimulator",
               memory_re=[0.0] * sim.radiation.memory_state.size,
               memory_im=[0.0] * sim.radiation.memory_state.size)
    with pytest.raises(ValueError, match="version 1 .*per station.*per distinct pole"):
        sim.set_state(old)
    rad = st["radiation"]
    with pytest.raises(ValueError, match="memory dimensions"):
        sim.set_state(dict(st, radiation=dict(rad, memory_re=rad["memory_re"][:-1],
                                              memory_im=rad["memory_im"][:-1])))


def test_memory_state_of_the_harmonic_pole_states_is_the_per_station_solution(wigley_db):
    """The per-pole states (two per distinct pole, issue 21) stand for every station's state of
    x_ik' = p_k x_ik + V_i: on the harmonic motion of start_harmonic (Y on its periodic
    solution for the inputs xi3' + U xi5 and xi5'), memory_state equals the per-station
    periodic solution of the section velocity V_i = xi3' - x_i xi5' + U xi5 (closed form,
    1e-12) with 2 n_u states instead of n_x (P + 1)."""
    U = math.sqrt(wigley_db.g * wigley_db.length) * 0.226
    sim = SeaSimulator(wigley_db, wave_amplitude=0.03, wave_frequency=4.0, forward_speed=U,
                       mode="linear", ramp_periods=0)
    H = (0.7 + 0.2j, 0.3 - 0.5j)
    start_harmonic(sim, H)

    def per_station(t):
        w, z = sim.radiation.we[0], sim.radiation.sea.amplitude[0]
        H3, H5 = np.asarray(H, complex) * z
        Vh = (-1j * w * (H3 - sim.radiation.x * H5) + U * H5) * np.exp(-1j * w * t)
        p = sim.radiation.fit.state_poles
        return Vh[:, None] / (2 * (-1j * w - p)) + np.conj(Vh)[:, None] / (2 * (1j * w - p))
    X = sim.radiation.memory_state
    assert X.shape == sim.radiation.fit.state_poles.shape
    ref = per_station(0.0)
    assert np.abs(X - ref).max() <= 1e-12 * np.abs(ref).max()
    Y = sim.radiation.memory_pole_state
    assert Y.shape == (2, np.unique(sim.radiation.fit.state_poles).size)
    assert Y.size < X.size / 8                 # 2 n_u against n_x (P + 1) states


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
    assert np.all(calm.state == 0.0) and np.all(calm.radiation.memory_state == 0.0)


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
    assert sim.radiation.fit.a_inf[10, jT] == pytest.approx(hw, rel=0.03)


@pytest.mark.parametrize("form", ["complete", "paper"])
def test_summed_exciting_force_equals_eqs_14_20_of_the_regular_model(wigley_db, form):
    """One component through irregular_excitation = exciting_force_coefficients (eqs. 14-20,
    with the horizontal FK moment for 'complete') of the regular model, Fn 0 and 0.226."""
    from fmu_src.irregular_excitation import exciting_forces
    for U in (0.0, 0.226 * math.sqrt(wigley_db.g * wigley_db.length)):
        sim = SeaSimulator(wigley_db, wave_amplitude=1.0, wave_frequency=4.5, forward_speed=U,
                           mode="linear", ramp_periods=0, froude_krylov_form=form)
        L = HullModel(wigley_db, froude_krylov_form=form).linear_system(4.5, U)
        q = U / sim.radiation.we[0]
        c = exciting_forces(sim.radiation._Y_rest, np.array([1.0, 0.0]), np.array([0.0, q]))
        s = exciting_forces(sim.radiation._Y_rest, np.array([0.0, 1.0]), np.array([-q, 0.0]))
        F = np.array(c) + 1j * np.array(s)                  # Re F cos + Im F sin
        ref = np.array([L.F_FK[0], L.F_D[0], L.F_FK[1], L.F_D[1]])
        np.testing.assert_allclose(F, ref, rtol=1e-10, atol=1e-9 * np.abs(ref).max())


# ------------------------------------------------------------------------------ a_inf, inputs
def _with_infinite_added_mass(db, values):
    """A copy of ``db`` with the attribute ``added_mass_infinite`` (station x draught) set."""
    import copy
    out = copy.copy(db)
    object.__setattr__(out, "added_mass_infinite", values)
    return out


def test_fit_takes_a_inf_from_the_database_when_it_has_it(wigley_db):
    """With ``added_mass_infinite`` in the database the fit uses it (one unknown less): a_inf
    is exactly the database's, and the fit still reproduces the database's b33 and a33 (median
    error < 1 % of their ranges, as the free fit).  Here the values given are a33 at the last
    database frequency (29 rad/s), a stand-in for the solver's a33(inf) of branch issue-9a."""
    from fmu_src.memory_radiation import fit_database
    hull = HullModel(wigley_db)
    given = wigley_db.added_mass[:, :, -1]
    f = fit_database(_with_infinite_added_mass(wigley_db, given), hull.levels, hull._pad)
    assert f.a_inf_source == "database"
    np.testing.assert_array_equal(f.a_inf, hull._pad(given))
    a, b = f.coefficients()
    lv = 1 if hull.prepended_zero else 0
    A, B = wigley_db.added_mass, wigley_db.radiation_damping
    wet = B.max(axis=-1) > 0
    ra = np.abs(A - given[..., None]).max(axis=-1)
    ea = np.abs(a[:, lv:] - A) / np.where(wet, ra, 1.0)[..., None]
    eb = np.abs(b[:, lv:] - B) / np.where(wet, B.max(axis=-1), 1.0)[..., None]
    assert np.median(ea[wet]) < 0.01 and np.median(eb[wet]) < 0.01
    assert np.all(f.weights >= 0)
    free = fit_database(_with_infinite_added_mass(wigley_db, None), hull.levels, hull._pad)
    assert free.a_inf_source == "fit"




def test_fitted_a_inf_against_the_database_a_inf_kramers_kronig(wigley_db_undamped):
    """When the database holds the 2D solver's a33(inf) (branch issue-9a), the free fit's
    constant (a Kramers-Kronig estimate from the finite-frequency a33, b33) agrees with it
    within 3 % at the design draught (the midship section: 1.1 % against the solver at
    K d = 1000, test_infinite_frequency_added_mass_against_exact_and_the_2d_solver).
    Undamped sections (gap_damping = 0): with the default damping lid (constant epsilon, not
    strictly causal) the estimate is measured 3.1 % off at midship (docs/validation/
    gap_damping.md)."""
    wigley_db = wigley_db_undamped
    from fmu_src.memory_radiation import fit_database
    ref = getattr(wigley_db, "added_mass_infinite", None)
    if ref is None:
        pytest.skip("this database has no added_mass_infinite")
    hull = HullModel(wigley_db)
    free = fit_database(_with_infinite_added_mass(wigley_db, None), hull.levels, hull._pad)
    jT = int(np.argmin(np.abs(wigley_db.draught - wigley_db.design_draught)))
    lv = 1 if hull.prepended_zero else 0
    wet = np.asarray(ref)[:, jT] > 0
    np.testing.assert_allclose(free.a_inf[wet, jT + lv], np.asarray(ref)[wet, jT], rtol=0.03)


def test_fit_database_takes_other_coefficients(wigley_db):
    """fit_database(db, levels, pad, added_mass=..., radiation_damping=...) fits the arrays
    given (e.g. the isolated demi-hulls' for hull_interaction) exactly as a database holding
    them, and they differ from the interacting twin section's fit."""
    from fmu_src.memory_radiation import fit_database
    hull = HullModel(wigley_db)
    iso = dict(added_mass=wigley_db.added_mass_isolated,
               radiation_damping=wigley_db.radiation_damping_isolated,
               added_mass_infinite=wigley_db.added_mass_infinite_isolated)
    f1 = fit_database(wigley_db, hull.levels, hull._pad, **iso)
    f2 = fit_database(dataclasses.replace(wigley_db, **iso), hull.levels, hull._pad)
    np.testing.assert_array_equal(f1.weights, f2.weights)
    np.testing.assert_array_equal(f1.a_inf, f2.a_inf)
    assert not np.allclose(f1.a_inf, radiation_fit_of(wigley_db).a_inf, rtol=1e-3)


def radiation_fit_of(db):
    from fmu_src.sea_simulator import radiation_fit
    return radiation_fit(db, HullModel(db))
