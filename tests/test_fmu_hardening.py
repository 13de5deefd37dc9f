"""The FMU as a hostile host drives it (issue 8): crashes, lost messages, silent nonsense.

Every misuse case runs in its own process (tests/fmu_probe.py: ctypes, no fmpy wrappers; fmpy's
simulate_fmu for the reported reproducers; the repo's C host; fmuCheck), so a crash is a failing
exit status, not a dead pytest.  The validity checks are also tested directly on the Simulator.
"""
from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmu_src.model import Simulator  # noqa: E402
from fmu_src.validity import (BREAKING_STEEPNESS, PITCH_LIMIT, ModelValidityError,  # noqa: E402
                              breaking_steepness_problem)
from fmu_tools import hosts  # noqa: E402
from test_fmu import database, db, fmu, ride_fmu, unzipped, work  # noqa: E402,F401 (fixtures)
from test_fmu_infrastructure import fmucheck_path  # noqa: E402

PROBE = Path(__file__).with_name("fmu_probe.py")


def run_python(args, timeout=120, env=None):
    """Run python with ``args`` in a subprocess: (returncode, stdout + stderr)."""
    env = dict(os.environ if env is None else env)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    p = subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=timeout,
                       env=env, cwd=str(ROOT))
    return p.returncode, p.stdout + p.stderr


def probe(case, fmu_dir, *args):
    """tests/fmu_probe.py CASE in a subprocess; its JSON result (the process must exit 0)."""
    rc, out = run_python([str(PROBE), case, str(fmu_dir), *map(str, args)])
    assert rc == 0, f"probe {case} exited with {rc} (a crash is < 0 or >= 128):\n{out[-3000:]}"
    line = [x for x in out.splitlines() if x.startswith("RESULT ")][-1]
    return json.loads(line[len("RESULT "):])


def texts(messages, status=None):
    return [m for s, m in messages if status is None or s == status]


# ------------------------------------------------------------------------------ crashes
def test_D1_percent_in_user_text_is_escaped_in_log_messages(fmu):
    """The reported reproducer (fmpy 10/10 crashes before): a '%s%s...' string parameter echoed
    in the error message, with fmpy's formatting logger (debug_logging=True)."""
    code = ("from fmpy import simulate_fmu\n"
            "try:\n"
            f"    simulate_fmu({str(fmu)!r}, stop_time=0.1, start_values={{'mode': '%s%s%s%s%s%s'}},"
            " debug_logging=True)\n"
            "except Exception as e:\n"
            "    print('RAISED', e)\n")
    rc, out = run_python(["-c", code])
    assert rc == 0, out
    assert "mode = '%s%s%s%s%s%s' is not allowed; allowed values: 'linear'" in out, out
    assert "RAISED fmi2SetString failed with status 3" in out


def test_simulate_twice_in_one_process_the_first_folder_deleted(fmu):
    """fmpy's simulate_fmu twice in one Python process: each call unpacks the FMU into a new
    temporary folder and deletes it afterwards, so the second instantiation meets the slave's
    modules cached in sys.modules with the deleted folder's paths (it segfaulted, exit 139:
    fmi2Instantiate failed reading a source file there and pythonfmu 0.7.0 crashed freeing the
    half-built instance).  Both runs must give the same record."""
    code = ("import numpy as np\n"
            "from fmpy import simulate_fmu\n"
            "r = [simulate_fmu(%r, stop_time=0.2, output_interval=0.05, output=['heave', 'pitch'])"
            " for _ in range(2)]\n"
            "print('SAME', all(np.array_equal(r[0][n], r[1][n]) for n in ('heave', 'pitch')),"
            " float(np.abs(r[0]['heave']).max()) > 0)\n" % str(fmu))
    rc, out = run_python(["-c", code])
    assert rc == 0, f"exit {rc}:\n{out[-3000:]}"
    assert "SAME True True" in out, out


