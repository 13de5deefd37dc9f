"""The native FMU (CatamaranMotionsNative, C99 kernel in native/) against the pythonfmu FMU.

Both are built from the same small Wigley-catamaran database (as tests/test_fmu.py) and driven
through the same matrix with fmpy's FMU2Slave: modes, speeds (incl. a change mid-run),
amplitudes up to clamping of the database, external forces, tunable-parameter changes, FMU
state save/restore and serialization.  The pythonfmu FMU (the Python model) is the reference.
Also: shared-library dependencies (readelf / objdump), the modelDescription (same variables,
fmpy validation), the error messages, fmuCheck in a clean environment, libcosim, wine.
"""
from __future__ import annotations

import dataclasses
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

from fmpy import read_model_description  # noqa: E402

from fmu_src.catamaran_slave import INTEGER_OUTPUTS, REAL_OUTPUTS, VARIABLES  # noqa: E402
from fmu_tools import hosts, model_description as mdtools, native  # noqa: E402
from test_fmu import BUILD  # noqa: E402  (build.py loaded by path)
import shared_builds  # noqa: E402  (FMUs built once per session)
from test_fmu_infrastructure import Logged, fmucheck_path, open_slave, status_of  # noqa: E402

RTOL = 1e-9      # required agreement of the two FMUs (max |difference| / max |reference|)
#: the load outputs (issue 20: native/loads.c, the twin of fmu_src/time_domain_loads.py) agree
#: closer: 1e-12 of the run's max |value| (max |M| for the bending moments)
from fmu_src.time_domain_loads import LOAD_OUTPUTS, WET_DECK_OUTPUTS  # noqa: E402
LOAD_RTOL = 1e-12
#: REAL_OUTPUTS has no wet_deck_clearance_* (the small Wigley hull of these tests has no
#: wet-deck: fmu_src.catamaran_slave.hull_variables; test_wet_deck_clearances_and_loads_same_as_
#: pythonfmu builds a pair with one); a database without a weight curve (the synthetic transom
#: hull) has no load outputs either: drive() reads the outputs an FMU has, 0 for the others


# ------------------------------------------------------------------------------ fixtures
@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("native_fmu")


@pytest.fixture(scope="module")
def database(work):
    from synthetic_database import write_small_wigley_database  # noqa: PLC0415
    return write_small_wigley_database(work / "small.nc")


def both_fmus(database, out: Path, platforms=None) -> dict:
    """Both FMUs built by build.py from one database, and their unzipped folders."""
    native.check_ported(VARIABLES)      # a variable not ported to native/: fail, saying which
    py = shared_builds.fmu(BUILD.build_catamaran_fmu, out, database)
    nat = shared_builds.fmu(BUILD.build_native_fmu, out, database, platforms=platforms)
    return {"python": py, "native": nat,
            "unzipped": {"python": hosts.extract_fmu(py, out / "u_py"),
                         "native": hosts.extract_fmu(nat, out / "u_native")}}


@pytest.fixture(scope="module")
def fmus(database, work):
    return both_fmus(database, work / "dist")


@pytest.fixture(scope="module")
def transom_fmus(work):
    """Both FMUs of the synthetic transom-stern hull (tests/synthetic_database.py): the end
    terms [f]_L of eqs. (6)-(20) are non-zero, the database starts above d = 0 (a dry level is
    prepended) and has 18 draught levels."""
    from synthetic_database import write_synthetic_database  # noqa: PLC0415
    return both_fmus(write_synthetic_database(work / "transom.nc", transom=True),
                     work / "transom", platforms=["linux64"])


@pytest.fixture(scope="module")
def speed():
    return 0.226 * math.sqrt(9.81 * 3.0)


# ------------------------------------------------------------------------------ driver
def drive(fmus, which, params, n, dt=0.01, events=None, log=None, start_time=0.0,
          outputs=None):
    """Outputs (Real ``outputs``, default REAL_OUTPUTS, 0 for those the FMU does not have, then
    Integer) after each of n steps; ``events`` {step: [(what, value)]}
    applied before that step: ('real', {name: value}), ('save', None), ('restore', None),
    ('serialize', None) = serialize the saved state and restore from the bytes."""
    s = open_slave(fmus[which], fmus["unzipped"][which], f"{which}_inst", log=log, init=False)
    s.setupExperiment(startTime=start_time)
    s.enterInitializationMode()
    hosts.set_values(s, s.vr, params)
    s.exitInitializationMode()
    names = outputs or REAL_OUTPUTS
    present = [j for j, k in enumerate(names) if k in s.vr]
    real_vr = [s.vr[names[j]] for j in present]
    int_vr = [s.vr[k] for k in INTEGER_OUTPUTS]
    rows, t, saved = [], start_time, None

    def row():
        r = np.zeros(len(names))
        r[present] = s.getReal(real_vr)
        return list(r) + [float(v) for v in s.getInteger(int_vr)]

    rows.append(row())
    for k in range(n):
        for what, value in (events or {}).get(k, []):
            if what == "real":
                for name, v in value.items():
                    s.setReal([s.vr[name]], [v])
            elif what == "save":
                saved = (s.getFMUstate(), t)
            elif what == "restore":
                s.setFMUstate(saved[0])
                t = saved[1]
            elif what == "serialize":
                data = s.serializeFMUstate(saved[0])
                state = s.deSerializeFMUstate(data)
                s.setFMUstate(state)
                s.freeFMUstate(state)
                t = saved[1]
        s.doStep(t, dt)
        t += dt
        rows.append(row())
    if saved is not None:
        s.freeFMUstate(saved[0])
    s.terminate()
    s.freeInstance()
    return np.array(rows)


def relative_difference(native_rows, python_rows, names=REAL_OUTPUTS + INTEGER_OUTPUTS):
    """Per output: max |native - python| / max |python| over the run (0/0 = 0)."""
    out = {}
    for j, name in enumerate(names):
        ref = python_rows[:, j]
        diff = np.max(np.abs(native_rows[:, j] - ref))
        scale = np.max(np.abs(ref))
        out[name] = 0.0 if diff == 0.0 else (diff / scale if scale > 0 else math.inf)
    return out


def assert_agree(fmus, params, n, dt=0.01, events=None, start_time=0.0, outputs=None):
    names = outputs or REAL_OUTPUTS
    nat = drive(fmus, "native", params, n, dt, events, start_time=start_time, outputs=names)
    py = drive(fmus, "python", params, n, dt, events, start_time=start_time, outputs=names)
    assert np.all(np.isfinite(nat))
    err = relative_difference(nat, py, tuple(names) + INTEGER_OUTPUTS)
    worst = max(err, key=err.get)
    print(f"\nworst relative difference native vs pythonfmu: {err[worst]:.3g} ({worst})")
    assert err[worst] <= RTOL, {k: v for k, v in err.items() if v > RTOL}
    loads = {k: err[k] for k in LOAD_OUTPUTS if k in err}
    if loads:
        print(f"loads: worst {max(loads.values()):.3g} ({max(loads, key=loads.get)})")
    assert all(v <= LOAD_RTOL for v in loads.values()), loads
    for name in INTEGER_OUTPUTS:                       # clamp counters: exactly equal
        j = len(names) + INTEGER_OUTPUTS.index(name)
        assert np.array_equal(nat[:, j], py[:, j]), name
    return nat, py


def test_native_variables_are_those_the_c_code_reads():
    """fmu_tools.native.NATIVE_VARIABLES (checked at build time against the FMU's VARIABLES) is
    exactly the set of VR_<name> that native/catamaran_fmu.c uses."""
    import re  # noqa: PLC0415
    used = set(re.findall(r"VR_([a-z0-9_]+)", (ROOT / "native" / "catamaran_fmu.c").read_text()))
    assert used == native.NATIVE_VARIABLES


def test_a_variable_not_ported_stops_the_native_build(database, work):
    from fmu_src.fmi_slave import FmuVariable  # noqa: PLC0415
    extra = VARIABLES + (FmuVariable("new_option", "parameter", "fixed", "not ported",
                                     type="String", start="a", choices=("a", "b")),)
    with pytest.raises(native.NativePortMissing, match="new_option"):
        native.check_ported(extra)
    mode = next(v for v in VARIABLES if v.name == "mode")
    other = tuple(dataclasses.replace(v, choices=v.choices + ("fully_nonlinear",))
                  if v is mode else v for v in VARIABLES)
    with pytest.raises(native.NativePortMissing, match="mode = 'fully_nonlinear'"):
        native.check_ported(other)
    native.check_ported(VARIABLES)                      # the current table: all ported


def test_kernel_outputs_are_those_of_the_python_model():
    """The O_* enumeration of native/model.h lists model.py's OUTPUT_NAMES in order (the
    generated variables.h maps every FMU output to its index there)."""
    import re  # noqa: PLC0415
    from fmu_src.model import OUTPUT_NAMES  # noqa: PLC0415
    header = (ROOT / "native" / "model.h").read_text()
    block = header[header.index("enum { O_TIME"):]
    block = block[:block.index("N_OUTPUTS")]
    assert tuple(n.lower() for n in re.findall(r"O_([A-Z0-9_]+)", block)) == OUTPUT_NAMES


# ------------------------------------------------------------------------------ binaries
def test_linux64_library_needs_only_libc_and_libm(fmus):
    lib = fmus["unzipped"]["native"] / "binaries" / "linux64" / "CatamaranMotionsNative.so"
    out = subprocess.run(["readelf", "-d", str(lib)], capture_output=True, text=True,
                         check=True).stdout
    needed = sorted(line.split("[")[1].split("]")[0] for line in out.splitlines()
                    if "(NEEDED)" in line)
    assert needed == ["libc.so.6", "libm.so.6"], needed


def test_win64_dll_imports_only_windows_system_dlls(fmus):
    dll = fmus["unzipped"]["native"] / "binaries" / "win64" / "CatamaranMotionsNative.dll"
    objdump = shutil.which("x86_64-w64-mingw32-objdump")
    if not dll.is_file() or objdump is None:
        pytest.skip("no win64 binary: x86_64-w64-mingw32-gcc not installed (Debian package "
                    "gcc-mingw-w64-x86-64)")
    out = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True,
                         check=True).stdout
    dlls = sorted(line.split(":", 1)[1].strip().lower() for line in out.splitlines()
                  if "DLL Name:" in line)
    assert dlls == ["kernel32.dll", "msvcrt.dll"], dlls
    exports = out[out.find("[Ordinal/Name Pointer] Table"):]
    for name in ("fmi2Instantiate", "fmi2DoStep", "fmi2SerializeFMUstate"):
        assert name in exports


def test_shipped_sources_build_a_working_library(fmus, work):
    """sources/ of the FMU is self-contained: the command of sources/BUILD.txt builds a library
    whose fmi2GetVersion answers (no header from outside the FMU)."""
    import ctypes  # noqa: PLC0415
    import zipfile  # noqa: PLC0415
    src = work / "shipped_sources"
    with zipfile.ZipFile(fmus["native"]) as zf:
        zf.extractall(src, [n for n in zf.namelist() if n.startswith("sources/")])
    src = src / "sources"
    assert "cc -std=c99" in (src / "BUILD.txt").read_text()
    lib = src / "rebuilt.so"
    subprocess.run(["gcc", "-std=c99", "-O2", "-shared", "-fPIC", "-I.", "-Ifmi2",
                    *native.SOURCES, "-o", str(lib), "-lm"],
                   cwd=src, check=True, capture_output=True)
    get_version = ctypes.CDLL(str(lib)).fmi2GetVersion
    get_version.restype = ctypes.c_char_p
    assert get_version() == b"2.0"


