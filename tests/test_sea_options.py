"""The issue-10 options and the validity checks in the memory-radiation model (SeaSimulator,
fmu_src/sea_options.py).

References: the regular-wave Simulator (its validity messages, its drag, its exciting forces of
eqs. 14-20 in every excitation_form / hull_interaction), the Lorentz frequency domain of the
fitted coefficients (quadratic drag in the time domain), the energy balance of a free decay with
drag, the database's isolated demi-hull coefficients (the fit of hull_interaction = "none")."""
import math
import re
import time

import numpy as np
import pytest

from fmu_src.frequency_domain import linear_raos
from fmu_src.model import HullModel, Simulator
from fmu_src.sea_options import radiation_coefficients
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.validity import SEA_STATE_STEEPNESS, ModelValidityError
from fmu_src.viscous_damping import ViscousDamping
from test_memory_radiation import fitted_database, steady_response, w0_for_encounter


def speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def _numbers_out(message):
    return re.sub(r"-?\d+(\.\d+)?(e[-+]?\d+)?", "#", message)


# ------------------------------------------------------------------------------ validity
def test_validity_messages_and_episodes_as_the_regular_simulator(wigley_db):
    """zeta0 = 0.2 m at w0 = 5 rad/s (H/lambda = 0.16): the same three episodes (steepness,
    deck, pitch) as the Simulator, once each; the steepness message byte-identical, the others
    identical up to the numbers (time, draught, angle: another radiation model moves
    differently)."""
    got = {}
    for cls in (Simulator, SeaSimulator):
        messages = []
        sim = cls(wigley_db, wave_amplitude=0.2, wave_frequency=5.0, ramp_periods=1.0,
                  on_validity_warning=messages.append)
        for _ in range(300):
            sim.step(0.01)
        got[cls.__name__] = messages
    ref, mem = got["Simulator"], got["SeaSimulator"]
    print("\n" + "\n".join(mem))
    assert len(mem) == len(ref) == 3
    assert mem[0] == ref[0] and "steeper than breaking: H/lambda" in mem[0]
    assert [_numbers_out(m) for m in mem] == [_numbers_out(m) for m in ref]


def test_validity_error_rolls_the_step_back_and_ignore_is_silent(wigley_db):
    sim = SeaSimulator(wigley_db, wave_amplitude=0.1, wave_frequency=5.0, ramp_periods=1.0,
                       validity="error")
    ref = SeaSimulator(wigley_db, wave_amplitude=0.1, wave_frequency=5.0, ramp_periods=1.0,
                       validity="ignore")
    with pytest.raises(ModelValidityError, match="deck edge"):
        for _ in range(300):
            sim.step(0.01)
            ref.step(0.01)
    assert 0.0 < sim.time < 3.0
    assert sim.time == ref.time and list(sim.state) == list(ref.state)     # not committed
    assert np.array_equal(sim.radiation.memory_state, ref.radiation.memory_state)
    with pytest.raises(ValueError, match="validity = 'sometimes' is not one of"):
        SeaSimulator(wigley_db, validity="sometimes")


def test_irregular_sea_steepness_is_the_significant_steepness(wigley_db):
    """Hs/lambda_p = 2 pi Hs/(g Tp^2) against 1/15 (DNV-RP-C205): warned once, with Hs and
    lambda_p; a sea just below the limit gives no steepness message."""
    tp = 1.4
    lam = wigley_db.g * tp ** 2 / (2 * math.pi)
    for factor, expected in ((1.05, 1), (0.95, 0)):
        hs = factor * SEA_STATE_STEEPNESS * lam
        messages = []
        sim = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=hs,
                           peak_period=tp, wave_components=40, mode="linear",
                           on_validity_warning=messages.append)
        for _ in range(30):
            sim.step(0.02)
        steep = [m for m in messages if "steeper than breaking" in m]
        assert len(steep) == expected, messages
        if steep:
            assert "the sea state is steeper than breaking: Hs/lambda_p = " in steep[0]
            assert f"> 1/15 (Hs = {hs:.4g} m, lambda_p = {lam:.4g} m)" in steep[0]