def test_D2_resource_uris_that_pythonfmu_cannot_decode(fmu, tmp_path):
    """Folders with '#', non-ASCII letters, '%' and spaces (fmpy's Path.as_uri()), RFC 8089 forms
    file:/p and file://localhost/p, and a missing folder (NULL + message, no crash)."""
    uris = []
    for name in ("a#b", "jürgen", "x%25y", "sp ace"):
        d = hosts.extract_fmu(fmu, tmp_path / name)
        uris.append((d / "resources").as_uri())
    res = str(hosts.extract_fmu(fmu, tmp_path / "plain") / "resources")
    uris += [f"file:{res}", f"file://localhost{res}", f"file://{res}/", res]
    missing = (tmp_path / "missing" / "resources").as_uri()
    remote = f"file://elsewhere{res}"
    result = probe("uri", tmp_path / "plain", *uris, missing, remote)
    for uri in uris:
        assert result[uri]["instance"] and result[uri]["statuses"] == [0, 0, 0, 0], (uri, result[uri])
    assert not result[missing]["instance"]
    assert any("does not exist" in m and "missing" in m for m in texts(result[missing]["messages"], 3))
    assert not result[remote]["instance"]
    assert any("'elsewhere'" in m for m in texts(result[remote]["messages"], 3))
    # the reported fmpy reproducer: extract into a folder with '#', then FMU2Slave.instantiate()
    code = ("import fmpy\nfrom fmpy import read_model_description\n"
            "from fmpy.fmi2 import FMU2Slave\n"
            f"d = fmpy.extract({str(fmu)!r}, {str(tmp_path / 'fmpy#dir')!r})\n"
            f"md = read_model_description({str(fmu)!r})\n"
            "s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier='CatamaranMotions',"
            " instanceName='x')\n"
            "s.instantiate(); s.setupExperiment(startTime=0); s.enterInitializationMode()\n"
            "s.exitInitializationMode(); s.doStep(0, 0.01); print('STEPPED'); s.terminate();"
            " s.freeInstance()\n")
    rc, out = run_python(["-c", code])
    assert rc == 0 and "STEPPED" in out, out


def test_D3_D10_state_and_string_misuse_is_fmi2Error_never_fatal(unzipped):
    """NULL FMU states, invalid UTF-8, a too small serialisation buffer: fmi2Error with a message,
    and a clean process exit (3 runs; the exit crash was 7 of 20 before)."""
    for _ in range(3):
        r = probe("state", unzipped)
        for key in ("set_state_null", "size_of_null", "set_string_invalid_utf8",
                    "set_string_null", "get_state_null", "serialize_small",
                    "serialize_null_buffer", "deserialize_null"):
            assert r[key] == 3, (key, r)
        for key in ("step", "get_state", "serialize", "deserialize", "set_restored",
                    "free_null_state"):
            assert r[key] == 0, (key, r)
        # the refused SetStrings put the instance into the error state (issue 17 item 12), which
        # the state saved after them keeps: its restore is refused in doStep like the original
        assert r["step_after_restore"] == 3, r
        assert r["free_states"] == [0, 0]
        misuse = texts(r["messages_misuse"], 3)
        assert any("fmi2SetFMUstate: FMUstate is NULL" in m for m in misuse)
        assert any("value reference" in m and "not valid UTF-8" in m for m in misuse)
        small = texts(r["messages_small"], 3)
        assert any("the state needs" in m for m in small), small


def test_null_instantiate_arguments_wrong_guid_and_model_exchange(unzipped):
    r = probe("instantiate", unzipped)
    expected = {"null_name": "instanceName is NULL", "empty_name": "instanceName is empty",
                "null_resources": "fmuResourceLocation is NULL",
                "wrong_guid": "does not match this FMU's guid",
                "null_guid": "does not match this FMU's guid",
                "model_exchange": "co-simulation only"}
    for key, text in expected.items():
        assert not r[key]["instance"], key
        assert any(text in m for m in texts(r[key]["messages"], 3)), (key, r[key])
    for key in ("null_logger", "null_callbacks"):   # FMI 2.0 requires them: NULL, no crash
        assert r[key] == {"instance": False}, r[key]


