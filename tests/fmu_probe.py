"""A hostile FMI 2.0 host (ctypes, no fmpy wrappers) for the hardening tests.

    python tests/fmu_probe.py CASE UNZIPPED_FMU_DIR [ARGS...]

Runs one group of misuse cases against the FMU's binaries/linux64/<model>.so and prints one JSON
object (statuses, returned values, log messages).  tests/test_fmu_hardening.py runs it in a
subprocess, so a crash shows as a non-zero exit status instead of killing pytest.
"""
from __future__ import annotations

import ctypes
import json
import math
import sys
from ctypes import (CFUNCTYPE, POINTER, Structure, byref, c_char_p, c_double, c_int, c_size_t,
                    c_uint, c_void_p)
from pathlib import Path

from fmpy import read_model_description

LOGGER = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p)
FMI_CO_SIMULATION, FMI_MODEL_EXCHANGE = 1, 0


class Callbacks(Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", c_void_p), ("freeMemory", c_void_p),
                ("stepFinished", c_void_p), ("componentEnvironment", c_void_p)]


class Host:
    """The FMU's shared library with typed entry points and a logger that records messages."""

    def __init__(self, fmu_dir: Path):
        self.dir = Path(fmu_dir)
        self.md = read_model_description(str(self.dir / "modelDescription.xml"))
        model = self.md.coSimulation.modelIdentifier
        self.lib = ctypes.CDLL(str(self.dir / "binaries" / "linux64" / f"{model}.so"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages = []
        self._logger = LOGGER(self._log)
        libc = ctypes.CDLL(None)
        self.callbacks = Callbacks(self._logger, ctypes.cast(libc.calloc, c_void_p).value,
                                   ctypes.cast(libc.free, c_void_p).value, None, None)
        L = self.lib
        L.fmi2Instantiate.restype = c_void_p
        L.fmi2Instantiate.argtypes = [c_char_p, c_int, c_char_p, c_char_p, POINTER(Callbacks),
                                      c_int, c_int]
        for name in ("fmi2SetupExperiment", "fmi2EnterInitializationMode",
                     "fmi2ExitInitializationMode", "fmi2DoStep", "fmi2Terminate",
                     "fmi2GetReal", "fmi2SetReal", "fmi2SetString", "fmi2GetFMUstate",
                     "fmi2SetFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                     "fmi2DeSerializeFMUstate", "fmi2FreeFMUstate", "fmi2Reset"):
            getattr(L, name).restype = c_int
        for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode",
                     "fmi2Terminate", "fmi2Reset"):
            getattr(L, name).argtypes = [c_void_p]
        L.fmi2SetDebugLogging.restype = c_int
        L.fmi2SetDebugLogging.argtypes = [c_void_p, c_int, c_size_t, POINTER(c_char_p)]
        L.fmi2SetupExperiment.argtypes = [c_void_p, c_int, c_double, c_double, c_int, c_double]
        L.fmi2DoStep.argtypes = [c_void_p, c_double, c_double, c_int]
        L.fmi2GetReal.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]
        L.fmi2SetReal.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)]
        L.fmi2SetString.argtypes = [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_char_p)]
        L.fmi2GetFMUstate.argtypes = [c_void_p, POINTER(c_void_p)]
        L.fmi2SetFMUstate.argtypes = [c_void_p, c_void_p]
        L.fmi2FreeFMUstate.argtypes = [c_void_p, POINTER(c_void_p)]
        L.fmi2SerializedFMUstateSize.argtypes = [c_void_p, c_void_p, POINTER(c_size_t)]
        L.fmi2SerializeFMUstate.argtypes = [c_void_p, c_void_p, c_char_p, c_size_t]
        L.fmi2DeSerializeFMUstate.argtypes = [c_void_p, c_char_p, c_size_t, POINTER(c_void_p)]
        L.fmi2FreeInstance.argtypes = [c_void_p]
        L.fmi2FreeInstance.restype = None

    def _log(self, env, name, status, category, message):
        self.messages.append([status, (message or b"").decode("utf-8", "replace")])

    def uri(self) -> str:
        return (self.dir / "resources").as_uri()

    def instantiate(self, name=b"probe", fmu_type=FMI_CO_SIMULATION, guid=None, uri=None,
                    callbacks=True, logging_on=0):
        guid = self.md.guid.encode() if guid is None else guid
        uri = self.uri().encode() if uri is None else uri
        cb = byref(self.callbacks) if callbacks is True else callbacks
        return self.lib.fmi2Instantiate(name, fmu_type, guid, uri, cb, 0, logging_on)

    def set_reals(self, c, values: dict) -> int:
        n = len(values)
        vrs = (c_uint * n)(*[self.vr[k] for k in values])
        return self.lib.fmi2SetReal(c, vrs, n, (c_double * n)(*values.values()))

    def set_string(self, c, name, value: bytes) -> int:
        return self.lib.fmi2SetString(c, (c_uint * 1)(self.vr[name]), 1, (c_char_p * 1)(value))

    def get_reals(self, c, vrs):
        n = len(vrs)
        out = (c_double * n)()
        status = self.lib.fmi2GetReal(c, (c_uint * n)(*vrs), n, out)
        return status, list(out)

    def initialised(self, start=0.0, reals=None, name=b"probe"):
        c = self.instantiate(name=name)
        assert c, self.messages
        if reals:
            assert self.set_reals(c, reals) == 0, self.messages
        statuses = [self.lib.fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0),
                    self.lib.fmi2EnterInitializationMode(c),
                    self.lib.fmi2ExitInitializationMode(c)]
        assert statuses == [0, 0, 0], (statuses, self.messages)
        return c


