"""FMU infrastructure tests on the stand-in FMU (fmu_tools/demo_slave.py).

To point them at the real FMU later, change TARGET (slave script, packages, resources, the
direct-Python reference and the names used) - the tests only use what TARGET provides.
Hosts: fmpy (API and command line), libcosimpy (OSP) with a second FMU, a plain C host (gcc).
"""
from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,  # noqa: E402
                       fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE)

from fmu_tools import hosts, model_description as mdtools  # noqa: E402
from fmu_tools.build import build_fmu  # noqa: E402
from fmu_tools.demo_slave import VARIABLES as DEMO_VARIABLES, DemoModel  # noqa: E402
from fmu_tools.shim import shim_available  # noqa: E402

RESOURCE_SCALE = 2.0  # content of the shipped resource file: the slave must read it


def demo_reference(params: dict, dt: float, n: int, force=None):
    """Direct Python API of the stand-in: outputs after each of n steps of dt."""
    m = DemoModel(resource_scale=RESOURCE_SCALE, **params)
    rows = [m.outputs()]
    for k in range(n):
        m.set_external_force(0.0 if force is None else force(k, m))
        m.step(dt)
        rows.append(m.outputs())
    return {key: np.array([r[key] for r in rows]) for key in rows[0]}


TARGET = dict(
    script=ROOT / "fmu_tools" / "demo_slave.py",
    packages=[ROOT / "fmu_tools", ROOT / "fmu_src"],
    model="DemoOscillator",
    variables=DEMO_VARIABLES,
    input="heave_force",
    velocity="heave_velocity",
    outputs=["heave", "heave_velocity", "heave_acceleration", "excitation_force"],
    reference=demo_reference,
    params={"damping": 1.5},
    # (parameter, invalid value, text the error message must contain)
    bad_parameters=[("mass", 0.0, "(0, inf) kg"), ("mass", -1.0, "mass"),
                    ("force_frequency", 200.0, "(0, 100] rad/s"),
                    ("max_internal_step", float("nan"), "max_internal_step")],
    # parameters that make the model blow up (non-finite state) in one long step
    unstable=({"mass": 1e-6, "stiffness": 1e6, "max_internal_step": 0.01}, 1.0),
)


# ------------------------------------------------------------------------------ fixtures
@pytest.fixture(scope="module")
def build_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmus")
    (d / "demo_resource.txt").write_text(f"{RESOURCE_SCALE}  # resource read by the slave\n")
    return d


@pytest.fixture(scope="module")
def fmu(build_dir):
    """The FMU under test, with the status shim (Linux default)."""
    assert shim_available(), "gcc and fmpy's FMI headers are needed for the status shim"
    return build_fmu(TARGET["script"], build_dir / "shim", packages=TARGET["packages"],
                     resources=[build_dir / "demo_resource.txt"], shim=True)


@pytest.fixture(scope="module")
def stock_fmu(build_dir):
    """Same FMU with pythonfmu's binary as the FMU binary (no shim)."""
    return build_fmu(TARGET["script"], build_dir / "stock", packages=TARGET["packages"],
                     resources=[build_dir / "demo_resource.txt"], shim=False)


@pytest.fixture(scope="module")
def ride_control_fmu(build_dir):
    return build_fmu(ROOT / "fmu_tools" / "ride_control_slave.py", build_dir / "shim",
                     packages=[ROOT / "fmu_src"], shim=True)


class Logged:
    """fmi2 callbacks that record (status, message)."""

    def __init__(self):
        self.messages = []
        from ctypes import c_void_p, cdll  # noqa: PLC0415
        libc = cdll.LoadLibrary(None)
        libc.calloc.restype = c_void_p
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)

    def _log(self, env, instance, status, category, message):
        self.messages.append((status, message.decode("utf-8", "replace")))

    def errors(self):
        return [m for s, m in self.messages if s >= 3]


def open_slave(fmu_path, unzip_dir, name="inst", log=None, params=None, init=True):
    md = read_model_description(str(fmu_path))
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(unzip_dir),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate(loggingOn=True, callbacks=log.callbacks if log else None)
    s.vr = vrs
    if init:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for k, v in (params or {}).items():
            s.setReal([vrs[k]], [v])
        s.exitInitializationMode()
    return s


def status_of(call, *args):
    try:
        call(*args)
        return 0
    except FMICallException as e:
        return e.status