# ------------------------------------------------------------------------------ messages
def test_D4_errors_reach_the_logger_with_logging_off(fmu):
    """simulate_fmu without debug_logging (loggingOn = fmi2False): the reason is logged."""
    code = ("from fmpy import simulate_fmu\n"
            "try:\n"
            f"    simulate_fmu({str(fmu)!r}, stop_time=0.1, start_values={{'wave_frequency': 20.0}})\n"
            "except Exception as e:\n"
            "    print('RAISED', e)\n")
    rc, out = run_python(["-c", code])
    assert rc == 0, out
    assert "wave_frequency = 20.0 rad/s is outside the allowed range [1.5, 7.5] rad/s" in out, out
    assert "Python runtime" not in out          # debug (fmi2OK) messages stay gated


def test_D7_D8_D11_D13_call_sequence_errors_and_debug_log_categories(unzipped):
    r = probe("calls", unzipped)
    assert r["terminate"] == 0 and r["step_after_terminate"] == 3            # D7
    assert any("after fmi2Terminate" in m for m in texts(r["messages_terminate"], 3))
    assert r["reset"] == 0 and r["after_reset"] == [0, 0, 0, 0]
    assert r["setup_nan"] == 3 and r["setup_stop_before_start"] == 3         # D8
    assert any("startTime = nan is not finite" in m for m in texts(r["messages_setup"], 3))
    assert r["step_half_second_off"] == 3                                    # D11
    assert any("by more than 1e-06 s" in m for m in texts(r["messages_time"], 3))
    assert r["steps_at_1e9"] == [0, 0, 0]          # an exact host at t = 1e9 s is accepted
    assert r["get_unknown"] == 3                                             # D13
    assert r["get_unknown_values"][0] == pytest.approx(0.03)  # the valid reference's value
    assert any("value reference 9999 is not a Real variable" in m
               for m in texts(r["messages_unknown"], 3)), r["messages_unknown"]
    assert r["step_after_unknown"] == 0            # the instance is not in the error state
    assert any("Python runtime" in m for m in r["debug_with_logging_on"])   # debug when on
    assert r["bad_category"] == 3 and r["error_only_category"] == 0 and r["logging_off"] == 0
    assert any("log category 'logNonsense' is not defined by this FMU" in m
               for m in r["messages_category"])


def test_D13_sinkage_message_names_the_allowed_range(db):
    """The stated range is the real one: its upper end itself is refused as 'at or above' the
    top level (it was reported as 'above' before), just inside either end is accepted."""
    with pytest.raises(ValueError) as exc:
        Simulator(db, sinkage=0.5)
    text = str(exc.value)
    assert "allowed: sinkage in (" in text and "no trim at sinkage = 0.5 m" in text, text
    lo, hi = (float(v) for v in text.split("sinkage in (")[1].split(")")[0].split(","))
    assert lo < 0.0 < hi
    with pytest.raises(ValueError, match="at or above the top database level"):
        Simulator(db, sinkage=hi * (1.0 + 1e-7))
    Simulator(db, sinkage=0.99 * hi)
    Simulator(db, sinkage=0.99 * lo)
    with pytest.raises(ValueError, match="every section dry"):
        Simulator(db, sinkage=1.01 * lo)
    with pytest.raises(ValueError) as exc:
        Simulator(db, trim=0.5)
    t_lo, t_hi = (float(v) for v in str(exc.value).split("trim in (")[1].split(")")[0].split(","))
    Simulator(db, trim=0.99 * t_hi)
    Simulator(db, trim=0.99 * t_lo)


