"""The real FMU (CatamaranMotions, fmu_src/catamaran_slave.py) in every host we support.

Built once per module from a small Wigley-catamaran database (11 stations, 6 draughts,
12 frequencies, 8 wave numbers, 8 panels: < 1 s) with build.py's own functions, plus the
RideControl FMU and a stock-binary variant.  Hosts: fmpy (simulate_fmu, command line, the
low-level FMU2Slave API), libcosimpy (OSP) coupled to RideControl, the plain C host (gcc).
Helpers (logging callbacks, slave opening, the C host and libcosim drivers) are the
infrastructure's: tests/test_fmu_infrastructure.py and fmu_tools.hosts.
"""
from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmpy import read_model_description, simulate_fmu  # noqa: E402

from fmu_src.catamaran_slave import (INTEGER_OUTPUTS, REAL_OUTPUTS,  # noqa: E402
                                     VARIABLES, hull_variables)
from fmu_src.database import load_database  # noqa: E402
from fmu_src.model import OUTPUT_NAMES, Simulator  # noqa: E402
from fmu_src.sea_simulator import SEA_OUTPUT_NAMES, SeaSimulator  # noqa: E402
from fmu_tools import hosts, model_description as mdtools  # noqa: E402
from test_fmu_infrastructure import Logged, open_slave, status_of  # noqa: E402


from build_script import load_build_script as _load_build_script  # noqa: E402
import shared_builds  # noqa: E402  (FMUs built once per session)


BUILD = _load_build_script()
FN = 0.226
W0 = 6.5
TABLE = {v.name: v for v in VARIABLES}
SIM_ARGS = ("wave_amplitude", "wave_frequency", "forward_speed", "mode", "ramp_periods",
            "sinkage", "trim", "max_step_fraction", "start_from_linear", "point_x",
            "froude_krylov_form", "viscous_damping", "viscous_damping_factor",
            "hull_interaction", "excitation_form", "radiation_speed_terms", "validity")


# ------------------------------------------------------------------------------ fixtures
@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("catamaran_fmu")


@pytest.fixture(scope="module")
def database(work):
    from synthetic_database import write_small_wigley_database
    return write_small_wigley_database(work / "small.nc")


@pytest.fixture(scope="module")
def db(database):
    return load_database(database)


@pytest.fixture(scope="module")
def fmu(database, work):
    """The FMU as build.py writes it (status shim on Linux)."""
    return shared_builds.fmu(BUILD.build_catamaran_fmu, work / "dist", database)


@pytest.fixture(scope="module")
def stock_fmu(database, work):
    """The same FMU with pythonfmu's binary (no shim): for the LD_PRELOAD recipe."""
    return shared_builds.fmu(BUILD.build_catamaran_fmu, work / "stock", database, shim=False)


@pytest.fixture(scope="module")
def ride_fmu(work):
    return shared_builds.fmu(BUILD.build_ride_control_fmu, work / "dist")


@pytest.fixture(scope="module")
def unzipped(fmu, work):
    return hosts.extract_fmu(fmu, work / "unzipped")


@pytest.fixture(scope="module")
def speed(db):
    return FN * math.sqrt(db.g * db.length)


@pytest.fixture(scope="module")
def params(speed):
    return {"forward_speed": speed, "wave_frequency": W0, "wave_amplitude": 0.03,
            "mode": "quasi_nonlinear", "ramp_periods": 3.0}


# ------------------------------------------------------------------------------ reference
def simulator(db, params):
    """The direct Python API with the FMU's start values overridden by ``params``."""
    kw = {name: TABLE[name].start for name in SIM_ARGS}
    kw.update({k: v for k, v in params.items() if k in SIM_ARGS})
    kw["start_from_linear"] = bool(kw["start_from_linear"])
    sim = Simulator(db, **kw)
    sim.set_external_force(params.get("heave_force_external", 0.0),
                           params.get("pitch_moment_external", 0.0))
    return sim


def direct_run(db, params, steps, force=None):
    """Outputs at the start and after each step of ``steps`` (s); ``force(k, sim)`` ->
    (F3, M5) held over step k."""
    sim = simulator(db, params)
    rows = [sim.outputs()]
    for k, dt in enumerate(steps):
        if force is not None:
            sim.set_external_force(*force(k, sim))
        sim.step(dt)
        rows.append(sim.outputs())
    return {key: np.array([r[key] for r in rows]) for key in rows[0]}


