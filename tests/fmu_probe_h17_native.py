"""Hostile-host cases of issue 17 for the native FMU (and, for comparison, the pythonfmu FMU).

    python tests/fmu_probe_h17_native.py CASE UNZIPPED_FMU_DIR [ARGS...]

Each CASE runs many cases in this one process and prints one JSON object (statuses, values,
log messages); tests/test_fmu_hardening_native2.py runs it in a subprocess, so a crash or a
hang is a failing exit status / a timeout, not a dead pytest.  The host is tests/fmu_probe.py's.
"""
from __future__ import annotations

import ctypes
import json
import math
import random
import struct
import sys
import zlib
from ctypes import POINTER, byref, c_char_p, c_double, c_size_t, c_uint, c_void_p
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fmu_probe import FMI_CO_SIMULATION, LOGGER, Callbacks, Host  # noqa: E402

HEADER = 24            # native serialized state: magic[8], size (u64), CRC-32 (u64)
BOX = 16               # native in-memory state: its size, padding, then the same bytes


def serialize(h: Host, c, state) -> bytes:
    n = c_size_t(0)
    assert h.lib.fmi2SerializedFMUstateSize(c, state, byref(n)) == 0, h.messages
    buf = ctypes.create_string_buffer(n.value)
    assert h.lib.fmi2SerializeFMUstate(c, state, buf, n.value) == 0, h.messages
    return buf.raw


def with_crc(data: bytes) -> bytes:
    """The serialized state with its header's CRC-32 made right again (zlib.crc32)."""
    return data[:16] + struct.pack("<Q", zlib.crc32(data[HEADER:])) + data[HEADER:]


def flip(data: bytes, bit: int) -> bytes:
    b = bytearray(data)
    b[bit // 8] ^= 1 << (bit % 8)
    return bytes(b)


def set_double(data: bytes, offset: int, value: float) -> bytes:
    return data[:offset] + struct.pack("<d", value) + data[offset + 8:]


def outputs(h: Host, c):
    vrs = [v.valueReference for v in h.md.modelVariables
           if v.causality == "output" and v.type == "Real"]
    return h.get_reals(c, vrs)[1]


def configure(h: Host, c, strings=None, reals=None):
    for k, v in (strings or {}).items():
        assert h.set_string(c, k, v.encode()) == 0, (k, h.messages)
    if reals:
        assert h.set_reals(c, reals) == 0, h.messages


def running(h: Host, steps=30, strings=None, reals=None, stop=None):
    """An initialised instance after ``steps`` steps of 0.01 s."""
    c = h.instantiate()
    assert c, h.messages
    configure(h, c, strings, reals)
    L = h.lib
    st = [L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1 if stop is not None else 0,
                                stop if stop is not None else 0.0),
          L.fmi2EnterInitializationMode(c), L.fmi2ExitInitializationMode(c)]
    assert st == [0, 0, 0], (st, h.messages)
    for k in range(steps):
        assert L.fmi2DoStep(c, k * 0.01, 0.01, 1) == 0, h.messages
    return c


def errors(h: Host):
    return [m for s, m in h.messages if s >= 3]