ERROR_PATHS_SCRIPT = """
import sys
from test_fmu_infrastructure import Logged, open_slave, status_of
fmu, unzipped, speed = sys.argv[1], sys.argv[2], float(sys.argv[3])
log = Logged()
for name, value in (("wave_amplitude", -1.0), ("wave_frequency", 30.0), ("sinkage", 0.5),
                    ("trim", float("nan")), ("mode", "cubic")):
    s = open_slave(fmu, unzipped, "bad", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    status_of(s.setString if isinstance(value, str) else s.setReal, [s.vr[name]], [value])
    status_of(s.exitInitializationMode)
    status_of(s.doStep, 0.0, 0.01)
    s.freeInstance()
s = open_slave(fmu, unzipped, "late", log=log, params={"forward_speed": speed})
s.doStep(0.0, 0.01)
saved = s.getFMUstate()
for name, value in (("wave_frequency", 30.0), ("forward_speed", 40.0), ("heave", 1.0),
                    ("sinkage", 0.1), ("heave_force_external", float("inf"))):
    status_of(s.setReal, [s.vr[name]], [value])
    s.setFMUstate(saved)
s.setReal([s.vr["forward_speed"]], [0.5 * speed])
s.doStep(0.01, 0.01)
s.setReal([s.vr["heave_force_external"]], [1e308])
status_of(s.doStep, 0.02, 0.5)
s.setFMUstate(saved)
s.doStep(0.01, 0.01)
state = s.deSerializeFMUstate(s.serializeFMUstate(saved))
s.setFMUstate(state)
s.reset()
s.freeFMUstate(saved)
s.freeFMUstate(state)
s.freeInstance()
s = open_slave(fmu, unzipped, "sea", log=log, init=False)     # the sea kernel (radiation_memory.c)
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.setString([s.vr["sea_state"], s.vr["radiation_model"]], ["jonswap", "memory"])
s.setReal([s.vr["significant_wave_height"], s.vr["peak_period"]], [0.08, 1.4])
s.setInteger([s.vr["wave_components"]], [40])
s.exitInitializationMode()
saved = s.getFMUstate()
for k in range(10):
    s.doStep(0.01 * k, 0.01)
s.setReal([s.vr["forward_speed"]], [speed])
s.doStep(0.1, 0.01)
s.setReal([s.vr["forward_speed"]], [40.0])
status_of(s.doStep, 0.11, 0.01)                       # refused speed: rolled back
state = s.deSerializeFMUstate(s.serializeFMUstate(saved))
s.setFMUstate(state)
s.freeFMUstate(saved)
s.freeFMUstate(state)
s.freeInstance()
s = open_slave(fmu, unzipped, "table", log=log, init=False)
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.setString([s.vr["sea_state"], s.vr["radiation_model"], s.vr["wave_table"]],
            ["table", "memory", "/nonexistent"])
status_of(s.exitInitializationMode)
s.freeInstance()
for mode in ("linear", "quasi_nonlinear"):     # the viscous drag (viscous.c), validity = error
    s = open_slave(fmu, unzipped, "viscous", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setString([s.vr["mode"]], [mode])
    s.setString([s.vr["viscous_damping"]], ["on"])
    s.setString([s.vr["validity"]], ["error"])
    s.setBoolean([s.vr["start_from_linear"]], [True])
    s.setReal([s.vr["forward_speed"]], [speed])
    s.exitInitializationMode()
    saved = s.getFMUstate()
    for k in range(20):
        s.setReal([s.vr["wave_amplitude"]], [0.02 + 0.001 * k])
        s.doStep(0.01 * k, 0.01)
    s.setReal([s.vr["wave_amplitude"]], [0.2])         # steeper than breaking: fmi2Error
    status_of(s.doStep, 0.2, 0.01)
    s.setFMUstate(saved)
    s.freeFMUstate(saved)
    s.freeInstance()
print("DONE", len(log.errors()))
"""


def _host_args(fmus, unzipped, n, params, outputs, uri_prefix="file://"):
    """Arguments of fmu_tools/c_host/fmi2_win_host.c after the library path."""
    md = read_model_description(str(fmus["native"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    def arg(k, v):
        kind = "s:" if isinstance(v, str) else "i:" if isinstance(v, int) else ""
        return f"{kind}{vr[k]}={v if kind else repr(v)}"
    return ([uri_prefix + str(unzipped / "resources"), md.guid, str(n), "0.01"]
            + [arg(k, v) for k, v in params.items()] + ["--"]
            + [str(vr[k]) for k in outputs])


def test_memory_clean_under_sanitizers_and_valgrind(fmus, work, speed):
    """The C host (fmu_tools/c_host/fmi2_win_host.c, built for Linux) runs instantiate, 80
    steps with clamped sections, state get/serialize/deserialize/set, replay, free: no error of
    AddressSanitizer + UndefinedBehaviorSanitizer (library rebuilt from the shipped sources),
    and none of valgrind memcheck on the shipped library (definite and indirect leaks count)."""
    from fmu_tools.shim import fmi_headers_dir  # noqa: PLC0415
    unz = fmus["unzipped"]["native"]
    san = ["-fsanitize=address,undefined", "-fno-sanitize-recover=undefined",
           "-fno-omit-frame-pointer", "-g", "-O1"]
    lib = work / "asan_lib.so"
    subprocess.run(["gcc", "-std=c99", *san, "-shared", "-fPIC", "-I.", "-Ifmi2",
                    *native.SOURCES, "-o", str(lib), "-lm"],
                   cwd=unz / "sources", check=True, capture_output=True)
    host_src = str(ROOT / "fmu_tools" / "c_host" / "fmi2_win_host.c")
    inc = ["-I", str(fmi_headers_dir()), "-D_POSIX_C_SOURCE=200112L"]
    subprocess.run(["gcc", "-std=c99", *san, *inc, host_src, "-o", str(work / "asan_host"),
                    "-ldl"], check=True, capture_output=True)
    args = _host_args(fmus, unz, 80, {"forward_speed": speed, "wave_frequency": 6.0,
                                      "wave_amplitude": 0.1}, ["heave", "pitch"])
    res = subprocess.run([str(work / "asan_host"), str(lib), *args], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.strip().endswith("REPLAY OK"), res.stderr[-3000:]
    assert "runtime error" not in res.stderr and "Sanitizer" not in res.stderr, res.stderr[-3000:]
    # the error paths (bad parameters, rejected values, divergence and rollback, restore,
    # reset) with the sanitized library inside a Python host: fmpy with libasan preloaded
    asan_fmu = work / "asan_fmu"
    if asan_fmu.exists():
        shutil.rmtree(asan_fmu)
    shutil.copytree(unz, asan_fmu)
    shutil.copyfile(lib, asan_fmu / "binaries" / "linux64" / "CatamaranMotionsNative.so")
    preload = ":".join(subprocess.run(["gcc", f"-print-file-name={n}"], capture_output=True,
                                      text=True, check=True).stdout.strip()
                       for n in ("libasan.so", "libubsan.so"))
    env = dict(os.environ, LD_PRELOAD=preload, ASAN_OPTIONS="detect_leaks=0",
               PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "tests")]))
    res = subprocess.run([sys.executable, "-c", ERROR_PATHS_SCRIPT, str(fmus["native"]),
                          str(asan_fmu), repr(speed)], env=env, capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0 and "DONE" in res.stdout, res.stderr[-3000:]
    assert "Sanitizer" not in res.stderr and "runtime error" not in res.stderr, res.stderr[-3000:]
    if shutil.which("valgrind") is None:
        pytest.skip("valgrind not installed (ASan + UBSan part passed)")
    subprocess.run(["gcc", "-std=c99", *inc, host_src, "-o", str(work / "plain_host"), "-ldl"],
                   check=True, capture_output=True)
    so = unz / "binaries" / "linux64" / "CatamaranMotionsNative.so"
    res = subprocess.run(["valgrind", "--error-exitcode=9", "--leak-check=full",
                          "--errors-for-leak-kinds=definite,indirect", "-q",
                          str(work / "plain_host"), str(so), *args[:2], "20", *args[3:]],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]


def test_instances_in_parallel_threads(fmus, speed):
    """No global state: two instances stepped at the same time from two threads (ctypes
    releases the GIL during the FMI calls) give the results of the sequential runs."""
    import threading  # noqa: PLC0415
    cases = [{"wave_amplitude": 0.03, "wave_frequency": 6.0, "forward_speed": speed},
             {"wave_amplitude": 0.05, "wave_frequency": 4.5, "mode": "linear"}]
    alone = [drive(fmus, "native", p, 300) for p in cases]
    results = [None, None]

    def work(i):
        results[i] = drive(fmus, "native", cases[i], 300)
    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, ref in zip(results, alone):
        assert np.array_equal(got, ref)


# ------------------------------------------------------------------------------ modelDescription
def test_model_description_valid_and_same_variables_as_pythonfmu(fmus):
    assert mdtools.validate_fmu(fmus["native"]) == []              # fmpy + FMI 2.0 XSD
    a = read_model_description(str(fmus["python"]))
    b = read_model_description(str(fmus["native"]))
    assert b.coSimulation.canGetAndSetFMUstate and b.coSimulation.canSerializeFMUstate
    assert not b.coSimulation.canBeInstantiatedOnlyOncePerProcess
    assert not b.coSimulation.needsExecutionTool

    def key(v):
        return (v.name, v.valueReference, v.type, v.causality, v.variability, v.initial,
                v.start, v.min, v.max, v.unit, v.displayUnit, v.description)
    # the native FMU is the pythonfmu FMU minus NOT_YET_NATIVE, every attribute identical
    # (value references included, so a host's bindings carry over)
    subset = [v for v in a.modelVariables if v.name not in native.NOT_YET_NATIVE]
    assert len(subset) == len(a.modelVariables) - len(native.NOT_YET_NATIVE)
    assert [key(v) for v in b.modelVariables] == [key(v) for v in subset]
    assert [(u.variable.name, [d.name for d in u.dependencies or []]) for u in b.outputs] == \
        [(u.variable.name, [d.name for d in u.dependencies or []]) for u in a.outputs]
    assert [u.variable.name for u in b.initialUnknowns] == \
        [u.variable.name for u in a.initialUnknowns]


def test_not_yet_native_is_declared_and_refused(fmus, monkeypatch):
    """NOT_YET_NATIVE names only parameters of the pythonfmu FMU, none the C code implements,
    and docs/native_fmu.md lists every one; a variable declared there leaves the native
    modelDescription (the others keep their value references) and the generated C table marks
    it absent (the native FMU then refuses its value reference like an unknown one)."""
    names = {v.name: v for v in VARIABLES}
    assert native.NOT_YET_NATIVE <= set(names)
    assert not native.NOT_YET_NATIVE & native.NATIVE_VARIABLES
    assert all(names[n].causality == "parameter" for n in native.NOT_YET_NATIVE)
    docs = (ROOT / "docs" / "native_fmu.md").read_text()
    for n in native.NOT_YET_NATIVE:
        assert f"`{n}`" in docs, n
    from lxml import etree  # noqa: PLC0415
    from fmu_src.catamaran_slave import CatamaranMotions  # noqa: PLC0415
    absent = native.NOT_YET_NATIVE | {"viscous_damping"}     # one more, for the mechanism
    monkeypatch.setattr(native, "NOT_YET_NATIVE", absent)
    native.check_ported(VARIABLES)
    root = etree.fromstring(native.model_description(VARIABLES, "{x}", CatamaranMotions))
    got = {sv.get("name"): int(sv.get("valueReference")) for sv in root.iter("ScalarVariable")}
    assert got == {v.name: i for i, v in enumerate(VARIABLES) if v.name not in absent}
    header = native.variables_header(VARIABLES, "{x}")
    line = [ln for ln in header.splitlines() if ln.startswith('    {"viscous_damping",')][0]
    assert line.rstrip("},").endswith(", 0")              # VarInfo.native = 0


# ------------------------------------------------------------------------------ the matrix
MATRIX = {
    "qnl_Fn0.226_w6.5_a3cm": ({"wave_amplitude": 0.03, "wave_frequency": 6.5,
                               "ramp_periods": 3.0}, True),
    "linear_Fn0.226_w6.5_a3cm": ({"wave_amplitude": 0.03, "wave_frequency": 6.5,
                                  "mode": "linear", "ramp_periods": 3.0}, True),
    "qnl_Fn0_w4.5_a4.5cm_from_linear": ({"wave_amplitude": 0.045, "wave_frequency": 4.5,
                                         "start_from_linear": True}, False),
    "linear_Fn0_w5_a1cm": ({"wave_amplitude": 0.01, "wave_frequency": 5.0, "mode": "linear"},
                           False),
    "qnl_Fn0.226_w4.5_a10cm_clamped": ({"wave_amplitude": 0.10, "wave_frequency": 4.5,
                                        "ramp_periods": 1.0}, True),
    "qnl_froude_krylov_paper": ({"wave_amplitude": 0.03, "wave_frequency": 5.0,
                                 "froude_krylov_form": "paper"}, True),
    "qnl_excitation_wave_frequency": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                       "excitation_form": "wave_frequency"}, True),
    "linear_excitation_no_speed_terms": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                          "mode": "linear",
                                          "excitation_form": "no_speed_terms"}, True),
    "qnl_excitation_zero_speed": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                   "excitation_form": "zero_speed"}, True),
    "qnl_excitation_relative_motion": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                        "excitation_form": "relative_motion"}, True),
    "linear_relative_motion_speed_dependent": (
        {"wave_amplitude": 0.03, "wave_frequency": 5.5, "mode": "linear",
         "excitation_form": "relative_motion", "hull_interaction": "speed_dependent"}, True),
    "qnl_radiation_gerritsma_beukelman": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                           "radiation_speed_terms": "gerritsma_beukelman"},
                                          True),
    "linear_gerritsma_beukelman_relative_motion": (
        {"wave_amplitude": 0.03, "wave_frequency": 5.5, "mode": "linear",
         "radiation_speed_terms": "gerritsma_beukelman",
         "excitation_form": "relative_motion"}, True),
    "qnl_hull_interaction_none": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                   "hull_interaction": "none"}, True),
    "qnl_hull_interaction_speed_dependent": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                                              "hull_interaction": "speed_dependent"}, True),
    "linear_hull_interaction_speed_dependent_zero_speed_excitation": (
        {"wave_amplitude": 0.03, "wave_frequency": 5.5, "mode": "linear",
         "hull_interaction": "speed_dependent", "excitation_form": "zero_speed"}, True),
    "qnl_viscous_damping": ({"wave_amplitude": 0.04, "wave_frequency": 5.5,
                             "viscous_damping": "on", "viscous_damping_factor": 2.0}, True),
    "linear_viscous_damping_from_linear": ({"wave_amplitude": 0.04, "wave_frequency": 5.5,
                                            "mode": "linear", "viscous_damping": "on",
                                            "start_from_linear": True}, True),
    "qnl_viscous_damping_Fn0": ({"wave_amplitude": 0.04, "wave_frequency": 5.0,
                                 "viscous_damping": "on"}, False),
    "qnl_sinkage_trim_point": ({"wave_amplitude": 0.03, "wave_frequency": 5.5, "sinkage": 0.01,
                                "trim": 0.005, "point_x": 0.7, "max_step_fraction": 0.02},
                               True),
}


