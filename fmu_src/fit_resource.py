"""The memory fits shipped in the pythonfmu FMU's resources (issue 18: fit at FMU load <= 0.5 s).

The fit of fmu_src.memory_radiation (non-negative least squares per station and draught) takes
0.6 s on a quiet machine and 1.3-1.8 s on a loaded one.  ``python build.py`` computes it once
(:func:`write_fit_resource`) and ships its arrays as ``resources/memory_fit.npz`` (numpy only at
run time, no pickles); the FMU's slave reads it at instantiation (:func:`load_fit_resource`) and
puts the fits in the cache of :func:`fmu_src.sea_simulator.radiation_fit`, so that SeaSimulator
finds them instead of fitting.  The resource is keyed (:func:`fit_key`) by

* the database's content hash (:func:`database_digest`: every array and attribute), and
* the fit's version: :data:`fmu_src.memory_radiation.FIT_VERSION` and a hash of the source of
  the modules that compute the fit (memory_radiation.py, sea_options.py, hull_tables.py),

so a stale fit is never used: a mismatch (or a missing / unreadable resource) returns no fits
and a message, the slave logs it and SeaSimulator refits at load as before.  The shipped arrays
are the fit's own float64 / complex128 arrays: the results are bit-identical to a refit
(tests/test_fit_resource.py, through fmpy).  The hull interactions shipped are those of the
native FMU's resource ("full", "none"); "speed_dependent" refits at each forward speed.

* :func:`database_digest`   sha256 of a SectionDatabase's content
* :func:`fit_key`           the key of the shipped fits of a database
* :func:`fit_arrays`        the fits of SHIPPED_INTERACTIONS as named arrays (build time)
* :func:`write_fit_resource` those arrays and the key as an .npz file (build time)
* :func:`read_fit_resource` the fits of an .npz file if its key matches, else a message
* :func:`load_fit_resource` read and install them in radiation_fit's cache (the slave)
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
from pathlib import Path

import numpy as np

from .memory_radiation import FIT_VERSION, RadiationFit

__all__ = ["FIT_RESOURCE", "SHIPPED_INTERACTIONS", "database_digest", "fit_key", "fit_arrays",
           "write_fit_resource", "read_fit_resource", "load_fit_resource"]

#: file name of the shipped fits inside the FMU's resources folder
FIT_RESOURCE = "memory_fit.npz"
#: hull_interaction values whose fit is shipped (as fmu_tools.native.MEMORY_FITS)
SHIPPED_INTERACTIONS = ("full", "none")
#: the modules whose source the fit depends on (the fit, the fitted coefficients, the levels)
FIT_SOURCES = ("memory_radiation.py", "sea_options.py", "hull_tables.py")
#: the RadiationFit fields stored as arrays (the rest: seconds, a_inf_source, below)
_ARRAY_FIELDS = ("poles", "weights", "a_inf", "levels", "omega", "used")
#: the fits requested by SeaSimulator: radiation_fit's cache key (hull_interaction, speed, fit)
MEMORY_FIT = "smooth"


def database_digest(db) -> str:
    """sha256 of every array (name, dtype, shape, bytes) and attribute of a SectionDatabase
    (not its source path): equal digests, equal fits."""
    h = hashlib.sha256()
    for f in dataclasses.fields(db):
        if f.name == "source":
            continue
        v = getattr(db, f.name)
        h.update(f.name.encode())
        if v is None:
            h.update(b"<none>")
        elif isinstance(v, np.ndarray):
            a = np.ascontiguousarray(v)
            h.update(f"{a.dtype.str}{a.shape}".encode())
            h.update(a.tobytes())
        else:
            h.update(json.dumps(v, sort_keys=True, default=repr).encode())
    return h.hexdigest()


@functools.lru_cache(maxsize=None)
def _sources_digest() -> str:
    """SHA-256 of the fit's sources, read once per process: the code that runs is the code
    imported, and a host that unpacks the FMU again into a new folder and deletes the first one
    (fmpy's simulate_fmu, twice in one process) finds this module cached in sys.modules with
    the deleted folder's __file__ (reading it again there made the second fmi2Instantiate fail,
    and pythonfmu 0.7.0 crashed freeing that half-built instance)."""
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for name in FIT_SOURCES:
        h.update(name.encode())
        h.update((here / name).read_bytes())
    return h.hexdigest()


def fit_key(db) -> str:
    """The key of the shipped fits: database content, fit version, the fit's sources."""
    return json.dumps({"database_sha256": database_digest(db), "fit_version": FIT_VERSION,
                       "fit_sources_sha256": _sources_digest(),
                       "hull_interactions": list(SHIPPED_INTERACTIONS),
                       "memory_fit": MEMORY_FIT}, sort_keys=True)


