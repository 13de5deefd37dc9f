"""The physically possible range (issue 17, items 8 and 9): fmu_src/physical_range.py and
native/physical_range.c.

* Whatever ``validity`` says, a motion outside the physically possible range (|pitch| > 45 deg,
  |heave| beyond the wave + the database's draught range + x_max 45 deg, every section dry or
  under the deck for a whole step, a non-finite motion) is an error naming what happened and
  the likely cause, and the step is not taken: directly on both simulators and, through
  subprocess probes (tests/fmu_probe_h17_guard.py: one process per FMU and group), with the
  issue's reproducers in both FMUs, whose messages must be identical.
* The wave parameters are refused where they are set (fmi2SetReal) beyond their physical range
  (the breaking limit at the database's longest wave, its wave frequencies).
* The bounds never fire in legitimate runs: the paper's largest amplitude at Fn 0 to 0.677 in the
  regular model, with the margin measured; the whole remaining suite runs with the check on.
"""
from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmu_src.model import (Simulator, forward_speed_range, instantaneous_draught,  # noqa: E402
                           wave_frequency_range)
from fmu_src.physical_range import (DRY, PITCH_MAX, SUBMERGED, PhysicalRange,  # noqa: E402
                                    PhysicalRangeError, parameter_problem)
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402
from test_fmu import database, db, work  # noqa: E402,F401 (fixtures: the small Wigley database)
from test_native_fmu import both_fmus  # noqa: E402

PROBE = Path(__file__).with_name("fmu_probe_h17_guard.py")
FN_HIGH = 0.677                 # the paper's highest Froude number


@pytest.fixture(scope="module")
def fmus(database, work):
    return both_fmus(database, work / "dist", platforms=["linux64"])


def high_speed(db):
    return FN_HIGH * math.sqrt(db.g * db.length)


def probes(fmus, case, *args):
    """The probe CASE on both FMUs at once (two subprocesses): {which: result}."""
    def run(which):
        p = subprocess.run([sys.executable, str(PROBE), case, str(fmus["unzipped"][which]),
                            *map(str, args)], capture_output=True, text=True, timeout=600,
                           cwd=str(ROOT))
        out = p.stdout + p.stderr
        assert p.returncode == 0, f"{which} probe {case} exited with {p.returncode}:\n{out[-3000:]}"
        line = [x for x in out.splitlines() if x.startswith("RESULT ")][-1]
        return json.loads(line[len("RESULT "):])
    with ThreadPoolExecutor(2) as pool:
        return dict(zip(("native", "python"), pool.map(run, ("native", "python"))))


def assert_same_results(native, python, where="result"):
    """The two FMUs' probe results: statuses, messages and keys identical, numbers within 1e-12
    relative (the agreement of the two FMUs; their summation orders differ in the last bits)."""
    if isinstance(native, dict):
        assert isinstance(python, dict) and native.keys() == python.keys(), where
        for key in native:
            assert_same_results(native[key], python[key], f"{where}[{key!r}]")
    elif isinstance(native, (list, tuple)):
        assert isinstance(python, (list, tuple)) and len(native) == len(python), where
        for i, (a, b) in enumerate(zip(native, python)):
            assert_same_results(a, b, f"{where}[{i}]")
    elif isinstance(native, float) and not isinstance(python, str):
        assert native == pytest.approx(python, rel=1e-12, abs=1e-300), where
    else:
        assert native == python, where


def errors(messages):
    return [m for s, m in messages if s >= 3]


