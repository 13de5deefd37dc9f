"""The per-station force densities in C of the two radiation strategies (loads.h): the memory
model's (native/radiation_memory.c cat_sea_station_forces and cat_sea_memory_station_forces), the
twin of fmu_src/sea_simulator.py SeaSimulator.station_forces, and the frequency model's
(native/radiation_frequency.c cat_sim_station_forces), the twin of fmu_src/model.py
Simulator.station_forces: the same q, m, P, G of every part and the same accelerations as the
Python simulator after the same steps (memory: regular and irregular, both modes, at speed, the
viscous drag, the three memory_speed_terms, an external force; frequency: both modes, both
radiation_forms, the Gerritsma-Beukelman speed terms, the excitation forms, viscous); their resultants
equal the C kernel's own force outputs (the closure of the densities); and the sectional loads
built on them with the database's weight curve (native/loads.c) vanish aft of the stern and at
the bow to round-off (the equations of motion: an independent check of every density, the
inertia and the weight)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "tests"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

from fmu_src.database import load_database  # noqa: E402
from fmu_src.model import Simulator  # noqa: E402
from fmu_src.sea_simulator import SeaSimulator  # noqa: E402
from fmu_src.station_forces import PARTS  # noqa: E402
from fmu_tools import native  # noqa: E402

#: (mode, sea_state, amplitude | Hs, frequency | Tp, speed, n_steps, dt, viscous, speed terms,
#: F3, F5)
CASES = {
    "qnl regular U1.2": (1, 0, 0.04, 5.0, 1.2, 40, 0.05, 0, "stf", 0.0, 0.0),
    "linear jonswap U1 viscous": (0, 1, 0.05, 1.4, 1.0, 30, 0.05, 1, "stf", 30.0, -4.0),
    "qnl jonswap convected viscous": (1, 1, 0.06, 1.3, 1.5, 30, 0.05, 1, "convected", 0.0, 0.0),
    "qnl regular infinite_frequency": (1, 0, 0.03, 4.0, 0.8, 30, 0.05, 0, "infinite_frequency",
                                       -20.0, 3.0),
}

#: frequency model: (mode, radiation_form 0 stabilised | 1 paper, amplitude, frequency, speed,
#: n_steps, dt, viscous, radiation_speed_terms 0 stf | 1 GB, excitation_form index, F3, F5)
FREQUENCY_CASES = {
    "qnl stabilised U1.2": (1, 0, 0.04, 5.0, 1.2, 30, 0.05, 0, 0, 0, 0.0, 0.0),
    "qnl paper U0.8 viscous": (1, 1, 0.04, 4.5, 0.8, 30, 0.05, 1, 0, 0, 25.0, -3.0),
    "linear stabilised U1 viscous": (0, 0, 0.03, 5.0, 1.0, 20, 0.05, 1, 0, 0, 0.0, 0.0),
    "linear paper GB U1": (0, 1, 0.03, 5.0, 1.0, 20, 0.05, 0, 1, 0, 0.0, 0.0),
    "qnl stabilised wave_frequency U1": (1, 0, 0.04, 5.0, 1.0, 20, 0.05, 0, 0, 1, 0.0, 0.0),
    "qnl stabilised relative_motion U1": (1, 0, 0.04, 5.0, 1.0, 20, 0.05, 0, 0, 4, 0.0, 0.0),
}
EXCITATION_FORMS = ("paper", "wave_frequency", "no_speed_terms", "zero_speed", "relative_motion")


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    from synthetic_database import write_small_wigley_database  # noqa: PLC0415
    work = tmp_path_factory.mktemp("station_forces")
    db = load_database(write_small_wigley_database(work / "s.nc"))
    res = native.write_database_resource(db, work / "small.bin")
    exe = work / "station_forces_driver"
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-I", str(ROOT / "native"),
                    str(ROOT / "tests" / "native_station_forces_driver.c")]
                   + [str(ROOT / "native" / f) for f in native.KERNEL_SOURCES]
                   + ["-o", str(exe), "-lm"], check=True)
    return exe, res, db


def run_c(exe, res, case):
    if case in FREQUENCY_CASES:
        v = FREQUENCY_CASES[case]
        args = [str(v[0]), "frequency"] + [str(a) for a in v[1:]]
    else:
        args = [str(v) for v in CASES[case]]
    out = subprocess.run([str(exe), str(res)] + args, capture_output=True, text=True,
                         check=True).stdout
    assert not out.startswith("ERROR"), out
    rows = {}
    for line in out.splitlines():
        w = line.split()
        if w[0] in ("q", "m", "P", "G"):
            rows[(w[0], w[1])] = np.array([float(v) for v in w[2:]])
        else:
            rows[w[0]] = np.array([float(v) for v in w[1:]])
    return rows


def run_python(db, case):
    if case in FREQUENCY_CASES:
        mode, form, a, w, U, n, dt, visc, gb, exc, F3, F5 = FREQUENCY_CASES[case]
        sim = Simulator(db, mode="quasi_nonlinear" if mode else "linear", wave_amplitude=a,
                        wave_frequency=w, forward_speed=U, ramp_periods=1.0,
                        radiation_form="paper" if form else "stabilised", validity="ignore",
                        viscous_damping="on" if visc else "off",
                        radiation_speed_terms="gerritsma_beukelman" if gb else "stf",
                        excitation_form=EXCITATION_FORMS[exc])
        sim.set_external_force(F3, F5)
        for _ in range(n):
            sim.step(dt)
        return sim
    mode, sea, a, w, U, n, dt, visc, terms, F3, F5 = CASES[case]
    kw = dict(wave_amplitude=a, wave_frequency=w) if sea == 0 else dict(
        sea_state="jonswap", significant_wave_height=a, peak_period=w, wave_components=40,
        wave_seed=1)
    sim = SeaSimulator(db, mode="quasi_nonlinear" if mode else "linear", forward_speed=U,
                       ramp_periods=1.0, max_step_fraction=0.02, validity="ignore",
                       viscous_damping="on" if visc else "off", memory_speed_terms=terms, **kw)
    sim.set_external_force(F3, F5)
    for _ in range(n):
        sim.step(dt)
    return sim


@pytest.mark.parametrize("case", [*CASES, *FREQUENCY_CASES])
def test_c_station_forces_equal_the_python_ones(setup, case):
    exe, res, db = setup
    c = run_c(exe, res, case)
    sim = run_python(db, case)
    sf = sim.station_forces()
    d = sim.radiation._detail()
    scale = db.mass * db.g / db.length            # a line load of the weight's size [N/m]
    acc = np.array([d["heave_acceleration"], d["pitch_acceleration"]])
    assert np.allclose(c["acc"], acc, rtol=0, atol=1e-11 * (1.0 + np.abs(acc).max()))
    worst = 0.0
    for part in PARTS:
        for kind in ("q", "m", "P", "G"):
            ref = getattr(sf, kind)[part]
            err = np.abs(c[(kind, part)] - ref).max()
            worst = max(worst, err / scale)
            assert err <= 1e-11 * scale, (part, kind, err, np.abs(ref).max())
    print(f"{case}: max |C - Python| / (m g / L) = {worst:.3g}")
    # the FMU's order (the outputs first, their accelerations and, frequency model, their
    # lookup reused): the same bits
    assert c["reuse"][0] == 0.0
    assert np.abs(sf.q["radiation"]).max() > 1e-3 * scale       # the parts are not all ~0
    assert np.abs(sf.q["froude_krylov"]).max() > 1e-3 * scale
    if (CASES.get(case) or FREQUENCY_CASES[case])[7]:
        assert np.abs(sf.q["viscous"]).max() > 1e-6 * scale


@pytest.mark.parametrize("case", [*CASES, *FREQUENCY_CASES])
def test_c_station_forces_close_on_the_outputs_and_the_loads_at_the_ends(setup, case):
    exe, res, db = setup
    c = run_c(exe, res, case)
    W, WL = c["scale"]
    out, resultant = c["out"], c["resultant"]
    np.testing.assert_allclose(resultant[0::2], out[0::2], rtol=0, atol=1e-12 * W)
    np.testing.assert_allclose(resultant[1::2], out[1::2], rtol=0, atol=1e-12 * WL)
    Q, M = c["loads"][:5], c["loads"][5:]
    print(f"{case}: Q at (stern-0.1, stern, 0, bow, bow+0.1) = {Q} N, M = {M} N m")
    # aft of or at the stern: the whole body, its equations of motion: zero to round-off (at
    # and forward of the bow the forward part is empty: zero by construction)
    assert np.all(np.abs(Q[[0, 1, 3, 4]]) <= 1e-11 * W), Q
    assert np.all(np.abs(M[[0, 1, 3, 4]]) <= 1e-11 * WL), M
    assert abs(M[2]) > 1e-4 * WL                  # a real bending moment amidships