# ------------------------------------------------------------------------------ validity
def test_breaking_steepness_limit_and_components():
    assert BREAKING_STEEPNESS == pytest.approx(0.142, abs=1e-3)        # Michell (1893)
    assert breaking_steepness_problem(1.0, 7.0) is None                 # exactly 1/7
    msg = breaking_steepness_problem(1.0, 6.9)
    assert msg and "H/lambda = 0.145 > 1/7" in msg
    # components of a sea: the steepest offender is named; the sea state separately
    msg = breaking_steepness_problem([0.1, 1.2, 1.0], [7.0, 7.0, 6.0], what="the sea")
    assert "component index 1" in msg and "H/lambda = 0.171" in msg    # 1.2/7 > 1.0/6
    assert breaking_steepness_problem([0.1, 0.2], [7.0, 7.0]) is None
    assert breaking_steepness_problem(0.0, 0.0) is None                 # calm water
    assert "sea state" in breaking_steepness_problem(3.0, 20.0, what="the sea state")


def _steep_wave(db, **kw):
    """zeta0 = 0.2 m at w0 = 5 rad/s (lambda = 2.47 m): H/lambda = 0.16, deck reached,
    pitch far beyond the small-angle limit (the issue's silent-nonsense case; 0.5 m, H/lambda =
    0.41, pitches the hull beyond 45 deg, outside the physically possible range: issue 17)."""
    return Simulator(db, wave_amplitude=0.2, wave_frequency=5.0, ramp_periods=1.0, **kw)


def test_simulator_validity_warns_once_per_episode(db):
    messages = []
    sim = _steep_wave(db, on_validity_warning=messages.append)
    over = 0
    for _ in range(300):
        sim.step(0.01)
        over += abs(sim.state[1]) > PITCH_LIMIT
    kinds = {k: sum(k in m for m in messages) for k in
             ("steeper than breaking", "deck edge", "small-angle limit")}
    print(f"\n{over} of 300 steps with |pitch| > 10 deg; messages: {kinds}")
    assert over >= 20                                  # many steps beyond the pitch limit ...
    assert kinds == {"steeper than breaking": 1, "deck edge": 1, "small-angle limit": 1}
    assert all(m.startswith("outside the validity range of the model") for m in messages)


def test_simulator_validity_error_rolls_the_step_back(db):
    sim = _steep_wave(db, validity="error")
    with pytest.raises(ModelValidityError, match="steeper than breaking"):
        sim.step(0.01)                                 # the wave itself is invalid
    assert sim.time == 0.0 and list(sim.state) == [0.0, 0.0, 0.0, 0.0]
    # zeta0 = 0.1 m (H/lambda = 0.08): valid at first, the bow reaches the deck after the ramp
    sim = Simulator(db, wave_amplitude=0.1, wave_frequency=5.0, ramp_periods=1.0,
                    validity="error")
    ref = Simulator(db, wave_amplitude=0.1, wave_frequency=5.0, ramp_periods=1.0,
                    validity="ignore")
    with pytest.raises(ModelValidityError, match="deck edge") as exc:
        for _ in range(300):
            sim.step(0.01)
            ref.step(0.01)
    assert 0.0 < sim.time < 3.0, exc.value
    assert sim.time == ref.time and list(sim.state) == list(ref.state)  # failed step: no change


@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
def test_deck_edge_message_says_what_the_mode_does_above_the_database(db, mode):
    """Above the top database level quasi-non-linear mode clamps the coefficients; linear mode
    evaluates them at the at-rest draught, so its message must not claim a clamp."""
    sim = Simulator(db, wave_amplitude=0.1, wave_frequency=5.0, ramp_periods=1.0,
                    validity="error", mode=mode)
    with pytest.raises(ModelValidityError, match="deck edge") as exc:
        for _ in range(300):
            sim.step(0.01)
    text = str(exc.value)
    assert "above the top database level" in text
    if mode == "linear":
        assert "nothing clamped" in text and "coefficients are clamped" not in text
    else:
        assert "the coefficients are clamped" in text