# ------------------------------------------------------------------------------ simulators
def wigley_restoring(db):
    """C33 and C55 of the analytic Wigley catamaran (DESIGN.md 6; eqs. 21-23): waterline beam
    B (1 - (2x/L)^2) per demi-hull integrated by the trapezoidal rule on the database stations
    (the model's quadrature), V (z_b - z_G) with the exact V = 2 (4/9) L B T and z_b - z_G =
    -3T/8 (the centroid of a breadth (1 - (z/T)^2) over depth; z_G on the waterline)."""
    L, B, T = 3.0, 0.3, 0.1875
    x = np.asarray(db.x, dtype=float)
    trap = lambda f: float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))      # noqa: E731
    bw = B * (1.0 - (2.0 * x / L) ** 2)
    V = 2 * (4.0 / 9.0) * L * B * T
    rg = db.rho * db.g
    return rg * 2 * trap(bw), rg * 2 * trap(x * x * bw) + rg * V * (-3.0 * T / 8.0)


def test_scales_of_the_cause_are_the_hydrostatic_restoring_of_the_hull(db):
    """The input scales named in the message: C33 x the draught range and C55 x 45 deg, within
    0.5 % of the analytic Wigley waterplane's (the database's Bw, S, z_c interpolated at rest)."""
    sim = Simulator(db, wave_amplitude=0.03, wave_frequency=5.0)
    rng = PhysicalRange(db, sim.hull)
    c33, c55 = wigley_restoring(db)
    D = float(sim.hull.levels[-1])
    assert D == pytest.approx(db.attrs["deck_height"])          # the database reaches the deck
    assert rng.heave_force_scale == pytest.approx(c33 * D, rel=0.005)
    assert rng.pitch_moment_scale == pytest.approx(c55 * math.pi / 4, rel=0.005)


@pytest.mark.parametrize("cls", [Simulator, SeaSimulator])
def test_pitch_beyond_45_deg_is_an_error_whatever_validity_says(db, cls):
    for validity in ("warn", "ignore"):
        sim = cls(db, wave_amplitude=0.03, wave_frequency=5.0, validity=validity)
        y = [0.0, math.radians(46.0), 0.0, 0.0]
        sim.state = y
        with pytest.raises(PhysicalRangeError, match=r"\|pitch\| = 4[56]\.\d+ deg exceeds 45 "
                                                     r"deg; likely cause: a numerical or model "
                                                     r"instability"):
            sim.step(0.01)
        assert sim.time == 0.0 and list(sim.state) == y                 # not committed
        sim.state = [0.0, math.radians(40.0), 0.0, 0.0]                 # inside: a step
        sim.step(0.01)
        assert sim.time == 0.01


@pytest.mark.parametrize("cls", [Simulator, SeaSimulator])
def test_hull_out_of_the_water_or_under_the_deck_for_a_whole_step(db, cls):
    """Every section dry (d < 0, eq. 3, computed here at the state) or above the deck for the
    whole step: an error.  A hull that is dry at the start of a step but re-enters the water
    within it is a slam, not an error."""
    zeta0 = 0.01
    sim = cls(db, wave_amplitude=zeta0, wave_frequency=5.0, ramp_periods=0.0)
    hull = sim.hull
    deck = db.attrs["deck_height"]
    for heave, text in ((0.3, "every section is out of the water for the whole step"),
                        (-0.4, "every section is immersed above the deck edge (0.3375 m) for "
                               "the whole step")):
        for zeta in (-zeta0, zeta0):          # the wave at its lowest and highest everywhere
            d = instantaneous_draught(hull.d_rest, hull.x, heave, 0.0, zeta)
            assert np.all(d < 0.0) if heave > 0 else np.all(d > deck)
        sim.state = [heave, 0.0, 0.0, 0.0]
        with pytest.raises(PhysicalRangeError, match=re.escape(text)):
            sim.step(0.02)
        assert sim.time == 0.0
    # dry at the start (0.22 m up, falling at 1.5 m/s): wet again within the step
    top = float(hull.d_rest.max()) + zeta0 + 0.02
    sim.state = [top, 0.0, -1.5, 0.0]
    sim.step(0.03)
    d = instantaneous_draught(hull.d_rest, hull.x, sim.state[0], sim.state[1], -zeta0)
    assert sim.time == 0.03 and np.all(d > 0.0)


