"""Regression matrix of the Python simulators (issue 19): short runs (a few s of model time)
of every option, both sea kinds, both modes and both radiation models, at the Python API and
through the pythonfmu FMU (fmpy), recorded BEFORE the one-simulator refactoring so that the
refactored code can be held to it (tests/test_regression_simulators.py).

    PYTHONPATH=$PWD python tests/regression/record_simulators.py          # record (both parts)
    PYTHONPATH=$PWD python tests/regression/record_simulators.py --check  # compare, print

The reference is tests/references/simulators_regression.npz (compressed, 0.66 MB; per case the
outputs of every step, the final state, the SHA-256 of the serialized state, per-station sums of
the memory states and the messages / FMI statuses), recorded with the code of commit 00885c8
(before issue 19) on the shipped database (build.py's default grid), then re-recorded once after
the one memory fit of issue 18 (which changes every memory-model case and removed the resolved
fit's case; the frequency-model cases were checked bit-identical across the re-recording)
and once more for the FMU's new log line 'memory fit read from memory_fit.npz' (the only
difference: every output of the 7 memory FMU cases bit-identical):
99 cases, 86 at the Python API, 13 through the FMU.  The FMU part runs in a
subprocess that does not import fmu_src itself, so the FMU uses the fmu_src it ships.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "tests" / "references" / "simulators_regression.npz"
FMU = ROOT / "dist" / "CatamaranMotions.fmu"

U1 = 1.0          # m/s (Fn 0.18 on the 3 m Wigley catamaran)
U2 = 2.0          # m/s (Fn 0.37)


def shipped_database():
    sys.path.insert(0, str(ROOT))
    import build
    from fmu_src.database import load_database
    path = build.build_or_reuse_database(build.DEFAULT_HULL,
                                         build.grid_options(build.parse_args([])))
    return load_database(path)


# ------------------------------------------------------------------------------ Python API
def _frequency(db, **kw):
    from fmu_src.model import Simulator
    return Simulator(db, **kw)


def _memory(db, **kw):
    from fmu_src.sea_simulator import SeaSimulator
    return SeaSimulator(db, **kw)


def _run(sim, n, dt, events=None, messages=None):
    """Outputs after every step (n, n_outputs); events: {step: callable(sim)} before the step."""
    from fmu_src.model import OUTPUT_NAMES
    rows = []
    for i in range(n):
        if events and i in events:
            events[i](sim)
        try:
            sim.step(dt)
        except Exception as exc:          # noqa: BLE001 - recorded: type and message
            if messages is None:
                raise
            messages.append(f"{type(exc).__name__}: {exc}")
            rows.append([math.nan] * len(OUTPUT_NAMES))
            continue
        o = sim.outputs()
        rows.append([o[k] for k in OUTPUT_NAMES])
    return np.array(rows)


def python_cases():
    """name -> (constructor, keyword arguments, steps, dt, events)."""
    F, M = _frequency, _memory
    speed = {10: lambda s: s.set_forward_speed(U2)}
    force = {0: lambda s: s.set_external_force(40.0, -7.0), 20: lambda s: s.set_external_force(
        -15.0, 3.0)}
    wave = {15: lambda s: s.set_wave(amplitude=0.02, frequency=4.5)}
    c = {}
    for mode in ("quasi_nonlinear", "linear"):
        m = mode[0]
        c[f"f_{m}_U0"] = (F, dict(mode=mode), 40, 0.05, None)
        c[f"f_{m}_U1"] = (F, dict(mode=mode, forward_speed=U1), 40, 0.05, None)
        c[f"f_{m}_radiation_paper"] = (F, dict(mode=mode, forward_speed=U1,
                                               radiation_form="paper"), 30, 0.05, None)
        c[f"f_{m}_fk_paper"] = (F, dict(mode=mode, forward_speed=U1,
                                        froude_krylov_form="paper"), 30, 0.05, None)
        for hi in ("none", "speed_dependent"):
            c[f"f_{m}_hull_{hi}"] = (F, dict(mode=mode, forward_speed=U1, hull_interaction=hi),
                                     30, 0.05, speed if hi == "speed_dependent" else None)
        for ex in ("wave_frequency", "no_speed_terms", "zero_speed", "relative_motion"):
            c[f"f_{m}_exc_{ex}"] = (F, dict(mode=mode, forward_speed=U1, excitation_form=ex),
                                    30, 0.05, None)
        c[f"f_{m}_gerritsma"] = (F, dict(mode=mode, forward_speed=U1,
                                         radiation_speed_terms="gerritsma_beukelman"),
                                 30, 0.05, None)
        c[f"f_{m}_viscous"] = (F, dict(mode=mode, forward_speed=U1, viscous_damping="on",
                                       viscous_damping_factor=2.0), 30, 0.05, None)
        c[f"f_{m}_speed_change"] = (F, dict(mode=mode, forward_speed=U1), 30, 0.05, speed)
        c[f"f_{m}_force"] = (F, dict(mode=mode, forward_speed=U1), 30, 0.05, force)
        c[f"f_{m}_set_wave"] = (F, dict(mode=mode, forward_speed=U1), 30, 0.05, wave)
        c[f"f_{m}_attitude"] = (F, dict(mode=mode, sinkage=0.01, trim=0.005, point_x=-0.7,
                                        ramp_periods=2.0), 30, 0.05, None)
        c[f"f_{m}_from_linear"] = (F, dict(mode=mode, forward_speed=U1,
                                           start_from_linear=True), 30, 0.05, None)
        # memory radiation: the regular wave and the irregular seas
        c[f"m_{m}_regular"] = (M, dict(mode=mode), 40, 0.05, None)
        c[f"m_{m}_regular_U1"] = (M, dict(mode=mode, forward_speed=U1), 40, 0.05, None)
        c[f"m_{m}_jonswap"] = (M, dict(mode=mode, sea_state="jonswap", forward_speed=U1,
                                       significant_wave_height=0.05, peak_period=1.4,
                                       wave_components=60), 40, 0.05, None)
        c[f"m_{m}_pm"] = (M, dict(mode=mode, sea_state="pierson_moskowitz",
                                  significant_wave_height=0.04, peak_period=1.2, wave_seed=7,
                                  wave_components=40), 30, 0.05, None)
        for st in ("convected", "infinite_frequency"):
            c[f"m_{m}_speed_terms_{st}"] = (M, dict(mode=mode, forward_speed=U1,
                                                    memory_speed_terms=st), 30, 0.05, speed)
        for hi in ("none", "speed_dependent"):
            c[f"m_{m}_hull_{hi}"] = (M, dict(mode=mode, forward_speed=U1, hull_interaction=hi),
                                     30, 0.05, speed if hi == "speed_dependent" else None)
        for ex in ("wave_frequency", "no_speed_terms", "zero_speed", "relative_motion"):
            c[f"m_{m}_exc_{ex}"] = (M, dict(mode=mode, forward_speed=U1, excitation_form=ex),
                                    25, 0.05, None)
        c[f"m_{m}_fk_paper"] = (M, dict(mode=mode, forward_speed=U1,
                                        froude_krylov_form="paper"), 25, 0.05, None)
        c[f"m_{m}_viscous"] = (M, dict(mode=mode, forward_speed=U1, viscous_damping="on",
                                       viscous_damping_factor=2.0, sea_state="jonswap",
                                       significant_wave_height=0.05, peak_period=1.4,
                                       wave_components=40), 30, 0.05, None)
        c[f"m_{m}_speed_change"] = (M, dict(mode=mode, forward_speed=U1), 30, 0.05, speed)
        c[f"m_{m}_force"] = (M, dict(mode=mode, forward_speed=U1), 30, 0.05, force)
        c[f"m_{m}_set_wave"] = (M, dict(mode=mode, forward_speed=U1), 30, 0.05, wave)
        c[f"m_{m}_attitude"] = (M, dict(mode=mode, sinkage=0.01, trim=0.005, point_x=-0.7,
                                        ramp_periods=2.0, max_step_fraction=0.05), 30, 0.05,
                                None)
    c["m_q_table"] = (M, dict(sea_state="table", forward_speed=U1), 25, 0.05, None)
    # validity episodes: the deck edge / the top of the database, warn and error
    for kind, ctor in (("f", F), ("m", M)):
        for v in ("warn", "error", "ignore"):
            c[f"{kind}_q_validity_{v}"] = (ctor, dict(wave_amplitude=0.15, wave_frequency=4.75,
                                                      ramp_periods=1.0, validity=v), 40, 0.05,
                                           None)
        c[f"{kind}_l_validity_steep"] = (ctor, dict(wave_amplitude=0.2, wave_frequency=5.5,
                                                    mode="linear", ramp_periods=1.0), 30, 0.05,
                                         None)
    return c


def _table_file():
    path = Path(tempfile.gettempdir()) / "h19_regression_wave_table.txt"
    path.write_text("4.0 0.010 0.3\n4.8 0.015 1.1\n5.5 0.008 -2.0\n6.3 0.004 0.7\n")
    return str(path)


def run_python_case(db, name, spec):
    ctor, kw, n, dt, events = spec
    kw = dict(kw)
    if kw.get("sea_state") == "table":
        kw["wave_table"] = _table_file()
    msgs = []
    kw["on_validity_warning"] = msgs.append
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sim = ctor(db, **kw)
        out = _run(sim, n, dt, events, messages=msgs if "validity" in name else None)
    rec = {"outputs": out, "state": np.array(sim.state, dtype=float),
           "serialized": _digest(sim.serialize_state()), "messages": np.array(json.dumps(msgs))}
    if name.startswith("m_"):
        X = sim.radiation.memory_state            # per station: sum of Re, Im and |x| (size)
        rec["memory"] = np.stack((X.real.sum(axis=1), X.imag.sum(axis=1), np.abs(X).sum(axis=1)))
    return rec


def _digest(blob):
    """The serialized state as its SHA-256 (bit-identity of the bytes; the file stays small)."""
    import hashlib
    return np.array(hashlib.sha256(blob).hexdigest())


def python_save_restore(db):
    """get_state mid-run, continue; set_state (dict) back and continue; deserialize into a
    fresh simulator started with other parameters and continue: all three records."""
    from fmu_src.model import Simulator
    from fmu_src.sea_simulator import SeaSimulator
    recs = {}
    for kind, ctor, other in (("f", Simulator, dict(wave_amplitude=0.01)),
                              ("m", SeaSimulator, dict(wave_amplitude=0.01, sea_state="jonswap",
                                                       significant_wave_height=0.03,
                                                       peak_period=1.2, wave_components=20))):
        for mode in ("quasi_nonlinear", "linear"):
            kw = dict(mode=mode, forward_speed=U1)
            if kind == "m":
                kw.update(sea_state="jonswap", significant_wave_height=0.05, peak_period=1.4,
                          wave_components=50)
            sim = ctor(db, **kw)
            _run(sim, 12, 0.05, {0: lambda s: s.set_external_force(10.0, 2.0)})
            saved, blob = sim.get_state(), sim.serialize_state()
            ev = {3: lambda s: s.set_forward_speed(U2)}
            a = _run(sim, 10, 0.05, ev)
            sim.set_state(saved)
            b = _run(sim, 10, 0.05, ev)
            fresh = ctor(db, **other)
            fresh.deserialize_state(blob)
            c = _run(fresh, 10, 0.05, ev)
            recs[f"{kind}_{mode[0]}_save_restore"] = {
                "outputs": np.vstack((a, b, c)), "serialized": _digest(blob)}
    return recs


def python_linear_raos(db):
    from fmu_src.frequency_domain import linear_raos
    w = np.linspace(2.0, 9.0, 15)
    out = {}
    for U in (0.0, U1):
        r = linear_raos(db, w, forward_speed=U)
        out[f"raos_U{U:g}"] = {"outputs": np.stack((r.heave.real, r.heave.imag, r.pitch.real,
                                                    r.pitch.imag, r.encounter_frequency))}
    r = linear_raos(db, w, forward_speed=U1, viscous_damping="on", wave_amplitude=0.03)
    out["raos_viscous"] = {"outputs": np.stack((r.heave.real, r.heave.imag, r.pitch.real,
                                                r.pitch.imag))}
    return out


def python_matrix(db, only=None):
    recs = {}
    for name, spec in python_cases().items():
        if only is None or name in only:
            recs[name] = run_python_case(db, name, spec)
    if only is None:
        recs.update(python_save_restore(db))
        recs.update(python_linear_raos(db))
    return recs


# ------------------------------------------------------------------------------ FMU (fmpy)
FMU_CASES = {
    # name: (string parameters, real parameters, integer/boolean parameters, steps, dt)
    "fmu_frequency_q": ({}, {"forward_speed": U1}, {}, 40, 0.05),
    "fmu_frequency_l": ({"mode": "linear", "viscous_damping": "on"}, {"forward_speed": U1},
                        {}, 30, 0.05),
    "fmu_frequency_options": ({"hull_interaction": "speed_dependent",
                               "excitation_form": "relative_motion",
                               "froude_krylov_form": "paper"}, {"forward_speed": U1},
                              {"start_from_linear": True}, 30, 0.05),
    "fmu_memory_regular": ({"radiation_model": "memory"}, {"forward_speed": U1}, {}, 40, 0.05),
    "fmu_memory_jonswap": ({"radiation_model": "memory", "sea_state": "jonswap"},
                           {"forward_speed": U1, "significant_wave_height": 0.05,
                            "peak_period": 1.4}, {"wave_components": 60}, 40, 0.05),
    "fmu_memory_convected_l": ({"radiation_model": "memory", "mode": "linear",
                                "memory_speed_terms": "convected", "viscous_damping": "on"},
                               {"forward_speed": U1}, {}, 30, 0.05),
    "fmu_frequency_validity": ({}, {"wave_amplitude": 0.15, "wave_frequency": 4.75,
                                    "ramp_periods": 1.0}, {}, 40, 0.05),
    "fmu_memory_validity": ({"radiation_model": "memory"}, {"wave_amplitude": 0.15,
                                                            "wave_frequency": 4.75,
                                                            "ramp_periods": 1.0}, {}, 40, 0.05),
    "fmu_frequency_validity_error": ({"validity": "error"}, {"wave_amplitude": 0.15,
                                                             "wave_frequency": 4.75,
                                                             "ramp_periods": 1.0}, {}, 40, 0.05),
    "fmu_memory_validity_error": ({"radiation_model": "memory", "validity": "error"},
                                  {"wave_amplitude": 0.15, "wave_frequency": 4.75,
                                   "ramp_periods": 1.0}, {}, 40, 0.05),
    "fmu_memory_refused_speed": ({"radiation_model": "memory"}, {"forward_speed": U1}, {}, 12,
                                 0.05),
}


def fmu_matrix(fmu_path):
    """Runs in a process that has not imported fmu_src (the FMU's own copy is used)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi1 import FMICallException
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    types = {v.name: v.type for v in md.modelVariables}
    unzip = extract(str(fmu_path))
    recs = {}

    def open_(name, strings, reals, ints):
        msgs = []
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, \
            fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
        from fmpy import calloc, free
        from ctypes import cast

        def logger(env, inst, status, category, message):
            msgs.append(f"{status}:{message.decode()}")
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate(loggingOn=True, callbacks=cb)
        s._keep = cb
        s.setupExperiment(startTime=0.0)
        for k, v in strings.items():
            s.setString([vr[k]], [v])
        for k, v in reals.items():
            s.setReal([vr[k]], [v])
        for k, v in ints.items():
            (s.setBoolean if types[k] == "Boolean" else s.setInteger)([vr[k]], [v])
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s, msgs

    def row(s):
        r = [s.getReal([vr[n]])[0] if types[n] == "Real" else float(s.getInteger([vr[n]])[0])
             for n in outs]
        return r

    def steps(s, t, n, dt, status, before=None):
        rows = []
        for i in range(n):
            if before:
                before(s, i)
            try:
                s.doStep(t, dt)
                status.append(0)
                t += dt
            except FMICallException as exc:
                status.append(int(exc.status))
            rows.append(row(s))
        return rows, t

    for name, (strings, reals, ints, n, dt) in FMU_CASES.items():
        s, msgs = open_(name, strings, reals, ints)
        status = []

        def before(s, i, name=name):
            if i == 0:
                s.setReal([vr["heave_force_external"], vr["pitch_moment_external"]], [20.0, -3.0])
            if i == 10:
                s.setReal([vr["forward_speed"]], [U2 if "refused" not in name else 3.7])
        rows, t = steps(s, 0.0, n, dt, status, before)
        recs[name] = {"outputs": np.array(rows), "status": np.array(status),
                      "messages": np.array(json.dumps(msgs))}
        s.terminate()
        s.freeInstance()
    # save / restore / serialize through the FMU
    for model in ("frequency", "memory"):
        s, msgs = open_("state_" + model, {"radiation_model": model}, {"forward_speed": U1}, {})
        status = []
        _, t = steps(s, 0.0, 12, 0.05, status)
        saved = s.getFMUstate()
        blob = s.serializeFMUstate(saved)
        ev = lambda s, i: s.setReal([vr["forward_speed"], vr["heave_force_external"]],  # noqa
                                    [U2, 5.0]) if i == 3 else None
        a, _ = steps(s, t, 10, 0.05, status, ev)
        s.setFMUstate(saved)
        b, _ = steps(s, t, 10, 0.05, status, ev)
        s.setFMUstate(s.deSerializeFMUstate(blob))
        c, _ = steps(s, t, 10, 0.05, status, ev)
        recs[f"fmu_{model}_save_restore"] = {"outputs": np.array(a + b + c),
                                             "status": np.array(status),
                                             "messages": np.array(json.dumps(msgs))}
        s.terminate()
        s.freeInstance()
    return recs


def _flatten(recs):
    return {f"{case}/{key}": value for case, rec in recs.items() for key, value in rec.items()}


def _unflatten(arrays):
    recs = {}
    for k in arrays.files:
        case, key = k.split("/", 1)
        recs.setdefault(case, {})[key] = arrays[k]
    return recs


def fmu_in_subprocess(fmu_path, out_path):
    code = ("import sys, numpy as np; sys.path.insert(0, %r); "
            "import record_simulators as r; "
            "np.savez(%r, **r._flatten(r.fmu_matrix(%r)))"
            % (str(Path(__file__).parent), str(out_path), str(fmu_path)))
    env = {k: v for k, v in __import__("os").environ.items() if k != "PYTHONPATH"}
    subprocess.run([sys.executable, "-c", code], check=True, env=env, cwd=tempfile.gettempdir())
    with np.load(out_path) as f:
        return _unflatten(f)


def compare(ref, got, rtol=1e-13):
    """(bit-identical cases, cases within rtol, failures [(case, key, worst relative diff)])."""
    same, close, bad = [], [], []
    for case, rec in ref.items():
        if case not in got:
            bad.append((case, "missing", math.inf))
            continue
        worst, identical = 0.0, True
        for key, a in rec.items():
            b = got[case].get(key)
            if b is None:
                bad.append((case, key, math.inf))
                identical = False
                continue
            if a.dtype.kind in "US" or a.dtype == np.uint8:
                if a.shape != b.shape or not np.array_equal(a, b):
                    bad.append((case, key, math.inf))
                    identical = False
                continue
            if a.shape != b.shape:
                bad.append((case, key, math.inf))
                identical = False
                continue
            eq = (a == b) | (np.isnan(a) & np.isnan(b))
            if not np.all(eq):
                identical = False
                scale = np.maximum(np.abs(a), np.max(np.abs(np.nan_to_num(a)), axis=0,
                                                     keepdims=True) if a.ndim > 1 else np.abs(a))
                d = np.abs(a - b)[~eq] / np.where(scale[~eq] > 0, scale[~eq], 1.0)
                worst = max(worst, float(np.nan_to_num(d, nan=math.inf).max()))
        if identical:
            same.append(case)
        elif worst <= rtol:
            close.append((case, worst))
        elif not any(c == case for c, _, _ in bad):
            bad.append((case, "outputs", worst))
    return same, close, bad


def main(argv):
    check = "--check" in argv
    db = shipped_database()
    recs = python_matrix(db)
    with tempfile.TemporaryDirectory() as tmp:
        recs.update(fmu_in_subprocess(FMU, Path(tmp) / "fmu.npz"))
    if check:
        with np.load(REFERENCE) as f:
            ref = _unflatten(f)
        same, close, bad = compare(ref, recs)
        print(f"bit-identical: {len(same)} cases; within 1e-13: {len(close)} {close}")
        for b in bad:
            print("DIFFERENT:", b)
        return 1 if bad else 0
    REFERENCE.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(REFERENCE, **_flatten(recs))
    print(f"wrote {REFERENCE} ({REFERENCE.stat().st_size / 1e3:.0f} kB, {len(recs)} cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
