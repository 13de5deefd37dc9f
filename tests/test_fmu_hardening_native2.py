"""Issue 17 (hardening, second round), the native FMU's items: restored states validated (2), a
bounded wave-table reader (3), the messages (11), the pythonfmu FMU's verdicts and messages
(13), and the native halves of 4-7 (setup after initialisation, exit without enter, the stop
time, NULL callbacks).

The cases run in few subprocesses (tests/fmu_probe_h17_native.py, many cases per process): a
crash or a hang is a failing exit status or a timeout, not a dead pytest.  The references are
independent: zlib.crc32 for the checksum, the pythonfmu FMU (and its reader
fmu_src/sea_state.table_components, np.loadtxt) for the table verdicts and messages, the FMI
2.0 call sequence and the texts fixed by the issue for the rest.
"""
from __future__ import annotations

import json
import os
import random
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from fmu_tools import native  # noqa: E402

PROBE = Path(__file__).with_name("fmu_probe_h17_native.py")
PREFIX = "fmi2ExitInitializationMode: ModelError: "     # how both FMUs report a sea's error


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    """Both FMUs of the small Wigley database (linux64) and their unzipped folders."""
    from synthetic_database import write_small_wigley_database  # noqa: PLC0415
    from test_native_fmu import both_fmus  # noqa: PLC0415
    work = tmp_path_factory.mktemp("h17_native")
    return both_fmus(write_small_wigley_database(work / "small.nc"), work / "dist",
                     platforms=["linux64"])