def test_dry_and_submerged_flags_are_never_wrong(db):
    """For random states and waves: the flags (bounds) imply the exact condition at every station
    (d < 0 everywhere / d > deck everywhere, eq. 3); the fast band never hides a flag."""
    sim = Simulator(db, wave_amplitude=0.05, wave_frequency=5.0)
    hull, rng = sim.hull, PhysicalRange(db, sim.hull)
    deck = db.attrs["deck_height"]
    gen = np.random.default_rng(17)
    lo, hi = rng.band(0.05)
    n_dry = n_sub = 0
    for _ in range(4000):
        heave = gen.uniform(-1.0, 1.0)
        pitch = gen.uniform(-PITCH_MAX, PITCH_MAX)
        zeta = 0.05 * np.cos(gen.uniform(0, 2 * np.pi) + 2.55 * hull.x)    # |zeta| <= 0.05
        try:
            flags = rng.substep(sim, heave, pitch, 0.0, 0.0, 0.0, 0.05)
        except PhysicalRangeError:
            continue                                        # beyond the heave bound
        d = instantaneous_draught(hull.d_rest, hull.x, heave, pitch, zeta)
        if flags & DRY:
            n_dry += 1
            assert np.all(d < 0.0)
        if flags & SUBMERGED:
            n_sub += 1
            assert np.all(d > deck)
        if lo < heave < hi:
            assert flags == 0
    print(f"\n{n_dry} dry, {n_sub} submerged of 4000 random states")
    assert n_dry > 100 and n_sub > 100


def test_heave_bound_and_non_finite_motion(db):
    sim = Simulator(db, wave_amplitude=0.03, wave_frequency=5.0)
    bound = 0.03 + float(sim.hull.levels[-1]) + float(np.abs(sim.hull.x).max()) * math.pi / 4
    sim.state = [-1.05 * bound, 0.0, 0.0, 0.0]
    with pytest.raises(PhysicalRangeError, match=rf"\|heave\| = \S+ m exceeds {bound:.4g} m"):
        sim.step(0.01)
    sim.state = [0.0, 0.0, 0.0, 0.0]
    sim.set_external_force(1e308, 0.0)                      # the accelerations overflow
    with pytest.raises(PhysicalRangeError, match="likely cause: input force or moment out of "
                                                 "scale .heave_force_external = 1e.308 N"):
        sim.step(0.5)
    assert sim.time == 0.0 and list(sim.state) == [0.0] * 4


def test_memory_model_at_high_speed_names_the_speed(db):
    """The issue's reproducer (the memory model at Fn 0.677 grows without bound: its frozen linear
    system diverges statically in pitch, README): stopped at |pitch| = 45 deg, the speed named;
    the same wave at Fn 0 runs."""
    U = high_speed(db)
    sim = SeaSimulator(db, wave_amplitude=0.03, wave_frequency=5.0, forward_speed=U,
                       validity="ignore")
    with pytest.raises(PhysicalRangeError) as exc:
        for _ in range(400):
            sim.step(0.05)
    text = str(exc.value)
    print("\n" + text)
    assert "exceeds 45 deg; likely cause: forward speed beyond the stable range of the memory " \
           f"radiation model (forward_speed = {U:.4g} m/s, Froude number 0.677, " \
           "memory_speed_terms = 'stf'; 'convected' has no static pitch divergence" in text
    assert abs(sim.state[1]) <= PITCH_MAX and np.all(np.isfinite(sim.radiation.memory_state))
    rest = SeaSimulator(db, wave_amplitude=0.03, wave_frequency=5.0, validity="ignore")
    for _ in range(int(sim.time / 0.05) + 40):
        rest.step(0.05)


