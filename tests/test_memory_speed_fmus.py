"""Issue 18 item 2 through the real FMUs (fmpy): JONSWAP at the paper's high speed Fn 0.677 with
memory_speed_terms = "convected" stays finite and stationary in the native and in the
pythonfmu FMU of the database ``python build.py`` ships.  Short version (100 peak periods, one
mode per FMU) of benchmarks/bench_memory_speed_fmus.py (1000 peak periods, both modes, Hs 2 and
8 cm; figures in docs/time_domain.md 13.2)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
TP, DT, PERIODS, SKIP = 1.4, 0.05, 100, 20      # peak period [s], output step [s], run, ramp


from build_script import load_build_script as _build_module  # noqa: E402
import shared_builds  # noqa: E402  (FMUs built once per session)


@pytest.fixture(scope="module")
def shipped(shipped_db, tmp_path_factory):
    """(database path, {"native": fmu, "python": fmu}) built by build.py's own functions from
    the database it ships (conftest's shipped_db)."""
    build = _build_module()
    path = Path(shipped_db.source)
    out = tmp_path_factory.mktemp("memory_speed_fmus")
    return path, {"python": shared_builds.fmu(build.build_catamaran_fmu, out, path),
                  "native": shared_builds.fmu(build.build_native_fmu, out, path,
                                              platforms=["linux64"])}


def start_values(hs, mode, U):
    return {"radiation_model": "memory", "sea_state": "jonswap", "significant_wave_height": hs,
            "peak_period": TP, "forward_speed": U, "mode": mode, "validity": "ignore",
            "max_step_fraction": 0.15, "ramp_periods": 5.0,
            "memory_speed_terms": "convected"}     # the default "stf" is refused at Fn 0.677


def superposition(db, hs, U, t):
    """Heave and pitch of the linear memory model at the sample times t as the superposition of
    the sea's components through the form's own frequency domain (eqs. 6-20 of the fitted
    coefficients with the "convected" radiation, fmu_src.memory_speed.memory_raos: the linear
    steady state), a_j |H_j| cos(we_j t + phase_j - arg H_j), over the components that exert
    a force; and the incident wave at the centre of gravity of all components."""
    from fmu_src.memory_speed import memory_raos
    from fmu_src.sea_simulator import SeaSimulator
    sim = SeaSimulator(db, sea_state="jonswap", significant_wave_height=hs, peak_period=TP,
                       forward_speed=U, mode="linear", memory_speed_terms="convected",
                       max_step_fraction=0.15)
    sea, forced = sim.radiation.sea, sim.radiation._forced
    we = sea.frequency + sea.frequency ** 2 / db.g * U
    th = np.outer(t, we) + sea.phase
    wave = (sea.amplitude * np.cos(th)).sum(axis=1)
    H = memory_raos(sim, sea.frequency[forced])
    a = sea.amplitude[forced]
    return wave, [(a * np.abs(h) * np.cos(th[:, forced] - np.angle(h))).sum(axis=1) for h in H]


@pytest.mark.parametrize("which, mode, hs", [("native", "linear", 0.02),
                                             ("python", "quasi_nonlinear", 0.08)])
def test_jonswap_at_fn_0_677_finite_and_stationary_in_the_fmu(shipped, which, mode, hs):
    """100 peak periods (140 s) at Fn 0.677, the record after 20 peak periods against the
    superposition of the same components through the form's frequency domain (a second
    method: no time stepping, no memory states; it is stationary by construction, so a
    growing or drifting record cannot match it):

    * the FMU's wave_elevation_cg is the sea's superposition to 1e-12 (the same components);
    * linear (native FMU, Hs 2 cm): heave and pitch equal the superposition within 1 % of
      their sigma, rms over the record (measured 0.12 % / 0.11 %: the ramp's transient and the
      RK4 step);
    * quasi-non-linear (pythonfmu FMU, Hs 8 cm, the draught-dependent coefficients and
      Froude-Krylov forces): sigma within 10 % of the linear superposition's and correlation
      with it above 0.9 (measured: sigma +1.7 % / -0.8 %, correlation 0.974 / 0.964)."""
    from fmpy import simulate_fmu
    from fmu_src.database import load_database
    path, fmus = shipped
    db = load_database(path)
    U = 0.677 * math.sqrt(db.g * db.length)
    r = simulate_fmu(str(fmus[which]), stop_time=PERIODS * TP, output_interval=DT,
                     output=["heave", "pitch", "wave_elevation_cg"],
                     start_values=start_values(hs, mode, U))
    keep = r[r["time"] > SKIP * TP]
    wave, ref = superposition(db, hs, U, keep["time"])
    np.testing.assert_allclose(keep["wave_elevation_cg"], wave, rtol=0, atol=1e-12)
    for q, y in zip(("heave", "pitch"), ref):
        got = keep[q]
        assert np.isfinite(got).all(), q
        if mode == "linear":
            err = np.sqrt(np.mean((got - y) ** 2)) / y.std()
            assert err < 0.01, (q, err)
        else:
            assert got.std() == pytest.approx(y.std(), rel=0.10), q
            assert np.corrcoef(got, y)[0, 1] > 0.9, q