# ------------------------------------------------------------------------------ item 2
def case_state_values(h: Host, memory: str, which_bits: str = "sample"):
    """A real serialized state after 30 steps with one value corrupted ('mode' 1.0 -> +inf and
    'viscous_damping' 0.0 -> 2.0, each one bit): refused by the checksum as it is, and - with
    the checksum made right - by the value checks at fmi2DeSerializeFMUstate; the same values
    written into an in-memory FMU state are refused by fmi2SetFMUstate, the instance unchanged
    and still stepping as a reference instance does.  Then single-bit flips (checksum made
    right) of every bit of the values and of a sample of the rest (``which_bits`` = 'all': of
    every bit of the state): no crash, every refusal with a message, every accepted state steps
    or is refused with a reason."""
    L = h.lib
    strings = {"radiation_model": "memory"} if memory == "memory" else {}
    reals = {"wave_amplitude": 0.03, "wave_frequency": 5.0}
    c = running(h, 30, strings, reals)
    ref = running(h, 30, strings, reals)
    state = c_void_p()
    assert L.fmi2GetFMUstate(c, byref(state)) == 0
    data = serialize(h, c, state)
    out = {"size": len(data), "crc_ok": struct.unpack("<Q", data[16:24])[0] == zlib.crc32(data[24:])}
    vr = h.vr
    cases = {"mode_inf": (HEADER + 8 * vr["mode"], math.inf),
             "viscous_damping_2": (HEADER + 8 * vr["viscous_damping"], 2.0),
             "wave_amplitude_nan": (HEADER + 8 * vr["wave_amplitude"], math.nan),
             "time_1e300": (None, 1e300)}
    out["stored"] = {"mode": struct.unpack_from("<d", data, cases["mode_inf"][0])[0],
                     "viscous_damping": struct.unpack_from("<d", data,
                                                           cases["viscous_damping_2"][0])[0]}
    # the FMU time (29 * 0.01 + 0.01 after the 30th step), followed by the start time 0.0:
    # found after the values (Saved: values, wave_table, Simulator state, ..., time, start)
    t_end = 29 * 0.01 + 0.01
    t_off = next(o for o in range(HEADER + 8 * len(h.md.modelVariables), len(data) - 8, 8)
                 if struct.unpack_from("<d", data, o)[0] == t_end
                 and struct.unpack_from("<d", data, o + 8)[0] == 0.0)
    cases["time_1e300"] = (t_off, 1e300)
    before = outputs(h, c)
    for key, (off, value) in cases.items():
        bad = set_double(data, off, value)
        r = {}
        h.messages.clear()
        restored = c_void_p()
        r["deserialize_old_crc"] = L.fmi2DeSerializeFMUstate(c, bad, len(bad), byref(restored))
        r["deserialize_new_crc"] = L.fmi2DeSerializeFMUstate(c, with_crc(bad), len(bad),
                                                             byref(restored))
        r["restored_is_null"] = restored.value is None
        # the same value in an in-memory state: fmi2SetFMUstate checks it too
        mem = c_void_p()
        assert L.fmi2GetFMUstate(c, byref(mem)) == 0
        ctypes.memmove(mem.value + BOX + off - HEADER, struct.pack("<d", value), 8)
        r["set_state"] = L.fmi2SetFMUstate(c, mem)
        r["unchanged"] = outputs(h, c) == before
        r["messages"] = errors(h)
        L.fmi2FreeFMUstate(c, byref(mem))
        out[key] = r
    # the refusals left the instance as it was: it steps on exactly as the reference
    out["steps_after"] = [L.fmi2DoStep(c, 0.3 + k * 0.01, 0.01, 1) for k in range(5)]
    for k in range(5):
        L.fmi2DoStep(ref, 0.3 + k * 0.01, 0.01, 1)
    out["same_as_reference"] = outputs(h, c) == outputs(h, ref)
    # single-bit flips (checksum made right): every bit of the values, a sample of the rest
    rng = random.Random(17)
    n_val = 8 * len(h.md.modelVariables)
    bits = [8 * HEADER + b for b in range(8 * n_val)]
    if which_bits == "all":
        bits = list(range(8 * HEADER, 8 * len(data)))
    else:
        bits += rng.sample(range(8 * (HEADER + n_val), 8 * len(data)), 1500)
    flips = {"accepted": 0, "refused_deserialize": 0, "refused_set": 0,
             "unmessaged": [], "empty_error_state": 0, "non_finite_accepted": 0}
    for bit in bits:
        h.messages.clear()
        restored = c_void_p()
        bad = with_crc(flip(data, bit))
        s1 = L.fmi2DeSerializeFMUstate(c, bad, len(bad), byref(restored))
        if s1 != 0:
            flips["refused_deserialize"] += 1
            if not any(m.startswith("fmi2DeSerializeFMUstate: ") for m in errors(h)):
                flips["unmessaged"].append(bit)
            continue
        s2 = L.fmi2SetFMUstate(c, restored)
        L.fmi2FreeFMUstate(c, byref(restored))
        if s2 != 0:
            flips["refused_set"] += 1
            if not any(m.startswith("fmi2SetFMUstate: ") for m in errors(h)):
                flips["unmessaged"].append(bit)
        else:
            flips["accepted"] += 1
            h.messages.clear()
            t = h.get_reals(c, [h.vr["heave"]])   # any value: the step below says the time
            s3 = L.fmi2DoStep(c, 0.3, 0.01, 1)
            if s3 >= 3 and any("error state ()" in m for m in errors(h)):
                flips["empty_error_state"] += 1
            if not all(math.isfinite(x) for x in outputs(h, c)):
                flips["non_finite_accepted"] += 1
            del t
        assert L.fmi2SetFMUstate(c, state) == 0, h.messages    # back to the good state
    out["flips"] = flips
    out["n_flips"] = len(bits)
    L.fmi2FreeFMUstate(c, byref(state))
    L.fmi2FreeInstance(c)
    L.fmi2FreeInstance(ref)
    return out



#: sizeof(CatKernelState) of native/model.h on linux64 (LP64): layout (int, padded to 8),
#: 11 doubles, clamp_events (long), validity_active (5 int, padded to 8), validity_last (5
#: doubles)
KERNEL_STATE_BYTES = 8 + 11 * 8 + 8 + 24 + 5 * 8