def test_legitimate_large_amplitude_runs_keep_a_margin(db):
    """The paper's test conditions at their largest amplitude (4.5 cm; Fn 0, 0.226, 0.677;
    w0 = 4.0 to 6.5 rad/s) and the database's lowest frequencies at Fn 0.677 (the largest
    heave), quasi-non-linear, 25 encounter periods: the check never fires; the largest ratio of
    each quantity to its limit (|pitch| / 45 deg, the dry and the submerged test, |heave| / its
    bound) is printed and stays below 0.75 (measured: 0.66, the submerged test at Fn 0.677,
    w0 = 3.5 rad/s)."""
    worst = {"pitch": (0.0, None), "dry": (0.0, None), "submerged": (0.0, None),
             "heave": (0.0, None)}
    amp = 0.045
    runs = [(fn, w0) for fn in (0.0, 0.226, FN_HIGH) for w0 in (4.0, 5.25, 6.5)]
    runs += [(FN_HIGH, 3.0), (FN_HIGH, 3.5)]
    for fn, w0 in runs:
        U = fn * math.sqrt(db.g * db.length)
        sim = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=U,
                        validity="ignore", ramp_periods=3.0)
        rng = PhysicalRange(db, sim.hull)
        bound = amp + rng.top + rng.x_max * PITCH_MAX
        dt = sim.encounter_period / 20
        for _ in range(25 * 20):
            sim.step(dt)
            y3, y5 = sim.state[:2]
            lift = rng.x_max * abs(y5)
            for key, value in (("pitch", abs(y5) / PITCH_MAX),
                               ("dry", (y3 - lift) / (rng.d_rest_max + amp)),
                               ("submerged", (-y3 - lift) / (rng.deck + amp - rng.d_rest_min)),
                               ("heave", abs(y3) / bound)):
                worst[key] = max(worst[key], (value, (fn, w0)))
    print("\nlargest ratio to the limit (Fn, w0): " + ", ".join(
        f"{k} {v:.3f} {where}" for k, (v, where) in worst.items()))
    assert max(v for v, _ in worst.values()) < 0.75


# ------------------------------------------------------------------------------ item 9
def test_parameter_range_from_the_database(db):
    lo = min(wave_frequency_range(db, 0.0)[0],
             wave_frequency_range(db, forward_speed_range(db)[1])[0])
    lam = 2 * math.pi * db.g / lo ** 2                      # the longest wave (deep water)
    a_max = lam / 14.0                                      # H = 2 a <= lambda / 7
    assert parameter_problem(db, "wave_amplitude", a_max * (1 - 1e-12)) is None
    msg = parameter_problem(db, "wave_amplitude", 1e300)
    assert msg.startswith(f"wave_amplitude = 1e+300 m is out of range: allowed range [0, "
                          f"{a_max:.6g}] m")
    assert parameter_problem(db, "significant_wave_height", 2 * a_max * (1 - 1e-12)) is None
    assert "significant_wave_height = 8.0" in parameter_problem(db, "significant_wave_height", 8.0)
    assert "wave_frequency = 1e-300 rad/s is outside" in parameter_problem(db, "wave_frequency",
                                                                           1e-300)
    assert parameter_problem(db, "forward_speed", 1e300) is None        # not a wave parameter