def case_uri(h: Host, uris):
    """Instantiate with each resource location; run a step where it succeeds."""
    out = {}
    for uri in uris:
        h.messages.clear()
        c = h.instantiate(uri=uri.encode())
        r = {"instance": bool(c)}
        if c:
            r["statuses"] = [h.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                             h.lib.fmi2EnterInitializationMode(c),
                             h.lib.fmi2ExitInitializationMode(c), h.lib.fmi2DoStep(c, 0.0, 0.01, 1)]
            h.lib.fmi2FreeInstance(c)
        r["messages"] = list(h.messages)
        out[uri] = r
    return out


def case_instantiate(h: Host):
    """NULL arguments, a wrong GUID, ModelExchange, a NULL logger."""
    out = {}
    for key, kwargs in (("null_name", dict(name=None)), ("empty_name", dict(name=b"")),
                        ("null_resources", dict(uri=None)),
                        ("wrong_guid", dict(guid=b"{00000000-0000-0000-0000-000000000000}")),
                        ("null_guid", dict(guid=None)),
                        ("model_exchange", dict(fmu_type=FMI_MODEL_EXCHANGE))):
        h.messages.clear()
        if key == "null_resources":
            c = h.lib.fmi2Instantiate(b"probe", 1, h.md.guid.encode(), None,
                                      byref(h.callbacks), 0, 0)
        elif key == "null_guid":
            c = h.lib.fmi2Instantiate(b"probe", 1, None, h.uri().encode(), byref(h.callbacks), 0, 0)
        else:
            c = h.instantiate(**kwargs)
        out[key] = {"instance": bool(c), "messages": list(h.messages)}
        if c:
            h.lib.fmi2FreeInstance(c)
    # a NULL logger (and NULL callbacks) must not crash at the first (error) message
    for key, cb in (("null_logger", byref(Callbacks(LOGGER(), None, None, None, None))),
                    ("null_callbacks", None)):
        c = h.instantiate(callbacks=cb)
        r = {"instance": bool(c)}
        if c:
            r["bad_set"] = h.set_reals(c, {"wave_amplitude": -1.0})
            r["step_before_init"] = h.lib.fmi2DoStep(c, 0.0, 0.01, 1)
            h.lib.fmi2FreeInstance(c)
        out[key] = r
    return out


def case_state(h: Host):
    """FMU-state misuse (D3, D10) and invalid UTF-8 (D3)."""
    L = h.lib
    c = h.initialised()
    out = {"step": L.fmi2DoStep(c, 0.0, 0.01, 1)}
    h.messages.clear()
    out["set_state_null"] = L.fmi2SetFMUstate(c, None)
    n = c_size_t(0)
    out["size_of_null"] = L.fmi2SerializedFMUstateSize(c, None, byref(n))
    out["set_string_invalid_utf8"] = h.set_string(c, "mode", b"\xff\xfe linear")
    out["set_string_null"] = L.fmi2SetString(c, (c_uint * 1)(h.vr["mode"]), 1,
                                             (c_char_p * 1)(None))
    out["get_state_null"] = L.fmi2GetFMUstate(c, None)
    out["messages_misuse"] = list(h.messages)
    state = c_void_p()
    out["get_state"] = L.fmi2GetFMUstate(c, byref(state))
    out["size"] = L.fmi2SerializedFMUstateSize(c, state, byref(n))
    size = n.value
    h.messages.clear()
    small = ctypes.create_string_buffer(size)
    out["serialize_small"] = L.fmi2SerializeFMUstate(c, state, small, size - 1)
    out["messages_small"] = list(h.messages)
    out["serialize_null_buffer"] = L.fmi2SerializeFMUstate(c, state, None, size)
    buf = ctypes.create_string_buffer(size)
    out["serialize"] = L.fmi2SerializeFMUstate(c, state, buf, size)
    restored = c_void_p()
    out["deserialize_null"] = L.fmi2DeSerializeFMUstate(c, None, size, byref(restored))
    out["deserialize"] = L.fmi2DeSerializeFMUstate(c, buf.raw, size, byref(restored))
    out["set_restored"] = L.fmi2SetFMUstate(c, restored)
    out["step_after_restore"] = L.fmi2DoStep(c, 0.01, 0.01, 1)
    out["free_null_state"] = L.fmi2FreeFMUstate(c, byref(c_void_p()))
    out["free_states"] = [L.fmi2FreeFMUstate(c, byref(state)),
                          L.fmi2FreeFMUstate(c, byref(restored))]
    L.fmi2FreeInstance(c)
    return out


