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


# ------------------------------------------------------------------------------ database
def small_wigley_database(path: Path, write) -> Path:
    """``write(path)`` (tests/synthetic_database.py's small Wigley database) once per session:
    a copy of the session's one at ``path``.  The key is the builder's sources (the database
    depends on nothing else)."""
    if _ROOT is None:
        return write(path)
    root = Path(__file__).resolve().parents[1]
    sources = [src.read_bytes() for src in sorted((root / "database_builder").glob("*.py"))]
    built = built_once("small_wigley_db", key_of(*sources),
                       lambda d: write(d / "small_wigley.nc"))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(built, path)
    return path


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