# ------------------------------------------------------------------------------ both FMUs
def test_fmus_divergence_same_error_outputs_kept(fmus, db):
    """The issue's reproducers in both FMUs (the memory model at Fn 0.677 in a regular wave with
    validity = warn and ignore and in a JONSWAP sea; a pitch moment of 1e12 N m): fmi2Error with
    the same message, naming the cause; the outputs stay those of the last valid step (|pitch| < 45 deg);
    the next doStep is refused.  Issue 18: with memory_speed_terms = 'stf' (the default) the
    memory model's speed change to Fn 0.677 (the input set after initialisation) is refused at
    once, before any divergence, by the static pitch stiffness test (the same message in both
    FMUs, naming 'convected'); with 'convected' the same run stays finite and small."""
    U = high_speed(db)
    r = probes(fmus, "diverge", repr(U))
    for case in ("memory_warn", "memory_ignore", "memory_jonswap", "moment"):
        nat, py = r["native"][case], r["python"][case]
        assert nat["messages"] == py["messages"], case
        assert nat["statuses"] == py["statuses"] and nat["statuses"][-1] == 3, case
        assert nat["again"] == py["again"] == 3
        err = errors(nat["messages"])[0]
        print(f"\n{case}: {err}")
        assert "failed: outside the physically possible range at t = " in err or (
            case.startswith("memory") and "is beyond the stable range of memory_speed_terms = "
            "'stf': static pitch stiffness C55 - U^2 int a(0) dx = " in err)
        for res in (nat, py):
            assert res["after"]["status"] == 0 and res["after"]["values"] == res["before"]
            assert all(math.isfinite(v) for v in res["before"])
            assert abs(res["before"][1]) <= PITCH_MAX and res["max_pitch"] <= PITCH_MAX
    for case in ("memory_warn", "memory_ignore", "memory_jonswap"):
        err = errors(r["native"][case]["messages"])[0]
        assert err.startswith("step from t = 0.0 s by 0.05 s failed: forward_speed = "
                              f"{U:.4g} m/s (Froude number 0.677) is beyond the stable range of "
                              "memory_speed_terms = 'stf'"), err
        assert "memory_speed_terms = 'convected' is stable here" in err
        assert r["native"][case]["statuses"] == [3]           # refused before it ran
    conv = r["native"]["memory_convected"]
    assert conv["statuses"] == r["python"]["memory_convected"]["statuses"]
    assert conv["max_pitch"] == pytest.approx(r["python"]["memory_convected"]["max_pitch"],
                                              rel=1e-12)
    assert 3 not in conv["statuses"] and len(conv["statuses"]) == 200
    assert conv["max_pitch"] < math.radians(5.0)
    moment = errors(r["native"]["moment"]["messages"])[0]
    assert r["native"]["moment"]["statuses"] == [3]
    assert "likely cause: input force or moment out of scale (heave_force_external = 0 N, " \
           "pitch_moment_external = 1e+12 N m; the hydrostatic restoring scales are" in moment
    assert r["native"]["moment"]["before"] == [0.0] * 5


def test_fmus_refuse_wave_parameters_where_set(fmus, db):
    lo = min(wave_frequency_range(db, 0.0)[0],
             wave_frequency_range(db, forward_speed_range(db)[1])[0])
    a_max = 2 * math.pi * db.g / lo ** 2 / 14.0
    r = probes(fmus, "setreal", repr(a_max), repr(2 * a_max))
    assert_same_results(r["native"], r["python"])
    res = r["native"]
    print("\n" + res["wave_amplitude=1e+300"]["messages"][0][1])
    for key in ("wave_amplitude=1e+300", "wave_amplitude=1e+30",
                f"wave_amplitude={a_max * (1 + 1e-9)!r}", "significant_wave_height=1e+300",
                f"significant_wave_height={2 * a_max * 1.001!r}", "wave_frequency=1e-300",
                "wave_frequency=20.0"):
        assert res[key]["status"] == 3, key
        name, value = key.split("=")
        assert res[key]["messages"][0][1].startswith(f"fmi2SetReal: {name} = {value} "), key
        assert res[key]["messages"][0][1].endswith("; value rejected"), key
    assert res[f"wave_amplitude={a_max * (1 - 1e-9)!r}"]["status"] == 0
    assert res["wave_frequency=7.4"]["status"] == 0
    late = res["after_init=1e+300"]
    assert late["status"] == 3 and late["pitch"] == 0.0
    assert "fmi2SetReal: wave_amplitude = 1e+300 m is out of range" in late["messages"][0][1]
    ok = res["after_init=0.05"]
    assert ok["status"] == 0 and ok["step"] == 0 and math.isfinite(ok["pitch"])