def test_validity_state_round_trip(wigley_db):
    """The open episodes are part of the state: a restored instance (re-initialised: other
    parameters) keeps its callback and does not warn again about the ongoing steepness episode;
    a fresh one does."""
    kw = dict(wave_amplitude=0.5, wave_frequency=5.0, ramp_periods=1.0)
    first, again, fresh = [], [], []
    a = SeaSimulator(wigley_db, on_validity_warning=first.append, **kw)
    a.step(0.01)
    assert len(first) == 1 and "steeper than breaking" in first[0]
    sim = SeaSimulator(wigley_db, validity="ignore", on_validity_warning=again.append, **kw)
    sim.set_state(a.serialize_state())
    assert sim.params["validity"] == "warn" and "steepness" in sim.validity.active
    b = SeaSimulator(wigley_db, on_validity_warning=fresh.append, **kw)
    b.set_state(dict(a.get_state(), validity={}))
    for _ in range(5):
        sim.step(0.01)
        b.step(0.01)
    assert not any("steeper" in m for m in again)
    assert sum("steeper" in m for m in fresh) == 1


# ------------------------------------------------------------------------------ viscous damping
def test_drag_of_one_component_equals_the_regular_model(wigley_db):
    """Same drag, time domain: one regular component through SeaSimulator gives the Simulator's
    quadratic cross-flow force (quasi-non-linear mode) at the same state and time to 1e-12."""
    U = speed(wigley_db, 0.226)
    kw = dict(wave_amplitude=0.03, wave_frequency=4.5, forward_speed=U, ramp_periods=0,
              viscous_damping="on", viscous_damping_factor=1.7)
    mem = SeaSimulator(wigley_db, **kw)
    reg = Simulator(wigley_db, **kw)
    rng = np.random.default_rng(3)
    for t in (0.0, 0.37, 1.91):
        y = rng.normal(size=4) * np.array([0.01, 0.02, 0.1, 0.2])
        d_mem = mem.radiation._rhs(t, *y, mem.radiation.memory_pole_state, detail=True)
        d_reg = reg.radiation._rhs(t, reg.radiation.omega_e * t, *y, detail=True)
        for name in ("heave_force_viscous", "pitch_moment_viscous"):
            assert d_mem[name] == pytest.approx(d_reg[name], rel=1e-12, abs=1e-12), name
        assert d_mem["heave_force_viscous"] != 0.0


def test_quadratic_drag_steady_state_equals_lorentz_of_the_fitted_coefficients(wigley_db):
    """Linear hydrodynamics at the Fn 0.226 resonance (w_e = 6.84 rad/s, a database sample;
    mu = int r exactly as in the derivation test of test_memory_radiation): the memory model's
    steady state with the quadratic drag equals the Lorentz-linearised frequency domain of the
    fitted a33, b33 (the regular model's linearisation) within the memory-fit error."""
    U = speed(wigley_db, 0.226)
    w0, amp = w0_for_encounter(float(wigley_db.omega[13]), U, wigley_db.g), 0.03
    out = {}
    for v in ("off", "on"):
        sim = SeaSimulator(wigley_db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U,
                           mode="linear", ramp_periods=0, max_step_fraction=0.05,
                           viscous_damping=v, validity="ignore",
                           memory_speed_terms="stf")      # the form of linear_raos (eqs. 6-13)
        fd = linear_raos(fitted_database(wigley_db, sim), [w0], U, viscous_damping=v,
                         wave_amplitude=amp)
        ref = np.array([fd.heave[0], fd.pitch[0]])
        # started on the frequency-domain motion (the fit's narrow kernels would take ~330 s
        # to forget a start from rest); the quadratic drag's own transient decays in 30 periods
        H = steady_response(sim, n_periods=30, start=ref)
        out[v] = (H, ref)
    (h0, f0), (h1, f1) = out["off"], out["on"]
    print(f"\n|RAO| off: TD {np.abs(h0)}, FD {np.abs(f0)}; on: TD {np.abs(h1)}, FD {np.abs(f1)}; "
          f"drag effect TD {np.abs(h1) / np.abs(h0)}, FD {np.abs(f1) / np.abs(f0)}; "
          f"|TD - FD| / |FD| with drag {np.abs(h1 - f1) / np.abs(f1)}")
    assert np.all(np.abs(h1) < 0.8 * np.abs(h0))                   # the drag matters here
    assert np.abs(h1 - f1).max() / np.abs(f1).max() < 0.01