def case_state_layout(h: Host):
    """The state is in layout 3 (issue 19: the kernel's part written once, its first field the
    layout; the memory states per pole and input signal, issue 21; native/model.h
    CAT_STATE_LAYOUT): the same state with the layout field set to 2 (the memory states' layout
    before issue 19) or 4, the checksum made right, is refused at fmi2DeSerializeFMUstate and
    at fmi2SetFMUstate with a message naming the layout; the instance steps on.  The field is
    found as the first of the sea state, whose kernel part (KERNEL_STATE_BYTES) is followed by
    t_ref 0 (no speed change), n_components 1 of the regular wave and n_memory, after the Saved
    block."""
    L = h.lib
    c = running(h, 30, {"radiation_model": "memory"}, {"wave_amplitude": 0.03,
                                                      "wave_frequency": 5.0})
    state = c_void_p()
    assert L.fmi2GetFMUstate(c, byref(state)) == 0
    data = serialize(h, c, state)
    pat = struct.pack("<di", 0.0, 1)
    offs = [o for o in range(HEADER + KERNEL_STATE_BYTES, len(data) - 16, 8)
            if data[o:o + 12] == pat
            and struct.unpack_from("<i", data, o - KERNEL_STATE_BYTES)[0] == 3]
    out = {"found": len(offs)}
    off = offs[-1] - KERNEL_STATE_BYTES
    out["n_memory"] = struct.unpack_from("<i", data, offs[-1] + 12)[0]
    for layout in (2, 4):
        bad = data[:off] + struct.pack("<i", layout) + data[off + 4:]
        h.messages.clear()
        restored = c_void_p()
        r = {"deserialize": L.fmi2DeSerializeFMUstate(c, with_crc(bad), len(bad),
                                                      byref(restored))}
        mem = c_void_p()
        assert L.fmi2GetFMUstate(c, byref(mem)) == 0
        ctypes.memmove(mem.value + BOX + off - HEADER, struct.pack("<i", layout), 4)
        r["set_state"] = L.fmi2SetFMUstate(c, mem)
        L.fmi2FreeFMUstate(c, byref(mem))
        r["messages"] = errors(h)
        out[str(layout)] = r
    restored = c_void_p()
    out["unchanged_accepted"] = L.fmi2DeSerializeFMUstate(c, data, len(data), byref(restored))
    out["steps_after"] = [L.fmi2DoStep(c, 0.3 + k * 0.01, 0.01, 1) for k in range(3)]
    L.fmi2FreeFMUstate(c, byref(state))
    L.fmi2FreeFMUstate(c, byref(restored))
    L.fmi2FreeInstance(c)
    return out


# ------------------------------------------------------------------------------ items 3, 13
def case_tables(h: Host, *paths):
    """sea_state = 'table' (memory model) with each wave table: the statuses of setting it and
    of fmi2ExitInitializationMode, and the error messages."""
    L = h.lib
    out = {}
    for path in paths:
        h.messages.clear()
        c = h.instantiate()
        st = [h.set_string(c, "sea_state", b"table"), h.set_string(c, "radiation_model", b"memory"),
              h.set_string(c, "wave_table", path.encode()),
              L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), L.fmi2EnterInitializationMode(c),
              L.fmi2ExitInitializationMode(c)]
        out[path] = {"statuses": st, "errors": errors(h)}
        L.fmi2FreeInstance(c)
    return out


