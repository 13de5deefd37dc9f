"""What the tests build once per test session and share between test files and pytest-xdist
workers: the small Wigley database and the FMUs of build.py's own functions.

Every artefact is built once per key (a hash of its inputs: the database's bytes, the build
function and its options) into a directory of the session, under a file lock (fcntl), so that a
second test file - or the second xdist worker - waits for the first build and copies it instead
of building it again.  The directory is the session's temporary root (shared by its xdist
workers, new for every run: nothing is reused from an earlier run, so a changed source is never
hidden by a stale build).  Callers get a copy in the directory they ask for, as the build
function would have written it: a test that changes its FMU or builds next to it changes
nothing another test sees.

Outside pytest (``configure`` not called: the scripts of tests/) everything is built directly.
"""
from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import shutil
import subprocess
from pathlib import Path

#: the session's shared directory (conftest.py: ``configure``); None: no sharing
_ROOT: Path | None = None


def session_root(tmp_path_factory) -> Path:
    """The temporary root of this pytest session: the same for all its xdist workers (each
    worker's basetemp is <root>/popen-gwN), its own basetemp without xdist."""
    base = Path(tmp_path_factory.getbasetemp())
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def configure(tmp_path_factory) -> Path:
    global _ROOT
    _ROOT = session_root(tmp_path_factory) / "shared_builds"
    _ROOT.mkdir(parents=True, exist_ok=True)
    return _ROOT


def session_directory() -> Path | None:
    """The session's shared directory, None outside pytest."""
    return _ROOT


@contextlib.contextmanager
def file_lock(path: Path):
    """An exclusive lock on ``path`` (created if missing) between processes: fcntl.flock."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a+") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def key_of(*parts) -> str:
    """sha256 of the parts: bytes as they are, paths by their file's bytes, the rest by JSON."""
    h = hashlib.sha256()
    for p in parts:
        if isinstance(p, Path):
            p = p.read_bytes()
        elif not isinstance(p, bytes):
            p = json.dumps(p, sort_keys=True, default=str).encode()
        h.update(len(p).to_bytes(8, "little") + p)
    return h.hexdigest()[:24]


def built_once(name: str, key: str, build) -> Path | None:
    """The directory ``<root>/<name>-<key>`` that ``build(directory)`` filled, built by the
    first caller of the session under a lock; ``build``'s result (a path inside the directory,
    or None) is recorded and returned as a path."""
    assert _ROOT is not None
    done = _ROOT / f"{name}-{key}"
    record = done / ".result.json"
    with file_lock(_ROOT / f"{name}-{key}.lock"):
        if not record.is_file():
            if done.exists():                       # a build that failed half-way
                shutil.rmtree(done)
            done.mkdir()
            result = build(done)
            rel = None if result is None else str(Path(result).resolve().relative_to(
                done.resolve()))
            record.write_text(json.dumps({"result": rel}))
    rel = json.loads(record.read_text())["result"]
    return None if rel is None else done / rel


def copy_into(path: Path | None, out: Path) -> Path | None:
    """A copy of the built file ``path`` in ``out`` (created), under its name."""
    if path is None:
        return None
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / path.name
    shutil.copyfile(path, target)
    return target


# ------------------------------------------------------------------------------ databases
def builder_database(path: Path, write, *key_parts) -> Path:
    """``write(path)`` (a database written by database_builder, of nothing but the builder's
    sources and ``key_parts``) once per session: a copy of the session's one at ``path``."""
    if _ROOT is None:
        return write(path)
    root = Path(__file__).resolve().parents[1]
    sources = [src.read_bytes() for src in sorted((root / "database_builder").glob("*.py"))]
    name = getattr(write, "__name__", "database").strip("_")
    built = built_once(name, key_of(*sources, *key_parts), lambda d: write(d / "database.nc"))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(built, path)
    return path


def small_wigley_database(path: Path, write) -> Path:
    """tests/synthetic_database.py's small Wigley database ``write(path)``, once per session."""
    return builder_database(path, write)


# ------------------------------------------------------------------------------ wine
def wine_prefix(wine) -> Path | None:
    """The session's wine prefix, made once (``wineboot --init``, seconds) under a lock; the
    wine runs of every test and worker use it (their wineserver serves them all).  None outside
    pytest: the caller uses its own."""
    if _ROOT is None:
        return None
    prefix = _ROOT / "wineprefix"
    made = _ROOT / "wineprefix.made"
    with file_lock(_ROOT / "wineprefix.lock"):
        if not made.is_file():
            env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(prefix))
            subprocess.run([wine, "wineboot", "--init"], env=env, capture_output=True,
                           timeout=600)
            made.write_text("")     # a failed wineboot: the tests' wine runs say what fails
    return prefix


# ------------------------------------------------------------------------------ FMUs
def fmu(build_function, out: Path, *args, **options) -> Path | None:
    """``build_function(*args, out, **options)`` (build.py's build_catamaran_fmu(database, out,
    shim=...), build_native_fmu(database, out, platforms=...), build_native_fmu3(...) or
    build_ride_control_fmu(out, shim=...)) once per (function, database bytes, options) in the
    session: a copy of its FMU in ``out``.  The arguments before ``out`` are the database path
    (hashed by content)."""
    if _ROOT is None:
        return build_function(*args, out, **options)
    name = getattr(build_function, "__name__", "build")
    options = _normal_options(name, options)
    key = key_of(name, *[Path(a) for a in args], options)
    built = built_once(name, key, lambda d: build_function(*args, d, **options))
    return copy_into(built, out)


def _normal_options(name, options):
    """platforms=None is 'every platform with a compiler here': the same build as that list."""
    options = dict(options)
    if name.startswith("build_native_fmu") and options.get("platforms") is None:
        from fmu_tools.native import compilers  # noqa: PLC0415
        available = compilers()
        options["platforms"] = [p for p in ("linux64", "win64") if p in available]
    return options