def fmpy_steps(h, n):
    """The step sizes of fmpy's simulate_fmu: communication points t_k = k*h, steps
    t_k+1 - t_k (not exactly h)."""
    return [(k + 1) * h - k * h for k in range(n)]


def libcosim_steps(h, n):
    """The step sizes libcosim passes: time points in integer nanoseconds, converted to
    seconds, step = t(k+1) - t(k) in double."""
    ns = int(round(h * 1e9))
    return [((k + 1) * ns) / 1e9 - (k * ns) / 1e9 for k in range(n)]


def amplitude(y, n_last):
    y = np.asarray(y)[-n_last:]
    return 0.5 * (np.max(y) - np.min(y))


def assert_same(got, ref, names, rtol=1e-12):
    worst = 0.0
    for name in names:
        g, r = np.asarray(got[name], float), np.asarray(ref[name], float)
        assert g.shape == r.shape, name
        assert np.all(np.isfinite(g)), name
        scale = 1.0 + np.max(np.abs(r))
        err = float(np.max(np.abs(g - r))) / scale
        worst = max(worst, err)
        assert err <= rtol, f"{name}: max |FMU - direct| / (1 + max|direct|) = {err:.3g}"
    return worst


def outputs_of(s, names=REAL_OUTPUTS):
    return s.getReal([s.vr[n] for n in names])


def run_steps(s, t0, n, dt, names=REAL_OUTPUTS):
    rows, t = [], t0
    for _ in range(n):
        s.doStep(t, dt)
        t += dt
        rows.append(outputs_of(s, names))
    return np.array(rows)


# ------------------------------------------------------------------------------ modelDescription
def test_model_description_valid_fmpy_and_schema(fmu, ride_fmu):
    for f in (fmu, ride_fmu):
        assert mdtools.validate_fmu(f) == []                       # fmpy + FMI 2.0 XSD
        assert mdtools.schema_errors(mdtools.read_model_description_xml(f)) == []
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "No problems found" in p.stdout, p.stdout + p.stderr


def test_model_description_content(fmu, db):
    md = read_model_description(str(fmu))
    assert md.modelName == "CatamaranMotions"
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert float(md.defaultExperiment.stopTime) > 0 and float(md.defaultExperiment.stepSize) > 0
    units = {u.name for u in md.unitDefinitions}
    by_name = {v.name: v for v in md.modelVariables}
    table = hull_variables(db)           # this database's table: no wet-deck outputs here
    assert [v.name for v in md.modelVariables] == [v.name for v in table]
    assert [v.name for v in table] == [v.name for v in VARIABLES
                                       if not v.name.startswith("wet_deck_clearance")]
    for var in table:
        v = by_name[var.name]
        assert v.description == var.description and len(v.description) > 10, var.name
        assert (v.causality, v.variability) == (var.causality, var.variability), var.name
        if var.type == "Real":
            assert v.unit and v.unit == var.unit and v.unit in units, var.name
        if var.causality in ("parameter", "input"):          # wave_table: "" = no file
            assert v.start is not None and (v.start != "" or var.name == "wave_table"), var.name
    # one name for one thing: outputs are Simulator.outputs() keys (SeaSimulator's for the
    # memory model), parameters the arguments of Simulator and SeaSimulator
    assert set(REAL_OUTPUTS + INTEGER_OUTPUTS) <= set(SEA_OUTPUT_NAMES)
    assert {"heave_force_external", "pitch_moment_external"} <= set(OUTPUT_NAMES)
    assert {v.name for v in VARIABLES if v.causality == "parameter"} == (
        set(SIM_ARGS) | set(SeaSimulator.PARAMETERS) | {"radiation_model"}) - {"forward_speed"}
    pitch = by_name["pitch"].description
    assert "BOW DOWN" in pitch and "heave - x*pitch" in pitch
    for name in ("heave", "pitch", "heave_velocity", "pitch_velocity", "heave_acceleration",
                 "pitch_acceleration", "wave_elevation_cg", "bow_vertical_displacement",
                 "bow_vertical_acceleration", "bow_relative_motion",
                 "point_vertical_displacement", "point_vertical_acceleration",
                 "point_relative_motion", "encounter_frequency", "heave_force_froude_krylov",
                 "heave_force_diffraction", "heave_force_radiation", "heave_force_hydrostatic",
                 "pitch_moment_radiation", "clamped_sections"):
        assert by_name[name].causality == "output", name
    assert by_name["forward_speed"].causality == "input"
    assert by_name["mode"].type == "String" and by_name["start_from_linear"].type == "Boolean"
    assert {u.variable.name for u in md.outputs} == set(REAL_OUTPUTS + INTEGER_OUTPUTS)
    assert all(u.dependencies == [] for u in md.outputs)           # no direct feed-through