def probe(case, fmu_dir, *args, timeout=300):
    """tests/fmu_probe_h17_native.py CASE in a subprocess: its JSON result (exit status 0)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    p = subprocess.run([sys.executable, str(PROBE), case, str(fmu_dir), *map(str, args)],
                       capture_output=True, text=True, timeout=timeout, env=env, cwd=str(ROOT))
    out = p.stdout + p.stderr
    assert p.returncode == 0, f"probe {case} exited with {p.returncode}:\n{out[-3000:]}"
    line = [x for x in out.splitlines() if x.startswith("RESULT ")][-1]
    return json.loads(line[len("RESULT "):]), p.stderr


def all_messages(result):
    """Every string in a probe result (the log messages among them)."""
    if isinstance(result, str):
        yield result
    elif isinstance(result, dict):
        for v in result.values():
            yield from all_messages(v)
    elif isinstance(result, list):
        for v in result:
            yield from all_messages(v)


# ------------------------------------------------------------------------------ item 2
@pytest.mark.parametrize("radiation_model,bits", [("frequency", "all"), ("memory", "sample")])
def test_corrupted_state_values_are_refused_and_the_instance_unchanged(fmus, radiation_model,
                                                                       bits):
    """The issue's reproducer: a real state after 30 steps, 'mode' 1.0 -> inf and
    'viscous_damping' 0.0 -> 2.0 (one bit each; SIGSEGV in model_initialize before), a NaN
    amplitude and a model time of 1e300.  As serialized, the CRC-32 (zlib's, recomputed by the
    test) refuses them; with the CRC made right the value checks do, at fmi2DeSerializeFMUstate
    and at fmi2SetFMUstate (the same values written into an in-memory state), naming the field;
    the instance is left as it was and steps on as a reference instance.  Single-bit flips with
    the CRC made right (frequency model: every bit of the state; memory model: every bit of the
    values and 1500 of the rest): no crash, every refusal with a message, no accepted state
    with non-finite outputs or an empty error."""
    r, _ = probe("state_values", fmus["unzipped"]["native"], radiation_model, bits)
    assert r["crc_ok"]                        # the header holds zlib.crc32 of the payload
    assert r["stored"] == {"mode": 1.0, "viscous_damping": 0.0}   # as in the issue
    expected = {"mode_inf": "stored value of 'mode' is not a valid choice (inf)",
                "viscous_damping_2": "stored value of 'viscous_damping' is not a valid choice "
                                     "(2.0)",
                "wave_amplitude_nan": "stored value of 'wave_amplitude' is invalid: "
                                      "wave_amplitude = nan is not finite",
                "time_1e300": "stored model time 1e+300 s is not finite or disagrees with the "
                              "stored simulator's time 0.3"}
    for key, text in expected.items():
        c = r[key]
        assert (c["deserialize_old_crc"], c["deserialize_new_crc"], c["set_state"]) == (3, 3, 3), c
        assert c["restored_is_null"] and c["unchanged"], c
        m = c["messages"]
        assert len(m) == 3, m
        assert m[0].startswith("fmi2DeSerializeFMUstate: the checksum (CRC-32)"), m
        assert m[1].startswith("fmi2DeSerializeFMUstate: " + text), m
        assert m[2].startswith("fmi2SetFMUstate: " + text) and m[2].endswith(
            "; the instance is left as it was"), m
    assert r["steps_after"] == [0] * 5 and r["same_as_reference"]
    f = r["flips"]
    print(f"\n{r['n_flips']} flips of a {r['size']}-byte state: {f}")
    assert f["unmessaged"] == [] and f["empty_error_state"] == 0
    assert f["non_finite_accepted"] == 0
    assert f["accepted"] + f["refused_deserialize"] + f["refused_set"] == r["n_flips"]
    assert f["refused_deserialize"] > 500 and f["accepted"] > 500     # both paths exercised



def test_memory_state_of_another_layout_is_refused_naming_it(fmus):
    """Issue 19: the state is in layout 3 (the kernel's part written once; the memory states
    per pole and input signal, issue 21); a state whose layout field says 2 (the memory states'
    layout before issue 19) or 4 is refused, as serialized (checksum made right) and in memory,
    with a message naming both layouts; the instance steps on."""
    r, _ = probe("state_layout", fmus["unzipped"]["native"])
    assert r["found"] == 1 and r["n_memory"] > 0 and r["n_memory"] % 2 == 0, r
    for layout in ("2", "4"):
        c = r[layout]
        assert (c["deserialize"], c["set_state"]) == (3, 3), c
        text = (f"stored sea simulator state is in layout {layout}, not layout 3 of this FMU")
        assert len(c["messages"]) == 2, c
        assert c["messages"][0].startswith("fmi2DeSerializeFMUstate: " + text), c
        assert c["messages"][1].startswith("fmi2SetFMUstate: " + text), c
    assert r["unchanged_accepted"] == 0 and r["steps_after"] == [0, 0, 0], r


# ------------------------------------------------------------------------------ items 3, 13
SHARED_TABLES = {       # name: content (bytes); the same verdict and message in both FMUs
    "hex_float": b"0x1.2p2 0.01 0.0\n",                             # item 13 (native accepted)
    "long_line": b"4.0 0.01 0.0" + b" " * 5000 + b"\n5.0 0.02 1.0\n",   # item 13 (> 4096 bytes)
    "long_number": b"4." + b"0" * 6000 + b" 0.01 0.0\n",
    "nul_bytes": b"\x00" * 100,                                     # binary content
    "binary_ff": b"4.0 0.01 0.0\n\x00\x01\x02\xff\n",
    "latin1_comment": b"4.0 0.01 0.0 # caf\xe9\n",
    "truncated_utf8": b"4.0 0.01 0.0\n\xe2\x80",
    "late_bad_byte": b"4.0 0.01 0.0\n" * 3000 + b"\xff\n",          # 39 kB: numpy's chunks
    "early_error_late_byte": b"bad 1 2\n" + b"4.0 0.01 0.0\n" * 3000 + b"\xff\n",
    "bom": b"\xef\xbb\xbf4.0 0.01 0.0\n",
    "comma": b"4.0,0.01,0.0\n",
    "fortran_exponent": b"4.0 1d-2 0.0\n",
    "underscore": b"4.0 0.01 0_0\n",
    "quote": b"4.0 it's 0.0\n",
    "long_token": b"4.0 " + b"x" * 200 + b" 0.0\n",                 # quoted with '%.100R'
    "ragged": b"4.0 0.01 0.0\n\n# c\n5.0 0.01\n",
    "four_columns": b"4.0 0.01 0.0 1\n",
    "empty": b"",
    "comment_only": b"# nothing\n",
    "infinite": b"inf 0.01 0.0\n",
    "nan_amplitude": b"4.0 nan 0.0\n",
    "unicode_spaces": "4.0\u00a00.01\u30000.0\u2028\n5.0\t0.02\x0b1.0\r\n6.0 0.01 0.0\r".encode(),
    "signs_and_points": b"+4.0 .01 -0.\n5. 2e-2 1E0\n",
    "valid": b"# f a p\n4.0 0.01 0.3\n5.2 0.02 -1.0  # peak\n\n6.1 0.008 2.5\n",
}


def _write_tables(d: Path):
    d.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, content in SHARED_TABLES.items():
        paths[name] = d / f"{name}.txt"
        paths[name].write_bytes(content)
    paths["folder"] = d
    paths["dev_zero"] = Path("/dev/zero")                            # item 3: the hang
    paths["dev_null"] = Path("/dev/null")
    paths["missing"] = d / "missing.txt"
    paths["quote'in path"] = d / "it's here.txt"                     # repr of the path
    paths["quote'in path"].write_bytes(b"4.0 0.01 0.0\n7e9 0.01 0.0\n")
    fifo = d / "fifo"
    os.mkfifo(fifo)                     # a FIFO nobody writes to: must not block
    paths["fifo"] = fifo
    return paths


def test_wave_tables_same_verdict_and_message_as_pythonfmu(fmus, tmp_path):
    """Items 3 and 13: every table above (hexadecimal floats, a 3-column line longer than 4096
    bytes, binary content, decoding errors early and late in a 39 kB file, /dev/zero, a FIFO,
    a folder, ...) gives the native FMU the pythonfmu FMU's statuses and messages (the
    pythonfmu FMU reads with np.loadtxt); /dev/zero and the FIFO return at once."""
    paths = _write_tables(tmp_path / "tables")
    args = [str(p) for p in paths.values()]
    nat, _ = probe("tables", fmus["unzipped"]["native"], *args, timeout=120)
    py, _ = probe("tables", fmus["unzipped"]["python"], *args, timeout=300)
    for name, p in paths.items():
        assert nat[str(p)] == py[str(p)], (name, nat[str(p)], py[str(p)])
    verdict = {name: nat[str(p)]["statuses"][-1] for name, p in paths.items()}
    assert verdict["valid"] == verdict["long_line"] == verdict["long_number"] == 0
    assert verdict["unicode_spaces"] == verdict["signs_and_points"] == 0
    assert verdict["hex_float"] == verdict["dev_zero"] == verdict["nul_bytes"] == 3
    text = {name: " ".join(nat[str(p)]["errors"]) for name, p in paths.items()}
    assert "could not convert string '0x1.2p2' to float64 at row 0, column 1." in text["hex_float"]
    assert "is not a readable file" in text["dev_zero"] and "is not a readable file" in text["fifo"]
    assert "'utf-8' codec can't decode byte 0xff in position 6232" in text["late_bad_byte"]
    assert "could not convert string 'bad'" in text["early_error_late_byte"]
    assert '"' + str(paths["quote'in path"]) + '"' in text["quote'in path"]   # repr: "it's"


def test_wave_table_reader_bounds(fmus, tmp_path):
    """The native reader's own bounds (the Python reader has none): a file above 8 MiB, a line
    above 1 Mi characters, more than 5000 lines of numbers: refused at once with a message
    naming the bound; 5000 lines are read."""
    d = tmp_path / "bounds"
    d.mkdir()
    big = d / "big.txt"
    with open(big, "wb") as f:
        f.write((b"# " + b"c" * 1000 + b"\n") * (native_bytes() // 1003 + 1))
    long_line = d / "long_line.txt"
    long_line.write_bytes(b"4.0 0.01 0.0" + b" " * (1024 * 1024) + b"\n")
    rows = d / "rows.txt"
    rows.write_bytes(b"4.0 0.0001 0.0\n" * 5001)
    ok_rows = d / "ok_rows.txt"
    ok_rows.write_bytes(b"4.0 0.0001 0.0\n" * 5000)
    nat, _ = probe("tables", fmus["unzipped"]["native"], big, long_line, rows, ok_rows,
                   timeout=120)
    assert "is larger than 8388608 bytes" in nat[str(big)]["errors"][0]
    assert "line 1 is longer than 1048576 characters" in nat[str(long_line)]["errors"][0]
    assert "more than 5000 lines of numbers" in nat[str(rows)]["errors"][0]
    assert nat[str(ok_rows)]["statuses"][-1] == 0, nat[str(ok_rows)]
    for p in (big, long_line, rows):
        assert nat[str(p)]["statuses"][-1] == 3


def native_bytes():
    return 8 * 1024 * 1024


def _random_table(rng: random.Random) -> bytes:
    """Tables near the valid ones: number lines with stray atoms (bad bytes, other spaces,
    other newlines, comments with multi-byte characters), some large (numpy reads in chunks),
    and random strings of the atoms."""
    atoms = [b"4.0", b"0.01", b"-1.5", b"+.5", b"1e-3", b"2.", b"inf", b"NaN", b"0x1p2", b"1d2",
             b"1_0", b"x", b" ", b"\t", b"#", "# caf\u00e9".encode(), b"\n", b"\r\n", b"\r",
             "\u00e9".encode(), "\u2028".encode(), "\u00a0".encode(), b"\xff", b"\xe2\x80",
             b"\xed\xa0\x80", "\U0001f600".encode(), b"\x00", b"\x0b", b"\x1c", b"'", b'"',
             b"\\", b"1e", b".", b"5.0 0.02 1.0\n"]
    if rng.random() < 0.4:
        parts = []
        for _ in range(rng.randint(500, 3000)):
            parts.append(rng.choice([b"4.0 0.01 0.0", "# \u00e9\u20ac\U0001f600".encode(),
                                     b"5.5 0.001 1", b"", "\u3000".encode()]))
            parts.append(rng.choice([b"\n", b"\r\n", b"\r"]))
        b = b"".join(parts)
        p = rng.randrange(len(b))
        return b[:p] + rng.choice([b"\xff", b"\xe2\x80", b"x", b"\xc3"]) + b[p:]
    if rng.random() < 0.5:                 # number lines, a few disturbed
        n = rng.choice([1, 3, 50, 1500])
        lines = [b"%.4f %.4f %.3f" % (rng.uniform(3, 6), rng.uniform(0, .02), rng.uniform(-3, 3))
                 for _ in range(n)]
        for _ in range(rng.randint(0, 2)):
            i = rng.randrange(n)
            lines[i] += rng.choice(atoms)
        sep = rng.choice([b"\n", b"\r\n", b"\r"])
        return sep.join(lines) + rng.choice([sep, b""])
    return b"".join(rng.choice(atoms) for _ in range(rng.randint(1, 60)))


def test_random_wave_tables_same_verdict_and_message_as_the_python_reader(fmus, tmp_path):
    """200 seeded random tables: the native FMU's verdict and message equal those of the
    pythonfmu FMU's reader (fmu_src/sea_state.table_components, np.loadtxt) as the pythonfmu
    FMU reports them ('fmi2ExitInitializationMode: ModelError: ' + the message); a table it
    reads initialises the native FMU."""
    from fmu_src.sea_state import table_components  # noqa: PLC0415
    rng = random.Random(1997)
    d = tmp_path / "random"
    d.mkdir()
    paths = []
    for k in range(200):
        p = d / f"t{k}.txt"
        p.write_bytes(_random_table(rng))
        paths.append(p)
    nat, _ = probe("tables", fmus["unzipped"]["native"], *paths, timeout=300)
    kinds = {"ok": 0, "error": 0}
    for p in paths:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                table_components(p, (1.5, 7.5))     # inside the database's range at U = 0
            expected = []
        except ValueError as exc:
            expected = [PREFIX + str(exc)]
        got = nat[str(p)]
        if expected and "outside the database range" in expected[0]:
            assert got["statuses"][-1] == 3 and "outside the database range" in got["errors"][0]
            continue
        kinds["error" if expected else "ok"] += 1
        assert got["errors"] == expected, (p.read_bytes()[:200], got, expected)
        assert got["statuses"][-1] == (3 if expected else 0)
    print(f"\nrandom tables: {kinds}")
    assert kinds["ok"] >= 5 and kinds["error"] >= 100


def test_utf8_check_repr_and_escaping_equal_pythons(tmp_path):
    """native/pytext.c against Python itself on 3000 seeded random strings (all bytes, multi-
    byte, unassigned, format and surrogate-like characters, quotes, backslashes): the UTF-8
    check equals bytes.decode('utf-8') succeeding, repr() equals Python's repr, and the escaped
    host text is valid UTF-8 without control characters but tab and newline (the original text
    where it was valid and had none)."""
    exe = tmp_path / "pytext_driver"
    subprocess.run(["gcc", "-std=c99", "-O2", "-I", str(ROOT / "native"),
                    str(ROOT / "tests" / "native_pytext_driver.c"),
                    str(ROOT / "native" / "pytext.c"), "-o", str(exe)], check=True)
    rng = random.Random(17)
    pool = [bytes([b]) for b in range(1, 256) if b != 10] + [
        c.encode() for c in "\u00e9\u20ac\U0001f600\u2028\ufeff\u200b'\"\\\t\x7f\U000e0001\u0378\u00a0"]
    cases = [b"".join(rng.choice(pool) for _ in range(rng.randint(0, 12))) for _ in range(3000)]
    p = subprocess.run([str(exe)], input="".join(c.hex() + "\n" for c in cases).encode(),
                       capture_output=True, check=True)
    lines = p.stdout.decode().split("\n")
    n_valid = 0

    def control(ch):                     # what the escaping removes (tab and newline kept)
        return (ch < " " and ch not in "\t\n") or ch == "\x7f"
    for i, c in enumerate(cases):
        flag, escaped = lines[2 * i].split(" ")
        escaped = bytes.fromhex(escaped).decode("utf-8")        # always valid UTF-8
        try:
            text = c.decode("utf-8")
        except UnicodeDecodeError:
            text = None
        assert (flag == "1") == (text is not None), c
        if text is not None:
            n_valid += 1
            assert bytes.fromhex(lines[2 * i + 1]).decode("utf-8") == repr(text), c
            if not any(control(ch) for ch in text):
                assert escaped == text, c
        assert not any(control(ch) for ch in escaped), c
    assert 300 < n_valid < 2900                    # both kinds well represented


def test_printable_table_is_this_pythons():
    """native/pytext_printable.h (repr's escapes) is the table of the Python that runs the
    pythonfmu FMU; regenerate with fmu_tools.native.python_printable_header() if not."""
    assert (ROOT / "native" / native.PRINTABLE_HEADER).read_text() == \
        native.python_printable_header()


# ------------------------------------------------------------------------------ items 4-7, 11
def test_call_sequence_stop_time_and_null_callbacks(fmus):
    """FMI 2.0 asks for an error: fmi2SetupExperiment after initialisation (refused, the time
    unchanged: the next step at the old time is taken), fmi2ExitInitializationMode without
    fmi2EnterInitializationMode (refused, no step runs; enter + exit then work), a step past
    stopTime = 0.05 (five steps of 0.01 s taken, the rest refused and not taken; round-off
    allowed: 3 x 0.1 reach 0.3), fmi2Instantiate with NULL callbacks or members (NULL, the
    reason on stderr)."""
    r, stderr = probe("calls", fmus["unzipped"]["native"])
    assert r["setup_after_init"] == 3 and r["setup_after_init_step"] == 0
    assert r["setup_after_init_messages"] == [
        "fmi2SetupExperiment is not allowed after initialisation (call it before "
        "fmi2EnterInitializationMode)"]
    assert r["exit_without_enter"] == [0, 3, 3] and r["then_enter_exit"] == [0, 0]
    assert r["exit_without_enter_messages"][0] == (
        "fmi2ExitInitializationMode called without fmi2EnterInitializationMode")
    st = r["stop_time"]
    assert st["init"] == [0, 0, 0] and st["steps"] == [0] * 5 + [3] * 5
    assert st["t"] == pytest.approx(0.05, abs=1e-12)
    assert st["messages"][0] == ("fmi2DoStep from t = 0.050000000000000003 s by 0.01 s would "
                                 "pass the stop time 0.050000000000000003 s set in "
                                 "fmi2SetupExperiment")
    assert len(st["messages"]) == 5            # refused, not the error state: each says so
    assert st["step_to_stop_exactly"] == [0, 0, 0]
    assert r["null_callbacks"] == {k: False for k in ("functions", "logger", "allocateMemory",
                                                      "freeMemory")}
    for what in ("functions", "functions->logger", "functions->allocateMemory",
                 "functions->freeMemory"):
        assert f"fmi2Instantiate: {what} is NULL" in stderr


def _same_paths(result, fmu_dir):
    return json.loads(json.dumps(result).replace(str(fmu_dir), "<FMU>"))


def test_messages_as_the_pythonfmu_fmu_and_no_invalid_utf8_echoed(fmus):
    """Item 11: a NULL or empty instance name (item 13: the native accepted an empty one), NULL
    serialization arguments, file://otherhost/..., a broken percent-encoding, a missing folder
    and a relative path give the pythonfmu FMU's messages (its shim's); an instance name that
    is not valid UTF-8 is refused; invalid UTF-8 from the host (GUID, resource location,
    string values) is refused or escaped as \\xNN, never echoed."""
    nat_dir, py_dir = fmus["unzipped"]["native"], fmus["unzipped"]["python"]
    nat, _ = probe("messages", nat_dir)
    py, _ = probe("messages", py_dir, "bad_utf8,bad_guid")   # item 1 is h17-python's
    n, p = _same_paths(nat, nat_dir), _same_paths(py, py_dir)
    assert n["names"]["null"] == p["names"]["null"] and not n["names"]["null"]["instance"]
    assert n["names"]["empty"] == p["names"]["empty"] and not n["names"]["empty"]["instance"]
    assert n["names"]["bad_utf8"] == {"instance": False, "messages": [
        "fmi2Instantiate: instanceName is not valid UTF-8"]}
    sn, sp = n["state_args"], p["state_args"]
    assert [sn[k] for k in sn if k != "messages"] == [3, 3, 3, 3, 0]
    def sizes_out(messages):                     # the states' sizes differ, the texts not
        return [re.sub(r"\d+", "N", m) for m in messages]
    assert sizes_out(sn["messages"]) == sizes_out(sp["messages"])
    for key in ("otherhost", "bad_percent", "missing", "relative"):
        assert n["uris"][key] == p["uris"][key], key
        assert not n["uris"][key]["instance"]
    assert "only" not in n["uris"]["otherhost"]["messages"][0]   # names the host instead:
    assert "the host 'otherhost' of the file URI is not this machine" in \
        n["uris"]["otherhost"]["messages"][0]
    assert "\\xff\\xfe" in n["uris"]["bad_utf8"]["messages"][0]
    assert n["set_string_bad_utf8"] == [3, 3] and not n["bad_guid"]
    assert "'{\\xff\\xfe-not-a-guid}'" in n["echo_messages"][0]
    assert all("\ufffd" not in m for m in all_messages(n))        # nothing invalid echoed