def case_calls(h: Host):
    """D7 doStep after terminate, D8 NaN start time, D11 absolute time tolerance, D13 unknown
    value references."""
    L = h.lib
    out = {}
    c = h.initialised()
    L.fmi2DoStep(c, 0.0, 0.01, 1)
    out["terminate"] = L.fmi2Terminate(c)
    h.messages.clear()
    out["step_after_terminate"] = L.fmi2DoStep(c, 0.01, 0.01, 1)
    out["messages_terminate"] = list(h.messages)
    out["reset"] = L.fmi2Reset(c)
    out["after_reset"] = [L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                          L.fmi2EnterInitializationMode(c), L.fmi2ExitInitializationMode(c),
                          L.fmi2DoStep(c, 0.0, 0.01, 1)]
    L.fmi2FreeInstance(c)

    c = h.instantiate()
    h.messages.clear()
    out["setup_nan"] = L.fmi2SetupExperiment(c, 0, 0.0, math.nan, 0, 0.0)
    out["setup_stop_before_start"] = L.fmi2SetupExperiment(c, 0, 0.0, 1.0, 1, 0.5)
    out["messages_setup"] = list(h.messages)
    L.fmi2FreeInstance(c)

    t0 = 1.0e9
    c = h.initialised(start=t0)
    h.messages.clear()
    out["step_half_second_off"] = L.fmi2DoStep(c, t0 + 0.5, 0.01, 1)
    out["messages_time"] = list(h.messages)
    L.fmi2FreeInstance(c)
    c = h.initialised(start=t0)
    out["steps_at_1e9"] = [L.fmi2DoStep(c, t0 + k * 0.01, 0.01, 1) for k in range(3)]
    L.fmi2FreeInstance(c)

    h.messages.clear()                      # debug messages: loggingOn and categories
    c = h.instantiate(logging_on=1)
    out["debug_with_logging_on"] = [m for s, m in h.messages if s == 0]
    out["bad_category"] = L.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"logNonsense"))
    out["messages_category"] = [m for s, m in h.messages if s == 3]
    out["error_only_category"] = L.fmi2SetDebugLogging(c, 1, 1, (c_char_p * 1)(b"logStatusError"))
    out["logging_off"] = L.fmi2SetDebugLogging(c, 0, 0, None)
    L.fmi2FreeInstance(c)

    c = h.initialised()
    L.fmi2DoStep(c, 0.0, 0.01, 1)
    vr_amp = h.vr["wave_amplitude"]
    h.messages.clear()
    out["get_unknown"], values = h.get_reals(c, [vr_amp, 9999])
    out["get_unknown_values"] = values
    out["messages_unknown"] = list(h.messages)
    out["step_after_unknown"] = L.fmi2DoStep(c, 0.01, 0.01, 1)
    L.fmi2FreeInstance(c)
    return out


def case_validity(h: Host, mode, amplitude, steps, radiation_model="frequency"):
    """Run a regular wave of the given amplitude with validity = mode (and radiation_model):
    statuses and messages."""
    L = h.lib
    c = h.instantiate()
    assert h.set_string(c, "validity", mode.encode()) == 0, h.messages
    assert h.set_string(c, "radiation_model", radiation_model.encode()) == 0, h.messages
    assert h.set_reals(c, {"wave_amplitude": amplitude, "wave_frequency": 5.0,
                           "ramp_periods": 1.0}) == 0
    assert [L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), L.fmi2EnterInitializationMode(c),
            L.fmi2ExitInitializationMode(c)] == [0, 0, 0], h.messages
    vr_pitch = h.vr["pitch"]
    statuses, t, rollback = [], 0.0, None
    dt = 0.01
    for _ in range(steps):
        before = h.get_reals(c, [vr_pitch])[1][0]
        s = L.fmi2DoStep(c, t, dt, 1)
        statuses.append(s)
        if s >= 3:
            rollback = {"pitch_before": before, "pitch_after": h.get_reals(c, [vr_pitch])[1][0],
                        "t": t}
            break
        t += dt
    L.fmi2FreeInstance(c)
    return {"statuses": statuses, "messages": list(h.messages), "rollback": rollback}


def main(argv):
    case, fmu_dir, *args = argv
    h = Host(Path(fmu_dir))
    if case == "uri":
        result = case_uri(h, args)
    elif case == "instantiate":
        result = case_instantiate(h)
    elif case == "state":
        result = case_state(h)
    elif case == "calls":
        result = case_calls(h)
    elif case == "validity":
        result = case_validity(h, args[0], float(args[1]), int(args[2]), *args[3:])
    else:
        raise SystemExit(f"unknown case {case!r}")
    print("RESULT " + json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1:])