@pytest.fixture(scope="module")
def unzipped(fmu, tmp_path_factory):
    return hosts.extract_fmu(fmu, tmp_path_factory.mktemp("unzipped"))


@pytest.fixture(scope="module")
def unzipped_stock(stock_fmu, tmp_path_factory):
    return hosts.extract_fmu(stock_fmu, tmp_path_factory.mktemp("unzipped_stock"))


# ------------------------------------------------------------------------------ modelDescription
def test_model_description_passes_fmpy_validation_and_schema(fmu, stock_fmu, ride_control_fmu):
    for f in (fmu, stock_fmu, ride_control_fmu):
        assert mdtools.validate_fmu(f) == []
        xml = mdtools.read_model_description_xml(f)
        assert mdtools.schema_errors(xml) == []


def test_model_description_content_comes_from_the_table(fmu):
    md = read_model_description(str(fmu))
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert md.defaultExperiment.stopTime is not None and float(md.defaultExperiment.stepSize) > 0
    units = {u.name for u in md.unitDefinitions}
    by_name = {v.name: v for v in md.modelVariables}
    assert [v.name for v in md.modelVariables] == [v.name for v in TARGET["variables"]]
    for var in TARGET["variables"]:
        v = by_name[var.name]
        assert v.causality == var.causality and v.variability == var.variability
        assert v.description == var.description and v.description
        if var.type == "Real":
            assert v.unit == var.unit and v.unit in units, var.name
    outputs = {u.variable.name for u in md.outputs}
    assert outputs == {v.name for v in TARGET["variables"] if v.causality == "output"}
    initial = {u.variable.name for u in md.initialUnknowns}
    assert initial == {v.name for v in TARGET["variables"]
                       if v.causality in ("output", "calculatedParameter")}
    newton = next(u for u in md.unitDefinitions if u.name == "N")
    assert (newton.baseUnit.kg, newton.baseUnit.m, newton.baseUnit.s) == (1, 1, -2)


def test_unit_parser():
    assert mdtools.parse_unit("N.s/m") == ({"kg": 1, "s": -1}, 1.0)
    assert mdtools.parse_unit("m/s2") == ({"m": 1, "s": -2}, 1.0)
    assert mdtools.parse_unit("N.m.s/rad") == ({"kg": 1, "m": 2, "s": -1, "rad": -1}, 1.0)
    exps, factor = mdtools.parse_unit("deg")
    assert exps == {"rad": 1} and factor == pytest.approx(math.pi / 180)
    assert mdtools.parse_unit("1") == ({}, 1.0)
    with pytest.raises(ValueError):
        mdtools.parse_unit("furlong")


def test_pythonfmu_alone_fails_fmpy_validation(tmp_path):
    """Documents why the post-processor exists (pythonfmu writes no InitialUnknowns)."""
    from pythonfmu.builder import FmuBuilder
    stage = tmp_path / "stage"
    for pkg in TARGET["packages"]:
        shutil.copytree(pkg, stage / Path(pkg).name,
                        ignore=shutil.ignore_patterns("__pycache__", "c_host", "c_shim"))
    script = shutil.copy2(TARGET["script"], stage / Path(TARGET["script"]).name)
    raw = FmuBuilder.build_FMU(script, dest=tmp_path,
                               project_files=[stage / Path(p).name for p in TARGET["packages"]])
    problems = mdtools.validate_fmu(raw)
    assert any("InitialUnknowns" in p for p in problems)


# ------------------------------------------------------------------------------ fmpy
def test_fmpy_simulate_fmu_equals_direct_api_and_reads_resource(fmu):
    dt, n = 0.01, 200
    res = simulate_fmu(str(fmu), stop_time=n * dt, output_interval=dt,
                       start_values=TARGET["params"])
    ref = TARGET["reference"](TARGET["params"], dt, n)
    assert len(res) == n + 1
    for name in TARGET["outputs"]:
        assert np.all(np.isfinite(res[name]))
        np.testing.assert_allclose(res[name], ref[name], rtol=0, atol=1e-12 * (1 + np.max(
            np.abs(ref[name]))), err_msg=name)
    # the excitation scale comes from the resource file shipped in the FMU
    assert np.max(np.abs(res["excitation_force"])) == pytest.approx(
        RESOURCE_SCALE * 10.0, rel=1e-3)