# ------------------------------------------------------------------------------ items 4-7, 11, 13
def case_calls(h: Host):
    """Setup after initialisation, exit without enter, a step past the stop time, NULL
    callbacks (the native FMU's halves of items 4-7)."""
    L = h.lib
    out = {}
    # item 4: fmi2SetupExperiment after initialisation: refused, time unchanged, still usable
    c = running(h, 3)
    h.messages.clear()
    out["setup_after_init"] = L.fmi2SetupExperiment(c, 0, 0.0, 5.0, 0, 0.0)
    out["setup_after_init_step"] = L.fmi2DoStep(c, 0.03, 0.01, 1)
    out["setup_after_init_messages"] = errors(h)
    L.fmi2FreeInstance(c)
    # item 5: exit without enter: refused, doStep refused (not initialised), enter + exit work
    c = h.instantiate()
    h.messages.clear()
    out["exit_without_enter"] = [L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                                 L.fmi2ExitInitializationMode(c), L.fmi2DoStep(c, 0.0, 0.01, 1)]
    out["exit_without_enter_messages"] = errors(h)
    out["then_enter_exit"] = [L.fmi2EnterInitializationMode(c), L.fmi2ExitInitializationMode(c)]
    L.fmi2FreeInstance(c)
    # item 6: stop time 0.05, ten steps of 0.01: five taken, the sixth refused and not taken
    c = h.instantiate()
    h.messages.clear()
    st = [L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 0.05), L.fmi2EnterInitializationMode(c),
          L.fmi2ExitInitializationMode(c)]
    t, steps = 0.0, []
    for _ in range(10):
        s = L.fmi2DoStep(c, t, 0.01, 1)
        steps.append(s)
        if s == 0:
            t += 0.01
    out["stop_time"] = {"init": st, "steps": steps, "t": t, "messages": errors(h),
                        "step_to_stop_exactly": None}
    L.fmi2FreeInstance(c)
    c = h.instantiate()                     # round-off: 3 steps of 0.1 reach stop = 0.3
    L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 0.3)
    L.fmi2EnterInitializationMode(c)
    L.fmi2ExitInitializationMode(c)
    t, st = 0.0, []
    for _ in range(3):
        st.append(L.fmi2DoStep(c, t, 0.1, 1))
        t += 0.1
    out["stop_time"]["step_to_stop_exactly"] = st
    L.fmi2FreeInstance(c)
    # item 7: NULL callbacks and NULL members: NULL, no crash
    libc = ctypes.CDLL(None)
    calloc = ctypes.cast(libc.calloc, c_void_p).value
    free = ctypes.cast(libc.free, c_void_p).value
    out["null_callbacks"] = {
        "functions": bool(h.instantiate(callbacks=None)),
        "logger": bool(h.instantiate(callbacks=byref(Callbacks(LOGGER(), calloc, free, None,
                                                              None)))),
        "allocateMemory": bool(h.instantiate(callbacks=byref(Callbacks(h._logger, None, free,
                                                                      None, None)))),
        "freeMemory": bool(h.instantiate(callbacks=byref(Callbacks(h._logger, calloc, None,
                                                                  None, None))))}
    return out


def case_messages(h: Host, skip=""):
    """The messages both FMUs have (the pythonfmu FMU's shim has them): NULL / empty / invalid
    UTF-8 instance names, NULL serialization arguments, remote and broken resource URIs,
    invalid UTF-8 strings never echoed.  ``skip``: comma-separated keys not run."""
    L = h.lib
    out = {}
    skip = set(skip.split(","))
    # items 11, 13: instance names
    names = {}
    for key, name in (("null", None), ("empty", b""), ("bad_utf8", b"\xff\xfe\xc3(bad\xed\xa0\x80")):
        if key in skip:
            continue
        h.messages.clear()
        names[key] = {"instance": bool(h.instantiate(name=name)), "messages": errors(h)}
    out["names"] = names
    # item 11: FMU-state arguments
    c = running(h, 2)
    state = c_void_p()
    L.fmi2GetFMUstate(c, byref(state))
    n = c_size_t(0)
    L.fmi2SerializedFMUstateSize(c, state, byref(n))
    h.messages.clear()
    buf = ctypes.create_string_buffer(n.value)
    out["state_args"] = {
        "serialize_null_buffer": L.fmi2SerializeFMUstate(c, state, None, n.value),
        "serialize_small": L.fmi2SerializeFMUstate(c, state, buf, n.value - 1),
        "deserialize_null_state_pointer": L.fmi2DeSerializeFMUstate(c, buf.raw, n.value, None),
        "deserialize_null_buffer": L.fmi2DeSerializeFMUstate(c, None, n.value, byref(c_void_p())),
        "messages": errors(h),
        "step_after": L.fmi2DoStep(c, 0.02, 0.01, 1)}
    L.fmi2FreeFMUstate(c, byref(state))
    L.fmi2FreeInstance(c)
    # item 11: resource locations
    res = str(h.dir / "resources")
    uris = {}
    for key, uri in (("otherhost", f"file://otherhost{res}"), ("bad_percent", f"file://{res}%zz"),
                     ("missing", f"file://{res}/nonexistent"), ("relative", "resources"),
                     ("bad_utf8", b"file:///nonexistent/\xff\xfe")):
        h.messages.clear()
        u = uri if isinstance(uri, bytes) else uri.encode()
        uris[key] = {"instance": bool(h.instantiate(uri=u)), "messages": errors(h)}
    out["uris"] = uris
    # item 11: invalid UTF-8 is never echoed (GUID, string values)
    h.messages.clear()
    if "bad_guid" not in skip:
        out["bad_guid"] = bool(h.instantiate(guid=b"{\xff\xfe-not-a-guid}"))
    c = h.instantiate()
    out["set_string_bad_utf8"] = [h.set_string(c, "mode", b"linear\xff"),
                                  h.set_string(c, "wave_table", b"/tmp/\xe9t\xe9.txt")]
    out["echo_messages"] = errors(h)
    L.fmi2FreeInstance(c)
    return out


def main(argv):
    case, fmu_dir, *args = argv
    h = Host(Path(fmu_dir))
    result = {"state_values": case_state_values, "tables": case_tables, "calls": case_calls,
              "messages": case_messages, "state_layout": case_state_layout}[case](h, *args)
    print("RESULT " + json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1:])