def test_simulator_validity_silent_in_the_valid_range_and_when_ignored(db):
    messages = []
    sim = Simulator(db, wave_amplitude=0.03, wave_frequency=5.0, forward_speed=1.0,
                    ramp_periods=1.0, on_validity_warning=messages.append)
    for _ in range(500):
        sim.step(0.01)
    assert messages == []
    sim = _steep_wave(db, validity="ignore", on_validity_warning=messages.append)
    for _ in range(100):
        sim.step(0.01)
    assert messages == []
    with pytest.raises(ValueError, match="validity = 'sometimes' is not one of"):
        Simulator(db, validity="sometimes")


def test_fmu_validity_warn_error_ignore(unzipped):
    """In the FMU (subprocess): fmi2Warning from the doStep that starts an episode, one message
    per episode; 'error': fmi2Error and the step rolled back; 'ignore': fmi2OK throughout."""
    warn = probe("validity", unzipped, "warn", 0.2, 300)
    n_warn = warn["statuses"].count(1)
    assert warn["statuses"][0] == 1 and 3 not in warn["statuses"]
    warnings = texts(warn["messages"], 1)
    assert 3 <= len(warnings) <= 6 and n_warn <= len(warnings), warnings
    assert any("steeper than breaking" in m for m in warnings)
    assert any("small-angle limit" in m for m in warnings)
    err = probe("validity", unzipped, "error", 0.2, 300)
    assert err["statuses"] == [3]
    assert err["rollback"]["pitch_after"] == err["rollback"]["pitch_before"]
    assert any("validity = 'error'" in m for m in texts(err["messages"], 3))
    quiet = probe("validity", unzipped, "ignore", 0.2, 100)
    assert set(quiet["statuses"]) == {0} and texts(quiet["messages"], 1) == []
    # the zeta0 = 1e30 m case is refused by fmi2SetReal since issue 17 (item 9:
    # tests/test_physical_range.py)


def test_fmu_validity_with_the_memory_model(unzipped):
    """radiation_model = 'memory' (SeaSimulator), the same regular-wave case in a subprocess:
    the same statuses and messages as the regular model's (fmu_src/validity.py reused)."""
    warn = probe("validity", unzipped, "warn", 0.2, 300, "memory")
    warnings = texts(warn["messages"], 1)
    assert warn["statuses"][0] == 1 and 3 not in warn["statuses"]
    kinds = [sum(k in m for m in warnings) for k in
             ("steeper than breaking: H/lambda", "deck edge", "small-angle limit")]
    assert kinds == [1, 1, 1], warnings
    err = probe("validity", unzipped, "error", 0.2, 300, "memory")
    assert err["statuses"] == [3]
    assert err["rollback"]["pitch_after"] == err["rollback"]["pitch_before"]
    assert any("validity = 'error'" in m for m in texts(err["messages"], 3))


# ------------------------------------------------------------------------------ fmuCheck
FMUCHECK_RUNS = int(os.environ.get("FMUCHECK_RUNS", "20"))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fmuCheck.linux64 is Linux-only")
def test_fmucheck_both_fmus_clean_in_consecutive_runs(fmu, ride_fmu, work):
    """The FMI compliance checker on CatamaranMotions and RideControl: 0 warnings, 0 errors and
    exit status 0 in FMUCHECK_RUNS (20) runs each, half of them with a preloaded libpython."""
    checker = fmucheck_path()
    if checker is None:
        pytest.skip("fmuCheck not found: set FMUCHECK=/path/to/fmuCheck.linux64 (see "
                    "/work/shared/tools/fmucheck/README.md)")
    jobs = []
    for f in (fmu, ride_fmu):
        for i in range(FMUCHECK_RUNS):
            jobs.append((f, i % 2 == 1, work / f"fmucheck_{f.stem}_{i}"))

    def run(job):
        f, preload, out = job
        out.mkdir(exist_ok=True)
        env = hosts.non_python_host_env(preload=preload)
        if not preload:
            for key in ("LD_PRELOAD", "PYTHONPATH", "PYTHONHOME"):
                env.pop(key, None)
        p = subprocess.run([checker, "-h", "0.01", "-s", "0.05", "-l", "3", "-o",
                            str(out / "out.csv"), "-t", str(out), str(f)],
                           capture_output=True, text=True, timeout=120, env=env)
        text = p.stdout + p.stderr
        clean = p.returncode == 0 and "0 Warning(s)" in text and "0 Error(s)" in text
        return clean, f.stem, preload, p.returncode, text[-1500:]

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(run, jobs))
    bad = [r for r in results if not r[0]]
    print(f"\nfmuCheck {checker}: {len(results)} runs, {len(bad)} not clean")
    assert not bad, bad[0]