def test_fmpy_command_line(fmu, tmp_path):
    out = tmp_path / "out.csv"
    cmd = [sys.executable, "-m", "fmpy", "simulate", str(fmu), "--stop-time", "1.0",
           "--output-interval", "0.01", "--output-file", str(out),
           "--start-values", "damping", "1.5"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    with open(out) as f:
        rows = list(csv.DictReader(f))
    ref = TARGET["reference"](TARGET["params"], 0.01, 100)
    assert len(rows) == 101
    for name in TARGET["outputs"]:
        got = np.array([float(r[name]) for r in rows])
        np.testing.assert_allclose(got, ref[name], rtol=0,
                                   atol=1e-12 * (1 + np.max(np.abs(ref[name]))))
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "No problems found" in p.stdout


def test_variable_communication_step(fmu, unzipped):
    s = open_slave(fmu, unzipped, "varstep")
    t = 0.0
    for h in (0.01, 0.003, 0.05, 0.0171, 0.1):
        s.doStep(t, h)
        t += h
    s.terminate(), s.freeInstance()


def test_string_parameter_and_integer_output(fmu, unzipped):
    log = Logged()
    s = open_slave(fmu, unzipped, "string", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert status_of(s.setString, [s.vr["integrator"]], ["leapfrog"]) == 3
    assert any("integrator" in m and "allowed values" in m for m in log.errors())
    s.freeInstance()
    s = open_slave(fmu, unzipped, "euler", init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setString([s.vr["integrator"]], ["euler"])
    s.exitInitializationMode()
    assert s.getString([s.vr["integrator"]]) == [b"euler"] or \
        s.getString([s.vr["integrator"]]) == ["euler"]
    z = _run(s, 0.0, 20, 0.01, ["heave"])[:, 0]
    m = DemoModel(resource_scale=RESOURCE_SCALE, integrator="euler")
    ref = []
    for _ in range(20):
        m.step(0.01)
        ref.append(m.state[0])
    np.testing.assert_allclose(z, ref, rtol=0, atol=1e-13)
    assert s.getInteger([s.vr["substep_count"]]) == [20 * 5]   # 0.01 s / 0.002 s
    s.terminate(), s.freeInstance()


# ------------------------------------------------------------------------------ state
def _run(s, t0, n, dt, outputs):
    rows = []
    t = t0
    for _ in range(n):
        s.doStep(t, dt)
        t += dt
        rows.append(s.getReal([s.vr[o] for o in outputs]))
    return np.array(rows)


def test_get_set_serialize_state_reproduces_trajectory_exactly(fmu, unzipped):
    outs = TARGET["outputs"]
    dt = 0.01
    s = open_slave(fmu, unzipped, "state", params=TARGET["params"])
    s.setReal([s.vr[TARGET["input"]]], [0.7])
    _run(s, 0.0, 50, dt, outs)
    saved = s.getFMUstate()
    blob = s.serializeFMUstate(saved)
    assert isinstance(blob, bytes) and len(blob) > 0
    s.setReal([s.vr[TARGET["input"]]], [-0.3])          # input changes after the save point
    first = _run(s, 0.5, 50, dt, outs)

    s.setFMUstate(saved)                                  # in-memory state
    s.setReal([s.vr[TARGET["input"]]], [-0.3])
    again = _run(s, 0.5, 50, dt, outs)
    assert np.array_equal(first, again)

    restored = s.deSerializeFMUstate(blob)               # serialized state, same instance
    s.setFMUstate(restored)
    s.setReal([s.vr[TARGET["input"]]], [-0.3])
    assert np.array_equal(first, _run(s, 0.5, 50, dt, outs))

    other = open_slave(fmu, unzipped, "state2")          # serialized state, other instance
    other.setFMUstate(other.deSerializeFMUstate(blob))
    assert other.getReal([other.vr[TARGET["input"]]]) == [0.7]   # inputs are part of the state
    other.setReal([other.vr[TARGET["input"]]], [-0.3])
    assert np.array_equal(first, _run(other, 0.5, 50, dt, outs))
    s.freeFMUstate(saved), s.freeFMUstate(restored)
    for x in (s, other):
        x.terminate(), x.freeInstance()


def test_state_serialization_is_exact_and_pickle_free():
    from fmu_src.fmi_slave import state_from_bytes, state_to_bytes
    state = {"a": np.array([[0.1, 1 / 3], [math.pi, -0.0]]), "b": 1e-300, "n": 7,
             "t": (1, "x"), "inf": float("inf"), "raw": b"\x00\x01", "none": None}
    back = state_from_bytes(state_to_bytes(state))
    assert np.array_equal(back["a"], state["a"]) and back["a"].dtype == state["a"].dtype
    assert back["b"] == 1e-300 and back["t"] == (1, "x") and back["inf"] == math.inf
    assert back["raw"] == b"\x00\x01" and back["none"] is None
    with pytest.raises(ValueError):
        state_from_bytes(b'{"magic": "other"}')


# ------------------------------------------------------------------------------ instances
def test_several_instances_in_one_process_are_independent(fmu, unzipped):
    dt, n = 0.01, 100
    pa, pb = {"damping": 0.5}, {"damping": 3.0, "stiffness": 20.0}
    a = open_slave(fmu, unzipped, "a", params=pa)
    b = open_slave(fmu, unzipped, "b", params=pb)
    c = open_slave(fmu, unzipped, "c", params=pa)
    ra, rb, rc = [], [], []
    t = 0.0
    for k in range(n):                                  # interleaved stepping
        for s, rows in ((a, ra), (b, rb), (c, rc)):
            s.doStep(t, dt)
            rows.append(s.getReal([s.vr["heave"]])[0])
        t += dt
    ref_a = TARGET["reference"](pa, dt, n)["heave"][1:]
    ref_b = TARGET["reference"](pb, dt, n)["heave"][1:]
    np.testing.assert_allclose(ra, ref_a, atol=1e-12)
    np.testing.assert_allclose(rb, ref_b, atol=1e-12)
    assert ra == rc
    for s in (a, b, c):
        s.terminate(), s.freeInstance()


def test_thin_slave_script_survives_many_instantiations(tmp_path):
    """A script that only imports its slave class needs protect_slave_module (refcount bug)."""
    script = tmp_path / "thin_slave.py"
    script.write_text("from fmu_src.fmi_slave import protect_slave_module\n"
                      "protect_slave_module(globals())\n"
                      "from fmu_tools.demo_slave import DemoOscillator\n")
    f = build_fmu(script, tmp_path, packages=[ROOT / "fmu_tools", ROOT / "fmu_src"], shim=False)
    code = (f"import sys; sys.path.insert(0, {str(ROOT)!r})\n"
            "from fmpy import read_model_description, extract\n"
            "from fmpy.fmi2 import FMU2Slave\n"
            f"md = read_model_description({str(f)!r}); d = extract({str(f)!r})\n"
            "for i in range(8):\n"
            "    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier='DemoOscillator',"
            " instanceName=f'i{i}')\n"
            "    s.instantiate(); s.setupExperiment(startTime=0); s.enterInitializationMode()\n"
            "    s.exitInitializationMode(); s.doStep(0, 0.01); s.terminate(); s.freeInstance()\n"
            "print('ok')\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "ok" in p.stdout, p.stdout + p.stderr


# ------------------------------------------------------------------------------ errors
@pytest.mark.parametrize("name,value,text", TARGET["bad_parameters"])
def test_bad_parameter_is_fmi2Error_with_message(fmu, unzipped, name, value, text):
    log = Logged()
    s = open_slave(fmu, unzipped, "bad", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert status_of(s.setReal, [s.vr[name]], [value]) == 3
    assert any(name in m and text in m for m in log.errors()), log.messages
    outs = s.getReal([s.vr[o] for o in TARGET["outputs"]])
    assert all(math.isfinite(x) for x in outs)
    s.freeInstance()


def test_nan_and_inf_inputs_are_fmi2Error_and_rejected(fmu, unzipped):
    log = Logged()
    s = open_slave(fmu, unzipped, "nan", log=log)
    vr = s.vr[TARGET["input"]]
    s.setReal([vr], [1.5])
    for bad in (float("nan"), float("inf"), -float("inf")):
        assert status_of(s.setReal, [vr], [bad]) == 3
    assert s.getReal([vr]) == [1.5]                       # value rejected
    assert any(TARGET["input"] in m and "not finite" in m for m in log.errors())
    assert status_of(s.doStep, 0.0, 0.01) == 3            # error state until restored
    assert all(math.isfinite(x) for x in s.getReal([s.vr[o] for o in TARGET["outputs"]]))
    s.reset()                                             # fmi2Reset clears it
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.01)
    s.terminate(), s.freeInstance()


@pytest.mark.parametrize("step", [-0.01, 0.0, float("nan"), float("inf"), 1e9])
def test_bad_step_sizes_are_fmi2Error(fmu, unzipped, step):
    log = Logged()
    s = open_slave(fmu, unzipped, "step", log=log)
    saved = s.getFMUstate()
    assert status_of(s.doStep, 0.0, step) == 3
    assert any("communicationStepSize" in m for m in log.errors()), log.messages
    s.setFMUstate(saved)                                  # recovery from the error state
    s.doStep(0.0, 0.01)
    s.freeFMUstate(saved)
    s.terminate(), s.freeInstance()


def test_wrong_communication_point_is_fmi2Error(fmu, unzipped):
    log = Logged()
    s = open_slave(fmu, unzipped, "time", log=log)
    s.doStep(0.0, 0.01)
    assert status_of(s.doStep, 0.5, 0.01) == 3
    assert any("currentCommunicationPoint" in m for m in log.errors())
    s.freeInstance()


def test_diverging_model_gives_error_never_nan(fmu, unzipped):
    params, step = TARGET["unstable"]
    log = Logged()
    s = open_slave(fmu, unzipped, "blowup", log=log, params=params)
    before = s.getReal([s.vr[o] for o in TARGET["outputs"]])
    with np.errstate(all="ignore"):
        assert status_of(s.doStep, 0.0, step) == 3
    after = s.getReal([s.vr[o] for o in TARGET["outputs"]])
    assert after == before and all(math.isfinite(x) for x in after)   # rolled back
    assert any("non-finite" in m for m in log.errors())
    s.freeInstance()


def test_stock_pythonfmu_binary_statuses(stock_fmu, unzipped_stock):
    """Without the shim pythonfmu can only return OK/Discard/Fatal: we get Discard + log."""
    log = Logged()
    s = open_slave(stock_fmu, unzipped_stock, "stock", log=log)
    vr = s.vr[TARGET["input"]]
    assert status_of(s.setReal, [vr], [float("nan")]) == 0        # logged, value rejected
    assert any("not finite" in m for m in log.errors())
    assert status_of(s.doStep, 0.0, -1.0) == 2                    # fmi2Discard
    assert all(math.isfinite(x) for x in s.getReal([s.vr[o] for o in TARGET["outputs"]]))
    s.terminate(), s.freeInstance()


# ------------------------------------------------------------------------------ libcosimpy
def test_libcosimpy_coupled_ride_control_matches_direct_computation(fmu, ride_control_fmu):
    gain, dt, stop = 5.0, 0.01, 3.0
    n = int(round(stop / dt))
    res = hosts.run_libcosim(
        {"hull": fmu, "ride": ride_control_fmu},
        connections=[("hull", TARGET["velocity"], "ride", "heave_velocity"),
                     ("ride", "heave_force", "hull", TARGET["input"])],
        observe=[("hull", "heave"), ("hull", TARGET["input"]), ("ride", "heave_force")],
        step=dt, stop=stop, initial_values={("ride", "heave_gain"): gain})
    z = np.array(res[("hull", "heave")])
    # libcosim's fixed-step master: all slaves step from t_k, then outputs are transferred, so
    # the force applied over [t_k, t_k+1] is -gain * v(t_k-1) (ride control's output computed
    # in its step from the velocity received at t_k-1).
    v_hist = [0.0]

    def force(k, m):
        return -gain * (v_hist[k - 1] if k >= 1 else 0.0)

    m = DemoModel(resource_scale=RESOURCE_SCALE)
    zs = [m.state[0]]
    for k in range(n):
        m.set_external_force(force(k, m))
        m.step(dt)
        zs.append(m.state[0])
        v_hist.append(m.state[1])
    zs = np.array(zs)[:len(z)]
    assert len(z) >= n
    np.testing.assert_allclose(z, zs, rtol=0, atol=1e-12)
    free = simulate_fmu(str(fmu), stop_time=stop, output_interval=dt)["heave"]
    late = slice(len(z) // 2, None)
    assert np.max(np.abs(z[late])) < 0.8 * np.max(np.abs(free[:len(z)][late]))


def test_libcosimpy_small_step_converges_to_coupled_ode(fmu, ride_control_fmu):
    from scipy.integrate import solve_ivp
    gain, dt, stop = 5.0, 0.001, 2.0
    res = hosts.run_libcosim(
        {"hull": fmu, "ride": ride_control_fmu},
        connections=[("hull", TARGET["velocity"], "ride", "heave_velocity"),
                     ("ride", "heave_force", "hull", TARGET["input"])],
        observe=[("hull", "heave")], step=dt, stop=stop,
        initial_values={("ride", "heave_gain"): gain})
    t = np.array(res["time"])
    m = DemoModel(resource_scale=RESOURCE_SCALE)

    def rhs(tt, y):
        return [y[1], (m.excitation(tt) - (m.c + gain) * y[1] - m.k * y[0]) / m.m]
    sol = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12)
    err = np.max(np.abs(np.array(res[("hull", "heave")]) - sol.y[0]))
    assert err < 1e-2 * np.max(np.abs(sol.y[0]))         # first order in dt (feedback lag)


# ------------------------------------------------------------------------------ C host
@pytest.fixture(scope="module")
def c_host(tmp_path_factory):
    assert shutil.which("gcc"), "gcc is required for the C host test"
    return hosts.compile_c_host(tmp_path_factory.mktemp("chost") / "fmi2_host")


def _host_args(fmu_path, unzip_dir, tmp):
    model, guid = hosts.write_variables_file(fmu_path, tmp / "vars.txt")
    return dict(fmu_dir=unzip_dir, model=model, guid=guid, variables=tmp / "vars.txt")


def test_c_host_full_sequence_with_shim_no_preload(c_host, fmu, unzipped, tmp_path):
    """The shim loads libpython itself: a plain C host needs no LD_PRELOAD."""
    args = _host_args(fmu, unzipped, tmp_path)
    env = hosts.non_python_host_env(preload=False)
    env.pop("LD_PRELOAD", None)
    r = hosts.run_c_host(c_host, **args, stop=1.0, step=0.01,
                         options=["--state", "--instances", "2", "--quiet"], env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "state restore reproduced" in r.stdout and "OK failures=0" in r.stdout
    r = hosts.run_c_host(c_host, **args, stop=0.2, step=0.01, options=["--expect-error"],
                         env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "setReal(NaN) -> 3" in r.stdout and "doStep(negative) -> 3" in r.stdout
    assert "heave_force = nan is not finite" in r.stdout


def test_c_host_stock_binary_needs_libpython(c_host, stock_fmu, unzipped_stock, tmp_path):
    args = _host_args(stock_fmu, unzipped_stock, tmp_path)
    env = hosts.non_python_host_env(preload=False)
    env.pop("LD_PRELOAD", None)
    r = hosts.run_c_host(c_host, **args, options=["--quiet"], env=env)
    assert r.returncode != 0 and "_Py_NoneStruct" in r.stdout
    r = hosts.run_c_host(c_host, **args, options=["--quiet", "--state"],
                         env=hosts.non_python_host_env(preload=True))
    assert r.returncode == 0, r.stdout + r.stderr


def test_c_host_exits_cleanly_many_times(c_host, fmu, unzipped, stock_fmu, unzipped_stock,
                                         tmp_path):
    """Heap corruption at exit (pythonfmu 0.7.0 destructor order) is worked around."""
    runs = int(os.environ.get("FMU_EXIT_RUNS", "30"))
    failures = []
    for i, (f, d, env) in enumerate(
            [(fmu, unzipped, hosts.non_python_host_env(preload=False)),
             (stock_fmu, unzipped_stock, hosts.non_python_host_env(preload=True))] * (runs // 2)):
        (tmp_path / str(i)).mkdir()
        args = _host_args(f, d, tmp_path / str(i))
        r = hosts.run_c_host(c_host, **args, stop=0.5, step=0.01, options=["--quiet"], env=env)
        if r.returncode != 0:
            failures.append((r.returncode, r.stdout[-300:], r.stderr[-300:]))
    assert failures == []


def fmucheck_path():
    """FMUCHECK, else /work/shared/tools/fmucheck, else ../shared/tools/fmucheck beside the repo
    (CI: a fresh clone with shared/ next to it)."""
    candidates = [os.environ.get("FMUCHECK"),
                  "/work/shared/tools/fmucheck/fmuCheck.linux64",
                  str(ROOT.parent / "shared" / "tools" / "fmucheck" / "fmuCheck.linux64")]
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return c
    return None