@pytest.mark.parametrize("case", list(MATRIX))
def test_same_outputs_as_pythonfmu(fmus, speed, case):
    params, moving = MATRIX[case]
    params = dict(params, forward_speed=speed if moving else 0.0)
    nat, _ = assert_agree(fmus, params, 250)
    if case.endswith("clamped"):      # the large wave leaves the database: clamping exercised
        assert nat[:, len(REAL_OUTPUTS)].max() > 0


@pytest.mark.parametrize("radiation_model", ["frequency", "memory"])
@pytest.mark.parametrize("mode", ["quasi_nonlinear", "linear"])
def test_transom_stern_same_outputs_as_pythonfmu(transom_fmus, mode, radiation_model):
    """The transom stern: the end terms [f]_L are not zero (with memory radiation in linear
    mode: the convected momentum's end terms folded into the at-rest read-out vectors)."""
    params = {"wave_amplitude": 0.04, "wave_frequency": 5.0, "forward_speed": 2.0,
              "mode": mode, "ramp_periods": 2.0, "radiation_model": radiation_model}
    events = {100: [("real", {"forward_speed": 3.5})]}
    assert_agree(transom_fmus, params, 200, events=events)


def test_start_time_not_zero(fmus, speed):
    """The wave and the ramp are counted from the start time of the experiment."""
    params = {"wave_amplitude": 0.03, "wave_frequency": 6.0, "forward_speed": speed}
    nat, _ = assert_agree(fmus, params, 100, start_time=7.25)
    assert np.array_equal(nat, drive(fmus, "native", params, 100))


def test_speed_change_forces_amplitude_and_frequency_change_mid_run(fmus, speed):
    params = {"wave_amplitude": 0.03, "wave_frequency": 5.0, "forward_speed": speed}
    events = {60: [("real", {"forward_speed": 0.5 * speed})],
              90: [("real", {"heave_force_external": 15.0, "pitch_moment_external": -4.0})],
              120: [("real", {"wave_amplitude": 0.04, "forward_speed": 0.0})],
              150: [("real", {"wave_frequency": 5.5, "heave_force_external": 0.0})]}
    nat, _ = assert_agree(fmus, params, 200, dt=0.013, events=events)
    j = REAL_OUTPUTS.index("encounter_frequency")
    assert len(set(np.round(nat[:, j], 12))) == 4            # four (speed, frequency) pairs


def test_state_save_restore_and_serialization(fmus, speed):
    params = {"wave_amplitude": 0.03, "wave_frequency": 6.0, "forward_speed": speed}
    events = {40: [("save", None)],
              70: [("real", {"forward_speed": 0.3 * speed, "heave_force_external": 5.0})],
              100: [("restore", None)],                          # back to step 40 ...
              130: [("serialize", None)]}                        # ... and again from bytes
    nat, _ = assert_agree(fmus, params, 160, events=events)
    # the replays after the restore reproduce the saved trajectory exactly
    assert np.array_equal(nat[101:131], nat[41:71])
    assert np.array_equal(nat[131:161], nat[41:71])


@pytest.mark.parametrize("which", ["native", "python"])
def test_serialized_state_restored_into_an_instance_with_other_parameters(fmus, speed, which):
    """A state serialized by an instance with other fixed parameters (sinkage, trim, mode,
    wave) restored into a second instance: the second continues exactly as the first."""
    vr_names = list(REAL_OUTPUTS)

    def start(name, params):
        s = open_slave(fmus[which], fmus["unzipped"][which], name, init=False)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for k, v in params.items():
            (s.setString if isinstance(v, str) else s.setReal)([s.vr[k]], [v])
        s.exitInitializationMode()
        return s
    a = start("a", {"forward_speed": speed, "wave_frequency": 6.0, "sinkage": 0.01,
                    "trim": 0.004, "wave_amplitude": 0.05})
    b = start("b", {"forward_speed": 0.0, "wave_frequency": 4.5, "mode": "linear"})
    vr = [a.vr[k] for k in vr_names]
    for k in range(30):
        a.doStep(k * 0.01, 0.01)
        b.doStep(k * 0.01, 0.01)
    data = a.serializeFMUstate(a.getFMUstate())
    state = b.deSerializeFMUstate(data)
    b.setFMUstate(state)
    b.freeFMUstate(state)
    assert b.getReal(vr) == a.getReal(vr)
    for k in range(30, 60):
        a.doStep(k * 0.01, 0.01)
        b.doStep(k * 0.01, 0.01)
        assert b.getReal(vr) == a.getReal(vr)
    assert b.getReal([b.vr["sinkage"]]) == [0.01]
    for s in (a, b):
        s.terminate(), s.freeInstance()


def test_several_native_instances_are_independent(fmus, speed):
    a_params = {"wave_amplitude": 0.03, "wave_frequency": 6.0, "forward_speed": speed}
    b_params = {"wave_amplitude": 0.02, "wave_frequency": 4.5, "mode": "linear"}
    alone_a = drive(fmus, "native", a_params, 50)
    alone_b = drive(fmus, "native", b_params, 50)
    insts = []
    for name, p in (("a", a_params), ("b", b_params)):
        s = open_slave(fmus["native"], fmus["unzipped"]["native"], name, init=False)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for k, v in p.items():
            (s.setString if isinstance(v, str) else s.setReal)([s.vr[k]], [v])
        s.exitInitializationMode()
        insts.append(s)
    vr = [insts[0].vr[k] for k in REAL_OUTPUTS]
    rows = {0: [insts[0].getReal(vr)], 1: [insts[1].getReal(vr)]}
    for k in range(50):                                          # interleaved
        for i, s in enumerate(insts):
            s.doStep(k * 0.01, 0.01)
            rows[i].append(s.getReal(vr))
    n = len(REAL_OUTPUTS)
    assert np.array_equal(np.array(rows[0]), alone_a[:, :n])
    assert np.array_equal(np.array(rows[1]), alone_b[:, :n])
    for s in insts:
        s.terminate(), s.freeInstance()


def test_reset_returns_to_start_values(fmus, speed):
    s = open_slave(fmus["native"], fmus["unzipped"]["native"], "reset",
                   params={"wave_frequency": 5.5, "forward_speed": speed})
    vr = [s.vr[k] for k in REAL_OUTPUTS]
    first = []
    for k in range(20):
        s.doStep(k * 0.01, 0.01)
        first.append(s.getReal(vr))
    s.reset()
    assert s.getReal([s.vr["wave_frequency"], s.vr["forward_speed"]]) == [5.0, 0.0]
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([s.vr["wave_frequency"], s.vr["forward_speed"]], [5.5, speed])
    s.exitInitializationMode()
    again = []
    for k in range(20):
        s.doStep(k * 0.01, 0.01)
        again.append(s.getReal(vr))
    assert first == again
    s.terminate(), s.freeInstance()


# ------------------------------------------------------------------------------ database
def test_database_resource_follows_the_documented_layout(database, fmus):
    """An independent reader of the layout of docs/native_fmu.md returns the arrays of the
    Python reader, bit for bit; a truncated resource is refused at instantiation."""
    import struct  # noqa: PLC0415
    import zipfile  # noqa: PLC0415
    from fmu_src.database import load_database  # noqa: PLC0415
    db = load_database(database)
    with zipfile.ZipFile(fmus["native"]) as zf:
        blob = zf.read("resources/catamaran_database.bin")
    assert blob[:8] == b"CATMDB\x00\x01"
    bom, version, nx, nd, no, nk = struct.unpack("<6I", blob[8:32])
    assert (bom, version) == (0x01020304, 6)
    assert (nx, nd, no, nk) == (db.x.size, db.draught.size, db.omega.size, db.wavenumber.size)
    data = np.frombuffer(blob, dtype="<f8", offset=32)
    attrs, data = data[:12], data[12:]
    assert list(attrs) == [db.n_hulls, db.mass, db.vcg, db.pitch_radius_of_gyration, db.rho,
                           db.g, db.design_draught, db.length, db.max_froude_number,
                           db.attrs.get("deck_height", -1.0), db.attrs.get("wetdeck_height", -1.0),
                           db.attrs.get("separation", 0.0)]
    shapes = {"x": (nx,), "draught": (nd,), "omega": (no,), "wavenumber": (nk,),
              "added_mass": (nx, nd, no), "radiation_damping": (nx, nd, no),
              "froude_krylov": (nx, nd, nk), "froude_krylov_moment": (nx, nd, nk),
              "diffraction_re": (nx, nd, no, nk),
              "diffraction_im": (nx, nd, no, nk), "added_mass_isolated": (nx, nd, no),
              "radiation_damping_isolated": (nx, nd, no),
              "diffraction_isolated_re": (nx, nd, no, nk),
              "diffraction_isolated_im": (nx, nd, no, nk), "waterline_beam": (nx, nd),
              "section_area": (nx, nd), "section_centroid_z": (nx, nd)}
    assert tuple(shapes) == native.DB_ARRAYS
    ref = {"diffraction_re": db.diffraction.real, "diffraction_im": db.diffraction.imag,
           "diffraction_isolated_re": db.diffraction_isolated.real,
           "diffraction_isolated_im": db.diffraction_isolated.imag}
    for name, shape in shapes.items():
        n = int(np.prod(shape))
        got, data = data[:n].reshape(shape), data[n:]
        assert np.array_equal(got, ref.get(name, getattr(db, name, None))), name
    # layout 5: the memory fits the SeaSimulator computes at load (radiation_fit: what the
    # pythonfmu FMU uses) of the twin-section and the isolated demi-hull coefficients
    from fmu_src.model import HullModel  # noqa: PLC0415
    from fmu_src.sea_simulator import radiation_fit  # noqa: PLC0415
    hull = HullModel(db)
    assert native.MEMORY_FITS == ("full", "none")
    for hull_interaction in native.MEMORY_FITS:
        fit = radiation_fit(db, hull, hull_interaction)
        rho, m = fit.readout()
        nl, ns = (int(v) for v in data[:2])
        assert (nl, ns) == (hull.levels.size, fit.state_poles.shape[1])
        data = data[2:]
        for name, ref in zip(native.DB_MEMORY_ARRAYS,
                             (hull.levels, fit.state_poles.real, fit.state_poles.imag, fit.a_inf,
                              rho.real, rho.imag, m.real, m.imag)):
            got, data = data[:ref.size].reshape(ref.shape), data[ref.size:]
            assert np.array_equal(got, ref), name
    # layout 6: the weight curve of the sectional loads (flag 1, then mass_per_length)
    assert db.mass_per_length is not None
    assert data[0] == 1.0 and np.array_equal(data[1:1 + nx], db.mass_per_length)
    data = data[1 + nx:]
    assert data.size == 0


def test_truncated_database_resource_fails_instantiation_with_message(fmus, work):
    import shutil as sh  # noqa: PLC0415
    broken = work / "u_broken"
    if broken.exists():
        sh.rmtree(broken)
    sh.copytree(fmus["unzipped"]["native"], broken)
    res = broken / "resources" / "catamaran_database.bin"
    res.write_bytes(res.read_bytes()[:-8])
    log = Logged()
    with pytest.raises(Exception):
        open_slave(fmus["native"], broken, "broken", log=log, init=False)
    assert any("catamaran_database.bin: size" in m and "expected" in m for m in log.errors()), \
        log.messages


# ------------------------------------------------------------------------------ errors
BAD = [
    ("wave_amplitude", -0.01), ("wave_frequency", 30.0), ("wave_frequency", 0.0),
    ("forward_speed", 40.0), ("max_step_fraction", 0.9), ("ramp_periods", -1.0),
    ("sinkage", 0.5), ("trim", float("nan")), ("mode", "cubic"),
]