# ------------------------------------------------------------------------------ Python runtime
@pytest.fixture(scope="module")
def c_host(work):
    return hosts.compile_c_host(work / "fmi2_host_hardening")


def _moved_runtime_copy(unzipped, target):
    """A copy of the unpacked FMU whose recorded libpython / site-packages do not exist."""
    shutil.copytree(unzipped, target)
    cfg = target / "resources" / "fmu_tools_shim.txt"
    lines = []
    for line in cfg.read_text().splitlines():
        key = line.split("=", 1)[0]
        if key in ("libpython", "pythonpath"):
            line = f"{key}=/nonexistent/{key}"
        lines.append(line)
    cfg.write_text("\n".join(lines) + "\n")
    return target


def _bare_env(path):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "FMU_TOOLS_", "LD_PRELOAD", "PYTEST_", "VIRTUAL_ENV"))}
    env["PATH"] = path
    return env


def test_runtime_python_found_on_path_when_recorded_paths_are_gone(c_host, unzipped, fmu, work):
    d = _moved_runtime_copy(unzipped, work / "moved_runtime")
    model, guid = hosts.write_variables_file(fmu, work / "vars_moved.txt")
    bindir = str(Path(sys.executable).parent)
    args = (c_host, d, model, guid, work / "vars_moved.txt")
    # python3 on PATH (its sysconfig gives libpython, its site the packages): the FMU runs
    r = hosts.run_c_host(*args, stop=0.05, step=0.01, env=_bare_env(bindir + ":/usr/bin:/bin"))
    assert r.returncode == 0 and "OK failures=0" in r.stdout, r.stdout[-3000:] + r.stderr[-2000:]
    assert f"Python runtime: {bindir}/python3 (Python 3." in r.stdout, r.stdout[:2000]
    # nothing usable: NULL from fmi2Instantiate with what was tried and how to fix it
    r = hosts.run_c_host(*args, stop=0.05, step=0.01, env=_bare_env("/nonexistent"))
    assert r.returncode != 0 and "fmi2Instantiate returned NULL" in r.stdout, r.stdout
    for text in ("no usable Python runtime", "FMU_TOOLS_LIBPYTHON: not set",
                 "recorded libpython /nonexistent/libpython: not found",
                 "python3 on PATH: not found (PATH=/nonexistent)", "Fix: put a python3"):
        assert text in r.stdout, (text, r.stdout)


def test_runtime_python_without_numpy_is_rejected_with_the_reason(c_host, unzipped, fmu, work):
    venv = work / "venv_no_numpy"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True,
                   timeout=120)
    d = _moved_runtime_copy(unzipped, work / "moved_runtime_venv")
    model, guid = hosts.write_variables_file(fmu, work / "vars_venv.txt")
    r = hosts.run_c_host(c_host, d, model, guid, work / "vars_venv.txt", stop=0.05, step=0.01,
                         env=_bare_env(f"{venv}/bin"))
    assert "fmi2Instantiate returned NULL" in r.stdout, r.stdout
    assert f"{venv}/bin/python3: numpy and scipy do not import" in r.stdout, r.stdout
    assert "No module named 'numpy'" in r.stdout
