"""Time-domain model (fmu_src.model): the tests of issue 3.

Physics tests run on the Wigley catamaran database built by database_builder from
examples/wigley_catamaran.toml (cached in the pytest cache; ~30 s the first time); API,
bookkeeping and long-wave tests also on synthetic analytic databases (tests/synthetic_database.py).
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from fmu_src.database import load_database
from fmu_src.physical_range import PhysicalRangeError
from fmu_src.model import (OUTPUT_NAMES, Y_NAMES, HullModel, SimulationError, Simulator,
                           exciting_force_coefficients, horizontal_froude_krylov_moment,
                           hydrostatic_force_terms, lookup,
                           ramp_factor, strip_theory_coefficients, weight_rows)
from synthetic_database import complex_ratio_errors, steady_state, write_synthetic_database

FROUDE_NUMBERS = (0.0, 0.226, 0.677)
REPORT = {}


def speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def heave_resonance(hull, U, lo=2.5, hi=7.4, step=0.05):
    """Wave frequency of the largest interior local maximum of the linear heave RAO."""
    w = np.arange(lo, hi, step)
    a = np.array([abs(hull.linear_system(v, U).response()[0]) for v in w])
    interior = np.where((a[1:-1] > a[:-2]) & (a[1:-1] > a[2:]))[0] + 1
    i = interior[np.argmax(a[interior])] if interior.size else int(np.argmax(a))
    return float(w[i])


# ----------------------------------------------------------------------------------------------
# Linear mode = frequency domain
# ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("fn", FROUDE_NUMBERS)
def test_linear_steady_state_equals_frequency_domain(wigley_db, fn):
    db = wigley_db
    U = speed(db, fn)
    hull = HullModel(db)
    w_res = heave_resonance(hull, U)
    freqs = sorted({2.0, 3.0, 4.0, 5.5, round(w_res, 3)})
    assert len(freqs) == 5
    worst = [0.0, 0.0]
    for w0 in freqs:
        H_fd = hull.linear_system(w0, U).response()
        sim = Simulator(db, wave_amplitude=0.01, wave_frequency=w0, forward_speed=U,
                        mode="linear", ramp_periods=5)
        # long enough for the free motions of the frozen system to decay by e^-8
        n = int(min(max(8.0 / (-sim.growth_rate * sim.encounter_period), 60), 3000))
        H_td = steady_state(sim, n) / 0.01
        for j, name in enumerate(("heave", "pitch")):
            ea, ep = complex_ratio_errors(H_td[j], H_fd[j])
            worst[0] = max(worst[0], abs(ea))
            worst[1] = max(worst[1], abs(ep))
            assert abs(ea) < 0.005, f"{name} amplitude at Fn {fn}, w0 {w0}: {ea:.2e}"
            assert abs(ep) < 2.0, f"{name} phase at Fn {fn}, w0 {w0}: {ep:.3f} deg"
    REPORT[f"linear_vs_fd_Fn{fn}"] = (freqs, worst)
    print(f"Fn {fn}: frequencies {freqs} (resonance {w_res}); worst amplitude error "
          f"{worst[0]:.1e}, worst phase error {worst[1]:.1e} deg")


def test_start_from_linear_is_already_steady(wigley_db):
    db = wigley_db
    U = speed(db, 0.226)
    sim = Simulator(db, wave_amplitude=0.02, wave_frequency=4.6, forward_speed=U,
                    mode="linear", start_from_linear=True)
    H_fd = sim.radiation.linear_system.response()
    H_td = steady_state(sim, 3, n_fit=2) / 0.02
    for j in range(2):
        ea, ep = complex_ratio_errors(H_td[j], H_fd[j])
        assert abs(ea) < 1e-4 and abs(ep) < 0.01


# ----------------------------------------------------------------------------------------------
# Quasi-non-linear -> linear as zeta0 -> 0
# ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("fn,w0", [(0.0, 4.0), (0.0, 6.3), (0.226, 4.6), (0.677, 3.0),
                                   (0.677, 4.2), (0.677, 3.45)])
def test_quasi_nonlinear_tends_to_linear(wigley_db, fn, w0):
    """Within 0.5 % at zeta0 = 1 mm, and the deviation falls like zeta0^2.  At the sharp
    Fn 0.677 heave resonance (w0 = 3.45, RAO 8.5: 1 mm of wave gives 8.5 mm of heave) the
    1 mm deviation is ~0.9 %: there the criterion holds at 0.3 mm."""
    db = wigley_db
    U = speed(db, fn)
    out = []
    for amp in (0.001, 0.0003):
        sim = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U,
                        mode="quasi_nonlinear", start_from_linear=True)
        H_fd = sim.radiation.linear_system.response()
        H_td = steady_state(sim, 30) / amp
        out.append([complex_ratio_errors(H_td[j], H_fd[j]) for j in range(2)])
    REPORT[f"qnl_Fn{fn}_w{w0}"] = out
    print(f"Fn {fn} w0 {w0} (|H3| {abs(H_fd[0]):.2f}): zeta0 = 1 mm: heave {out[0][0][0]:+.2e} "
          f"({out[0][0][1]:+.3f} deg), pitch {out[0][1][0]:+.2e} ({out[0][1][1]:+.3f} deg); "
          f"0.3 mm: heave {out[1][0][0]:+.2e}, pitch {out[1][1][0]:+.2e}")
    resonant = abs(H_fd[0]) > 5.0
    errs = out[1] if resonant else out[0]
    for ea, ep in errs:
        assert abs(ea) < 0.005 and abs(ep) < 0.5
    for j in range(2):   # O(zeta0^2): 0.3 mm deviation well below the 1 mm one
        assert abs(out[1][j][0]) <= 0.3 * abs(out[0][j][0]) + 5e-4


# ----------------------------------------------------------------------------------------------
# Calm water and free decay
# ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
@pytest.mark.parametrize("fn", [0.0, 0.677])
def test_calm_water_stays_at_rest(wigley_db, mode, fn):
    db = wigley_db
    sim = Simulator(db, wave_amplitude=0.0, wave_frequency=4.0, forward_speed=speed(db, fn),
                    mode=mode, max_step_fraction=0.05)
    n = 1000
    sim.step(n * sim.encounter_period)     # 1000 periods, 20 RK4 steps each
    assert np.all(np.abs(sim.state) < 1e-12), sim.state
    o = sim.outputs()
    assert abs(o["heave_force_hydrostatic"]) < 1e-9 and abs(o["pitch_moment_hydrostatic"]) < 1e-9


def test_static_equilibrium_balances_weight(wigley_db, syn_db):
    for db in (wigley_db, syn_db):
        hull = HullModel(db)
        s0, t0 = hull.static_offset
        assert abs(s0) < 1e-4 * db.design_draught and abs(t0) < 1e-6   # mass = displacement
        assert hull.displacement() == pytest.approx(db.mass, rel=1e-12)
    # a heavier hull floats deeper, at rest again
    heavy = type(syn_db)(**{**syn_db.__dict__, "attrs": {**syn_db.attrs,
                                                           "mass": 1.05 * syn_db.mass}})
    hull = HullModel(heavy)
    assert hull.static_offset[0] > 0.0
    assert hull.displacement() == pytest.approx(heavy.mass, rel=1e-10)
    sim = Simulator(heavy, wave_amplitude=0.0, wave_frequency=4.0, mode="quasi_nonlinear")
    sim.step(50 * sim.encounter_period)
    assert np.all(np.abs(sim.state) < 1e-12)


def _energy(sim):
    y3, y5, v3, v5 = sim.state
    A = sim.radiation.coefficients()["A"]
    Ms = np.diag([sim.mass, sim.pitch_inertia]) + 0.5 * (A + A.T)
    v = np.array([v3, v5])
    if sim.mode == "linear":
        x = np.array([y3, y5])
        V = 0.5 * x @ sim.radiation.linear_system.C @ x
    else:
        V = sim.hull.hydrostatic_potential(sim.radiation._prep, y3, y5)
    return 0.5 * v @ Ms @ v + V


@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
@pytest.mark.parametrize("w0,heave0,pitch0", [(4.0, 0.03, 0.0), (6.0, 0.03, 0.0),
                                              (6.0, 0.0, 0.02), (7.0, 0.01, 0.01)])
def test_free_decay_energy_decreases(wigley_db, mode, w0, heave0, pitch0):
    """Zero speed (symmetric A, B, C): E = 1/2 v'(M+A)v + V(xi) never grows.  In the
    quasi-non-linear mode V is the potential of the exact buoyancy force."""
    sim = Simulator(wigley_db, wave_amplitude=0.0, wave_frequency=w0, forward_speed=0.0,
                    mode=mode)
    sim.state = [heave0, pitch0, 0.0, 0.0]
    E = [_energy(sim)]
    for _ in range(250):
        sim.step(0.01)
        E.append(_energy(sim))
    E = np.array(E)
    assert np.all(np.diff(E) <= 1e-9 * E[0]), np.diff(E).max() / E[0]
    assert E[-1] < 0.6 * E[0]


def test_hydrostatic_force_is_gradient_of_potential(wigley_db):
    sim = Simulator(wigley_db, wave_amplitude=0.0, wave_frequency=5.0, mode="quasi_nonlinear")
    hull, prep = sim.hull, sim.radiation._prep
    for h, p in ((0.02, 0.01), (-0.05, 0.02), (0.01, -0.03)):
        e = 1e-6
        g3 = -(hull.hydrostatic_potential(prep, h + e, p)
               - hull.hydrostatic_potential(prep, h - e, p)) / (2 * e)
        g5 = -(hull.hydrostatic_potential(prep, h, p + e)
               - hull.hydrostatic_potential(prep, h, p - e)) / (2 * e)
        sim.state = [h, p, 0.0, 0.0]
        o = sim.outputs()
        assert o["heave_force_hydrostatic"] == pytest.approx(g3, rel=1e-5, abs=1e-6)
        assert o["pitch_moment_hydrostatic"] == pytest.approx(g5, rel=1e-5, abs=1e-6)


def test_quasi_nonlinear_hydrostatics_linearise_to_C(wigley_db):
    sim = Simulator(wigley_db, wave_amplitude=0.0, wave_frequency=5.0, mode="quasi_nonlinear")
    C = sim.radiation.linear_system.C
    e = 1e-5
    J = np.zeros((2, 2))
    for j in range(2):
        s = [0.0, 0.0, 0.0, 0.0]
        s[j] = e
        sim.state = s
        o = sim.outputs()
        fp = np.array([o["heave_force_hydrostatic"], o["pitch_moment_hydrostatic"]])
        s[j] = -e
        sim.state = s
        o = sim.outputs()
        fm = np.array([o["heave_force_hydrostatic"], o["pitch_moment_hydrostatic"]])
        J[:, j] = -(fp - fm) / (2 * e)
    assert J == pytest.approx(C, rel=2e-3, abs=2e-3 * C[0, 0] * 1e-3)


# ----------------------------------------------------------------------------------------------
# The paper's trends (DESIGN.md section 5) on the Wigley catamaran
# ----------------------------------------------------------------------------------------------
# (paper_db, tests/conftest.py: the paper's undamped sections, gap_damping = 0)

def test_trend_resonance_peak_lower_and_falls_with_amplitude_at_high_speed(paper_db):
    db = paper_db
    U = speed(db, 0.677)
    hull = HullModel(db)
    w_res = heave_resonance(hull, U)
    H_lin = abs(hull.linear_system(w_res, U).response()[0])
    ratios = []
    for amp in (0.01, 0.03, 0.045):
        sim = Simulator(db, wave_amplitude=amp, wave_frequency=w_res, forward_speed=U,
                        mode="quasi_nonlinear", ramp_periods=5)
        H = steady_state(sim, 40) / amp
        ratios.append(abs(H[0]) / H_lin)
    REPORT["trend_Fn0.677"] = (w_res, H_lin, ratios)
    print(f"Fn 0.677, w0 = {w_res} (linear heave RAO {H_lin:.2f}): non-linear/linear heave "
          f"peak at zeta0 = 1, 3, 4.5 cm: {np.round(ratios, 3)}")
    assert ratios[0] < 1.0
    assert ratios[0] > ratios[1] > ratios[2]


def test_trend_crest_trough_asymmetry(paper_db):
    db = paper_db
    res = {}
    for mode in ("linear", "quasi_nonlinear"):
        sim = Simulator(db, wave_amplitude=0.045, wave_frequency=4.75, forward_speed=0.0,
                        mode=mode, ramp_periods=5)
        _, r = steady_state(sim, 30, record=True)
        h = r[:, 2]
        res[mode] = (h.max(), -h.min())
    asym = {m: (c - t) / (c + t) for m, (c, t) in res.items()}
    print(f"heave crest/trough at Fn 0, w0 4.75, zeta0 4.5 cm: {res}; asymmetry {asym}")
    assert abs(asym["linear"]) < 1e-3
    assert abs(asym["quasi_nonlinear"]) > 0.05


def test_trend_zero_speed_modes_close(paper_db):
    """Paper Fig. 10 condition: Fn 0, w0 = 4.0 rad/s, zeta0 up to 4.5 cm."""
    db = paper_db
    for amp in (0.03, 0.045):
        H = {}
        for mode in ("linear", "quasi_nonlinear"):
            sim = Simulator(db, wave_amplitude=amp, wave_frequency=4.0, forward_speed=0.0,
                            mode=mode, ramp_periods=5)
            H[mode] = steady_state(sim, 25) / amp
        d = np.abs(np.abs(H["quasi_nonlinear"]) / np.abs(H["linear"]) - 1)
        print(f"Fn 0, w0 4.0, zeta0 {amp}: |QNL/linear - 1| heave {d[0]:.2e}, pitch {d[1]:.2e}")
        assert np.all(d < 0.03)


# ----------------------------------------------------------------------------------------------
# Vectorised lookup against a straightforward per-section implementation
# ----------------------------------------------------------------------------------------------

def _naive_y(hull, prep, heave, pitch, a, b, U, omega):
    """Per-section np.interp on the database levels (draught_interpolation='linear'), explicit
    trapezoidal integrals, then the equation-group functions."""
    x = hull.x
    k = prep.k
    zeta = a * np.cos(k * x) - b * np.sin(k * x)
    d = hull.d_rest + zeta - (heave - x * pitch)
    ds = hull.d_rest - (heave - x * pitch)
    lv = hull.levels
    st = prep.station_tables
    vals = {c: np.array([np.interp(min(max(d[i], 0), lv[-1]), lv, st[c][i]) for i in range(x.size)])
            for c in ("a", "b", "fk", "fdre", "fdim", "fkm")}
    f = hull.fine
    for c, tab in (("S", hull.S_fine), ("M1", hull.M1_fine)):
        vals[c] = np.array([np.interp(min(max(ds[i], 0), f[-1]), f, tab[i]) for i in range(x.size)])
        slope = np.diff(tab, axis=1) / np.diff(f)
        jj = [min(int(np.searchsorted(f, min(max(v, 0), f[-1]), side="right")) - 1, f.size - 1)
              for v in ds]
        vals[c[0:1] + ("P" if c == "S" else "1P")] = np.array(
            [slope[i, j] if j < f.size - 1 else 0.0 for i, j in enumerate(jj)])
    vals["SP"] = vals.pop("SP")
    vals["M1P"] = vals.pop("M1P")
    rows = weight_rows(x, k)
    I = {}
    for c in vals:
        for r, w in rows.items():
            I[f"{c}:{r}"] = float(np.dot(w, vals[c]))
    y = {}
    y.update(strip_theory_coefficients(I, U, omega))
    exc = exciting_force_coefficients(I, U, omega)
    exc["F5_FK"] += horizontal_froude_krylov_moment(I, k)
    for name, v in exc.items():
        y[name + "_re"], y[name + "_im"] = v.real, v.imag
    y.update(hydrostatic_force_terms(I, hull.rho, hull.g, hull.n_hulls, hull.zg))
    y0 = strip_theory_coefficients(I, 0.0, omega)
    y["A33_0"], y["A35_0"], y["A55_0"] = y0["A33"], y0["A35"], y0["A55"]
    y["n_clamp"] = float(np.sum(d >= lv[-1]))
    y["n_clamp_static"] = float(np.sum(ds >= lv[-1]))
    return y


def test_vectorised_lookup_matches_per_section_loop(wigley_db):
    db = wigley_db
    hull = HullModel(db, draught_interpolation="linear")
    U = speed(db, 0.4)
    prep = hull.prepare(4.0, U)
    rng = np.random.default_rng(1)
    for _ in range(20):
        heave, pitch = rng.normal(0, 0.04), rng.normal(0, 0.03)
        a, b = rng.normal(0, 0.05, 2)
        y = dict(zip(Y_NAMES, lookup(prep, heave, pitch, a, b)))
        ref = _naive_y(hull, prep, heave, pitch, a, b, U, prep.omega_e)
        for name in Y_NAMES:
            scale = max(abs(ref[name]), 1e-9 * max(abs(v) for v in ref.values()))
            assert y[name] == pytest.approx(ref[name], rel=1e-9, abs=1e-9 * scale), name
    # extreme states: sections dry and above the top level
    y = dict(zip(Y_NAMES, lookup(prep, -0.25, 0.0, 0.0, 0.0)))
    assert y["n_clamp"] == db.x.size and y["n_clamp_static"] == db.x.size
    y = dict(zip(Y_NAMES, lookup(prep, 0.5, 0.0, 0.0, 0.0)))
    assert all(y[n] == 0.0 for n in ("A33", "B33", "F3_FK_re", "F3_D_re", "h3"))


def test_prepared_tables_interpolate_the_database(wigley_db):
    db = wigley_db
    hull = HullModel(db)
    prep = hull.prepare(3.7, speed(db, 0.3))
    i, j = 10, 4
    off = 1 if hull.prepended_zero else 0
    ref = np.interp(prep.omega_e, db.omega, db.added_mass[i, j])
    assert prep.station_tables["a"][i, j + off] == pytest.approx(ref, rel=1e-12)
    ref = np.interp(prep.k, db.wavenumber, db.froude_krylov[i, j])
    assert prep.station_tables["fk"][i, j + off] == pytest.approx(ref, rel=1e-12)
    # PCHIP resampling passes through the database levels
    f = hull.fine
    v = prep.values[i * f.size:(i + 1) * f.size, 0]
    pch = PchipInterpolator(hull.levels, prep.station_tables["a"][i])
    assert np.allclose(v, pch(f), rtol=1e-12, atol=1e-9)


# ----------------------------------------------------------------------------------------------
# API, bookkeeping, bad input
# ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("viscous", ["off", "on"])
def test_outputs_complete_and_consistent(wigley_db, viscous):
    db = wigley_db
    sim = Simulator(db, wave_amplitude=0.03, wave_frequency=4.5, forward_speed=1.2,
                    point_x=0.7, viscous_damping=viscous)
    sim.set_external_force(20.0, -5.0)
    for _ in range(30):
        sim.step(0.02)
    o = sim.outputs()
    assert tuple(o) == OUTPUT_NAMES
    wet_deck = ("wet_deck_clearance_bow", "wet_deck_clearance_point")   # this hull has none
    assert all(math.isfinite(v) for k, v in o.items() if k not in wet_deck)
    assert all(math.isnan(o[k]) for k in wet_deck)
    xb = float(db.x[-1])
    assert o["bow_vertical_displacement"] == pytest.approx(o["heave"] - xb * o["pitch"])
    assert o["point_vertical_acceleration"] == pytest.approx(
        o["heave_acceleration"] - 0.7 * o["pitch_acceleration"])
    zeta_bow = o["bow_relative_motion"] + o["bow_vertical_displacement"]
    assert zeta_bow == pytest.approx(sim.wave_elevation(xb))
    assert o["heave_force_external"] == 20.0 and o["pitch_moment_external"] == -5.0
    assert o["encounter_frequency"] == pytest.approx(4.5 + 4.5 ** 2 / db.g * 1.2)
    # equation of motion closes: M a = sum of the force components
    parts = ("froude_krylov", "diffraction", "radiation", "hydrostatic", "external", "viscous")
    F3 = sum(o[f"heave_force_{c}"] for c in parts)
    F5 = sum(o[f"pitch_moment_{c}"] for c in parts)
    assert (o["heave_force_viscous"] != 0.0) == (viscous == "on")
    assert F3 == pytest.approx(sim.mass * o["heave_acceleration"], rel=1e-9, abs=1e-9)
    assert F5 == pytest.approx(sim.pitch_inertia * o["pitch_acceleration"], rel=1e-9, abs=1e-9)


def test_external_force_static_response(syn_db):
    """A constant external heave force in calm water settles at F/C33 (linear mode)."""
    sim = Simulator(syn_db, wave_amplitude=0.0, wave_frequency=4.0, mode="linear")
    C = sim.radiation.linear_system.C
    sim.set_external_force(50.0, 3.0)
    sim.step(60.0)
    assert sim.state[:2] == pytest.approx(np.linalg.solve(C, [50.0, 3.0]), rel=1e-4)


def test_substepping_is_exact(syn_db):
    kw = dict(wave_amplitude=0.03, wave_frequency=4.0, forward_speed=1.0, max_step_fraction=0.01)
    s1 = Simulator(syn_db, **kw)
    s2 = Simulator(syn_db, **kw)
    T = s1.encounter_period
    s1.step(0.37 * T)                 # 37 sub-steps of T/100
    for _ in range(37):
        s2.step(0.01 * T)
    assert s1.time == pytest.approx(s2.time, rel=1e-15)
    assert np.allclose(s1.state, s2.state, rtol=1e-12, atol=1e-15)


def test_state_roundtrip_and_serialisation(wigley_db):
    kw = dict(wave_amplitude=0.03, wave_frequency=4.6, forward_speed=1.2, ramp_periods=3)
    a = Simulator(wigley_db, **kw)
    for _ in range(40):
        a.step(0.013)
    blob = a.serialize_state()
    assert isinstance(blob, bytes)
    json.loads(blob)                  # plain JSON, no pickle
    b = Simulator(wigley_db, wave_amplitude=0.0, wave_frequency=3.0, mode="linear")
    b.set_state(blob)
    c = Simulator(wigley_db, **kw)
    c.set_state(a.get_state())
    for s in (a, b, c):
        for _ in range(25):
            s.step(0.013)
    assert np.array_equal(a.state, b.state) and np.array_equal(a.state, c.state)
    assert a.outputs() == b.outputs()
    with pytest.raises(ValueError):
        b.set_state({"version": 99})


def test_ramp_factor():
    assert ramp_factor(0.0, 5, 1.0) == 0.0
    assert ramp_factor(2.5, 5, 1.0) == pytest.approx(0.5)
    assert ramp_factor(5.0, 5, 1.0) == 1.0 and ramp_factor(9.0, 5, 1.0) == 1.0
    assert ramp_factor(0.0, 0, 1.0) == 1.0


def test_speed_and_frequency_changes_keep_phase_continuous(syn_db):
    sim = Simulator(syn_db, wave_amplitude=0.02, wave_frequency=4.0, forward_speed=0.5,
                    ramp_periods=0.0)
    for _ in range(50):
        sim.step(0.01)
    z0 = sim.wave_elevation(0.0)
    sim.set_forward_speed(1.5)
    assert sim.wave_elevation(0.0) == pytest.approx(z0)
    assert sim.outputs()["encounter_frequency"] == pytest.approx(4.0 + 16 / syn_db.g * 1.5)
    sim.set_wave(frequency=4.5)
    assert sim.wave_elevation(0.0) == pytest.approx(z0)
    sim.step(0.1)
    assert np.all(np.isfinite(sim.state))


def test_clamped_sections_counted(syn_db):
    sim = Simulator(syn_db, wave_amplitude=0.0, wave_frequency=4.0, mode="quasi_nonlinear")
    sim.state = [-0.2, 0.0, 0.0, 0.0]          # 0.2 m down: above the deck (0.15 m freeboard)
    o = sim.outputs()
    assert o["clamped_sections"] == syn_db.x.size and o["clamped_sections_static"] == syn_db.x.size
    with pytest.raises(PhysicalRangeError, match="every section is immersed above the deck"):
        sim.step(0.001)                        # the whole hull under its deck: not a motion
    assert sim.time == 0.0 and list(sim.state) == [-0.2, 0.0, 0.0, 0.0]     # not committed
    sim.state = [-0.1, 0.1, 0.0, 0.0]          # bow down 5.7 deg: the bow half above the deck
    sim.clamp_events = 0
    sim.step(0.001)
    assert sim.clamp_events > 0
    sim.state = [0.3, 0.0, 0.0, 0.0]           # out of the water: no hydrodynamic force
    o = sim.outputs()
    assert o["heave_force_hydrostatic"] == pytest.approx(-syn_db.mass * syn_db.g, rel=1e-9)
    assert o["heave_force_radiation"] == 0.0 and o["clamped_sections"] == 0


def test_monohull_database(tmp_path):
    db = load_database(write_synthetic_database(tmp_path / "mono.nc", separation=0.0))
    assert db.n_hulls == 1
    sim = Simulator(db, wave_amplitude=0.01, wave_frequency=4.0, forward_speed=1.0)
    H_fd = sim.radiation.linear_system.response()
    sim = Simulator(db, wave_amplitude=0.01, wave_frequency=4.0, forward_speed=1.0,
                    mode="linear")
    H_td = steady_state(sim, 80) / 0.01
    for j in range(2):
        ea, ep = complex_ratio_errors(H_td[j], H_fd[j])
        assert abs(ea) < 0.005 and abs(ep) < 2


@pytest.mark.parametrize("kwargs,name", [
    (dict(wave_frequency=40.0), "wave_frequency"),
    (dict(wave_frequency=0.05), "wave_frequency"),
    (dict(wave_frequency=-1.0), "wave_frequency"),
    (dict(wave_frequency=float("nan")), "wave_frequency"),
    (dict(forward_speed=10.0), "forward_speed"),
    (dict(forward_speed=-0.5), "forward_speed"),
    (dict(forward_speed=float("inf")), "forward_speed"),
    (dict(wave_amplitude=-0.01), "wave_amplitude"),
    (dict(wave_amplitude=float("nan")), "wave_amplitude"),
    (dict(mode="nonlinear"), "mode"),
    (dict(ramp_periods=-1), "ramp_periods"),
    (dict(max_step_fraction=0.0), "max_step_fraction"),
    (dict(sinkage=float("nan")), "sinkage"),
    (dict(sinkage=0.5), "sinkage"),
    (dict(trim=float("inf")), "trim"),
    (dict(point_x=float("nan")), "point_x"),
])
def test_bad_parameters_raise(syn_db, kwargs, name):
    args = dict(wave_amplitude=0.02, wave_frequency=4.0, forward_speed=1.0)
    args.update(kwargs)
    with pytest.raises(ValueError) as e:
        Simulator(syn_db, **args)
    msg = str(e.value)
    assert name in msg
    if name in ("wave_frequency", "forward_speed") and "finite" not in msg:
        assert "allowed range" in msg and "[" in msg


def test_bad_inputs_raise(syn_db):
    sim = Simulator(syn_db, wave_amplitude=0.02, wave_frequency=4.0, forward_speed=1.0)
    for dt in (0.0, -0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="dt"):
            sim.step(dt)
    with pytest.raises(ValueError, match="heave_force"):
        sim.set_external_force(float("nan"), 0.0)
    with pytest.raises(ValueError, match="pitch_moment"):
        sim.set_external_force(0.0, float("inf"))
    with pytest.raises(ValueError, match="forward_speed.*allowed range"):
        sim.set_forward_speed(100.0)
    with pytest.raises(ValueError, match="wave_frequency.*allowed range"):
        sim.set_wave(frequency=50.0)
    with pytest.raises(ValueError, match="wave_amplitude"):
        sim.set_wave(amplitude=-1.0)
    with pytest.raises(ValueError, match="state"):
        sim.state = [0.0, float("nan"), 0.0, 0.0]
    # the simulator is still usable and unchanged after the rejected inputs
    sim.step(0.01)
    assert np.all(np.isfinite(sim.state)) and sim.forward_speed == 1.0


def test_divergence_is_reported_not_returned(syn_db):
    sim = Simulator(syn_db, wave_amplitude=0.02, wave_frequency=4.0, mode="linear")
    sim.state = [1e308, 0.0, 1e308, 0.0]
    with pytest.raises((SimulationError, OverflowError)):
        sim.step(0.1)