def test_free_decay_energy_balance_with_drag(wigley_db):
    """Calm water, Fn 0, linear: the energy 1/2 v'Mv + 1/2 y'Cy lost equals the work of the
    radiation and drag forces (outputs), and the drag's share equals int sum c |V|^3 dt from
    the section velocities (the quadratic law) -- energy dissipated, per cycle > 0."""
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear", viscous_damping="on",
                       viscous_damping_factor=3.0, max_step_fraction=0.02)
    sim.state = [0.02, 0.0, 0.0, 0.0]
    hull = sim.hull
    c = ViscousDamping(hull, 5.0, 0.0, 5.0, 0.0, 3.0).c
    M = np.diag([hull.mass, hull.inertia])
    C = hull.restoring_matrix()
    dt, n = 0.005, 600
    E, P_work, P_drag, P_quad = [], [], [], []
    for i in range(n + 1):
        o = sim.outputs()
        v = np.array([o["heave_velocity"], o["pitch_velocity"]])
        y = np.array([o["heave"], o["pitch"]])
        E.append(0.5 * v @ M @ v + 0.5 * y @ C @ y)
        P_work.append(o["heave_force_radiation"] * v[0] + o["pitch_moment_radiation"] * v[1])
        P_drag.append(o["heave_force_viscous"] * v[0] + o["pitch_moment_viscous"] * v[1])
        V = v[0] - hull.x * v[1]
        P_quad.append(-np.sum(c * np.abs(V) ** 3))
        if i < n:
            sim.step(dt)
    E, P_work, P_drag, P_quad = map(np.array, (E, P_work, P_drag, P_quad))
    trap = lambda p: float(np.sum(0.5 * (p[1:] + p[:-1])) * dt)   # noqa: E731
    lost = E[0] - E[-1]
    work = -(trap(P_work) + trap(P_drag))
    print(f"\nenergy lost {lost:.6g} J, work of radiation + drag {work:.6g} J, drag "
          f"{-trap(P_drag):.6g} J (quadratic law {-trap(P_quad):.6g} J)")
    assert lost == pytest.approx(work, rel=2e-3)
    assert trap(P_drag) == pytest.approx(trap(P_quad), rel=1e-9)
    assert -trap(P_drag) > 0.1 * lost                              # a real share of the loss


def test_drag_lowers_the_irregular_sea_variance(wigley_db):
    """JONSWAP Hs 6 cm, Tp 1.4 s, Fn 0.226 (memory model stable), linear hydrodynamics,
    40 Tp: standard deviations of heave and pitch with / without the drag (measured)."""
    U = speed(wigley_db, 0.226)
    sd = {}
    for v in ("off", "on"):
        sim = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=0.06,
                           peak_period=1.4, wave_components=100, wave_seed=5, forward_speed=U,
                           mode="linear", ramp_periods=3, max_step_fraction=0.1,
                           viscous_damping=v, validity="ignore")
        rec = []
        for i in range(int(40 * 1.4 / 0.05)):
            sim.step(0.05)
            if sim.time > 5 * 1.4:
                rec.append(sim.state[:2])
        sd[v] = np.std(np.array(rec), axis=0)
    ratio = sd["on"] / sd["off"]
    print(f"\nsigma heave, pitch: off {sd['off']}, on {sd['on']}, ratio {ratio}")
    assert np.all(ratio < 0.95) and np.all(ratio > 0.3)