def fit_arrays(db) -> dict:
    """The fits SeaSimulator computes at load for SHIPPED_INTERACTIONS as named arrays
    ("<hull_interaction>/<field>") and the key ("key")."""
    from .model import HullModel  # noqa: PLC0415
    from .sea_simulator import radiation_fit  # noqa: PLC0415
    hull = HullModel(db)
    out = {"key": np.array(fit_key(db))}
    for hi in SHIPPED_INTERACTIONS:
        fit = radiation_fit(db, hull, hi, 0.0, MEMORY_FIT)
        for name in _ARRAY_FIELDS:
            out[f"{hi}/{name}"] = np.asarray(getattr(fit, name))
        out[f"{hi}/seconds"] = np.array(fit.seconds)
        out[f"{hi}/a_inf_source"] = np.array(fit.a_inf_source)
    return out


def write_fit_resource(db, path) -> Path:
    """Write the fits of ``db`` (:func:`fit_arrays`) to ``path`` (.npz, uncompressed)."""
    path = Path(path)
    with open(path, "wb") as fh:
        np.savez(fh, **fit_arrays(db))
    return path


def read_fit_resource(path, db):
    """(fits, None): {hull_interaction: RadiationFit} of the .npz file at ``path`` when its key
    is that of ``db`` and of this fit; else (None, why not) - the caller refits."""
    path = Path(path)
    if not path.is_file():
        return None, f"no shipped memory fit ({path.name} not found): fitting at load"
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except Exception as exc:  # noqa: BLE001 - any reader failure: refit
        return None, f"the shipped memory fit {path.name} is unreadable ({exc}): fitting at load"
    if "key" not in data:
        return None, f"the shipped memory fit {path.name} has no key: fitting at load"
    try:
        stored = json.loads(str(data["key"]))
    except ValueError:
        stored = {}
    want = json.loads(fit_key(db))
    diff = [k for k in sorted(want) if stored.get(k) != want[k]]
    if diff:
        return None, (f"the shipped memory fit {path.name} does not belong to this database and "
                      f"fit (differs in: {', '.join(diff)}): fitting at load")
    fits = {}
    for hi in SHIPPED_INTERACTIONS:
        missing = [n for n in _ARRAY_FIELDS if f"{hi}/{n}" not in data]
        if missing:
            return None, (f"the shipped memory fit {path.name} misses {hi}/{missing[0]}: "
                          f"fitting at load")
        fits[hi] = RadiationFit(**{n: data[f"{hi}/{n}"] for n in _ARRAY_FIELDS},
                                seconds=float(data[f"{hi}/seconds"]),
                                a_inf_source=str(data[f"{hi}/a_inf_source"]))
    return fits, None


def load_fit_resource(path, db):
    """Read the shipped fits of ``db`` and put them in radiation_fit's cache (SeaSimulator on
    this database object then uses them).  Returns (True, message) or (False, why not)."""
    from .sea_simulator import install_fits  # noqa: PLC0415
    fits, why = read_fit_resource(path, db)
    if fits is None:
        return False, why
    install_fits(db, {(hi, None, MEMORY_FIT): fit for hi, fit in fits.items()})
    return True, (f"memory fit read from {Path(path).name} "
                  f"({', '.join(SHIPPED_INTERACTIONS)}; key matches the database)")