def _errors(fmus, which, name, value, speed):
    log = Logged()
    s = open_slave(fmus[which], fmus["unzipped"][which], "bad", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([s.vr["forward_speed"]], [speed])
    setter = s.setString if isinstance(value, str) else s.setReal
    statuses = (status_of(setter, [s.vr[name]], [value]), status_of(s.exitInitializationMode),
                status_of(s.doStep, 0.0, 0.01))
    outputs = s.getReal([s.vr[k] for k in REAL_OUTPUTS])
    s.freeInstance()
    return statuses, log.errors(), outputs


@pytest.mark.parametrize("name,value", BAD, ids=[f"{n}={v}" for n, v in BAD])
def test_bad_parameters_give_the_same_status_and_message(fmus, speed, name, value):
    st_n, msg_n, out_n = _errors(fmus, "native", name, value, speed)
    st_p, msg_p, _ = _errors(fmus, "python", name, value, speed)
    assert st_n == st_p and 3 in st_n
    assert msg_n == msg_p
    assert all(math.isfinite(x) for x in out_n)


def test_bad_values_after_initialisation_same_messages(fmus, speed):
    def run(which):
        log = Logged()
        s = open_slave(fmus[which], fmus["unzipped"][which], "late", log=log,
                       params={"forward_speed": speed, "wave_frequency": 6.0})
        s.doStep(0.0, 0.01)
        saved = s.getFMUstate()
        statuses = []
        for vr_name, value in (("wave_frequency", 30.0), ("forward_speed", 40.0),
                               ("heave_force_external", float("inf")), ("sinkage", 0.01),
                               ("heave", 1.0), ("x_bow", 1.0), ("mode", 1.0), (999, 1.0)):
            vr = s.vr.get(vr_name, vr_name)
            statuses.append(status_of(s.setReal, [vr], [value]))
            s.setFMUstate(saved)
        for setter, name, value in ((s.setString, "mode", "linear"),
                                    (s.setBoolean, "start_from_linear", True),
                                    (s.setInteger, "clamped_sections", 3)):
            statuses.append(status_of(setter, [s.vr[name]], [value]))
            s.setFMUstate(saved)
        for t, dt in ((0.01, -0.01), (0.01, 1e9), (0.5, 0.01)):
            statuses.append(status_of(s.doStep, t, dt))
            s.setFMUstate(saved)
        statuses.append(status_of(s.doStep, 0.01, 0.01))
        out = []                       # and it continues: 100 more steps
        for k in range(2, 102):
            s.doStep(k * 0.01, 0.01)
            out.append(s.getReal([s.vr[k] for k in REAL_OUTPUTS]))
        s.freeFMUstate(saved)
        s.freeInstance()
        return statuses, log.errors(), out
    a, b = run("native"), run("python")
    assert a[0] == b[0] == [3] * 14 + [0]
    assert a[1] == b[1]
    err = relative_difference(np.array(a[2]), np.array(b[2]), REAL_OUTPUTS)
    print(f"\nafter the rejected values: worst relative difference {max(err.values()):.3g}")
    assert max(err.values()) <= RTOL


def test_non_finite_step_is_fmi2Error_and_rolled_back(fmus, speed):
    """An external force so large that the accelerations overflow: fmi2Error in both FMUs with
    the same message (fmu_src/physical_range.py, native/physical_range.c: the first RK4
    sub-step's end is outside the physically possible range), outputs kept at the last good
    point (never NaN/inf)."""
    def run(which):
        log = Logged()
        s = open_slave(fmus[which], fmus["unzipped"][which], "inf", log=log,
                       params={"forward_speed": speed})
        s.doStep(0.0, 0.01)
        before = s.getReal([s.vr[k] for k in REAL_OUTPUTS])
        s.setReal([s.vr["heave_force_external"]], [1e308])
        status = status_of(s.doStep, 0.01, 0.5)
        after = s.getReal([s.vr[k] for k in REAL_OUTPUTS])
        s.freeInstance()
        return status, log.errors(), before, after
    a, b = run("native"), run("python")
    assert a[0] == b[0] == 3
    assert len(a[1]) == 1 and a[1][0].startswith(
        "step from t = 0.01 s by 0.5 s failed: outside the physically possible range at t = "), a
    assert "likely cause: input force or moment out of scale (heave_force_external = 1e+308 N" \
        in a[1][0] and a[1][0].endswith("(outputs kept at t = 0.01 s)"), a[1]
    assert b[1] == a[1]
    assert a[3] == a[2] and all(math.isfinite(x) for x in a[3])
    assert b[3] == b[2]


# ------------------------------------------------------------------------------ hosts
def test_fmucheck_100_runs_clean_environment(fmus, work):
    checker = fmucheck_path()      # $FMUCHECK, /work/shared/..., ../shared/... beside the repo
    if checker is None:
        pytest.skip("fmuCheck not found: set FMUCHECK=/path/to/fmuCheck.linux64")
    for i in range(100):
        res = subprocess.run(["/usr/bin/env", "-i", checker, "-o", str(work / "fc.csv"),
                              "-l", "3", str(fmus["native"])], capture_output=True, text=True,
                             cwd=work)
        text = res.stdout + res.stderr
        assert res.returncode == 0, (i, res.returncode, text[-2000:])
        summary = " ".join(text[text.find("FMU check summary"):].split())
        assert ("FMU reported: 0 warning(s) and error(s) Checker reported: 0 Warning(s) "
                "0 Error(s)") in summary, (i, text[-2000:])


def test_libcosim_ride_control_example_same_with_native_fmu(fmus, database, work, speed):
    pytest.importorskip("libcosimpy")
    sys.path.insert(0, str(ROOT / "examples"))
    import cosim_ride_control as example  # noqa: PLC0415
    ride = shared_builds.fmu(BUILD.build_ride_control_fmu, work / "dist")
    values = {"forward_speed": speed, "wave_frequency": 4.5, "wave_amplitude": 0.02}
    t_n, z_n, p_n = example.run(fmus["native"], ride, 300.0, 100.0, values, 0.01, 8.0)
    t_p, z_p, p_p = example.run(fmus["python"], ride, 300.0, 100.0, values, 0.01, 8.0)
    assert t_n == t_p and len(z_n) == len(z_p) >= 800
    for a, b in ((z_n, z_p), (p_n, p_p)):
        a, b = np.array(a), np.array(b)
        err = np.max(np.abs(a - b)) / np.max(np.abs(b))
        print(f"\nlibcosim native vs pythonfmu: max relative difference {err:.3g}")
        assert err <= RTOL


def _wine():
    return shutil.which("wine64") or shutil.which("wine") or next(
        (p for p in ("/usr/lib/wine/wine64",) if os.path.isfile(p)), None)


WINE_CASES = {
    "regular": {"wave_frequency": 6.0, "wave_amplitude": 0.04},
    "jonswap_memory_qnl": {"sea_state": "jonswap", "radiation_model": "memory",   # < 1 %
                           "significant_wave_height": 0.07, "peak_period": 2.2,  # dropped:
                           "peak_enhancement": 10.0, "wave_seed": 11,            # no warning
                           "wave_components": 150},
    "table_memory": {"sea_state": "table", "radiation_model": "memory",   # wave_table.c on
                     "wave_table": "WAVES"},                                # msvcrt (stat, strtod)
}


@pytest.mark.parametrize("case", list(WINE_CASES))
def test_win64_dll_under_wine_same_outputs_as_linux(fmus, work, speed, case):
    from fmu_tools.shim import fmi_headers_dir  # noqa: PLC0415
    dll = fmus["unzipped"]["native"] / "binaries" / "win64" / "CatamaranMotionsNative.dll"
    wine = _wine()
    if not dll.is_file() or wine is None or not shutil.which(native.MINGW_CC):
        pytest.skip("win64 DLL not exercised: needs x86_64-w64-mingw32-gcc and wine (Debian "
                    "packages gcc-mingw-w64-x86-64, wine64)")
    exe = work / "win_host.exe"
    subprocess.run([native.MINGW_CC, "-std=c99", "-O1", "-I", str(fmi_headers_dir()),
                    str(ROOT / "fmu_tools" / "c_host" / "fmi2_win_host.c"), "-o", str(exe)],
                   check=True, capture_output=True)
    params = dict(WINE_CASES[case], forward_speed=speed)
    if params.get("wave_table") == "WAVES":     # a unix path: wine resolves it on drive Z:
        (work / "wine_waves.txt").write_bytes(b"# f a p\r\n4.0 0.01 0.3\n5.2 0.02 -1.0\r"
                                              b"6.1\t0.008 2.5 # last\n")
        params["wave_table"] = str(work / "wine_waves.txt")
    names = ["heave", "pitch", "heave_acceleration", "bow_relative_motion",
             "heave_force_hydrostatic", "pitch_moment_radiation"]
    n = 120
    unz = fmus["unzipped"]["native"]
    prefix = shared_builds.wine_prefix(wine) or work / "wineprefix"   # made once per session
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(prefix))
    args = _host_args(fmus, unz, n, params, names, uri_prefix="file:///Z:")  # Z: is / in wine
    res = subprocess.run([wine, str(exe), "binaries\\win64\\CatamaranMotionsNative.dll", *args],
                         cwd=unz, env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout[-1000:] + res.stderr[-1000:]
    lines = res.stdout.strip().splitlines()
    assert lines[-1] == "REPLAY OK"                 # state serialized and restored on Windows
    win = np.array([[float(x) for x in line.split()] for line in lines[:-1]])
    lin = drive(fmus, "native", params, n)[1:]
    idx = [REAL_OUTPUTS.index(k) for k in names]
    err = relative_difference(win, lin[:, idx], names)
    print(f"\nwin64 (wine) vs linux64: worst relative difference {max(err.values()):.3g}")
    assert max(err.values()) <= RTOL, err


@pytest.mark.parametrize("radiation_form", ["stabilised", "paper"])
def test_kernel_radiation_forms_equal_python_simulator(database, work, speed, radiation_form):
    """The kernel alone (tests/native_kernel_driver.c, no FMI layer) against the Python
    Simulator, in both radiation forms (the FMU uses 'stabilised'; 'paper' is the kernel's
    port of Simulator(radiation_form='paper') for the fidelity options to come)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import Simulator  # noqa: PLC0415
    db = load_database(database)
    res = work / "kernel_db.bin"
    native.write_database_resource(db, res)
    exe = work / "kernel_driver"
    subprocess.run(["gcc", "-std=c99", "-O2", "-I", str(ROOT / "native"),
                    str(ROOT / "tests" / "native_kernel_driver.c")]
                   + [str(ROOT / "native" / f) for f in native.KERNEL_SOURCES]
                   + ["-o", str(exe), "-lm"], check=True)
    n, dt, w0, amp = 150, 0.01, 5.5, 0.03
    out = subprocess.run([str(exe), str(res), "0" if radiation_form == "stabilised" else "1",
                          "1", repr(amp), repr(w0), repr(speed), str(n), repr(dt)],
                         capture_output=True, text=True, check=True).stdout
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    sim = Simulator(db, wave_amplitude=amp, wave_frequency=w0, forward_speed=speed,
                    radiation_form=radiation_form)
    ref = []
    for _ in range(n):
        sim.step(dt)
        ref.append(sim.state)
    ref = np.array(ref)
    err = np.max(np.abs(got - ref), axis=0) / np.max(np.abs(ref), axis=0)
    print(f"\nkernel vs Python Simulator ({radiation_form}): {err.max():.3g}")
    assert err.max() <= RTOL


# ------------------------------------------------------------------------------ validity
def validity_run(fmus, which, params, n, dt=0.01):
    """Outputs after each step, the log (status, message) and the fmi2 status of every doStep
    (stops at the first fmi2Error: the instance is then in the error state)."""
    log = Logged()
    s = open_slave(fmus[which], fmus["unzipped"][which], f"validity_{which}", log=log,
                   init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for k, v in params.items():
        (s.setString if isinstance(v, str) else s.setReal)([s.vr[k]], [v])
    s.exitInitializationMode()
    rows = [s.getReal([s.vr[k] for k in REAL_OUTPUTS])]
    statuses = []
    for k in range(n):
        before = len(log.messages)
        status = status_of(s.doStep, k * dt, dt)
        if status == 0 and any(st == 1 for st, _ in log.messages[before:]):
            status = 1                      # fmpy does not raise on fmi2Warning
        statuses.append(status)
        if status >= 3:
            break
        rows.append(s.getReal([s.vr[k] for k in REAL_OUTPUTS]))
    s.freeInstance()
    return np.array(rows), [(st, m) for st, m in log.messages if st >= 1], statuses


VALIDITY_CASES = {   # (parameters, what the first warning says)
    "steep": ({"wave_amplitude": 0.11, "wave_frequency": 6.5}, "steeper than breaking"),
    "deck": ({"wave_amplitude": 0.10, "wave_frequency": 4.5}, "the waterline reaches the deck"),
    # radiation_model = 'memory' (MemoryRadiation.validity_wave; native/sea_excitation.c
    # cat_sea_validity_wave)
    "memory_steep": ({"radiation_model": "memory", "wave_amplitude": 0.11,
                      "wave_frequency": 6.5}, "steeper than breaking"),
    "memory_deck": ({"radiation_model": "memory", "wave_amplitude": 0.10, "wave_frequency": 4.5},
                    "the waterline reaches the deck"),
    "jonswap_steep_sea": ({"radiation_model": "memory", "sea_state": "jonswap",
                           "significant_wave_height": 0.25, "peak_period": 1.4},
                          "the sea state is steeper than breaking: Hs/lambda_p"),
    # linear mode (no station pass): the native checks reach zeta at the stations only when a
    # bound of |zeta| (its last value + |t - t_b| sum a_j |omega_e,j|) does not decide; the
    # deck first reached after the ramp, so the bound path decides it
    "jonswap_linear_deck": ({"radiation_model": "memory", "mode": "linear",
                             "sea_state": "jonswap", "significant_wave_height": 0.15,
                             "peak_period": 1.4}, "the waterline reaches the deck"),
}


@pytest.mark.parametrize("validity", ["warn", "error", "ignore"])
@pytest.mark.parametrize("case", list(VALIDITY_CASES))
def test_validity_same_statuses_and_messages(fmus, speed, validity, case):
    """validity = warn / error / ignore: the same episodes (steepness, deck reached with the
    sections clamped), the same fmi2 status at every step, the same messages, the same
    outputs."""
    params, first = VALIDITY_CASES[case]
    params = dict(params, forward_speed=speed, ramp_periods=1.0, validity=validity)
    a, b = validity_run(fmus, "native", params, 250), validity_run(fmus, "python", params, 250)
    print(f"\nvalidity = {validity}: statuses {sorted(set(a[2]))}, messages:\n  "
          + "\n  ".join(m for _, m in a[1]))
    assert a[2] == b[2]
    assert a[1] == b[1]
    if validity == "warn":
        found = [m for _, m in a[1] if "validity range" in m]   # (+ a dropped-energy warning)
        assert a[1] and all(st == 1 for st, _ in a[1]) and first in found[0]
        assert a[2].count(1) >= 1 and 3 not in a[2]
    elif validity == "error":
        assert a[2][-1] == 3 and "validity = 'error'; step not taken" in a[1][-1][1]
        assert first in a[1][-1][1]
    else:
        assert not any("validity" in m for _, m in a[1]) and set(a[2]) == {0}
    err = relative_difference(a[0], b[0], REAL_OUTPUTS)
    print(f"worst relative difference native vs pythonfmu: {max(err.values()):.3g}")
    assert max(err.values()) <= RTOL, err


def validity_replay(fmus, which, params, plan, dt=0.01):
    """Run ``plan``: ('step', n) doSteps (recording the outputs, the fmi2 status and the
    messages of each), ('save', name), ('restore', name) (fmi2GetFMUstate/SetFMUstate, also
    from the error state).  Returns the list of (outputs, status, messages) per step."""
    log = Logged()
    s = open_slave(fmus[which], fmus["unzipped"][which], f"replay_{which}", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for k, v in params.items():
        (s.setString if isinstance(v, str) else s.setReal)([s.vr[k]], [v])
    s.exitInitializationMode()
    t, saved, out = 0.0, {}, []
    for what, arg in plan:
        if what == "save":
            saved[arg] = (s.getFMUstate(), t)
        elif what == "restore":
            s.setFMUstate(saved[arg][0])
            t = saved[arg][1]
        else:
            for _ in range(arg):
                before = len(log.messages)
                status = status_of(s.doStep, t, dt)
                msgs = [(st, m) for st, m in log.messages[before:] if st >= 1]
                if status == 0:
                    t += dt
                    status = 1 if msgs else 0         # fmpy does not raise on fmi2Warning
                out.append((np.array(s.getReal([s.vr[k] for k in REAL_OUTPUTS])), status,
                            [m for _, m in msgs]))
    for state, _ in saved.values():
        s.freeFMUstate(state)
    s.freeInstance()
    return out


@pytest.mark.parametrize("mode", ["quasi_nonlinear", "linear"])
@pytest.mark.parametrize("validity", ["warn", "error"])
def test_memory_validity_episode_state_save_restore_and_rollback(fmus, speed, validity, mode):
    """radiation_model = 'memory' (QNL; linear: the checks through the bound of |zeta|), the
    deck reached at t = 1.22 s (QNL): a state saved before the
    episode and one inside it (warn), restored (also from the error state after the rolled-back
    step of validity = error): the native FMU gives the pythonfmu FMU's statuses, messages and
    outputs; the replays repeat the first pass exactly, the episode memory travels with the
    state (no second warning when restored inside the episode, the warning again when restored
    before it) and a refused step leaves the outputs of the last good step."""
    params = {"radiation_model": "memory", "wave_amplitude": 0.10, "wave_frequency": 4.5,
              "forward_speed": speed, "ramp_periods": 1.0, "validity": validity, "mode": mode}
    plan = [("step", 100), ("save", "before"), ("step", 24), ("save", "inside"), ("step", 10),
            ("restore", "inside"), ("step", 10), ("restore", "before"), ("step", 34)]
    nat = validity_replay(fmus, "native", params, plan)
    py = validity_replay(fmus, "python", params, plan)
    assert [(st, m) for _, st, m in nat] == [(st, m) for _, st, m in py]
    a, b = np.array([o for o, _, _ in nat]), np.array([o for o, _, _ in py])
    err = relative_difference(a, b, REAL_OUTPUTS)
    print(f"\nworst relative difference native vs pythonfmu: {max(err.values()):.3g}")
    assert max(err.values()) <= RTOL, err
    first = [i for i, (_, st, m) in enumerate(nat) if st > 0][0]
    assert 100 < first < 124 and "the waterline reaches the deck" in nat[first][2][0]
    if validity == "warn":                              # one episode, warned once per pass
        warned = [i for i, (_, st, _) in enumerate(nat) if st == 1]
        assert [nat[i][1] for i in warned] == [1, 1] and warned[0] == first
        assert warned[1] == 144 + first - 100         # again after restoring "before" only
        assert np.array_equal(a[134:144], a[124:134])   # restored inside: the same steps
        assert np.array_equal(a[144:], a[100:134])
    else:                                               # refused; the outputs of the last step
        assert nat[first][1] == 3 and "validity = 'error'; step not taken" in nat[first][2][0]
        assert np.array_equal(a[first], a[first - 1])
        assert {st for _, st, _ in nat[first:144]} == {3}  # error state (also the state
        #                                                 saved in it) until "before" restored
        assert [st for _, st, _ in nat[144:144 + first - 100]] == [0] * (first - 100)
        assert np.array_equal(a[144:144 + first - 100], a[100:first])   # the same steps
        assert nat[144 + first - 100][1:] == nat[first][1:]            # and the same refusal


def test_host_misuse_same_statuses_and_messages(fmus, speed):
    """The issue-8 checks of GuardedSlave in both FMUs: setupExperiment arguments, unknown value
    references in getters (fmi2Error, no error state), the communication-point tolerance and a
    doStep after fmi2Terminate give the same statuses and messages."""
    def run(which):
        log = Logged()
        out = []
        for args in ({"startTime": math.inf}, {"startTime": 1.0, "stopTime": 0.5},
                     {"startTime": 0.0, "tolerance": -1.0}):
            s = open_slave(fmus[which], fmus["unzipped"][which], "misuse", log=log, init=False)
            out.append(status_of(lambda: s.setupExperiment(**args)))
            s.freeInstance()
        s = open_slave(fmus[which], fmus["unzipped"][which], "misuse", log=log,
                       params={"forward_speed": speed, "wave_frequency": 6.0})
        out.append(status_of(s.getReal, [s.vr["heave"], 99999, 99998]))
        out.append(status_of(s.getString, [s.vr["heave"]]))
        out.append(status_of(s.doStep, 0.0, 0.01))              # still usable
        out.append(status_of(s.doStep, 0.01 + 5e-10, 0.01))     # within 1e-9 s: accepted
        s.terminate()
        out.append(status_of(s.doStep, 0.02 + 5e-10, 0.01))     # after terminate: refused
        s.freeInstance()
        s = open_slave(fmus[which], fmus["unzipped"][which], "misuse", log=log,
                       params={"forward_speed": speed, "wave_frequency": 6.0})
        out.append(status_of(s.doStep, 0.0, 0.01))
        out.append(status_of(s.doStep, 0.01 + 3e-9, 0.01))      # beyond the tolerance
        s.freeInstance()
        return out, log.errors()
    a, b = run("native"), run("python")
    assert a[0] == b[0] == [3, 3, 3, 3, 3, 0, 0, 3, 0, 3]
    assert a[1] == b[1]
    assert any("after fmi2Terminate" in m for m in a[1])


@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
def test_viscous_damping_amplitude_speed_change_and_state(fmus, speed, mode):
    """viscous_damping = on with the wave amplitude changed mid-run (linear mode: a new Lorentz
    linearisation), the speed changed, a state saved and restored: both FMUs agree."""
    params = {"wave_amplitude": 0.03, "wave_frequency": 5.5, "forward_speed": speed,
              "mode": mode, "viscous_damping": "on"}
    events = {30: [("save", None)],
              50: [("real", {"wave_amplitude": 0.045})],
              80: [("real", {"forward_speed": 0.5 * speed})],
              110: [("restore", None)],
              140: [("serialize", None)]}
    nat, _ = assert_agree(fmus, params, 170, events=events)
    assert np.array_equal(nat[111:131], nat[31:51])      # the replay, up to the change


# ------------------------------------------------------------------------------ irregular seas
#: radiation_model = 'memory' (the SeaSimulator, native/radiation_memory.c): regular and irregular
#: seas, linear and quasi-non-linear, Fn 0 and 0.226 (moving = True) or the Froude number given
MEMORY_MATRIX = {
    # Fn 0.677, the paper's high-speed case: memory_speed_terms "convected" (the default "stf"
    # is refused there, test_memory_speed_terms_refusals_same_in_both_fmus)
    "memory_regular_qnl_Fn0.677": ({"wave_amplitude": 0.03, "wave_frequency": 4.0,
                                    "memory_speed_terms": "convected"}, 0.677),
    "jonswap_linear_Fn0.677": ({"sea_state": "jonswap", "significant_wave_height": 0.02,
                                "peak_period": 1.4, "mode": "linear",
                                "memory_speed_terms": "convected"}, 0.677),
    "jonswap_qnl_Fn0.677": ({"sea_state": "jonswap", "significant_wave_height": 0.08,
                             "peak_period": 1.4, "wave_seed": 3,
                             "memory_speed_terms": "convected"}, 0.677),
    "memory_regular_linear_infinite_frequency_Fn0.677": ({
        "wave_amplitude": 0.03, "wave_frequency": 4.0, "mode": "linear",
        "memory_speed_terms": "infinite_frequency"}, 0.677),
    # memory_speed_terms at Fn 0.226 (the rest of the matrix: the default "stf") and 0.5
    "jonswap_qnl_convected_Fn0.226": ({"sea_state": "jonswap", "significant_wave_height": 0.08,
                                       "peak_period": 1.4, "wave_seed": 7,
                                       "memory_speed_terms": "convected"}, True),
    "memory_regular_qnl_infinite_frequency": ({"wave_amplitude": 0.04, "wave_frequency": 5.0,
                                               "memory_speed_terms": "infinite_frequency"},
                                              True),
    "memory_regular_qnl_stf_Fn0.5": ({"wave_amplitude": 0.03, "wave_frequency": 4.5,
                                      "memory_speed_terms": "stf"}, 0.5),
    "memory_regular_linear": ({"wave_amplitude": 0.03, "wave_frequency": 5.5,
                               "mode": "linear"}, True),
    "memory_regular_qnl": ({"wave_amplitude": 0.04, "wave_frequency": 5.0}, True),
    "memory_regular_qnl_Fn0": ({"wave_amplitude": 0.04, "wave_frequency": 5.0}, False),
    "jonswap_linear_Fn0": ({"sea_state": "jonswap", "significant_wave_height": 0.06,
                            "peak_period": 1.4, "mode": "linear"}, False),
    "jonswap_qnl_Fn0.226": ({"sea_state": "jonswap", "significant_wave_height": 0.08,
                             "peak_period": 1.4, "wave_seed": 7}, True),
    "jonswap_qnl_Fn0_paper_fk": ({"sea_state": "jonswap", "significant_wave_height": 0.08,
                                  "peak_period": 1.5, "froude_krylov_form": "paper",
                                  "peak_enhancement": 5.0}, False),
    "pierson_moskowitz_linear_Fn0.226": ({"sea_state": "pierson_moskowitz",
                                          "significant_wave_height": 0.06, "peak_period": 1.3,
                                          "mode": "linear", "wave_components": 60}, True),
    "pierson_moskowitz_qnl_Fn0_point": ({"sea_state": "pierson_moskowitz",
                                         "significant_wave_height": 0.1, "peak_period": 1.5,
                                         "point_x": 0.6, "sinkage": 0.005,
                                         "wave_seed": 123456}, False),
    # excitation_form (fmu_src/sea_options.py component_diffraction, native/sea_excitation.c)
    "memory_regular_qnl_wave_frequency": ({"wave_amplitude": 0.04, "wave_frequency": 5.0,
                                           "excitation_form": "wave_frequency"}, True),
    "memory_regular_linear_relative_motion_Fn0": ({"wave_amplitude": 0.03,
                                                   "wave_frequency": 5.5, "mode": "linear",
                                                   "excitation_form": "relative_motion"}, False),
    "jonswap_linear_no_speed_terms_Fn0.226": ({"sea_state": "jonswap",
                                               "significant_wave_height": 0.06,
                                               "peak_period": 1.4, "mode": "linear",
                                               "excitation_form": "no_speed_terms"}, True),
    "jonswap_qnl_zero_speed_Fn0.226": ({"sea_state": "jonswap", "significant_wave_height": 0.08,
                                        "peak_period": 1.4, "wave_components": 80,
                                        "excitation_form": "zero_speed"}, True),
    # viscous_damping (fmu_src/sea_options.py CrossFlowDrag: quadratic in both modes)
    "memory_regular_qnl_viscous_Fn0": ({"wave_amplitude": 0.04, "wave_frequency": 5.0,
                                        "viscous_damping": "on"}, False),
    "memory_regular_linear_viscous_factor": ({"wave_amplitude": 0.04, "wave_frequency": 5.5,
                                              "mode": "linear", "viscous_damping": "on",
                                              "viscous_damping_factor": 2.0}, True),
    "jonswap_qnl_viscous_Fn0.226": ({"sea_state": "jonswap", "significant_wave_height": 0.08,
                                     "peak_period": 1.4, "wave_components": 80,
                                     "viscous_damping": "on"}, True),
    "jonswap_linear_viscous_relative_motion_Fn0": ({"sea_state": "jonswap",
                                                    "significant_wave_height": 0.06,
                                                    "peak_period": 1.4, "mode": "linear",
                                                    "viscous_damping": "on",
                                                    "excitation_form": "relative_motion"},
                                                   False),
    # hull_interaction = 'none' (the second memory fit of the resource, isolated f_D)
    "memory_regular_qnl_hull_none": ({"wave_amplitude": 0.04, "wave_frequency": 5.0,
                                      "hull_interaction": "none"}, True),
    "jonswap_linear_hull_none_Fn0": ({"sea_state": "jonswap", "significant_wave_height": 0.06,
                                      "peak_period": 1.4, "mode": "linear",
                                      "hull_interaction": "none"}, False),
    "jonswap_qnl_hull_none_zero_speed_Fn0.226": ({"sea_state": "jonswap",
                                                  "significant_wave_height": 0.08,
                                                  "peak_period": 1.4, "wave_components": 80,
                                                  "hull_interaction": "none",
                                                  "excitation_form": "zero_speed"}, True),
    "jonswap_qnl_hull_none_relative_motion_viscous_Fn0": ({
        "sea_state": "jonswap", "significant_wave_height": 0.08, "peak_period": 1.4,
        "wave_components": 80, "hull_interaction": "none", "excitation_form": "relative_motion",
        "viscous_damping": "on"}, False),
    "jonswap_qnl_relative_motion_Fn0.226": ({"sea_state": "jonswap",
                                             "significant_wave_height": 0.08,
                                             "peak_period": 1.4, "wave_components": 80,
                                             "excitation_form": "relative_motion"}, True),
}


#: the memory model's agreement (issue 18: every memory_speed_terms form within 1e-12)
MEMORY_RTOL = 1e-12


def memory_params(params, moving, speed):
    U = (speed if moving is True else moving * math.sqrt(9.81 * 3.0)) if moving else 0.0
    return dict(params, radiation_model="memory", ramp_periods=params.get("ramp_periods", 2.0),
                forward_speed=U)


@pytest.mark.parametrize("case", list(MEMORY_MATRIX))
def test_memory_radiation_and_irregular_seas_same_outputs_as_pythonfmu(fmus, speed, case):
    params, moving = MEMORY_MATRIX[case]
    nat, py = assert_agree(fmus, memory_params(params, moving, speed), 200)
    err = relative_difference(nat, py)
    assert max(err.values()) <= MEMORY_RTOL, {k: v for k, v in err.items() if v > MEMORY_RTOL}
    assert np.ptp(nat[:, REAL_OUTPUTS.index("heave")]) > 0
    drag = np.abs(nat[:, REAL_OUTPUTS.index("heave_force_viscous")]).max()
    assert (drag > 1e-3) == (params.get("viscous_damping") == "on"), drag


@pytest.mark.parametrize("sea_state,options", [
    ("jonswap", {}), ("pierson_moskowitz", {}),
    ("jonswap", {"hull_interaction": "none", "excitation_form": "relative_motion",
                 "viscous_damping": "on", "validity": "error"})],
    ids=["jonswap", "pierson_moskowitz", "jonswap_options"])
def test_irregular_speed_change_external_force_save_restore_serialize(fmus, speed, sea_state,
                                                                      options):
    """Mid-run: a forward-speed change (excitation tables re-prepared in C, phases continuous),
    external forces, a state saved, restored and restored again from bytes (memory states
    and phases included), also with the memory model's options: both FMUs agree, the replays
    are exact."""
    params = memory_params(dict({"sea_state": sea_state, "significant_wave_height": 0.07,
                                 "peak_period": 1.4, "wave_components": 150}, **options),
                           True, speed)
    events = {40: [("save", None)],
              60: [("real", {"forward_speed": 0.5 * speed, "heave_force_external": 12.0,
                             "pitch_moment_external": -3.0})],
              100: [("restore", None)],
              140: [("serialize", None)]}
    nat, _ = assert_agree(fmus, params, 180, events=events)
    assert np.array_equal(nat[101:121], nat[41:61])
    assert np.array_equal(nat[141:161], nat[41:61])
    j = REAL_OUTPUTS.index("encounter_frequency")
    assert len(set(np.round(nat[:, j], 12))) == 2                  # two speeds


def test_memory_speed_terms_refusals_same_in_both_fmus(fmus):
    """memory_speed_terms (issue 18): 'stf' (the default) at Fn 0.677 is refused at
    initialisation and at a speed change mid-run by the static pitch stiffness test (fmi2Error,
    byte-identical messages naming the form, its stiffness and 'convected'; the outputs of the
    last step kept); 'convected' at the same speed runs; a non-default form with
    radiation_model = 'frequency' is refused (it would be ignored there)."""
    U = 0.677 * math.sqrt(9.81 * 3.0)
    sea = {"sea_state": "jonswap", "radiation_model": "memory", "significant_wave_height": 0.05,
           "peak_period": 1.4}
    res = {w: run_initialisation(fmus, w, dict(sea, forward_speed=U)) for w in ("native",
                                                                              "python")}
    (st_n, msg_n, _), (st_p, msg_p, _) = res["native"], res["python"]
    print("\n" + "\n".join(msg_n))
    assert st_n == st_p and st_n[-2] == 3 and msg_n == msg_p
    assert msg_n[0].startswith(f"fmi2ExitInitializationMode: ModelError: forward_speed = "
                               f"{U:.4g} m/s (Froude number 0.677) is beyond the stable range "
                               f"of memory_speed_terms = 'stf': static pitch stiffness C55 - "
                               f"U^2 int a(0) dx = "), msg_n
    conv = {w: run_initialisation(fmus, w, dict(sea, forward_speed=U,
                                                memory_speed_terms="convected"))
            for w in ("native", "python")}
    assert conv["native"][0] == conv["python"][0] and 3 not in conv["native"][0], conv
    # a speed change mid-run: refused with the same message, outputs of the last step kept
    params = memory_params({"sea_state": "jonswap", "significant_wave_height": 0.05,
                            "peak_period": 1.4}, True, 0.226 * math.sqrt(9.81 * 3.0))
    def speed_change(which):
        log = Logged()
        s = open_slave(fmus[which], fmus["unzipped"][which], "speed_change", log=log,
                       init=False)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        hosts.set_values(s, s.vr, params)
        s.exitInitializationMode()
        vr = [s.vr[k] for k in REAL_OUTPUTS]
        t = 0.0
        for _ in range(20):
            s.doStep(t, 0.01)
            t += 0.01
        before = np.array(s.getReal(vr))
        s.setReal([s.vr["forward_speed"]], [U])
        st = status_of(s.doStep, t, 0.01)
        after = np.array(s.getReal(vr))
        s.freeInstance()
        return before, st, after, log.errors()
    (b_n, st_n, a_n, err_n), (b_p, st_p, a_p, err_p) = map(speed_change, ("native", "python"))
    print(err_n[0])
    assert st_n == st_p == 3 and err_n == err_p
    assert err_n[0].startswith("step from t = 0.2") and \
        "is beyond the stable range of memory_speed_terms = 'stf'" in err_n[0]
    assert np.array_equal(a_n, b_n) and np.array_equal(a_p, b_p)    # not taken: kept
    assert np.abs(b_n - b_p).max() <= MEMORY_RTOL * np.abs(b_p).max()
    # with radiation_model = 'frequency': refused, not ignored
    reg = {"wave_amplitude": 0.03, "wave_frequency": 5.0, "memory_speed_terms": "convected"}
    (st_n, msg_n, _), (st_p, msg_p, _) = (run_initialisation(fmus, w, reg)
                                          for w in ("native", "python"))
    assert st_n == st_p and st_n[-2] == 3 and msg_n == msg_p
    assert ("memory_speed_terms = 'convected' needs radiation_model = 'memory': radiation_model "
            "= 'frequency' is eqs. 6-13 at the encounter frequency, the 'stf' form") in msg_n[0]


def test_restored_state_at_an_unstable_speed_is_refused(fmus):
    """Issue 17 item 2 for issue 18's static test: a real memory-model state at Fn 0.226
    ('stf') with its forward speed rewritten to Fn 0.677 (native: every stored copy of the
    speed, the CRC-32 made right, zlib's; pythonfmu: its JSON) is refused by fmi2SetFMUstate
    with the static-stiffness message in both FMUs (native: the instance left as it was;
    pythonfmu: its error state, as for its other refused restores)."""
    import struct  # noqa: PLC0415
    import zlib  # noqa: PLC0415
    U0, U1 = (fn * math.sqrt(9.81 * 3.0) for fn in (0.226, 0.677))
    params = memory_params({"wave_amplitude": 0.03, "wave_frequency": 5.0}, True, U0)
    refused = {}
    for which in ("native", "python"):
        log = Logged()
        s = open_slave(fmus[which], fmus["unzipped"][which], "restore_speed", log=log,
                       init=False)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        hosts.set_values(s, s.vr, params)
        s.exitInitializationMode()
        for k in range(10):
            s.doStep(k * 0.01, 0.01)
        state = s.getFMUstate()
        data = bytearray(s.serializeFMUstate(state))
        if which == "native":
            old, new = struct.pack("<d", U0), struct.pack("<d", U1)
            hits = [o for o in range(24, len(data) - 7, 8) if data[o:o + 8] == old]
            assert len(hits) == 2, hits          # the input's value and the sea state's
            for o in hits:
                data[o:o + 8] = new
            data[16:24] = struct.pack("<Q", zlib.crc32(bytes(data[24:])))
        else:
            text = data.decode()
            assert repr(U0) in text
            data = bytearray(text.replace(repr(U0), repr(U1)).encode())
        bad = s.deSerializeFMUstate(bytes(data))
        status = status_of(s.setFMUstate, bad)
        err = log.errors()
        print(f"\n{which}: {err[-1]}")
        assert status == 3
        assert (f"fmi2SetFMUstate: forward_speed = {U1:.4g} m/s (Froude number "
                f"0.677) is beyond the stable range of memory_speed_terms = 'stf'") in err[-1]
        refused[which] = err[-1]
        s.freeInstance()
    assert refused["native"] == refused["python"]         # the same message in both FMUs


def test_wave_table_sea_same_outputs_as_pythonfmu(fmus, speed, work):
    table = work / "waves.txt"
    table.write_text("# frequency amplitude phase\n4.0 0.01 0.3\n5.2 0.02 -1.0  # peak\n"
                     "\n6.1 0.008 2.5\n")
    params = memory_params({"sea_state": "table", "wave_table": str(table)}, True, speed)
    nat, _ = assert_agree(fmus, params, 150)
    assert nat[-1, REAL_OUTPUTS.index("encounter_frequency")] == \
        pytest.approx(5.2 + 5.2 ** 2 * speed / 9.81, rel=1e-12)


def test_dropped_energy_warning_and_output_same(fmus):
    """A spectrum with energy outside the database range: dropped_wave_energy_fraction > 1 %,
    logged as a warning by both FMUs with the same text."""
    params = memory_params({"sea_state": "jonswap", "significant_wave_height": 0.05,
                            "peak_period": 2.5}, False, 0.0)
    logs = {}
    for which in ("native", "python"):
        logs[which] = Logged()
        rows = drive(fmus, which, params, 3, log=logs[which])
        dropped = rows[0, REAL_OUTPUTS.index("dropped_wave_energy_fraction")]
        assert dropped > 0.01
    warn = [m for st, m in logs["native"].messages if st == 1]
    assert warn and warn == [m for st, m in logs["python"].messages if st == 1]
    assert "% of the spectrum's energy lies outside the database range" in warn[0]


SEA_BAD = [
    ({"wave_components": 0}, "wave_components = 0 is outside"),
    ({"peak_period": 0.0}, "peak_period = 0.0 is outside"),
    ({"peak_period": -1.0}, "peak_period = -1.0 is outside"),
    ({"significant_wave_height": 2000.0},       # refused by fmi2SetReal (physical_range)
     "significant_wave_height = 2000.0 m is out of range: allowed range [0, "),
    ({"peak_period": 2e4}, "peak_period = 20000.0 is outside"),
    ({"peak_enhancement": 30.0}, "peak_enhancement = 30.0 is outside"),
    ({"wave_seed": -3}, "wave_seed = -3 is outside"),
    ({"radiation_model": "frequency"}, "irregular seas need radiation_model = 'memory'"),
    ({"radiation_speed_terms": "gerritsma_beukelman"},
     "radiation_speed_terms = 'gerritsma_beukelman' is not available with radiation_model = "
     "'memory' (allowed there: ('stf',)): the modified strip theory"),
    ({"forward_speed": 40.0}, "forward_speed = 40.0 m/s is outside"),
    ({"sea_state": "table", "wave_table": "/nonexistent/waves.txt"}, "is not a readable file"),
    ({"sea_state": "table", "wave_table": "OUTSIDE"}, "component(s) outside the database"),
    ({"sea_state": "table", "wave_table": "TWO_COLUMNS"}, "need 3 columns"),
    ({"sea_state": "table", "wave_table": "NEGATIVE"}, "amplitudes >= 0"),
]


@pytest.mark.parametrize("bad,expected", SEA_BAD, ids=[str(b) for b, _ in SEA_BAD])
def test_bad_sea_parameters_same_status_and_message(fmus, work, bad, expected):
    files = {"OUTSIDE": "4.0 0.01 0.0\n60.0 0.01 0.0\n0.1 0.02 1.0\n",
             "TWO_COLUMNS": "4.0 0.01\n5.0 0.02\n", "NEGATIVE": "4.0 -0.01 0.0\n"}
    bad = dict(bad)
    if bad.get("wave_table") in files:
        path = work / f"{bad['wave_table']}.txt"
        path.write_text(files[bad["wave_table"]])
        bad["wave_table"] = str(path)
    params = dict({"sea_state": "jonswap", "radiation_model": "memory",
                   "significant_wave_height": 0.05, "peak_period": 1.4}, **bad)

    (st_n, msg_n, out_n), (st_p, msg_p, _) = (run_initialisation(fmus, w, params)
                                              for w in ("native", "python"))
    print("\n" + "\n".join(msg_n))
    assert st_n == st_p and 3 in st_n
    assert msg_n == msg_p
    assert any(expected in m for m in msg_n), msg_n
    assert all(math.isfinite(x) for x in out_n)


def run_initialisation(fmus, which, params):
    """Statuses of setting ``params``, exitInitializationMode and one doStep; the error
    messages; the outputs after them."""
    log = Logged()
    s = open_slave(fmus[which], fmus["unzipped"][which], "bad_sea", log=log, init=False)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    statuses = []
    for k, v in params.items():
        setter = (s.setString if isinstance(v, str) else
                  s.setInteger if isinstance(v, int) else s.setReal)
        statuses.append(status_of(setter, [s.vr[k]], [v]))
    statuses += [status_of(s.exitInitializationMode), status_of(s.doStep, 0.0, 0.01)]
    outputs = s.getReal([s.vr[k] for k in REAL_OUTPUTS])
    s.freeInstance()
    return statuses, log.errors(), outputs


@pytest.mark.parametrize("entry", native.MEMORY_MODEL_ONLY, ids=lambda e: e[0])
def test_memory_model_only_refused_by_native_naming_why(fmus, entry):
    """What the native memory model does not have (fmu_tools/native.py MEMORY_MODEL_ONLY) is
    refused at initialisation with the variable, its value, the allowed one and the reason --
    never silently ignored; where the Python SeaSimulator refuses it too (reason None), with its
    status and message, else the pythonfmu FMU runs it."""
    from fmu_src.catamaran_slave import VARIABLES  # noqa: PLC0415
    name, allowed, reason = entry
    value = [c for c in {v.name: v for v in VARIABLES}[name].choices if c not in allowed][-1]
    params = {"sea_state": "jonswap", "radiation_model": "memory",
              "significant_wave_height": 0.05, "peak_period": 1.4, name: value}
    st_n, msg_n, _ = run_initialisation(fmus, "native", params)
    st_p, msg_p, _ = run_initialisation(fmus, "python", params)
    assert st_n[-2] == 3, (st_n, msg_n)
    why = native.memory_refusal_reason(name, reason)
    assert (f"{name} = '{value}' is not available with radiation_model = 'memory' (allowed "
            f"there: {allowed!r}): {why}") in msg_n[0]
    if reason is None:
        assert (st_n, msg_n) == (st_p, msg_p)
    else:
        assert "not ported to the native FMU" in why and set(st_p) == {0}, (st_p, msg_p)


def test_sea_kernel_components_and_rng_equal_numpy(database, work):
    """The wave components of the C kernel (native/sea_state.c, numpy's default_rng in
    native/pcg64.c) equal fmu_src/sea_state.py's (make_sea: the components inside the database
    range, then the whole sea's outside them) for many seeds: phases and the outside
    components' amplitudes bit for bit, the PCG64 stream itself equals numpy's
    (tests/native_sea_driver.c, n_steps = 0 prints the components); an inside amplitude
    sqrt(2 m0 E_j) to 4 ulps of the cumulative energy fraction P (its bin energy E_j is the
    difference of P at the bin's edges, measured 2.8 ulps); frequencies to 1e-15 relative
    plus, outside the range, 4 ulps of the
    cumulative energy c: a frequency far in the tail is the inverse of a nearly flat c(w), and
    one ulp of c (~2.2e-16; numpy's SIMD exp/pow and libm's may differ by that) moves it by
    dw/dc x 2.2e-16."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import wave_frequency_range  # noqa: PLC0415
    from fmu_src.sea_state import WHOLE_SPECTRUM, jonswap_spectrum  # noqa: PLC0415
    from fmu_src.sea_state import spectrum_components  # noqa: PLC0415
    db = load_database(database)
    res = work / "sea_db.bin"
    native.write_database_resource(db, res)
    exe = _sea_driver(work)
    lo, hi = wave_frequency_range(db, 0.0)
    wp = 2.0 * math.pi / 1.4
    w = np.concatenate((np.linspace(WHOLE_SPECTRUM[0] * wp, lo, 20001),      # the outside
                        np.linspace(hi, WHOLE_SPECTRUM[1] * wp, 20001)))      # grids
    dwdc = {}
    for gam in (3.3, 1.0):
        S = jonswap_spectrum(w, 1.0, 1.4, gam)
        inc = 0.5 * (S[1:] + S[:-1]) * np.diff(w)
        inc[20000] = 0.0                                          # the gap (lo, hi)
        c = np.concatenate(([0.0], np.cumsum(inc)))
        with np.errstate(divide="ignore", over="ignore"):          # c flat (to rounding)
            dwdc[gam] = np.diff(w) / np.diff(c / c[-1])
    worst = worst_out = worst_ulps = worst_amp_ulps = 0.0
    n_out = 0
    seeds = [0, 1, 2, 7, 42, 1000, 65535, 2 ** 31 - 1] + list(range(100, 140))
    for seed in seeds:
        for sea, gam, n in ((1, 3.3, 150), (2, 1.0, 37)):
            out = subprocess.run([str(exe), str(res), str(sea), "1", "0.03", "5.0", "0.07",
                                  "1.4", repr(gam), str(seed), str(n), "-", "0.0", "0", "0.01"],
                                 capture_output=True, text=True, check=True).stdout
            got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
            ref = spectrum_components(0.07, 1.4, gam, n, seed, (lo, hi), whole=True)
            assert got.shape[0] == ref.frequency.size > n, seed
            assert np.array_equal(got[n:, 1], ref.amplitude[n:]), seed
            frac = ref.amplitude[:n] ** 2 / np.sum(ref.amplitude[:n] ** 2)   # E_j / E
            ulps = np.abs(got[:n, 1] / ref.amplitude[:n] - 1) * 2 * frac / 2.2e-16
            worst_amp_ulps = max(worst_amp_ulps, float(ulps.max()))
            assert np.array_equal(got[:, 2], ref.phase), seed           # = 2 pi u, the stream
            rel = np.abs(got[:, 0] - ref.frequency) / ref.frequency
            worst = max(worst, float(rel[:n].max()))
            f = ref.frequency[n:]
            i = np.clip(np.searchsorted(w, f) - 1, 0, w.size - 2)
            ulp_c = dwdc[gam][i] * 2.2e-16 / f                    # one ulp of c, relative
            worst_out = max(worst_out, float(rel[n:].max()))
            worst_ulps = max(worst_ulps, float(np.max((rel[n:] - 1e-15) / ulp_c)))
            n_out += f.size
    print(f"\ncomponents of {2 * len(seeds)} seas: inside the database range within "
          f"{worst:.3g} relative; {n_out} outside within {worst_out:.3g} (beyond 1e-15 at most "
          f"{worst_ulps:.2g} ulps of the cumulative energy); amplitudes inside within "
          f"{worst_amp_ulps:.2g} ulps of it")
    assert worst <= 1e-15
    assert worst_amp_ulps <= 4.0
    assert worst_ulps <= 4.0


def _sea_driver(work, *flags):
    """tests/native_sea_driver.c with the kernel, compiled with ``flags`` once per session
    (shared_builds; outside pytest: into ``work``)."""
    def compile_into(directory):
        exe = Path(directory) / ("sea_driver" + "".join(f.replace("-", "_") for f in flags))
        if not exe.exists():
            subprocess.run(["gcc", "-std=c99", "-O2", *flags, "-I", str(ROOT / "native"),
                            str(ROOT / "tests" / "native_sea_driver.c")]
                           + [str(ROOT / "native" / f) for f in native.KERNEL_SOURCES]
                           + ["-o", str(exe), "-lm"], check=True)
        return exe
    if shared_builds.session_directory() is None:
        return compile_into(work)
    return shared_builds.built_once("sea_driver", shared_builds.key_of(list(flags)),
                                    compile_into)


def test_sea_kernel_divergence_names_memory_speed_terms_as_python(database, work):
    """The physical-range guard of the C sea kernel (no FMI layer, so no static test before it:
    tests/native_sea_driver.c, 'stf' at Fn 0.677, regular wave 3 cm at 5 rad/s) stops the
    diverging motion with the same message as the Python SeaSimulator, its likely cause naming
    memory_speed_terms (issue 18)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.physical_range import PhysicalRangeError  # noqa: PLC0415
    from fmu_src.sea_simulator import SeaSimulator  # noqa: PLC0415
    db = load_database(database)
    res = work / "sea_db_diverge.bin"
    native.write_database_resource(db, res)
    U = 0.677 * math.sqrt(db.g * db.length)
    out = subprocess.run([str(_sea_driver(work)), str(res), "0", "1", "0.03", "5.0", "0", "1",
                          "3.3", "1", "150", "-", repr(U), "400", "0.05"],
                         capture_output=True, text=True).stdout
    c_msg = out.splitlines()[-1]
    sim = SeaSimulator(db, wave_amplitude=0.03, wave_frequency=5.0, forward_speed=U,
                       max_step_fraction=0.02, validity="ignore")
    with pytest.raises(PhysicalRangeError) as exc:
        for _ in range(400):
            sim.step(0.05)
    print("\n" + c_msg)
    assert c_msg == f"ERROR {exc.value}"
    assert "likely cause: forward speed beyond the stable range of the memory radiation model " \
           f"(forward_speed = {U:.4g} m/s, Froude number 0.677, memory_speed_terms = 'stf'; " \
           "'convected' has no static pitch divergence" in c_msg


_ONE_SEA_DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include "model.h"
#include "sea.h"
/* argv: resource, wave_components; prints the frequency strategy's verdict on a JONSWAP sea of
 * that many components and on the regular wave of the same functions (sea_state.c), then the
 * frequency strategy's first steps on that regular wave */
int main(int argc, char **argv) {
    CatDatabase db;
    CatWaves sea, one;
    CatSimulator sim;
    CatSimState p = {0};
    char err[CAT_ERRLEN];
    double lo, hi, out[N_OUTPUTS];
    int k;
    if (argc < 3 || cat_database_load(&db, argv[1], err)) { printf("ERROR %s\n", err); return 1; }
    cat_wave_frequency_range(&db, 0.0, &lo, &hi);
    if (cat_spectrum_components(0.06, 1.4, 3.3, atoi(argv[2]), 5, lo, hi, 0, &sea, err)) {
        printf("ERROR %s\n", err);
        return 1;
    }
    printf("%d %s\n", cat_sim_sea_problem(&sea, err), err);
    cat_regular_component(0.03, 5.0, &one);
    err[0] = 0;
    printf("%d %s\n", cat_sim_sea_problem(&one, err), err);
    p.ks.wave_amplitude = 0.03; p.ks.wave_frequency = 5.0; p.ramp_periods = 2.0;
    p.max_step_fraction = 0.02; p.mode = CAT_QUASI_NONLINEAR; p.validity = CAT_VALIDITY_IGNORE;
    if (cat_sim_init(&sim, &db, &p, err)) { printf("ERROR %s\n", err); return 1; }
    for (k = 0; k < 50; k++) {
        if (cat_sim_step(&sim, 0.01, err) || cat_sim_outputs(&sim, out, err)) {
            printf("ERROR %s\n", err);
            return 1;
        }
        printf("%.17g %.17g %.17g\n", out[O_TIME], out[O_WAVE_ELEVATION_CG], out[O_HEAVE]);
    }
    cat_sim_free(&sim); cat_waves_free(&sea); cat_waves_free(&one); cat_database_free(&db);
    return 0;
}
"""


def test_frequency_strategy_takes_one_component_of_the_sea(database, work):
    """The C frequency strategy takes its wave from the sea of sea_state.c (issue 19: the
    regular wave is a one-component sea): a JONSWAP sea of 40 components made by the memory
    strategy's functions is refused with the reason of the Python configuration_problem
    (irregular seas need radiation_model = 'memory'), the one regular component accepted, and
    the wave it then runs on is zeta0 R(t) cos(omega_e t) at x = 0 with the Python
    Simulator's heave (the kernel alone, no FMI layer)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import Simulator  # noqa: PLC0415
    from fmu_src.simulator import configuration_problem  # noqa: PLC0415
    db = load_database(database)
    res = work / "one_sea_db.bin"
    native.write_database_resource(db, res)
    src = work / "one_sea_driver.c"
    src.write_text(_ONE_SEA_DRIVER)
    exe = work / "one_sea_driver"
    subprocess.run(["gcc", "-std=c99", "-O2", "-I", str(ROOT / "native"), str(src)]
                   + [str(ROOT / "native" / f) for f in native.KERNEL_SOURCES]
                   + ["-o", str(exe), "-lm"], check=True)
    lines = subprocess.run([str(exe), str(res), "40"], capture_output=True, text=True,
                           check=True).stdout.splitlines()
    reason = configuration_problem("frequency", "jonswap")
    assert lines[0].startswith("1 radiation_model = 'frequency' takes one regular wave, not a "
                               "sea of 40 components")
    assert reason.split(": ", 1)[1] in lines[0]      # the Python reason, word for word
    assert lines[1] == "0 "
    got = np.array([[float(v) for v in line.split()] for line in lines[2:]])
    sim = Simulator(db, wave_amplitude=0.03, wave_frequency=5.0, forward_speed=0.0,
                    ramp_periods=2.0, max_step_fraction=0.02, validity="ignore")
    we = sim.radiation.omega_e
    ramp = 2.0 * 2 * math.pi / we
    t = got[:, 0]
    r = np.where(t < ramp, 0.5 * (1 - np.cos(np.pi * t / ramp)), 1.0)
    np.testing.assert_allclose(got[:, 1], 0.03 * r * np.cos(we * t), rtol=0, atol=1e-15)
    heave = []
    for _ in range(50):
        sim.step(0.01)
        heave.append(sim.outputs()["heave"])
    assert np.max(np.abs(got[:, 2] - heave)) <= 1e-12 * np.max(np.abs(heave))


def test_pcg64_stream_equals_numpy_default_rng(work):
    """random() of native/pcg64.c against numpy.random.default_rng(seed).random() for 200
    seeds up to 2^63 - 1 (one and two 32-bit entropy words), 2000 numbers each: bit-identical."""
    src = work / "pcg_driver.c"
    src.write_text('#include <stdio.h>\n#include <stdlib.h>\n#include "pcg64.h"\n'
                   "int main(int c, char **v) { CatPcg64 g; int i, n = atoi(v[2]);\n"
                   "  cat_pcg64_seed(&g, strtoull(v[1], 0, 10));\n"
                   '  for (i = 0; i < n; i++) printf("%.17g\\n", cat_pcg64_random(&g));\n'
                   "  return c < 3; }\n")
    exe = work / "pcg_driver"
    subprocess.run(["gcc", "-std=c99", "-O2", "-I", str(ROOT / "native"), str(src),
                    str(ROOT / "native" / "pcg64.c"), "-o", str(exe)], check=True)
    rng = np.random.default_rng(2024)
    seeds = [0, 1, 2 ** 32 - 1, 2 ** 32, 2 ** 63 - 1] + [int(v) for v in
                                                         rng.integers(0, 2 ** 63 - 1, 195)]
    for seed in seeds:
        out = subprocess.run([str(exe), str(seed), "2000"], capture_output=True, text=True,
                             check=True).stdout
        got = np.array([float(v) for v in out.split()])
        assert np.array_equal(got, np.random.default_rng(seed).random(2000)), seed


@pytest.mark.parametrize("simd", ["default", "sse2", "portable"])
def test_sea_kernel_equals_python_sea_simulator(database, work, speed, simd):
    """The sea kernel alone (tests/native_sea_driver.c, no FMI layer) against the Python
    SeaSimulator, every output after each of 80 steps of 0.01 s: JONSWAP quasi-non-linear at
    Fn 0.226 with the speed halved at step 40, Pierson-Moskowitz linear at Fn 0 and 0.226 (the
    at-rest read-out vectors with the convected end terms, issue 21); with the
    station loop the CPU selects (AVX where it has it, issue 21), with the SSE2 loop
    (-DCAT_NO_AVX) and with the portable C loops (-DCAT_NO_SIMD, what non-x86 targets
    compile)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import OUTPUT_NAMES  # noqa: PLC0415
    from fmu_src.sea_simulator import SeaSimulator  # noqa: PLC0415
    db = load_database(database)
    res = work / "sea_db.bin"
    native.write_database_resource(db, res)
    exe = _sea_driver(work, *{"default": [], "sse2": ["-DCAT_NO_AVX"],
                              "portable": ["-DCAT_NO_SIMD"]}[simd])
    for sea, mode, U, change in (("jonswap", 1, speed, 40), ("pierson_moskowitz", 0, 0.0, -1),
                                 ("pierson_moskowitz", 0, speed, -1)):   # linear: the U terms
        args = [str(exe), str(res), str(("regular", "jonswap", "pierson_moskowitz").index(sea)),
                str(mode), "0.03", "5.0", "0.08", "1.4", "3.3", "5", "150", "-", repr(U), "80",
                "0.01"] + ([str(change), repr(0.5 * U)] if change >= 0 else [])
        out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
        got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
        sim = SeaSimulator(db, sea_state=sea, significant_wave_height=0.08, peak_period=1.4,
                           wave_seed=5, forward_speed=U, max_step_fraction=0.02,
                           mode=("linear", "quasi_nonlinear")[mode])
        ref = []
        for k in range(80):
            if k == change:
                sim.set_forward_speed(0.5 * U)
            sim.step(0.01)
            o = sim.outputs()
            ref.append([o[name] for name in OUTPUT_NAMES])
        ref = np.array(ref)
        # the load outputs are not the kernel's (loads.c, after it: checked through the FMUs
        # and tests/test_native_station_forces.py); cat_outputs leaves them NaN
        keep = [j for j, name in enumerate(OUTPUT_NAMES) if name not in LOAD_OUTPUTS]
        assert np.all(np.isnan(np.delete(got, keep, axis=1)))
        got, ref = got[:, keep], ref[:, keep]
        diff = np.max(np.abs(got - ref), axis=0)
        err = np.where(diff == 0, 0.0, diff / np.maximum(np.max(np.abs(ref), axis=0), 1e-300))
        print(f"\nsea kernel ({simd}) vs SeaSimulator, {sea}: {err.max():.3g} "
              f"({[n for n in OUTPUT_NAMES if n not in LOAD_OUTPUTS][int(np.argmax(err))]})")
        assert err.max() <= RTOL


# ------------------------------------------------------------------------------ loads (issue 20)
@pytest.fixture(scope="module")
def wet_deck_fmus(work):
    """Both FMUs (linux64) of the small Wigley catamaran with a wet-deck 8 cm above the design
    waterline (database_builder Hull.wetdeck_height): the FMUs have the wet_deck_clearance_*
    outputs."""
    path = shared_builds.builder_database(work / "wet_deck.nc", _write_wet_deck_database)
    return dict(both_fmus(path, work / "wet_deck", platforms=["linux64"]), database=path)


def _write_wet_deck_database(path):
    import dataclasses  # noqa: PLC0415
    from database_builder.database import build_database, default_grid, write_database  # noqa
    from database_builder.hull import wigley_catamaran  # noqa: PLC0415
    hull = wigley_catamaran(n_stations=11, n_points=9)
    hull = dataclasses.replace(hull, wetdeck_height=hull.design_draught + 0.08)
    grid = default_grid(hull, n_draughts=6, n_omega=12, n_wavenumber=8, n_panels=8)
    write_database(build_database(hull, grid, workers=1, progress=False), path)
    return path


@pytest.mark.parametrize("case", ["frequency_qnl", "memory_jonswap_qnl"])
def test_wet_deck_clearances_and_loads_same_as_pythonfmu(wet_deck_fmus, speed, case):
    """A hull with a wet-deck: the clearances and the loads of the native FMU equal the
    pythonfmu FMU's to 1e-12 of the run's max; and the clearance is, at every step, the wet-deck
    height minus the at-rest draught minus the relative motion at that x (an independent
    recomputation from the FMU's own outputs: (W1) with eq. 3)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.model import HullModel  # noqa: PLC0415
    names = REAL_OUTPUTS + WET_DECK_OUTPUTS
    params = ({"wave_amplitude": 0.04, "wave_frequency": 5.0, "forward_speed": speed,
               "ramp_periods": 1.0, "point_x": -0.6} if case == "frequency_qnl" else
              {"radiation_model": "memory", "sea_state": "jonswap",
               "significant_wave_height": 0.08, "peak_period": 1.4, "wave_seed": 5,
               "forward_speed": speed, "ramp_periods": 1.0, "point_x": 0.9})
    nat, _ = assert_agree(wet_deck_fmus, params, 150, dt=0.02, outputs=names)
    db = load_database(wet_deck_fmus["database"])
    hull = HullModel(db)
    s0, t0 = hull.static_offset
    h = db.attrs["wetdeck_height"]
    col = {k: nat[:, names.index(k)] for k in names}
    for where, x in (("bow", hull.x[-1]), ("point", params["point_x"])):
        d_rest = db.design_draught + s0 + t0 * x
        ref = h - d_rest - col[f"{where}_relative_motion"]
        np.testing.assert_allclose(col[f"wet_deck_clearance_{where}"], ref, rtol=0,
                                   atol=1e-13 * h)
    assert np.ptp(col["wet_deck_clearance_bow"]) > 0.01      # the water moves under the deck
    assert np.ptp(col["vertical_bending_moment"]) > 1e-3 * np.abs(col["vertical_bending_moment"]).max()


@pytest.mark.parametrize("model", ["frequency", "memory"])
def test_loads_off_same_as_pythonfmu(fmus, speed, model):
    """loads = false (the switch of issue 20's cost rule): the six load outputs are 0 in both
    FMUs and every other output is bit for bit the one of loads = true (nothing else changes)."""
    params = {"wave_amplitude": 0.04, "wave_frequency": 5.0, "forward_speed": speed,
              "ramp_periods": 1.0}
    if model == "memory":
        params = dict(params, radiation_model="memory", sea_state="jonswap",
                      significant_wave_height=0.08, peak_period=1.4)
    off, _ = assert_agree(fmus, dict(params, loads=False), 60, dt=0.02)
    on = drive(fmus, "native", params, 60, dt=0.02)
    loads = [REAL_OUTPUTS.index(k) for k in LOAD_OUTPUTS[:6]]
    assert np.all(off[:, loads] == 0.0)
    wave = [REAL_OUTPUTS.index(k) for k in ("wave_induced_shear_force",
                                             "wave_induced_bending_moment")]
    assert np.all(np.abs(on[:, wave]).max(axis=0) > 0)    # loads = true: real loads there
    rest = [j for j in range(on.shape[1]) if j not in loads]
    assert np.array_equal(off[:, rest], on[:, rest])
