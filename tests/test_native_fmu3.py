"""The FMI 3.0 co-simulation variant of the native FMU (CatamaranMotionsNative3, native/fmi3/)
against the FMI 2.0 native FMU (CatamaranMotionsNative), both built from the same small Wigley
database by build.py's functions: the same model and kernel behind two generic layers, so the
reference is the FMI 2.0 FMU run by the same host.  Hosts: fmpy (FMU3Slave / simulate_fmu),
NTNU's ecos (ecospy), libcosim (libcosimpy: its FMI 3.0 loading crashes on a minimal FMI 3.0
FMU of our own, shown by test_libcosim_fmi3_loading_crashes_on_a_minimal_fmu), our C host under
wine for the win64 DLL.  Also: the modelDescription (fmpy + FMI 3.0 schema, the same variables
as the FMI 2.0 FMU), FMU state replay, the hostile-host probe (tests/fmu_probe_fmi3.py).
"""
from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmpy import read_model_description  # noqa: E402

from fmu_tools import cross_check, hosts, native, native3  # noqa: E402
from test_fmu import BUILD  # noqa: E402  (build.py loaded by path)
import shared_builds  # noqa: E402  (FMUs built once per session)

RTOL = 1e-12     # required agreement with the FMI 2.0 native FMU (max |diff| / max |ref|)
SPEED = 0.226 * math.sqrt(9.81 * 3.0)          # Fn 0.226 of the 3 m Wigley model: 1.226 m/s
CASES = {   # the ride-control example's wave (examples/cosim_ride_control.py); an irregular sea
    "regular": {"forward_speed": SPEED, "wave_frequency": 4.5, "wave_amplitude": 0.02},
    "irregular": {"forward_speed": SPEED, "sea_state": "jonswap", "radiation_model": "memory",
                  "significant_wave_height": 0.07, "peak_period": 2.2,   # < 1 % of the
                  "peak_enhancement": 10.0, "wave_seed": 11,              # energy dropped:
                  "wave_components": 150},                                # no warning
}
STOP, STEP = 20.0, 0.01
OBSERVED = ("heave", "pitch", "heave_acceleration", "bow_relative_motion",
            "heave_force_radiation", "pitch_moment_diffraction")


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("native_fmu3")


@pytest.fixture(scope="module")
def fmus(work):
    from synthetic_database import write_small_wigley_database  # noqa: PLC0415
    db = write_small_wigley_database(work / "small.nc")
    out = work / "dist"
    f2 = shared_builds.fmu(BUILD.build_native_fmu, out, db)
    f3 = shared_builds.fmu(BUILD.build_native_fmu3, out, db)
    return {"2": f2, "3": f3, "u2": hosts.extract_fmu(f2, work / "u2"),
            "u3": hosts.extract_fmu(f3, work / "u3")}


