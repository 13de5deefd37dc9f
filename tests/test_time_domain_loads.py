"""The simulators' load and wet-deck outputs (fmu_src.time_domain_loads, SimulatorBase.outputs):
checks against independent references (docs/loads.md s. 7).

* closure: for the whole body the forces and the inertia balance (the equations of motion), so
  Q and M at a cut aft of the stern and forward of the bow vanish to round-off, relative to the
  largest |M| along the hull: regular waves (both modes, both radiation_forms, at speed) and an
  irregular sea (memory model, both modes);
* at the centre of gravity M is the pitch equation's moment of the forward part, summed here by
  hand from the StationForces with the trapezoidal weights of the forward stations;
* linear: the wave-induced M of the time domain (linear mode, steady state, first harmonic
  fitted over whole periods) equals fmu_src.frequency_domain_loads' RAO (a separate code path
  through fmu_src.section_loads) within 0.5 %, at Fn 0 and 0.226, near the heave peak and off it;
* still water: a box barge with a uniform weight curve floats level with Q = M = 0 (closed form)
  at every cut; a running sinkage keeps the closure (the steady force is distributed);
* wet-deck: the clearance equals wetdeck_height minus the at-rest draught minus the relative
  motion output at that x, every step; NaN without a wet-deck;
* load_x: the default is the station nearest the centre of flotation (x = 0 on the fore-aft
  symmetric Wigley hull), a cut outside the stations is refused naming the range.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fmu_src.database import load_database
from fmu_src.frequency_domain_loads import linear_load_raos
from fmu_src.model import Simulator
from fmu_src.section_loads import LoadOperator
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.simulator import make_simulator
from fmu_src.time_domain_loads import rest_draught_at, still_water_density
from synthetic_database import synthetic_database_arrays, write_database_file

JONSWAP = dict(sea_state="jonswap", significant_wave_height=0.06, peak_period=1.4,
               wave_components=40)


def _loads_along(sim, cuts):
    """Total Q, M at ``cuts`` (any x, also outside the hull) from the simulator's state, with
    the same densities as its outputs."""
    d = sim.radiation._detail()
    hull, m = sim.hull, sim.db.mass_per_length
    f, G, mu = sim.station_forces(d).load_densities()
    op = LoadOperator(hull.x, cuts, m)
    return op.evaluate(f + still_water_density(hull, m), G, mu, d["heave_acceleration"],
                       d["pitch_acceleration"], hull.g, sim._ext3, sim._ext5)


REGULAR = {
    "quasi_nonlinear stabilised Fn0.226": dict(forward_speed=1.226, wave_amplitude=0.04,
                                               wave_frequency=4.5),
    "quasi_nonlinear paper Fn0.226 viscous": dict(forward_speed=1.226, wave_amplitude=0.04,
                                                  wave_frequency=4.5, radiation_form="paper",
                                                  viscous_damping="on"),
    "linear stabilised U0": dict(mode="linear", wave_frequency=6.0),
    "linear paper Fn0.226": dict(mode="linear", radiation_form="paper", forward_speed=1.226),
}
IRREGULAR = {
    "memory quasi_nonlinear jonswap U1": dict(forward_speed=1.0, **JONSWAP),
    "memory linear jonswap U1": dict(mode="linear", forward_speed=1.0, **JONSWAP),
}


@pytest.mark.parametrize("case", list(REGULAR) + list(IRREGULAR))
def test_closure_at_the_ends(shipped_db, case):
    cls, kw = (Simulator, REGULAR[case]) if case in REGULAR else (SeaSimulator, IRREGULAR[case])
    sim = cls(shipped_db, ramp_periods=1.0, **kw)
    sim.set_external_force(25.0, -6.0)
    x = shipped_db.x
    cuts = np.concatenate(([x[0] - 0.3, x[0]], x[1:-1], [x[-1], x[-1] + 0.2]))
    for _ in range(4):
        for _ in range(10):
            sim.step(0.04)
        Q, M = _loads_along(sim, cuts)
        scale = np.abs(M).max()
        assert scale > 1.0                                       # N m: not a trivial state
        for i in (0, 1, -2, -1):                                 # aft of / at the ends
            assert abs(M[i]) <= 1e-11 * scale, (case, cuts[i], M[i], scale)
            assert abs(Q[i]) <= 1e-11 * scale / shipped_db.length, (case, cuts[i], Q[i])
        out = sim.outputs()                                      # the output at load_x = 0
        j = int(np.argmin(np.abs(cuts - sim.load_x)))
        assert out["vertical_bending_moment"] == pytest.approx(M[j], rel=1e-12, abs=1e-9)
        assert out["vertical_shear_force"] == pytest.approx(Q[j], rel=1e-12, abs=1e-9)
        assert (out["still_water_bending_moment"] + out["wave_induced_bending_moment"]
                == out["vertical_bending_moment"])
    # without the inertia the balance fails: the check can fail
    d = sim.radiation._detail()
    f, G, mu = sim.station_forces(d).load_densities()
    op = LoadOperator(x, [x[0] - 0.3], shipped_db.mass_per_length)
    _, M0 = op.evaluate(f + still_water_density(sim.hull, shipped_db.mass_per_length), G, mu,
                        0.0, 0.0, shipped_db.g, sim._ext3, sim._ext5)
    assert abs(M0[0]) > 1e-6 * scale


def test_moment_at_the_cg_is_the_pitch_moment_of_the_forward_part(shipped_db):
    """M(0) = bow-down moment about the CG of every load on the part x >= 0 (x = 0 is a station
    of the shipped hull): -sum w' x q + sum w' mu + (end forces: -x_bow G(bow) + sum w' G)
    + the external pitch moment (a point load at x = 0 belongs to the forward part), the
    inertia and weight -sum w' x (-m (g + a3 - x a5)), w' the trapezoidal weights of the
    forward stations only; and Q(0) the same forces' sum."""
    sim = Simulator(shipped_db, forward_speed=1.226, wave_amplitude=0.04, wave_frequency=4.5,
                    radiation_form="paper", ramp_periods=1.0, load_x=0.0)
    sim.set_external_force(25.0, -6.0)
    for _ in range(37):
        sim.step(0.03)
    out = sim.outputs()
    d = sim.radiation._detail()
    sf = sim.station_forces(d)
    x, m, g = shipped_db.x, shipped_db.mass_per_length, shipped_db.g
    i0 = int(np.flatnonzero(x == 0.0)[0])
    xf = x[i0:]
    wf = np.zeros(xf.size)
    wf[:-1] += 0.5 * np.diff(xf)
    wf[1:] += 0.5 * np.diff(xf)
    q = sum(sf.q[p][i0:] for p in sf.q) + still_water_density(sim.hull, m)[i0:]
    q = q - m[i0:] * (g + d["heave_acceleration"] - xf * d["pitch_acceleration"])
    Gs = sum(sf.G[p][i0:] for p in sf.G)
    mus = sum(sf.m[p][i0:] for p in sf.m) - Gs
    M_ref = (-(wf * xf).dot(q) + wf.dot(mus) - xf[-1] * Gs[-1] + wf.dot(Gs) + sim._ext5)
    Q_ref = wf.dot(q) + Gs[-1] - Gs[0] + sim._ext3
    scale = abs(out["still_water_bending_moment"])
    assert out["vertical_bending_moment"] == pytest.approx(M_ref, rel=0, abs=1e-12 * scale)
    assert out["vertical_shear_force"] == pytest.approx(Q_ref, rel=0,
                                                         abs=1e-12 * scale / shipped_db.length)
    assert abs(out["wave_induced_bending_moment"]) > 1e-3 * scale       # waves matter here


def _first_harmonic(t, y, omega):
    A = np.column_stack((np.cos(omega * t), np.sin(omega * t), np.ones_like(t)))
    c = np.linalg.lstsq(A, y, rcond=None)[0]
    return c[0] + 1j * c[1]          # y = Re[c exp(-i w t)]


@pytest.mark.parametrize("fn", [0.0, 0.226])
@pytest.mark.parametrize("radiation_form", ["stabilised", "paper"])
def test_linear_wave_induced_moment_equals_the_frequency_domain_rao(shipped_db, fn,
                                                                     radiation_form):
    """Near the heave peak (w0 2.0 rad/s at Fn 0, 4.5 at Fn 0.226, linear_raos) and off it
    (6.5 rad/s); start_from_linear: the steady state from t = 0; 4 encounter periods, 40
    samples each."""
    U = fn * math.sqrt(shipped_db.g * shipped_db.length)
    for w0 in ((2.0, 6.5) if fn == 0.0 else (4.5, 6.5)):
        zeta0 = 0.01
        sim = Simulator(shipped_db, mode="linear", wave_amplitude=zeta0, wave_frequency=w0,
                        forward_speed=U, start_from_linear=True, load_x=0.3,
                        radiation_form=radiation_form)
        n = 40
        dt = sim.encounter_period / n
        t, Mw, Qw = [], [], []
        for _ in range(4 * n):
            sim.step(dt)
            o = sim.outputs()
            t.append(o["time"])
            Mw.append(o["wave_induced_bending_moment"])
            Qw.append(o["wave_induced_shear_force"])
        t = np.array(t)
        ref = linear_load_raos(shipped_db, [w0], 0.3, forward_speed=U)
        M_td = _first_harmonic(t, np.array(Mw), sim.radiation.omega_e) / zeta0
        Q_td = _first_harmonic(t, np.array(Qw), sim.radiation.omega_e) / zeta0
        M_fd, Q_fd = ref.moment[0, 0], ref.shear[0, 0]
        assert abs(M_td - M_fd) <= 5e-3 * abs(M_fd), (fn, w0, M_td, M_fd)
        assert abs(Q_td - Q_fd) <= 5e-3 * abs(Q_fd), (fn, w0, Q_td, Q_fd)


def _box_database(path, sinkage_mass_factor=1.0, beam_taper=0.0):
    """A twin box-section hull (synthetic arrays, box geometry: Bw = B, S = B d, z_c = d/2),
    with the uniform weight curve of its displacement at T (mass, LCG 0 and k_yy of that
    curve's trapezoidal rule)."""
    coords, data, attrs = synthetic_database_arrays(n_stations=21)
    x, d = coords["x"], coords["draught"]
    B, T, n, rho = 0.3, attrs["design_draught"], attrs["n_hulls"], attrs["rho"]
    x = x - 0.5 * (x[0] + x[-1])
    coords["x"] = x
    nx = x.size
    L = x[-1] - x[0]
    data["waterline_beam"] = np.tile((B * (1.0 - beam_taper * x / L))[:, None], (1, d.size))
    data["section_area"] = np.tile(B * d, (nx, 1))
    data["section_centroid_z"] = np.tile(0.5 * d, (nx, 1))
    w = np.zeros(nx)
    w[:-1] += 0.5 * np.diff(x)
    w[1:] += 0.5 * np.diff(x)
    m = np.full(nx, n * rho * B * T * sinkage_mass_factor)
    attrs = {**attrs, "mass": float(w.dot(m)), "lcg": 0.0,
             "pitch_radius_of_gyration": float(math.sqrt(w.dot(m * x * x) / w.dot(m)))}
    return load_database(write_database_file(path, coords, {**data, "mass_per_length": m},
                                             attrs))


def test_still_water_box_barge_has_no_loads(tmp_path):
    db = _box_database(tmp_path / "box.nc")
    x = db.x
    for sinkage in (0.0, 0.02):
        for cls in (Simulator, SeaSimulator):
            sim = cls(db, wave_amplitude=0.0, wave_frequency=5.0, sinkage=sinkage,
                      load_x=float(x[7]))
            sim.step(0.1)
            o = sim.outputs()
            weight = db.mass * db.g
            Q, M = _loads_along(sim, np.concatenate(([x[0] - 0.1], x, [x[-1] + 0.1])))
            if sinkage == 0.0:          # floats level at T: the buoyancy is the weight, locally
                assert np.abs(M).max() <= 1e-13 * weight * db.length
                assert np.abs(Q).max() <= 1e-13 * weight
                assert abs(o["still_water_bending_moment"]) <= 1e-13 * weight * db.length
                assert abs(o["vertical_bending_moment"]) <= 1e-13 * weight * db.length
            else:                       # deeper: the steady force closes the balance
                assert abs(o["still_water_shear_force"]) <= 1e-13 * weight   # uniform excess
                for i in (0, 1, -2, -1):
                    assert abs(M[i]) <= 1e-12 * weight * db.length
                    assert abs(Q[i]) <= 1e-12 * weight
            assert o["wave_induced_bending_moment"] == 0.0


def test_wet_deck_clearance_is_the_height_above_the_local_water(shipped_db):
    h = 0.26
    db = dataclasses.replace(shipped_db, attrs={**shipped_db.attrs, "wetdeck_height": h})
    for cls, kw in ((Simulator, dict(forward_speed=1.226, wave_amplitude=0.04,
                                     wave_frequency=4.5)),
                    (SeaSimulator, dict(forward_speed=1.0, **JONSWAP))):
        sim = cls(db, ramp_periods=1.0, point_x=-0.7, validity="ignore", **kw)
        hull = sim.hull
        seen = []
        for _ in range(30):
            sim.step(0.05)
            o = sim.outputs()
            for name, x in (("bow", hull.x_bow), ("point", -0.7)):
                ref = h - rest_draught_at(hull, x) - o[f"{name}_relative_motion"]
                assert o[f"wet_deck_clearance_{name}"] == pytest.approx(ref, rel=0, abs=1e-14)
                seen.append(o[f"wet_deck_clearance_{name}"])
        assert np.ptp(seen) > 0.02                              # the wave moves it
        np.testing.assert_allclose(rest_draught_at(hull, hull.x), hull.d_rest, rtol=0,
                                   atol=1e-15)
    o = Simulator(shipped_db).outputs()                         # no wet-deck: NaN
    assert math.isnan(o["wet_deck_clearance_bow"]) and math.isnan(o["wet_deck_clearance_point"])


def test_load_x_default_and_range(shipped_db, transom_db, tmp_path):
    assert Simulator(shipped_db).load_x == 0.0          # fore-aft symmetric: the LCF at x = 0
    sim = make_simulator(shipped_db, radiation_model="memory", load_x=-0.6)
    assert sim.load_x == -0.6
    x = shipped_db.x
    for bad in (x[0] - 1e-6, x[-1] + 0.01, float("nan"), float("inf"), "aft"):
        with pytest.raises(ValueError, match=r"load_x = .* outside the allowed range "
                                             r"\[-1\.5, 1\.5\] m"):
            Simulator(shipped_db, load_x=bad)
        with pytest.raises(ValueError, match="load_x"):
            SeaSimulator(shipped_db, load_x=bad)
    # a waterplane tapering forward, Bw = B (1 - 0.6 x/L): centre of flotation at
    # -0.6 L/12 = -0.15 m (a station of the 21; the trapezoidal rule moves it by 0.5 %)
    db = _box_database(tmp_path / "taper.nc", beam_taper=0.6)
    assert db.length == pytest.approx(3.0) and np.any(np.isclose(db.x, -0.15, atol=1e-12))
    assert Simulator(db).load_x == pytest.approx(-0.15, abs=1e-12)
    assert SeaSimulator(db).load_x == pytest.approx(-0.15, abs=1e-12)
    assert math.isnan(Simulator(transom_db).outputs()["vertical_bending_moment"])  # no curve


def test_pythonfmu_fmu_gives_the_simulators_load_outputs(small_wigley_fmu, tmp_path):
    """fmpy drives the FMU (load_x set, an external force, both radiation models); every load
    output equals the simulator's with the same parameters after each step; the start of
    load_x is the simulator's default cut and its range the stations."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    path, fmu = small_wigley_fmu
    db = load_database(path)
    md = read_model_description(str(fmu))
    var = {v.name: v for v in md.modelVariables}
    assert float(var["load_x"].start) == Simulator(db).load_x
    assert (float(var["load_x"].min), float(var["load_x"].max)) == (db.x[0], db.x[-1])
    assert "wet_deck_clearance_bow" not in var                   # this hull has no wet-deck
    names = ("vertical_shear_force", "vertical_bending_moment", "still_water_shear_force",
             "still_water_bending_moment", "wave_induced_shear_force",
             "wave_induced_bending_moment")
    unzip = extract(str(fmu), str(tmp_path / "u"))
    from pathlib import Path
    from fmu_src.fit_resource import FIT_RESOURCE, load_fit_resource
    load_fit_resource(Path(unzip) / "resources" / FIT_RESOURCE, db)   # the FMU's memory fit
    for model in ("frequency", "memory"):
        params = dict(wave_amplitude=0.03, wave_frequency=5.0, forward_speed=0.8, load_x=-0.3,
                      max_step_fraction=0.01)       # (the FMU start; SeaSimulator: 0.02)
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=model)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setString([var["radiation_model"].valueReference], [model])
        for k, v in params.items():
            s.setReal([var[k].valueReference], [v])
        s.exitInitializationMode()
        sim = make_simulator(db, radiation_model=model, **params)
        s.setReal([var["heave_force_external"].valueReference,
                   var["pitch_moment_external"].valueReference], [15.0, -2.0])
        sim.set_external_force(15.0, -2.0)
        t = 0.0
        for _ in range(25):
            s.doStep(t, 0.04)
            t += 0.04
            sim.step(0.04)
            o = sim.outputs()
            got = s.getReal([var[n].valueReference for n in names])
            for n, g in zip(names, got):
                assert g == pytest.approx(o[n], rel=1e-12, abs=1e-12 * abs(
                    o["still_water_bending_moment"])), (model, n)
        assert abs(o["wave_induced_bending_moment"]) > 0.0
        s.terminate()
        s.freeInstance()
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="off")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setBoolean([var["loads"].valueReference], [False])
    s.exitInitializationMode()
    s.doStep(0.0, 0.04)
    assert s.getReal([var[n].valueReference for n in names]) == [0.0] * len(names)
    assert s.getReal([var["heave"].valueReference])[0] != 0.0
    s.terminate()
    s.freeInstance()


def test_loads_switched_off_are_zero_and_change_nothing_else(shipped_db):
    """loads = False: the six load outputs are 0, every other output (the wet-deck clearances
    included) is bit-identical to the run with the loads."""
    db = dataclasses.replace(shipped_db, attrs={**shipped_db.attrs, "wetdeck_height": 0.26})
    for cls in (Simulator, SeaSimulator):
        on = cls(db, forward_speed=1.0, ramp_periods=1.0, validity="ignore")
        off = cls(db, forward_speed=1.0, ramp_periods=1.0, validity="ignore", loads=False)
        for _ in range(10):
            on.step(0.05)
            off.step(0.05)
            a, b = on.outputs(), off.outputs()
            for k in a:
                if k.endswith(("_shear_force", "_bending_moment")):
                    assert b[k] == 0.0 and a[k] != 0.0, k
                else:
                    assert a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])), k
    with pytest.raises(ValueError, match="loads = 'no' must be True or False"):
        Simulator(shipped_db, loads="no")


def test_fmu_variable_table_follows_the_database(shipped_db, transom_db):
    """catamaran_slave.hull_variables: the wet-deck outputs only for a hull with a wet-deck, the
    load variables only with a weight curve, load_x's start / range from the database; the
    older variables keep their order (value references) in every case."""
    from fmu_src.catamaran_slave import VARIABLES, hull_variables
    names = [v.name for v in VARIABLES]
    old = names[:names.index("load_x")]
    wet = dataclasses.replace(shipped_db, attrs={**shipped_db.attrs, "wetdeck_height": 0.26})
    for db, has_wet, has_loads in ((shipped_db, False, True), (wet, True, True),
                                   (transom_db, False, False)):
        table = hull_variables(db)
        got = [v.name for v in table]
        assert got[:len(old)] == old
        assert ("wet_deck_clearance_bow" in got) == has_wet
        assert ("wet_deck_clearance_point" in got) == has_wet
        assert ("load_x" in got and "vertical_bending_moment" in got
                and "loads" in got) == has_loads
        if has_loads:
            v = table[got.index("load_x")]
            assert (v.start, v.min, v.max) == (Simulator(db).load_x, db.x[0], db.x[-1])
            assert v.check(db.x[-1] + 0.01) and not v.check(db.x[-1])
    assert [v.name for v in hull_variables(wet)] == names                 # the full table