# ------------------------------------------------------------------------------ fmpy
@pytest.mark.parametrize("case", ["quasi_nonlinear", "linear_from_linear"])
def test_fmpy_simulate_fmu_equals_direct_python(fmu, db, params, case):
    p = dict(params)
    if case == "linear_from_linear":
        p.update(mode="linear", start_from_linear=True, point_x=0.4, trim=0.002,
                 sinkage=0.001, max_step_fraction=0.02)
    h, n = 0.01, 300
    res = simulate_fmu(str(fmu), stop_time=n * h, output_interval=h, start_values=p)
    ref = direct_run(db, p, fmpy_steps(h, n))
    assert len(res) == n + 1
    worst = assert_same(res, ref, REAL_OUTPUTS + INTEGER_OUTPUTS)
    print(f"\n[{case}] fmpy simulate_fmu vs direct Simulator: max relative difference "
          f"{worst:.3g}")
    assert np.max(np.abs(res["heave"])) > 1e-4                     # something happened


def test_fmpy_command_line(fmu, db, params, tmp_path):
    out = tmp_path / "out.csv"
    p = dict(params, mode="linear")
    cmd = [sys.executable, "-m", "fmpy", "simulate", str(fmu), "--stop-time", "1.0",
           "--output-interval", "0.01", "--output-file", str(out), "--start-values"]
    for k, v in p.items():
        cmd += [k, str(v) if not isinstance(v, float) else repr(v)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 101
    got = {name: [float(row[name]) for row in rows] for name in REAL_OUTPUTS}
    ref = direct_run(db, p, fmpy_steps(0.01, 100))
    assert_same(got, ref, REAL_OUTPUTS, rtol=1e-12)                # CSV keeps 17 digits


def test_variable_steps_and_inputs_equal_direct_python(fmu, unzipped, db, params, speed):
    """Variable communication steps, external force/moment and a speed change (input)."""
    s = open_slave(fmu, unzipped, "varstep", params={k: v for k, v in params.items()
                                                      if k != "mode"})
    steps = [0.01, 0.003, 0.05, 0.0171, 0.1, 0.02, 0.2, 0.007] * 3
    forces = [(5.0 * math.sin(i), -0.7 * math.cos(i)) for i in range(len(steps))]
    speeds = [speed if i < 10 else 0.8 * speed for i in range(len(steps))]
    rows, t = [], 0.0
    for dt, (f3, m5), u in zip(steps, forces, speeds):
        s.setReal([s.vr["heave_force_external"], s.vr["pitch_moment_external"],
                   s.vr["forward_speed"]], [f3, m5, u])
        s.doStep(t, dt)
        t += dt
        rows.append(outputs_of(s))
    sim = simulator(db, params)
    ref = []
    for dt, (f3, m5), u in zip(steps, forces, speeds):
        if u != sim.forward_speed:
            sim.set_forward_speed(u)
        sim.set_external_force(f3, m5)
        sim.step(dt)
        o = sim.outputs()
        ref.append([o[n] for n in REAL_OUTPUTS])
    assert np.array_equal(np.array(rows), np.array(ref))
    i = REAL_OUTPUTS.index("encounter_frequency")
    assert rows[-1][i] < rows[0][i]                              # the speed input acted
    s.terminate(), s.freeInstance()


# ------------------------------------------------------------------------------ state
def test_get_set_serialize_state_reproduces_trajectory_exactly(fmu, unzipped, params, speed):
    start = {k: v for k, v in params.items() if k != "mode"}
    dt = 0.02
    s = open_slave(fmu, unzipped, "state", params=start)
    s.setReal([s.vr["heave_force_external"]], [3.0])
    run_steps(s, 0.0, 60, dt)                                    # mid-run: inside the ramp end
    saved = s.getFMUstate()
    blob = s.serializeFMUstate(saved)
    assert isinstance(blob, bytes) and len(blob) > 0

    def second_half(inst):
        inst.setReal([inst.vr["heave_force_external"], inst.vr["pitch_moment_external"],
                      inst.vr["forward_speed"]], [-2.0, 0.5, 0.9 * speed])
        first = run_steps(inst, 1.2, 40, dt)
        inst.setReal([inst.vr["wave_amplitude"]], [0.02])       # tunable parameter
        return np.vstack([first, run_steps(inst, 2.0, 40, dt)])

    reference = second_half(s)
    s.setFMUstate(saved)                                         # in-memory state
    assert np.array_equal(reference, second_half(s))
    restored = s.deSerializeFMUstate(blob)                       # serialized, same instance
    s.setFMUstate(restored)
    assert s.getReal([s.vr["wave_amplitude"]]) == [0.03]         # parameters are restored
    assert np.array_equal(reference, second_half(s))
    other = open_slave(fmu, unzipped, "state2")                  # serialized, other instance
    other.setFMUstate(other.deSerializeFMUstate(blob))          # (started with other params)
    assert other.getReal([other.vr["heave_force_external"]]) == [3.0]
    assert np.array_equal(reference, second_half(other))
    s.freeFMUstate(saved), s.freeFMUstate(restored)
    for x in (s, other):
        x.terminate(), x.freeInstance()


def test_several_instances_are_independent(fmu, unzipped, db, params):
    pa = {k: v for k, v in params.items() if k != "mode"}
    pb = dict(pa, wave_frequency=5.0, wave_amplitude=0.02)
    a = open_slave(fmu, unzipped, "a", params=pa)
    b = open_slave(fmu, unzipped, "b", params=pb)
    c = open_slave(fmu, unzipped, "c", params=pa)
    b.setReal([b.vr["heave_force_external"]], [10.0])
    h, n = 0.01, 150
    ra, rb, rc = [], [], []
    for k in range(n):                                          # interleaved stepping
        for s, rows in ((a, ra), (b, rb), (c, rc)):
            s.doStep(k * h, h)
            rows.append(s.getReal([s.vr["heave"], s.vr["pitch"]]))
    ta = direct_run(db, pa, [h] * n)
    tb = direct_run(db, dict(pb, heave_force_external=10.0), [h] * n)
    assert np.array_equal(np.array(ra)[:, 0], ta["heave"][1:])
    assert np.array_equal(np.array(rb)[:, 1], tb["pitch"][1:])
    assert ra == rc and ra != rb
    for s in (a, b, c):
        s.terminate(), s.freeInstance()


# ------------------------------------------------------------------------------ errors
BAD_BEFORE_INIT = [
    # (variable, value, call that fails: "set" or "init", text the log must contain)
    ("wave_amplitude", -0.01, "set", "wave_amplitude = -0.01 is outside the allowed range "
                                     "[0, inf) m"),
    ("wave_amplitude", float("nan"), "set", "wave_amplitude = nan is not finite"),
    ("wave_frequency", 0.0, "set", "wave_frequency = 0.0 is outside the allowed range "
                                   "(0, inf) rad/s"),
    ("wave_frequency", 20.0, "set", "wave_frequency = 20.0 rad/s is outside the allowed "
                                    "range [1.5, 7.5] rad/s at any forward speed"),
    ("wave_frequency", 1.0, "set", "wave_frequency = 1.0 rad/s is outside the allowed range"),
    ("forward_speed", 50.0, "init", "forward_speed = 50.0 m/s is outside the allowed range "
                                    "[0, "),
    ("forward_speed", -1.0, "set", "forward_speed = -1.0 is outside the allowed range "
                                   "[0, inf) m/s"),
    ("max_step_fraction", 0.0, "set", "max_step_fraction = 0.0 is outside the allowed range "
                                      "[0.0001, 0.5]"),
    ("max_step_fraction", 1e-7, "set", "max_step_fraction = 1e-07 is outside the allowed range "
                                       "[0.0001, 0.5]"),                       # D12
    ("max_step_fraction", 0.9, "set", "[0.0001, 0.5]"),
    ("ramp_periods", -1.0, "set", "ramp_periods = -1.0 is outside the allowed range [0, inf)"),
    ("sinkage", 0.5, "init", "sinkage = 0.5 m"),
    ("validity", "maybe", "set", "validity = 'maybe' is not allowed; allowed values: 'warn', "
                                 "'error', 'ignore'"),
    ("mode", "cubic", "set", "mode = 'cubic' is not allowed; allowed values: 'linear', "
                             "'quasi_nonlinear'"),
    ("load_x", 2.0, "set", "load_x = 2.0 is outside the allowed range [-1.5, 1.5] m"),
    ("load_x", float("nan"), "set", "load_x = nan is not finite"),
]


@pytest.mark.parametrize("name,value,where,text", BAD_BEFORE_INIT,
                         ids=[f"{n}={v}" for n, v, _, _ in BAD_BEFORE_INIT])
def test_bad_parameter_is_fmi2Error_naming_variable_and_range(fmu, unzipped, params, name,
                                                              value, where, text):
    log = Logged()
    s = open_slave(fmu, unzipped, "bad", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    good = {k: v for k, v in params.items() if k not in ("mode", name)}
    if name == "forward_speed":                                 # speed at fixed frequency
        good["wave_frequency"] = 3.0
    for k, v in good.items():
        s.setReal([s.vr[k]], [v])
    setter = s.setString if isinstance(value, str) else s.setReal
    set_status = status_of(setter, [s.vr[name]], [value])
    init_status = status_of(s.exitInitializationMode)
    if where == "set":
        assert set_status == 3
    else:
        assert set_status == 0 and init_status == 3
    assert any(name in m and text in m for m in log.errors()), log.messages
    assert status_of(s.doStep, 0.0, 0.01) == 3                   # refused, says why
    assert all(math.isfinite(x) for x in outputs_of(s))          # never NaN outputs
    s.freeInstance()


def test_bad_values_after_initialisation_are_rejected_and_rolled_back(fmu, unzipped, params):
    log = Logged()
    start = {k: v for k, v in params.items() if k != "mode"}
    s = open_slave(fmu, unzipped, "late", log=log, params=start)
    run_steps(s, 0.0, 10, 0.01)
    saved = s.getFMUstate()
    before = outputs_of(s)
    # tunable parameter outside the database: rejected, old value kept
    assert status_of(s.setReal, [s.vr["wave_frequency"]], [30.0]) == 3
    assert s.getReal([s.vr["wave_frequency"]]) == [W0]
    assert any("wave_frequency = 30.0 rad/s is outside the allowed range" in m
               for m in log.errors())
    s.setFMUstate(saved)
    # speed input outside the database range (checked when set)
    assert status_of(s.setReal, [s.vr["forward_speed"]], [40.0]) == 3
    assert any("forward_speed = 40.0 m/s is outside the allowed range [0, " in m
               for m in log.errors())
    assert s.getReal([s.vr["forward_speed"]]) == [params["forward_speed"]]
    s.setFMUstate(saved)
    # NaN / inf inputs
    for name in ("heave_force_external", "pitch_moment_external", "forward_speed"):
        for bad in (float("nan"), float("inf"), -float("inf")):
            assert status_of(s.setReal, [s.vr[name]], [bad]) == 3
            s.setFMUstate(saved)
        assert any(name in m and "is not finite" in m for m in log.errors())
    assert s.getReal([s.vr["heave_force_external"]]) == [0.0]
    # fixed parameter after initialisation
    assert status_of(s.setReal, [s.vr["sinkage"]], [0.01]) == 3
    assert any("sinkage is a fixed parameter" in m for m in log.errors())
    s.setFMUstate(saved)
    assert outputs_of(s) == before and all(math.isfinite(x) for x in before)
    s.doStep(0.1, 0.01)                                          # and it continues
    s.freeFMUstate(saved)
    s.terminate(), s.freeInstance()


@pytest.mark.parametrize("step", [-0.01, 0.0, float("nan"), float("inf"), 1e9])
def test_bad_step_is_fmi2Error(fmu, unzipped, step):
    log = Logged()
    s = open_slave(fmu, unzipped, "step", log=log)
    saved = s.getFMUstate()
    assert status_of(s.doStep, 0.0, step) == 3
    assert any("communicationStepSize" in m and "(0, 60]" in m for m in log.errors()) or \
        any("communicationStepSize" in m and "> 0" in m for m in log.errors()), log.messages
    assert all(math.isfinite(x) for x in outputs_of(s))
    s.setFMUstate(saved)                                         # recovery
    s.doStep(0.0, 0.01)
    s.freeFMUstate(saved)
    s.terminate(), s.freeInstance()


def test_reset_returns_to_start_values(fmu, unzipped, params):
    s = open_slave(fmu, unzipped, "reset", params={"wave_frequency": 5.5})
    first = run_steps(s, 0.0, 20, 0.01)
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([s.vr["wave_frequency"]], [5.5])
    s.exitInitializationMode()
    assert np.array_equal(first, run_steps(s, 0.0, 20, 0.01))
    s.terminate(), s.freeInstance()


# ------------------------------------------------------------------------------ libcosimpy
def _cosim(fmu, ride_fmu, params, c3, c5, dt, stop):
    hull_values = {("hull", k): v for k, v in params.items() if k != "mode"}
    return hosts.run_libcosim(
        {"hull": fmu, "ride": ride_fmu},
        connections=[("hull", "heave_velocity", "ride", "heave_velocity"),
                     ("hull", "pitch_velocity", "ride", "pitch_velocity"),
                     ("ride", "heave_force", "hull", "heave_force_external"),
                     ("ride", "pitch_moment", "hull", "pitch_moment_external")],
        observe=[("hull", "heave"), ("hull", "pitch"), ("hull", "heave_velocity"),
                 ("ride", "heave_force")],
        step=dt, stop=stop,
        initial_values={**hull_values, ("ride", "heave_gain"): c3, ("ride", "pitch_gain"): c5})


def test_libcosimpy_ride_control_lowers_heave_and_matches_direct_python(fmu, ride_fmu, db,
                                                                        speed):
    params = {"forward_speed": speed, "wave_frequency": 4.5, "wave_amplitude": 0.02,
              "ramp_periods": 3.0}
    c3, c5, dt, stop = 300.0, 100.0, 0.01, 8.0
    n = int(round(stop / dt))
    coupled = _cosim(fmu, ride_fmu, params, c3, c5, dt, stop)
    free = _cosim(fmu, ride_fmu, params, 0.0, 0.0, dt, stop)
    idx = np.rint(np.array(coupled["time"]) / dt).astype(int)     # sampled points t_k
    assert len(idx) >= n and idx[0] == 0 and np.all(np.diff(idx) == 1)
    z = np.array(coupled[("hull", "heave")])
    # direct Python: libcosim steps every slave from t_k, then transfers the outputs, so the
    # ride control's force over [t_k, t_k+1] is -c3 * v(t_k-1) (0 for k = 0: start at rest)
    hist = []

    def force(k, sim):
        hist.append(sim.state)
        if k == 0:
            return 0.0, 0.0
        v3, v5 = hist[k - 1][2], hist[k - 1][3]
        return -c3 * v3, -c5 * v5
    ref = direct_run(db, params, libcosim_steps(dt, n), force=force)
    err = np.max(np.abs(z - ref["heave"][idx])) / np.max(np.abs(ref["heave"]))
    assert err == 0.0, err                                       # same arithmetic: exact
    assert np.array_equal(coupled[("hull", "pitch")], ref["pitch"][idx])
    np.testing.assert_allclose(coupled[("ride", "heave_force")][1:],
                               -c3 * np.array(coupled[("hull", "heave_velocity")][:-1]),
                               rtol=0, atol=1e-12)
    zf = np.array(free[("hull", "heave")])
    free_ref = direct_run(db, params, libcosim_steps(dt, n))
    assert np.array_equal(zf, free_ref["heave"][idx])
    n_last = int(round(3 * 2 * math.pi / ref["encounter_frequency"][-1] / dt))
    a_free, a_ctrl = amplitude(zf, n_last), amplitude(z, n_last)
    print(f"\nlibcosim: heave amplitude free {a_free * 1e3:.2f} mm, controlled "
          f"{a_ctrl * 1e3:.2f} mm; max relative difference to direct Python {err:.2g}")
    # the same system as a continuous ODE (no delay) differs by O(dt): a sanity bound
    cont = direct_run(db, params, [dt / 10] * (10 * n),
                      force=lambda k, sim: (-c3 * sim.state[2], -c5 * sim.state[3]))
    a_cont = amplitude(cont["heave"][::10], n_last)
    assert abs(a_ctrl - a_cont) < 0.05 * a_cont
    assert a_ctrl < 0.7 * a_free


# ------------------------------------------------------------------------------ C host
@pytest.fixture(scope="module")
def c_host(work):
    return hosts.compile_c_host(work / "fmi2_host")


def _variables_file(fmu_path, path, overrides):
    """The C host's variables list with some start values replaced (what the host sets)."""
    model, guid = hosts.write_variables_file(fmu_path, path)
    lines = []
    for line in path.read_text().splitlines():
        vr, typ, causality, variability, start, name = line.split()
        if name in overrides:
            start = repr(float(overrides[name]))
        lines.append(" ".join((vr, typ, causality, variability, start, name)))
    path.write_text("\n".join(lines) + "\n")
    return model, guid


def _c_host_checksum(db, params, step, n):
    """The C host's checksum: sum over the steps of the sum of the Real outputs (in the
    modelDescription order), accumulated in the same order."""
    sim = simulator(db, params)
    checksum = 0.0
    for _ in range(n):
        sim.step(step)
        out = sim.outputs()
        s = 0.0
        for name in REAL_OUTPUTS:
            s += out[name]
        checksum += s
    return checksum


def test_c_host_full_sequence_equals_direct_python(c_host, fmu, unzipped, db, params, work):
    overrides = {"forward_speed": params["forward_speed"], "wave_frequency": W0}
    model, guid = _variables_file(fmu, work / "vars_c.txt", overrides)
    args = dict(fmu_dir=unzipped, model=model, guid=guid, variables=work / "vars_c.txt")
    env = hosts.non_python_host_env(preload=False)
    env.pop("LD_PRELOAD", None)                                  # the shim loads libpython
    r = hosts.run_c_host(c_host, **args, stop=1.0, step=0.01,
                         options=["--state", "--instances", "2"], env=env)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    n_out = len(REAL_OUTPUTS)
    assert f"state restore reproduced {n_out} outputs" in r.stdout and "OK failures=0" in r.stdout
    checksum = float(r.stdout.split("checksum ")[1].split()[0])
    expected = _c_host_checksum(db, overrides, 0.01, 100)
    print(f"\nC host checksum {checksum!r}, direct Python {expected!r}")
    assert checksum == pytest.approx(expected, rel=1e-13)
    r = hosts.run_c_host(c_host, **args, stop=0.2, step=0.01, options=["--expect-error"],
                         env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "setReal(NaN) -> 3" in r.stdout and "doStep(negative) -> 3" in r.stdout
    assert "forward_speed = nan is not finite; allowed range [0, inf) m/s" in r.stdout


def test_c_host_runs_and_exits_cleanly_many_times(c_host, fmu, unzipped, stock_fmu, work):
    """Exit-crash fix on the real FMU: 5 runs with the shim (no preload) and 5 with the stock
    pythonfmu binary and the LD_PRELOAD recipe; every run must exit with status 0 (the repeat
    count that catches the intermittent crash is test_fmu_infrastructure's, on a small FMU)."""
    stock_dir = hosts.extract_fmu(stock_fmu, work / "unzipped_stock")
    runs = []
    for i in range(5):
        runs.append((fmu, unzipped, hosts.non_python_host_env(preload=False)))
        runs.append((stock_fmu, stock_dir, hosts.non_python_host_env(preload=True)))
    failures = []
    for i, (f, d, env) in enumerate(runs):
        model, guid = hosts.write_variables_file(f, work / f"vars_{i}.txt")
        r = hosts.run_c_host(c_host, d, model, guid, work / f"vars_{i}.txt", stop=0.1,
                             step=0.01, options=["--quiet"], env=env)
        if r.returncode != 0 or "OK failures=0" not in r.stdout:
            failures.append((i, r.returncode, r.stdout[-300:], r.stderr[-300:]))
    print(f"\nC host: {len(runs)} runs, {len(failures)} failures/aborts")
    assert failures == []