def relative_error(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.max(np.abs(b))
    return float(np.max(np.abs(a - b)) / scale) if scale else float(np.max(np.abs(a - b)))


# ------------------------------------------------------------------------------ description
def test_model_description_valid_fmi3_and_same_variables_as_fmi2(fmus):
    """fmpy's validation and the FMI 3.0 XML schema report nothing; every variable of the FMI
    2.0 native FMU is there with the same value reference, causality, variability, unit,
    range and start (Real -> Float64, Integer -> Int32), plus the independent variable time
    and the array outputs."""
    assert native3.validate_fmu3(fmus["3"]) == []
    md2 = read_model_description(str(fmus["2"]))
    md3 = read_model_description(str(fmus["3"]))
    from lxml import etree  # noqa: PLC0415
    with zipfile.ZipFile(fmus["3"]) as zf:
        cs = etree.fromstring(zf.read("modelDescription.xml")).find("CoSimulation")
    assert md3.fmiVersion == "3.0" and cs.get("canGetAndSetFMUState") == "true"
    assert cs.get("canSerializeFMUState") == "true" and cs.get("hasEventMode") == "false"
    v3 = {v.name: v for v in md3.modelVariables}
    assert v3.pop("time").causality == "independent"
    for name, *_ in native3.ARRAYS:                  # the FMI 3.0 arrays (their own test)
        assert v3.pop(name).causality == "output"
    count = v3.pop(native3.TABLE_COUNT[0])           # the wave-component arrays and their size
    assert (count.causality, count.variability, count.type) == ("structuralParameter", "fixed",
                                                                "UInt64")
    for name, *_ in native3.TABLE_ARRAYS:
        w = v3.pop(name)
        assert (w.causality, w.variability, w.type) == ("parameter", "fixed", "Float64")
        assert [d.variable.name for d in w.dimensions] == [count.name]
    kinds = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
    assert sorted(v3) == sorted(v.name for v in md2.modelVariables)
    for v in md2.modelVariables:
        w = v3[v.name]
        assert (w.valueReference, w.causality, w.variability, w.type) == (
            v.valueReference, v.causality, v.variability, kinds[v.type]), v.name
        assert (w.unit, w.min, w.max, w.start) == (v.unit, v.min, v.max, v.start), v.name
    assert ({u.variable.name for u in md3.outputs} == {u.variable.name for u in md2.outputs}
            | {name for name, *_ in native3.ARRAYS})


# ------------------------------------------------------------------------------ hosts
def fmpy_run(fmu, params):
    from fmpy import simulate_fmu  # noqa: PLC0415
    res = simulate_fmu(str(fmu), stop_time=STOP, step_size=STEP, output_interval=STEP,
                       start_values=params, output=list(OBSERVED))
    return np.array([res[k] for k in OBSERVED]).T


@pytest.mark.parametrize("case", list(CASES))
def test_fmpy_runs_fmi3_as_fmi2(fmus, case):
    """fmpy simulates both for 20 s: the FMI 3.0 FMU's outputs are the FMI 2.0 FMU's."""
    a, b = fmpy_run(fmus["3"], CASES[case]), fmpy_run(fmus["2"], CASES[case])
    assert a.shape == b.shape == (int(STOP / STEP) + 1, len(OBSERVED))
    assert np.max(np.abs(b[:, 0])) > 1e-3                  # the hull moves
    err = max(relative_error(a[:, j], b[:, j]) for j in range(len(OBSERVED)))
    print(f"\nfmpy FMI 3.0 vs FMI 2.0 ({case}): max relative difference {err:.3g}")
    assert err <= RTOL


def ecos_run(fmu, params):
    from fmu_tools.system_hosts import ecos_unavailable  # noqa: PLC0415
    if ecos_unavailable():
        pytest.skip(ecos_unavailable())
    from ecospy import EcosSimulation, EcosSimulationStructure  # noqa: PLC0415
    structure = EcosSimulationStructure()
    structure.add_model("hull", str(fmu))
    structure.add_parameter_set("case", {f"hull::{k}": v for k, v in params.items()})
    sim = EcosSimulation(structure=structure, step_size=STEP)
    rows = []
    try:
        assert sim.init(parameter_set="case")
        for _ in range(int(round(STOP / STEP))):
            sim.step(1)
            rows.append([sim.get_real(f"hull::{k}") for k in OBSERVED])
        sim.terminate()
    finally:
        sim.free()
    return np.array(rows)


@pytest.mark.parametrize("case", list(CASES))
def test_ecos_runs_fmi3_as_fmi2_and_fmpy(fmus, case):
    """ecos (ecospy, its fmilibcpp FMI 3.0 import) runs the FMI 3.0 FMU for 20 s with the
    case's parameters: the outputs are those of the FMI 2.0 FMU in ecos (to 1e-12).  Against
    fmpy (the parameters were applied) to 1e-10 only: ecos's communication points are summed
    (t + dt: 1.0000000000000007 s after 100 steps of 0.01 s), fmpy's are k dt, so the wave
    phase differs in the last bits (6e-12 relative measured)."""
    a, b = ecos_run(fmus["3"], CASES[case]), ecos_run(fmus["2"], CASES[case])
    assert a.shape == b.shape == (int(STOP / STEP), len(OBSERVED))
    err = max(relative_error(a[:, j], b[:, j]) for j in range(len(OBSERVED)))
    ref = fmpy_run(fmus["3"], CASES[case])[1:]
    err_fmpy = max(relative_error(a[:, j], ref[:, j]) for j in range(len(OBSERVED)))
    print(f"\necos FMI 3.0 vs FMI 2.0 ({case}): {err:.3g}; vs fmpy: {err_fmpy:.3g}")
    assert err <= RTOL and err_fmpy <= 1e-10


MINIMAL_FMI3 = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Minimal"
  instantiationToken="{00000000-0000-4000-8000-000000000000}">
  <CoSimulation modelIdentifier="Minimal"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="y" valueReference="1" causality="output" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <InitialUnknown valueReference="1"/>
  </ModelStructure>
</fmiModelDescription>
"""
LIBCOSIM_LOAD = """import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy._internal import get_last_error_message
ex = CosimExecution.from_step_size(step_size=10000000)
slave = CosimLocalSlave(fmu_path=sys.argv[1], instance_name="m")
print("slave", "NULL" if not slave._CosimLocalSlave__ptr else "ok", get_last_error_message(),
      flush=True)
index = ex.add_local_slave(slave)
print("loaded", index, flush=True)
"""


def libcosim_load(fmu, work):
    script = work / "libcosim_load.py"
    script.write_text(LIBCOSIM_LOAD)
    return subprocess.run([sys.executable, str(script), str(fmu)], capture_output=True,
                          text=True, timeout=120)


def test_libcosim_fmi3_loading_crashes_on_a_minimal_fmu(fmus, work):
    """libcosim (libcosimpy 0.0.6) cannot import FMI 3.0: for an FMU whose only content is a
    valid minimal FMI 3.0 modelDescription (one output; no binary is needed to read it) its
    cosim_local_slave_create returns NULL with "Unsupported feature: Unsupported FMI version for
    FMU ...", and libcosimpy's CosimLocalSlave does not check it, so add_local_slave then kills
    the process (SIGSEGV in cosim_execution_add_slave); the same for CatamaranMotionsNative3,
    while the FMI 2.0 native FMU loads.  When a libcosimpy release loads the minimal FMU, this
    test fails: then run the FMI 3.0 FMU in libcosim like the others
    (fmu_tools/hosts.simulate_observed)."""
    pytest.importorskip("libcosimpy")
    minimal = work / "Minimal3.fmu"
    with zipfile.ZipFile(minimal, "w") as zf:
        zf.writestr("modelDescription.xml", MINIMAL_FMI3)
    from fmpy.validation import validate_fmu  # noqa: PLC0415
    assert validate_fmu(str(minimal)) == []                # a valid FMI 3.0 description
    ok = libcosim_load(fmus["2"], work)
    assert ok.returncode == 0 and "slave ok" in ok.stdout and "loaded 0" in ok.stdout, \
        ok.stderr[-2000:]
    for fmu in (minimal, fmus["3"]):
        res = libcosim_load(fmu, work)
        assert "slave NULL Unsupported feature: Unsupported FMI version" in res.stdout, (
            fmu, res.stdout, res.stderr[-2000:])
        assert res.returncode == -11 and "loaded" not in res.stdout, (fmu, res.returncode)


# ------------------------------------------------------------------------------ FMU state
def test_state_save_restore_serialize_replays_bit_identically(fmus):
    """fmpy's FMU3Slave: the state saved after 50 steps, restored in place and from its
    serialized bytes (into a second instance too), replays the next 100 steps bit for bit; the
    FMI 2.0 state bytes are refused by the FMI 3.0 FMU."""
    from fmpy.fmi3 import FMU3Slave  # noqa: PLC0415
    md = read_model_description(str(fmus["3"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    obs = [vr[k] for k in OBSERVED]

    def slave(name):
        s = FMU3Slave(guid=md.guid, unzipDirectory=str(fmus["u3"]),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        s.enterInitializationMode(startTime=0.0)
        s.setFloat64([vr["forward_speed"], vr["significant_wave_height"], vr["peak_period"]],
                     [SPEED, 0.07, 2.2])
        s.setString([vr["sea_state"], vr["radiation_model"]], ["jonswap", "memory"])
        s.exitInitializationMode()
        return s

    def run(s, t0, n):
        rows = []
        for k in range(n):
            s.doStep(t0 + k * STEP, STEP)
            rows.append(s.getFloat64(obs))
        return np.array(rows)

    s = slave("a")
    run(s, 0.0, 50)
    state = s.getFMUState()
    data = s.serializeFMUState(state)
    first = run(s, 50 * STEP, 100)
    s.setFMUState(state)
    again = run(s, 50 * STEP, 100)
    s.setFMUState(s.deserializeFMUState(data))
    from_bytes = run(s, 50 * STEP, 100)
    other = slave("b")
    other.setFMUState(other.deserializeFMUState(data))
    elsewhere = run(other, 50 * STEP, 100)
    assert np.max(np.abs(first[:, 0])) > 1e-4
    for replay in (again, from_bytes, elsewhere):
        assert replay.tobytes() == first.tobytes()
    with pytest.raises(Exception):                   # an FMI 2.0 state's magic: refused
        s.deserializeFMUState(b"CATMST04" + bytes(data[8:]))
    for x in (s, other):
        x.terminate()
        x.freeInstance()


# ------------------------------------------------------------------------------ table arrays
def table_slave(fmus, name, params, table=None, wave_table=""):
    """An initialised FMU3Slave of sea_state = 'table': the components from the arrays (table:
    frequency, amplitude, phase; size set in Configuration Mode) or from the file wave_table."""
    from fmpy.fmi3 import FMU3Slave  # noqa: PLC0415
    md = read_model_description(str(fmus["3"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU3Slave(guid=md.guid, unzipDirectory=str(fmus["u3"]),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    if table is not None:
        s.enterConfigurationMode()
        s.setUInt64([vr["wave_component_count"]], [len(table[0])])
        s.exitConfigurationMode()
        for key, values in zip(("frequency", "amplitude", "phase"), table):
            s.setFloat64([vr[f"wave_component_{key}"]], [float(x) for x in values])
    s.enterInitializationMode(startTime=0.0)
    s.setFloat64([vr[k] for k in params], list(params.values()))
    s.setString([vr["sea_state"], vr["radiation_model"], vr["wave_table"]],
                ["table", "memory", str(wave_table)])
    s.exitInitializationMode()
    return s, vr


def test_wave_component_arrays_are_the_same_sea_as_the_file_table(fmus, work):
    """sea_state = 'table': 40 components given as the arrays wave_component_frequency /
    _amplitude / _phase (size: the structural parameter wave_component_count, set in
    Configuration Mode through fmpy's FMU3Slave) and the same components written to a
    wave_table file (repr: exact round trip) give bit-identical outputs over 3 s, in fmpy; the
    first heave differs from a sea with one amplitude changed (the arrays are used)."""
    rng = np.random.default_rng(3)
    n = 40
    table = [np.sort(rng.uniform(3.5, 6.0, n)), rng.uniform(0.0, 2e-3, n),
             rng.uniform(0.0, 2 * math.pi, n)]
    path = work / "components.txt"
    path.write_text("# frequency amplitude phase\n" + "".join(
        f"{float(f)!r} {float(a)!r} {float(p)!r}\n" for f, a, p in zip(*table)))
    params = {"forward_speed": SPEED}
    obs = None
    runs = []
    changed = [table[0], table[1].copy(), table[2]]
    changed[1][n // 2] *= 2.0
    for kw in ({"table": table}, {"wave_table": path}, {"table": changed}):
        s, vr = table_slave(fmus, "t", params, **kw)
        obs = [vr[k] for k in OBSERVED]
        rows = []
        for k in range(300):
            s.doStep(k * STEP, STEP)
            rows.append(s.getFloat64(obs))
        s.terminate()
        s.freeInstance()
        runs.append(np.array(rows))
    arrays, from_file, other = runs
    assert np.max(np.abs(arrays[:, 0])) > 1e-4              # the hull moves
    assert arrays.tobytes() == from_file.tobytes()
    assert np.max(np.abs(other[:, 0] - arrays[:, 0])) > 1e-6


def test_wave_component_arrays_travel_with_the_fmu_state(fmus):
    """The arrays are part of the FMU state: a state of the 40-component table sea, serialized
    after 50 steps and deserialized into an instance configured with another table (2
    components), replays the first instance's next 100 steps bit for bit."""
    rng = np.random.default_rng(5)
    n = 40
    table = [np.sort(rng.uniform(3.5, 6.0, n)), rng.uniform(0.0, 2e-3, n),
             rng.uniform(0.0, 2 * math.pi, n)]
    a, vr = table_slave(fmus, "a", {"forward_speed": SPEED}, table=table)
    b, _ = table_slave(fmus, "b", {"forward_speed": SPEED},
                       table=[[4.0, 5.0], [0.01, 0.0], [0.0, 0.0]])
    obs = [vr[k] for k in OBSERVED]

    def run(s, t0, steps):
        rows = []
        for k in range(steps):
            s.doStep(t0 + k * STEP, STEP)
            rows.append(s.getFloat64(obs))
        return np.array(rows)

    run(a, 0.0, 50)
    data = a.serializeFMUState(a.getFMUState())
    first = run(a, 50 * STEP, 100)
    b.setFMUState(b.deserializeFMUState(data))
    assert b.getUInt64([vr["wave_component_count"]]) == [n]
    assert b.getFloat64([vr["wave_component_phase"]], nValues=n) == [float(x) for x in table[2]]
    assert run(b, 50 * STEP, 100).tobytes() == first.tobytes()
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def test_wave_component_arrays_out_of_range_refused_with_the_file_message(fmus, work, capsys):
    """A frequency outside the database range: refused at fmi3ExitInitializationMode with the
    file's message (the count and the listing of the elements outside), the arrays named where
    the file's message names the file; fmpy raises, no crash."""
    from fmpy.fmi1 import FMICallException  # noqa: PLC0415
    table = [[4.0, 400.0, 5.0], [0.001, 0.001, 0.001], [0.0, 0.0, 0.0]]
    path = work / "bad.txt"
    path.write_text("".join(f"{f!r} {a!r} {p!r}\n" for f, a, p in zip(*table)))
    messages = []
    for kw in ({"table": table}, {"wave_table": path}):
        capsys.readouterr()
        with pytest.raises(FMICallException):
            table_slave(fmus, "bad", {"forward_speed": SPEED}, **kw)
        messages.append(capsys.readouterr().out)
    arrays, from_file = messages
    assert "wave_component_frequency, _amplitude, _phase: 1 component(s) outside the " \
           "database range" in arrays and "element 2: 400 rad/s" in arrays
    assert f"wave_table = '{path}': 1 component(s) outside" in from_file
    assert "line 2: 400 rad/s" in from_file
    assert arrays.split("outside the")[1].split("element")[0] == \
        from_file.split("outside the")[1].split("line")[0]       # the same range, same words


def test_fmpy_simulate_fmu_takes_the_arrays_at_their_start_size(fmus, work):
    """fmpy's simulate_fmu (which sets start values without Configuration Mode) with one
    component as arrays of the start size 1 = the same component as a one-line file."""
    from fmpy import simulate_fmu  # noqa: PLC0415
    path = work / "one.txt"
    path.write_text("4.5 0.02 0.3\n")
    base = {"forward_speed": SPEED, "sea_state": "table", "radiation_model": "memory"}
    runs = []
    for extra in ({"wave_component_frequency": [4.5], "wave_component_amplitude": [0.02],
                   "wave_component_phase": [0.3]}, {"wave_table": str(path)}):
        res = simulate_fmu(str(fmus["3"]), stop_time=2.0, step_size=STEP, output_interval=STEP,
                           start_values={**base, **extra}, output=list(OBSERVED))
        runs.append(np.array([res[k] for k in OBSERVED]).T)
    assert np.max(np.abs(runs[0][:, 0])) > 1e-4
    assert runs[0].tobytes() == runs[1].tobytes()


# ------------------------------------------------------------------------------ hostile host
def test_hostile_host_gets_errors_not_crashes(fmus):
    """tests/fmu_probe_fmi3.py in a subprocess: NULL instance to every entry point, refused
    instantiations, calls out of the FMI 3.0 call sequence, unknown value references, arrays
    of the wrong size, NULL pointers, a string that is not UTF-8, FMU-state misuse (short
    buffers, changed bytes, a forged state with a valid CRC-32): each fmi3Error (3) with a
    message naming the problem, the process alive, the instance usable after."""
    md = read_model_description(str(fmus["3"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    res = subprocess.run([sys.executable, str(ROOT / "tests" / "fmu_probe_fmi3.py"),
                          str(fmus["u3"]), md.guid, str(vr["heave"]),
                          str(vr["wave_amplitude"]), str(vr["heave_force_parts"]),
                          str(vr["mode"])],
                         capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr[-3000:]
    out = json.loads(res.stdout)
    assert out["null_instance"] == [3] * 12
    assert out["instantiate"] == [True] * 7
    msgs = out["instantiate_messages"]
    assert "instanceName is NULL" in msgs[0] and "instantiationToken = '{wrong}'" in msgs[3]
    assert "eventModeUsed = true is not supported" in msgs[5]
    ok = [0, 0.01]
    assert out["sequence"] == [3, 3, 0, 3, 0, 3, ok, 0, 3, 0, 0, 0, ok, 3, [3, 0.01]]
    text = " | ".join(out["sequence_messages"])
    for what in ("fmi3DoStep is not allowed in Instantiated",
                 "fmi3EnterInitializationMode is not allowed in Initialization Mode",
                 "fmi3ExitInitializationMode is not allowed in Step Mode",
                 "fmi3DoStep is not allowed in Terminated",
                 "eventHandlingNeeded is NULL", "currentCommunicationPoint = 0.5 differs"):
        assert what in text, what
    assert out["values"][:8] == [3] * 8 and out["values"][8][0] == 0 and out["values"][9] == 3
    assert out["values"][8][1][0] == pytest.approx(0.01)    # time, then heave
    text = " | ".join(out["values_messages"])
    for what in ("value reference 4242 is not a Float64 variable",
                 "nValues = 2 but the 1 value reference(s) hold 1 value(s)",
                 "valueReferences or values is NULL", "time (value reference 999999) is the "
                 "independent variable and cannot be set", "no Int8 variable",
                 "value reference 29 is not an Int32 variable", "is not valid UTF-8"):
        assert what in text, what
    assert out["arrays"] == [0, 3, 3, 3, 0, 3]      # [array, heave]: 6 values; 1 array: 5
    assert "nValues = 2 but the 2 value reference(s) hold 6 value(s)" in text
    assert "nValues = 1 but the 1 value reference(s) hold 5 value(s)" in text
    assert "nValues = 8 but the 1 value reference(s) hold 5 value(s)" in text
    assert ("heave_force_parts (value reference 1000000) is an output array and cannot be "
            "set") in text
    assert "fmi2" not in " ".join(out["sequence_messages"] + out["values_messages"])
    assert out["state"] == [3, 3, 0, 0, 3, 0, 3, 3, 3, 3, 0, 0, [0, 0.02], 0, [0, 0.02]]
    text = " | ".join(out["state_messages"])
    assert "stored value of 'wave_amplitude' is invalid" in text   # a forged state, valid CRC
    assert "the buffer has" in text and "checksum (CRC-32)" in text and "bad header" in text
    # the wave-component arrays (tests/fmu_probe_fmi3.py table_arrays, in its order)
    assert out["table"] == [3, 0, 3, 3, 3, 0, [0, 3], 0, 3, [0, 3], 3, 3, 3, 0, 0, 0, 0, 3,
                            0, [0, 1], 0, 0, 0, 0, 0, 0, 0, 0, 0, 3, 3]
    text = " | ".join(out["table_messages"])
    for what in ("wave_component_count is a structural parameter: it can be set in "
                 "Configuration Mode only", "wave_component_count = 0 is outside the allowed "
                 "range [1, 5000]", "wave_component_count = 5001 is outside",
                 "fmi3SetFloat64 is not allowed in Configuration Mode",
                 "fmi3ExitConfigurationMode is not allowed in Instantiated",
                 "nValues = 2 but the 1 value reference(s) hold 3 value(s)",
                 "value reference 29 is not a UInt64 variable",
                 "ModelError: wave_component_frequency, _amplitude, _phase: values must be "
                 "finite and amplitudes >= 0",
                 "wave_component_frequency is a fixed parameter and cannot be changed after "
                 "initialisation", "fmi3EnterConfigurationMode is not allowed in Step Mode"):
        assert what in text, what


# ------------------------------------------------------------------------------ sources, memory
def test_shipped_sources_rebuild_clean_under_sanitizers(fmus, work):
    """sources/ of the FMI 3.0 FMU is self-contained: the command of sources/BUILD.txt, with
    AddressSanitizer + UndefinedBehaviorSanitizer, builds a library with which the C host
    (fmu_tools/c_host/fmi3_win_host.c) runs the irregular case with state replay, and the
    hostile-host probe gives the shipped library's answers - no sanitizer report in either."""
    src = fmus["u3"] / "sources"
    cmd = " ".join(line.strip().rstrip("\\").strip() for line in
                   (src / "BUILD.txt").read_text().split("\n\n")[1].splitlines())
    assert cmd.startswith("cc -std=c99") and "fmi3/fmi3Functions.c" in cmd
    san = ["-fsanitize=address,undefined", "-fno-sanitize-recover=undefined",
           "-fno-omit-frame-pointer", "-g", "-O1"]
    asan = work / "asan3"
    if asan.exists():
        shutil.rmtree(asan)
    shutil.copytree(fmus["u3"], asan)
    lib = asan / "binaries" / "x86_64-linux" / "CatamaranMotionsNative3.so"
    words = cmd.split()
    words[words.index("-o") + 1] = str(lib)
    subprocess.run(["gcc", *san, *words[1:]], cwd=src, check=True, capture_output=True)
    host = work / "asan_host3"
    subprocess.run(["gcc", "-std=c99", *san, "-D_POSIX_C_SOURCE=200112L", "-I",
                    str(ROOT / "native" / "fmi3"),
                    str(ROOT / "fmu_tools" / "c_host" / "fmi3_win_host.c"), "-o", str(host),
                    "-ldl"], check=True, capture_output=True)
    md = read_model_description(str(fmus["3"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    args = [f"{'s:' if isinstance(v, str) else 'i:' if isinstance(v, int) else ''}{vr[k]}="
            f"{v if isinstance(v, (str, int)) else repr(v)}" for k, v in CASES["irregular"].items()]
    res = subprocess.run([str(host), str(lib), str(asan / "resources") + "/", md.guid, "80",
                          "0.01", *args, "--", str(vr["heave"]), str(vr["pitch"])],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and res.stdout.strip().endswith("REPLAY OK"), res.stderr[-3000:]
    assert "runtime error" not in res.stderr and "Sanitizer" not in res.stderr
    preload = ":".join(subprocess.run(["gcc", f"-print-file-name={n}"], capture_output=True,
                                      text=True, check=True).stdout.strip()
                       for n in ("libasan.so", "libubsan.so"))
    env = dict(os.environ, LD_PRELOAD=preload, ASAN_OPTIONS="detect_leaks=0")
    probe = [sys.executable, str(ROOT / "tests" / "fmu_probe_fmi3.py"), None, md.guid,
             str(vr["heave"]), str(vr["wave_amplitude"]), str(vr["heave_force_parts"]),
             str(vr["mode"])]
    runs = []
    for folder, e in ((asan, env), (fmus["u3"], None)):
        probe[2] = str(folder)
        runs.append(subprocess.run(probe, env=e, capture_output=True, text=True, timeout=300))
    assert runs[0].returncode == 0, runs[0].stderr[-3000:]
    assert "runtime error" not in runs[0].stderr and "Sanitizer" not in runs[0].stderr
    assert json.loads(runs[0].stdout) == json.loads(runs[1].stdout)


# ------------------------------------------------------------------------------ win64 (wine)
def _wine():
    return shutil.which("wine64") or shutil.which("wine") or next(
        (p for p in ("/usr/lib/wine/wine64",) if os.path.isfile(p)), None)


@pytest.mark.parametrize("case", list(CASES))
def test_win64_dll_under_wine_same_outputs_as_linux(fmus, work, case):
    """fmu_tools/c_host/fmi3_win_host.c, built for Windows, runs the win64 DLL under wine
    (120 steps, state serialized and replayed): the outputs are the linux64 library's, run by
    the same host built for Linux, to 1e-12 (msvcrt's libm: 0 regular, 2e-15 irregular
    measured), and the replay is bitwise identical on both."""
    dll = fmus["u3"] / "binaries" / "x86_64-windows" / "CatamaranMotionsNative3.dll"
    wine = _wine()
    if not dll.is_file() or wine is None:
        pytest.skip("win64 DLL not exercised: needs x86_64-w64-mingw32-gcc and wine")
    src = str(ROOT / "fmu_tools" / "c_host" / "fmi3_win_host.c")
    inc = ["-I", str(ROOT / "native" / "fmi3")]
    exe, lin = work / "fmi3_host.exe", work / "fmi3_host"
    subprocess.run([native.MINGW_CC, "-std=c99", "-O1", *inc, src, "-o", str(exe)], check=True,
                   capture_output=True)
    subprocess.run(["gcc", "-std=c99", "-O1", "-D_POSIX_C_SOURCE=200112L", *inc, src, "-o",
                    str(lin), "-ldl"], check=True, capture_output=True)
    md = read_model_description(str(fmus["3"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}

    def arg(k, v):
        kind = "s:" if isinstance(v, str) else "i:" if isinstance(v, int) else ""
        return f"{kind}{vr[k]}={v if kind else repr(v)}"
    tail = ["120", "0.01", *[arg(k, v) for k, v in CASES[case].items()], "--",
            *[str(vr[k]) for k in OBSERVED]]
    prefix = shared_builds.wine_prefix(wine) or work / "wineprefix"   # made once per session
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(prefix))
    win = subprocess.run([wine, str(exe), "binaries\\x86_64-windows\\CatamaranMotionsNative3.dll",
                          "Z:" + str(fmus["u3"] / "resources") + "\\", md.guid, *tail],
                         cwd=fmus["u3"], env=env, capture_output=True, text=True, timeout=300)
    here = subprocess.run([str(lin), str(dll.parents[1] / "x86_64-linux"
                                         / "CatamaranMotionsNative3.so"),
                           str(fmus["u3"] / "resources") + "/", md.guid, *tail],
                          capture_output=True, text=True, timeout=300)
    for res in (win, here):
        assert res.returncode == 0, res.stdout[-1000:] + res.stderr[-1000:]
        assert res.stdout.strip().splitlines()[-1] == "REPLAY OK"
    rows = [np.array([[float(x) for x in line.split()] for line in r.stdout.splitlines()[:-1]])
            for r in (win, here)]
    err = relative_error(rows[0], rows[1])
    print(f"\nwin64 (wine) vs linux64 FMI 3.0 ({case}): {err:.3g}")
    assert rows[0].shape == (120, len(OBSERVED)) and err <= RTOL


# ------------------------------------------------------------------------------ cross-check
XC_CASE = dict(cross_check.CASE, stop=2.0)    # the packaged case, shortened for the test


@pytest.fixture(scope="module")
def xc_repo(fmus, work):
    """The cross-check folders of the three FMUs (the pythonfmu FMU built here too) for a 2 s
    case: both sides, fmus/ and results/."""
    py = shared_builds.fmu(BUILD.build_catamaran_fmu, work / "dist", work / "small.nc")
    out = work / "xc"
    folders = cross_check.write_packages([py, fmus["2"], fmus["3"]], out, case=XC_CASE,
                                         database_note="the small test database", log=None)
    return out, folders


def test_cross_check_packages_validate_with_fmpy(xc_repo):
    """fmpy's validate_vendor_repo finds no problem (its FMI 1.0/2.0 folders), nor do
    validate_test_fmu and validate_cross_check_result on every folder, FMI 3.0 included (sizes:
    FMU <= 10 MB, other files <= 1 MB); the layout is the rules' (fmus/<fmi>/cs/<platform>/
    <tool>/<version>/<model>/ and results/.../FMPy/<version>/<tool>/<version>/<model>/); the
    pythonfmu FMU is packaged for linux64 only, the native ones for each of their binaries."""
    from fmpy.cross_check.validate_vendor_repo import validate_repo  # noqa: PLC0415
    out, folders = xc_repo
    version = cross_check.tool_version()
    rel = sorted(str(d.relative_to(out)) for d in folders["fmus"])
    assert rel == sorted(f"fmus/{v}/cs/{p}/{cross_check.TOOL_NAME}/{version}/{m}" for v, p, m in (
        ("2.0", "linux64", "CatamaranMotions"), ("2.0", "linux64", "CatamaranMotionsNative"),
        ("2.0", "win64", "CatamaranMotionsNative"), ("3.0", "linux64", "CatamaranMotionsNative3"),
        ("3.0", "win64", "CatamaranMotionsNative3")))
    for d in folders["fmus"]:
        m = d.name
        assert {f.name for f in d.iterdir()} == {f"{m}.fmu", f"{m}_ref.csv", f"{m}_in.csv",
                                                 f"{m}_ref.opt", "ReadMe.txt"}
    assert len(folders["results"]) == 3 and all((d / "passed").is_file()
                                                for d in folders["results"])
    assert validate_repo(str(out)) == (5, 3, [])
    assert cross_check.validate(out) == []


def test_cross_check_references_agree_between_the_fmus(xc_repo):
    """The three references are one physics: the FMI 3.0 FMU's _ref.csv is the FMI 2.0 native
    FMU's bit for bit, the pythonfmu FMU's agrees to 1e-9 (tests/test_native_fmu.py RTOL);
    fmpy's imported _out.csv equals its _ref.csv; the rows run from StartTime to StopTime."""
    from fmpy.cross_check.validate_vendor_repo import read_csv  # noqa: PLC0415
    out, folders = xc_repo
    ref = {d.name: read_csv(str(d / f"{d.name}_ref.csv")) for d in folders["fmus"]
           if d.parents[2].name == "linux64"}
    a, b, c = (ref[k] for k in ("CatamaranMotionsNative3", "CatamaranMotionsNative",
                                "CatamaranMotions"))
    assert a["time"][0] == 0.0 and a["time"][-1] == pytest.approx(XC_CASE["stop"])
    assert a.tobytes() == b.tobytes()
    for name in cross_check.OUTPUTS:
        assert relative_error(b[name], c[name]) <= 1e-9, name
    assert np.max(np.abs(a["heave"])) > 1e-4
    for d in folders["results"]:
        got = read_csv(str(d / f"{d.name}_out.csv"))
        assert got.tobytes() == ref[d.name].tobytes()


def test_cross_check_import_fails_on_a_wrong_reference_and_refuses_big_fmus(xc_repo, work):
    """The importing side can fail: with a _ref.csv whose heave is the FMU's shifted by its
    range (max - min; fmpy's band is 10 % of the range), fmpy's validate_result rejects the
    result ('failed', naming heave, no 'passed'); and an FMU over the rules' 10 MB is refused
    with a message saying so."""
    out, folders = xc_repo
    src = next(d for d in folders["fmus"] if d.name == "CatamaranMotionsNative3"
               and d.parents[2].name == "linux64")
    bad = work / "xc_bad" / src.relative_to(out)
    shutil.copytree(src, bad)
    ref = (bad / f"{bad.name}_ref.csv").read_text().splitlines()
    names = [n.strip('"') for n in ref[0].split(",")]
    j = names.index("heave")
    rows = [r.split(",") for r in ref[1:]]
    heave = [float(r[j]) for r in rows]
    for r in rows:
        r[j] = repr(float(r[j]) + max(heave) - min(heave))
    (bad / f"{bad.name}_ref.csv").write_text("\n".join([ref[0], *(",".join(r) for r in rows)])
                                             + "\n")
    res = cross_check.import_with_fmpy(bad, work / "xc_bad")
    assert not (res / "passed").exists() and "heave" in (res / "failed").read_text()
    big = work / "big" / "CatamaranMotionsNative3.fmu"
    big.parent.mkdir(exist_ok=True)
    shutil.copyfile(src / f"{src.name}.fmu", big)
    with zipfile.ZipFile(big, "a", compression=zipfile.ZIP_STORED) as zf:
        zf.writestr("resources/padding.bin", os.urandom(10_000_001))
    with pytest.raises(ValueError, match="the cross-check rules allow 10 MB"):
        cross_check.package(big, work / "xc_big", case=XC_CASE, log=None)


def test_build_cross_check_writes_valid_packages_and_says_which_database(fmus, work,
                                                                         monkeypatch, capsys):
    """build.py --cross-check's packaging step (write_cross_check) on the native FMUs built
    here (the builders replaced by the fixture's FMUs; the pythonfmu FMU is left out to keep
    the test short): exit status 0, fmpy's validation clean, and each ReadMe.txt names the
    database's grid."""
    monkeypatch.setattr(BUILD, "build_catamaran_fmu", lambda *a, **k: None)
    monkeypatch.setattr(BUILD, "build_native_fmu", lambda *a, **k: fmus["2"])
    monkeypatch.setattr(BUILD, "build_native_fmu3", lambda *a, **k: fmus["3"])
    out = work / "xc_build"
    assert BUILD.write_cross_check(work / "small.nc", out, None, 0.0) == 0
    assert "0 problem(s) (fmpy.cross_check)" in capsys.readouterr().out
    readmes = sorted(out.glob("fmus/*/cs/*/*/*/*/ReadMe.txt"))
    assert len(readmes) == 4                          # 2 FMUs x (linux64, win64)
    for r in readmes:
        text = " ".join(r.read_text().split())
        assert "11 stations, 6 draughts, 12 encounter frequencies, 8 wave numbers" in text
        assert "its irregular-sea tails off" in text
    assert cross_check.validate(out) == []