# ------------------------------------------------------------------------------ hull interaction
def test_isolated_fit_gives_back_the_isolated_coefficients(wigley_db):
    """hull_interaction = "none": the kernels are fitted to the database's isolated demi-hull
    a33, b33 with a_inf = the solver's added_mass_infinite_isolated.  Measured, in % of the
    maximum of b33 and of a33 - a_inf on the fitted samples: median 0.47 / 0.16 %, 99th
    percentile 9.8 / 9.0 % — the worst samples are the lowest frequency (w 0.99), where the fit's
    Kramers-Kronig cap on a(0) (docs/time_domain.md 13.3) holds the low-frequency growth back."""
    sim = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear", hull_interaction="none")
    f = sim.radiation.fit
    a_fit, b_fit = f.coefficients()
    lv = 1 if sim.hull.prepended_zero else 0
    a, b = wigley_db.added_mass_isolated, wigley_db.radiation_damping_isolated
    used = f.used[:, lv:]
    for fit, ref in ((b_fit[:, lv:], b), (a_fit[:, lv:] - f.a_inf[:, lv:, None],
                                          a - f.a_inf[:, lv:, None])):
        scale = np.abs(ref).max(axis=2, keepdims=True) + 1e-300
        err = np.where(used, np.abs(fit - ref) / scale, 0.0)
        print(f"\nmax error / max: {err.max():.3g}, median {np.median(err[used]):.3g}")
        assert np.median(err[used]) < 0.01 and np.percentile(err[used], 99) < 0.10
    twin = SeaSimulator(wigley_db, wave_amplitude=0.0, mode="linear")
    assert not np.allclose(twin.radiation.fit.a_inf, f.a_inf)


def test_speed_dependent_equals_full_at_zero_speed_and_refits_with_speed(wigley_db):
    kw = dict(sea_state="jonswap", significant_wave_height=0.04, peak_period=1.4,
              wave_components=40, mode="quasi_nonlinear", ramp_periods=1, validity="ignore")
    full = SeaSimulator(wigley_db, **kw)
    sd = SeaSimulator(wigley_db, hull_interaction="speed_dependent", **kw)
    for _ in range(40):
        full.step(0.05)
        sd.step(0.05)
    assert np.allclose(sd.state, full.state, rtol=1e-9, atol=1e-12 * np.abs(full.state).max())
    # a speed change refits the blended coefficients; the memory states carry over
    X = sd.radiation.memory_state
    U = speed(wigley_db, 0.5)
    t0 = time.perf_counter()
    sd.set_forward_speed(U)
    cost = time.perf_counter() - t0
    assert np.array_equal(sd.radiation.memory_state, X)
    a, b, _ = radiation_coefficients(wigley_db, sd.hull, "speed_dependent", U)
    lv = 1 if sd.hull.prepended_zero else 0
    _, b_fit = sd.radiation.fit.coefficients()
    used = sd.radiation.fit.used[:, lv:]
    err = np.abs(b_fit[:, lv:] - b) / (np.abs(b).max(axis=2, keepdims=True) + 1e-300)
    assert np.median(err[used]) < 0.01
    assert not np.allclose(b, wigley_db.radiation_damping)          # blended at this speed
    print(f"\nspeed change with refit: {cost:.3f} s")
    for _ in range(10):
        sd.step(0.05)
    assert np.all(np.isfinite(sd.state))


# ------------------------------------------------------------------------------ excitation forms
@pytest.mark.parametrize("interaction", ["full", "none", "speed_dependent"])
@pytest.mark.parametrize("form", ["paper", "wave_frequency", "no_speed_terms", "zero_speed",
                                  "relative_motion"])
def test_one_component_equals_the_regular_exciting_force(wigley_db, form, interaction):
    """Every excitation_form x hull_interaction: one component through the excitation tables =
    the regular model's exciting force (HullModel.linear_system) to 1e-10, Fn 0 and 0.226."""
    from fmu_src.irregular_excitation import exciting_forces
    for U in (0.0, speed(wigley_db, 0.226)):
        sim = SeaSimulator(wigley_db, wave_amplitude=1.0, wave_frequency=4.5, forward_speed=U,
                           mode="linear", ramp_periods=0, excitation_form=form,
                           hull_interaction=interaction)
        L = HullModel(wigley_db, excitation_form=form,
                      hull_interaction=interaction).linear_system(4.5, U)
        q = sim.radiation._uq[1]             # U / omega_e (0 for the forms without speed terms)
        c = exciting_forces(sim.radiation._Y_rest, np.array([1.0, 0.0]), np.array([0.0, q]))
        s = exciting_forces(sim.radiation._Y_rest, np.array([0.0, 1.0]), np.array([-q, 0.0]))
        F = np.array(c) + 1j * np.array(s)
        ref = np.array([L.F_FK[0], L.F_D[0], L.F_FK[1], L.F_D[1]])
        np.testing.assert_allclose(F, ref, rtol=1e-10, atol=1e-9 * np.abs(ref).max())


def test_gerritsma_beukelman_is_refused_with_the_reason(wigley_db):
    with pytest.raises(ValueError, match="radiation_speed_terms = 'gerritsma_beukelman' is not "
                                         "available with radiation_model = 'memory'.*causal"):
        SeaSimulator(wigley_db, radiation_speed_terms="gerritsma_beukelman")


# ------------------------------------------------------------------------------ fused stage
@pytest.mark.parametrize("options", [
    {}, {"viscous_damping": "on"}, {"froude_krylov_form": "paper"},
    {"excitation_form": "no_speed_terms", "hull_interaction": "none"},
    {"hull_interaction": "speed_dependent", "excitation_form": "relative_motion"}])
@pytest.mark.parametrize("mode", ["quasi_nonlinear", "linear"])
def test_fused_stage_equals_the_reference_stage(wigley_db, options, mode):
    """The fast stage (MemoryRadiation._rhs_fast; quasi-non-linear: weights, speed terms and the
    draught interpolation folded into the tables, rows kept per station, time terms kept per
    time; linear: the same rows at rest summed over the stations once per speed) = the
    reference stage (_rhs, the equations as written) to round-off: at random states (1e-12 of
    the largest value) and along a 4 s JONSWAP run (1e-9 of the motion).  Linear mode with the
    viscous drag runs the reference stage."""
    U = speed(wigley_db, 0.226)
    kw = dict(sea_state="jonswap", significant_wave_height=0.06, peak_period=1.4,
              wave_components=80, forward_speed=U, ramp_periods=1, validity="ignore",
              max_step_fraction=0.15, mode=mode, **options)
    fast, ref = SeaSimulator(wigley_db, **kw), SeaSimulator(wigley_db, **kw)
    ref.radiation.fused_stage = False
    if mode == "linear" and options.get("viscous_damping") == "on":
        assert fast.radiation._fast_stage() is None
        return
    assert fast.radiation._fast_stage() is not None and ref.radiation._fast_stage() is None
    rec = []
    for _ in range(80):
        fast.step(0.05)
        ref.step(0.05)
        rec.append((fast.state, ref.state))
    a, b = np.array([r[0] for r in rec]), np.array([r[1] for r in rec])
    assert np.abs(a - b).max(axis=0) == pytest.approx(0.0, abs=1e-9 * np.abs(b).max())
    assert np.abs(fast.radiation.memory_state - ref.radiation.memory_state).max() <= 1e-9 * np.abs(
        ref.radiation.memory_state).max()
    rng = np.random.default_rng(7)
    for _ in range(6):
        y = np.array(fast.state) + rng.normal(size=4) * np.array([0.005, 0.01, 0.05, 0.1])
        Y = fast.radiation.memory_pole_state
        X = Y * (1 + 0.1 * rng.normal(size=Y.shape))
        t = fast.time + rng.uniform(0.0, 1.0)
        r = ref.radiation._rhs(t, *y, X)
        f = fast.radiation._rhs_fast(t, *y, X)
        assert f[0] == pytest.approx(r[0], rel=1e-12, abs=1e-12 * abs(r[0]) + 1e-13)
        assert f[1] == pytest.approx(r[1], rel=1e-12, abs=1e-12 * abs(r[1]) + 1e-13)
        assert np.abs(f[2] - r[2]).max() <= 1e-12 * np.abs(r[2]).max()
