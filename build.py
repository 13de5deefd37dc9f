#!/usr/bin/env python3
"""Hull file -> sectional database -> FMI 2.0 co-simulation FMU (+ a demonstration).

    python build.py                                  # example Wigley catamaran + demo
    python build.py my_hull.toml --out dist_my_hull  # another hull
    python build.py --no-demo --frequencies 60       # database grid options as database_builder

Steps (progress printed):

1. load and validate the hull file (docs/hull_format.md);
2. build the sectional database with ``database_builder`` - or reuse it from the cache
   ``.cache/databases/`` next to this file, keyed by a hash of the hull file's contents, the grid
   options and the builder (version and source files);
3. write ``<out>/CatamaranMotions.fmu``: the slave ``fmu_src/catamaran_slave.py`` (entry script
   ``fmu_src/catamaran_fmu_script.py``), the
   ``fmu_src`` package, the database (``resources/database.nc``) and its memory fit computed
   here (``resources/memory_fit.npz``, fmu_src/fit_resource.py); modelDescription rewritten
   and validated (fmpy + FMI 2.0 XSD), status shim on Linux (see docs/fmu_hosts.md);
4. write ``<out>/CatamaranMotionsNative.fmu``: the same model in C99 (``native/``, no Python on
   the target; linux64 with gcc, win64 with mingw-w64 gcc when installed), the database as
   ``resources/catamaran_database.bin`` (docs/native_fmu.md), and
   ``<out>/CatamaranMotionsNative3.fmu``: the same model and kernel as an FMI 3.0
   co-simulation FMU (``native/fmi3``, fmu_tools/native3.py);
5. write ``<out>/RideControl.fmu`` (heave_force = -heave_gain*heave_velocity, pitch_moment =
   -pitch_gain*pitch_velocity), the second FMU of ``examples/cosim_ride_control.py``, and the
   system packages of both (``fmu_tools/ssp.py``): ``RideControlSystem.ssp`` (SSP 1.0),
   ``OspSystemStructure.xml`` and ``<model>_OspModelDescription.xml`` (docs/system_packages.md);
6. unless ``--no-demo``: run the FMU with fmpy (default: the paper's Fig. 1 condition, Fn 0,
   w0 4.75 rad/s, zeta0 4.5 cm, quasi_nonlinear, 20 s), print the heave and pitch amplitudes and plot ``<out>/demo.png``.
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

DEFAULT_HULL = ROOT / "examples" / "wigley_catamaran.toml"
CACHE_DIR = ROOT / ".cache" / "databases"
SLAVE_SCRIPT = ROOT / "fmu_src" / "catamaran_fmu_script.py"   # thin: class in catamaran_slave
RIDE_CONTROL_SCRIPT = ROOT / "fmu_tools" / "ride_control_slave.py"
MODEL_NAME = "CatamaranMotions"
DATABASE_RESOURCE = "database.nc"      # = fmu_src.catamaran_slave.DATABASE_RESOURCE

# grid options: (argparse dest, flag, type, default, help) - the same as python -m database_builder
GRID_OPTIONS = (
    ("draughts", "--draughts", int, 12, "number of draught levels"),
    ("wave_frequency_range", "--wave-frequency-range", float, (1.5, 7.5),
     "wave frequencies w0 to cover [rad/s] (MIN MAX)"),
    ("frequencies", "--frequencies", int, None,
     "number of encounter frequencies of the regular-wave range (default: 44 graded, 40 "
     "uniform; the tail adds its own)"),
    # the spacing of the omega axis (database_builder.database.omega_axis; also python -m
    # database_builder --omega-axis, whose default is "uniform"): build.py ships "graded", dense
    # below 0.8 w0_max where a33, b33 turn (docs/validation/between_samples.md)
    ("omega_axis", "--omega-axis", str, "graded",
     "spacing of the omega axis: graded (dense below the knee 0.8 x the top wave frequency, "
     "spacing growing like omega above) or uniform (the axis of builds before issue 18 s. 3)"),
    ("wavenumbers", "--wavenumbers", int, 24, "number of wave numbers"),
    ("max_froude", "--max-froude", float, 0.7, "largest Froude number"),
    ("panels", "--panels", int, 20, "panels per side of a demi-hull section"),
    # build.py only (not python -m database_builder): the axes' irregular-sea tails, see
    # extend_axis; 60 makes the example cover 99 % of the heave-resonance seas (docs/fmu.md)
    ("tail_encounter_frequency", "--tail-encounter-frequency", float, 60.0,
     "extend the omega axis to this encounter frequency [rad/s] (spacing +15 %% per sample; "
     "0: no tail)"),
    ("tail_wavenumber", "--tail-wavenumber", float, 60.0,
     "extend the wavenumber axis to this wave number [rad/m] (spacing +15 %% per sample; "
     "0: no tail)"),
)
#: the omega-axis spacings (= database_builder.database.OMEGA_AXES, checked there)
OMEGA_AXES = ("uniform", "graded")
#: growth of the sample spacing along an axis's tail (extend_axis)
TAIL_RATIO = 1.15


def _say(step, text):
    print(f"[{step}] {text}", flush=True)


def parse_args(argv=None):
    p = argparse.ArgumentParser(
        description="Build the catamaran motions FMU from a hull file (database cached).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("hull_file", nargs="?", default=str(DEFAULT_HULL.relative_to(ROOT)),
                   help="hull description (TOML, docs/hull_format.md)")
    p.add_argument("--out", default="dist", help="output folder of the FMUs and the demo plot")
    g = p.add_argument_group("database grid (as python -m database_builder)")
    for dest, flag, typ, default, text in GRID_OPTIONS:
        if isinstance(default, tuple):
            g.add_argument(flag, dest=dest, type=typ, nargs=2, default=default,
                           metavar=("MIN", "MAX"), help=text)
        elif dest == "omega_axis":
            g.add_argument(flag, dest=dest, choices=OMEGA_AXES, default=default, help=text)
        else:
            g.add_argument(flag, dest=dest, type=typ, default=default, help=text)
    g.add_argument("--workers", type=int, default=None,
                   help="database build processes (default: 2 or the number of cores)")
    p.add_argument("--database", default=None,
                   help="use this existing database file (.nc) instead of building one")
    p.add_argument("--no-cache", action="store_true", help="rebuild the database")
    p.add_argument("--no-shim", action="store_true",
                   help="keep pythonfmu's stock binary (no fmi2Error status, see docs/fmu.md)")
    p.add_argument("--no-ride-control", action="store_true", help="do not build RideControl.fmu")
    p.add_argument("--cross-check", metavar="DIR", default=None,
                   help="write the FMI Cross-Check packages of the three FMUs into DIR instead "
                        "(fmus/ and results/, fmu_tools/cross_check.py; the database without the "
                        "irregular-sea tails, so that each FMU fits the rules' 10 MB)")
    p.add_argument("--no-native", action="store_true",
                   help="do not build CatamaranMotionsNative.fmu (the C99 FMU)")
    d = p.add_argument_group("demonstration")
    d.add_argument("--no-demo", action="store_true", help="skip the fmpy demonstration")
    d.add_argument("--demo-froude", type=float, default=0.0, help="Froude number")
    d.add_argument("--demo-frequency", type=float, default=4.75, help="wave frequency w0 [rad/s]")
    d.add_argument("--demo-amplitude", type=float, default=0.045, help="wave amplitude [m]")
    d.add_argument("--demo-mode", default="quasi_nonlinear",
                   choices=("linear", "quasi_nonlinear"))
    d.add_argument("--demo-duration", type=float, default=20.0, help="simulated time [s]")
    d.add_argument("--demo-step", type=float, default=0.01, help="communication step [s]")
    return p.parse_args(argv)


# ------------------------------------------------------------------------------ database
def grid_options(args) -> dict:
    return {dest: (list(getattr(args, dest)) if isinstance(default, tuple)
                   else getattr(args, dest))
            for dest, _, _, default, _ in GRID_OPTIONS}


def database_key(hull_file: Path, options: dict) -> str:
    """Hash of the hull file's contents, the grid options and the builder (its version and its
    source files, so that a changed builder never reuses a stale database)."""
    import database_builder  # noqa: PLC0415
    h = hashlib.sha256()
    h.update(hull_file.read_bytes())
    h.update(json.dumps({"grid": options, "builder": database_builder.__version__},
                        sort_keys=True).encode())
    for src in sorted(Path(database_builder.__file__).parent.glob("*.py")):
        h.update(src.name.encode() + b"\0" + src.read_bytes())
    return h.hexdigest()[:20]


def extend_axis(axis, top, ratio=TAIL_RATIO):
    """``axis`` continued up to ``top`` with spacings growing by ``ratio`` from its last one
    (the fewest samples that reach ``top``, all spacings scaled so the last sample is ``top``);
    the samples below axis[-1] unchanged.  For the irregular-sea tails: the short waves of a
    spectrum at the heave resonance lie far above a regular-wave grid, and the coefficients
    there are smooth (a -> a_inf, b -> 0, f_FK and f_D decaying like the e^{kz} of the waves)."""
    import numpy as np  # noqa: PLC0415
    axis = np.asarray(axis, float)
    span = float(top) - float(axis[-1])
    if not top or span <= 0 or axis.size < 2:
        return axis
    s0 = float(axis[-1] - axis[-2])
    steps = [s0 * ratio]
    while sum(steps) < span:
        steps.append(steps[-1] * ratio)
    steps = np.array(steps) * (span / sum(steps))
    tail = float(axis[-1]) + np.cumsum(steps)
    tail[-1] = float(top)
    return np.concatenate((axis, tail))


def database_grid(hull, options: dict):
    """The database grid of ``hull`` for build.py's grid ``options`` (grid_options): the
    builder's default_grid with the irregular-sea tails of extend_axis (the grid that
    build_or_reuse_database builds)."""
    from database_builder.database import default_grid  # noqa: PLC0415
    grid = default_grid(hull, n_draughts=options["draughts"],
                        wave_frequency_range=tuple(options["wave_frequency_range"]),
                        n_omega=options["frequencies"], n_wavenumber=options["wavenumbers"],
                        max_froude_number=options["max_froude"], n_panels=options["panels"],
                        omega_axis_kind=options.get("omega_axis", "uniform"))
    return dataclasses.replace(
        grid, omega=extend_axis(grid.omega, options["tail_encounter_frequency"]),
        wavenumber=extend_axis(grid.wavenumber, options["tail_wavenumber"]))


def build_or_reuse_database(hull_file: Path, options: dict, workers=None,
                            use_cache=True, cache_dir: Path = CACHE_DIR) -> Path:
    from database_builder.database import build_database, write_database
    from database_builder.hull import load_hull  # noqa: PLC0415

    hull = load_hull(hull_file)           # validates: clear message on a bad hull file
    key = database_key(hull_file, options)
    path = Path(cache_dir) / f"{hull.name}-{key}.nc"
    if use_cache and path.is_file():
        _say("database", f"reusing the cached database {path}")
        return path
    grid = database_grid(hull, options)
    _say("database", f"building the database of {hull.name!r}: {len(hull.stations)} stations x "
         f"{grid.draught.size} draughts x {grid.omega.size} frequencies x "
         f"{grid.wavenumber.size} wave numbers, {grid.n_panels} panels")
    t0 = time.perf_counter()
    db = build_database(hull, grid, workers=workers, progress=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
    write_database(db, tmp)
    os.replace(tmp, path)                 # atomic: a concurrent build never sees half a file
    _say("database", f"mass distribution: {db['attrs']['mass_distribution']}; "
         f"{db['attrs']['mass_distribution_station_correction']}")
    _say("database", f"wrote {path} in {time.perf_counter() - t0:.1f} s")
    return path


# ------------------------------------------------------------------------------ FMUs
def build_catamaran_fmu(database: Path, out: Path, shim=None) -> Path:
    """``<out>/CatamaranMotions.fmu`` with ``database`` shipped as resources/database.nc and
    its memory fit, computed here, as resources/memory_fit.npz (fmu_src/fit_resource.py: the
    FMU reads it instead of fitting at load)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.fit_resource import FIT_RESOURCE, write_fit_resource  # noqa: PLC0415
    from fmu_tools.build import build_fmu  # noqa: PLC0415
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="catamaran_fmu_") as tmp:
        staged = Path(tmp) / DATABASE_RESOURCE
        shutil.copyfile(database, staged)
        from fmu_src.catamaran_slave import hull_variables  # noqa: PLC0415
        db = load_database(staged)
        fit = write_fit_resource(db, Path(tmp) / FIT_RESOURCE)
        return build_fmu(SLAVE_SCRIPT, out, packages=[ROOT / "fmu_src"], resources=[staged, fit],
                         module_name="catamaran_motions_fmu", shim=shim,
                         variables=hull_variables(db))   # load_x's start, the hull's loads


def build_native_fmu(database: Path, out: Path, platforms=None):
    """``<out>/CatamaranMotionsNative.fmu``: the C99 kernel of native/ with the database as
    resources/catamaran_database.bin (fmu_tools/native.py, docs/native_fmu.md).  None (and a
    message) when the FMU's variable table has variables the native kernel does not implement
    yet: the native FMU is never built with a parameter it would ignore."""
    from fmu_tools.native import NativePortMissing  # noqa: PLC0415
    from fmu_tools.native import build_native_fmu as build  # noqa: PLC0415
    try:
        return build(database, out, platforms=platforms,
                     log=lambda text: print(text, flush=True))
    except NativePortMissing as exc:
        _say("2/4", f"warning: {exc}")
        return None


def build_native_fmu3(database: Path, out: Path, platforms=None) -> Path:
    """``<out>/CatamaranMotionsNative3.fmu``: the native FMU's model and kernel behind the FMI
    3.0 co-simulation layer native/fmi3 (fmu_tools/native3.py); its modelDescription checked
    against fmpy and the FMI 3.0 schema."""
    from fmu_tools.native3 import build_native_fmu3 as build, validate_fmu3  # noqa: PLC0415
    fmu = build(database, out, platforms=platforms, log=lambda text: print(text, flush=True))
    problems = validate_fmu3(fmu)
    if problems:
        raise SystemExit(f"{fmu}: modelDescription problems:\n  " + "\n  ".join(problems))
    return fmu


def build_ride_control_fmu(out: Path, shim=None) -> Path:
    from fmu_tools.build import build_fmu  # noqa: PLC0415
    out.mkdir(parents=True, exist_ok=True)
    return build_fmu(RIDE_CONTROL_SCRIPT, out, packages=[ROOT / "fmu_src"],
                     module_name="ride_control_slave", shim=shim)


def write_system_packages(out: Path, database: Path) -> list:
    """``<out>/RideControlSystem.ssp``, ``OspSystemStructure.xml`` and the OSP model
    descriptions, for every hull FMU variant present (fmu_tools.ssp.HULL_VARIANTS)."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_tools.ssp import package_systems  # noqa: PLC0415
    db = load_database(database)
    return package_systems(out, db.length, db.g, say=lambda text: _say("3/4", text))


def check_fmu(fmu: Path):
    from fmu_tools.model_description import validate_fmu  # noqa: PLC0415
    problems = validate_fmu(fmu)
    if problems:
        raise SystemExit(f"{fmu}: modelDescription problems:\n  " + "\n  ".join(problems))


def write_cross_check(database: Path, out: Path, shim, t_start) -> int:
    """``python build.py --cross-check DIR``: the three FMUs built from ``database`` (the
    default grid without the irregular-sea tails) into DIR/build/, then the FMI Cross-Check
    folders of each (fmu_tools/cross_check.py) and fmpy's verdict on them."""
    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_tools import cross_check  # noqa: PLC0415
    db = load_database(database)
    build = out / "build"
    _say("xc", f"building the FMUs of the cross-check case from {database.name} "
         f"({db.x.size} stations x {db.draught.size} draughts x {db.omega.size} frequencies x "
         f"{db.wavenumber.size} wave numbers)")
    fmus = [build_catamaran_fmu(database, build, shim=shim), build_native_fmu(database, build),
            build_native_fmu3(database, build)]
    note = (f"The database of these FMUs ({database.name}): {db.x.size} stations, "
            f"{db.draught.size} draughts, {db.omega.size} encounter frequencies, "
            f"{db.wavenumber.size} wave numbers: the grid of python build.py's options with "
            f"its irregular-sea tails off (--tail-encounter-frequency 0 --tail-wavenumber 0), "
            f"so that each FMU fits the 10 MB of the rules; in a regular wave inside the grid "
            f"the tails are not used.")
    _say("xc", f"writing the packages into {out}")
    cross_check.write_packages([f for f in fmus if f is not None], out, database_note=note,
                               log=print)
    problems = cross_check.validate(out)
    for text in problems:
        print(f"    {text}", file=sys.stderr)
    _say("done", f"{len(problems)} problem(s) (fmpy.cross_check) in "
         f"{time.perf_counter() - t_start:.1f} s")
    return 1 if problems else 0


# ------------------------------------------------------------------------------ demo
def steady_amplitude(t, y, period, n_periods=5):
    """Half the peak-to-peak range over the last ``n_periods`` periods."""
    import numpy as np  # noqa: PLC0415
    t = np.asarray(t)
    y = np.asarray(y)
    sel = t >= t[-1] - n_periods * period
    return 0.5 * float(np.max(y[sel]) - np.min(y[sel]))


def run_demo(fmu: Path, database: Path, out: Path, args) -> dict:
    import matplotlib  # noqa: PLC0415
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415
    from fmpy import simulate_fmu  # noqa: PLC0415

    from fmu_src.database import load_database  # noqa: PLC0415
    from fmu_src.frequency_domain import linear_raos  # noqa: PLC0415
    from fmu_src.model import forward_speed_range, wave_frequency_range  # noqa: PLC0415

    db = load_database(database)
    U = args.demo_froude * math.sqrt(db.g * db.length)
    U = min(U, forward_speed_range(db)[1])
    lo, hi = wave_frequency_range(db, U)
    w0 = args.demo_frequency
    if not lo <= w0 <= hi:
        w0 = 0.5 * (lo + hi)
        _say("demo", f"w0 = {args.demo_frequency} rad/s is outside this database at "
             f"U = {U:.3f} m/s (allowed [{lo:.3g}, {hi:.3g}] rad/s): using {w0:.3f} rad/s")
    fn = U / math.sqrt(db.g * db.length)
    params = {"forward_speed": U, "wave_frequency": w0, "wave_amplitude": args.demo_amplitude,
              "mode": args.demo_mode}
    _say("demo", f"fmpy: {fmu.name}, Fn = {fn:.3f} (U = {U:.3f} m/s), w0 = {w0:g} rad/s, "
         f"zeta0 = {args.demo_amplitude:g} m, {args.demo_mode}, {args.demo_duration:g} s in "
         f"steps of {args.demo_step:g} s")
    t0 = time.perf_counter()
    res = simulate_fmu(str(fmu), stop_time=args.demo_duration, output_interval=args.demo_step,
                       start_values=params,
                       output=["heave", "pitch", "wave_elevation_cg", "bow_relative_motion",
                               "encounter_frequency", "clamped_sections"])
    wall = time.perf_counter() - t0
    we = float(res["encounter_frequency"][-1])
    Te = 2 * math.pi / we
    heave_amp = steady_amplitude(res["time"], res["heave"], Te)
    pitch_amp = steady_amplitude(res["time"], res["pitch"], Te)
    rao = linear_raos(db, [w0], forward_speed=U)
    k = w0 * w0 / db.g
    z0 = args.demo_amplitude
    print(f"    encounter frequency {we:.3f} rad/s (Te = {Te:.3f} s); simulated "
          f"{args.demo_duration:g} s in {wall:.2f} s wall time "
          f"(real-time factor {args.demo_duration / wall:.0f})")
    print(f"    heave amplitude  {heave_amp * 1e3:8.2f} mm    = {heave_amp / z0:6.3f} zeta0   "
          f"(linear RAO: {abs(rao.heave[0]):.3f})")
    print(f"    pitch amplitude  {math.degrees(pitch_amp):8.3f} deg   = "
          f"{pitch_amp / (k * z0):6.3f} k zeta0 (linear RAO: {abs(rao.pitch[0]) / k:.3f})")
    print(f"    (amplitudes: half the peak-to-peak range over the last 5 encounter periods; "
          f"sections clamped at the end: {int(res['clamped_sections'][-1])})")

    fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True)
    t = res["time"]
    axes[0].plot(t, res["wave_elevation_cg"] * 1e3, color="tab:blue")
    axes[0].set_ylabel("wave at CG [mm]")
    axes[1].plot(t, res["heave"] * 1e3, color="tab:green")
    axes[1].set_ylabel("heave [mm]")
    axes[2].plot(t, [math.degrees(p) for p in res["pitch"]], color="tab:red")
    axes[2].set_ylabel("pitch [deg]\n(bow down +)")
    axes[2].set_xlabel("time [s]")
    fig.suptitle(f"{db.hull_name}: Fn {fn:.3f}, w0 {w0:g} rad/s, zeta0 {z0 * 100:g} cm, "
                 f"{args.demo_mode} - heave {heave_amp * 1e3:.1f} mm, pitch "
                 f"{math.degrees(pitch_amp):.2f} deg")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    png = out / "demo.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    _say("demo", f"plot written to {png}")
    return {"heave_amplitude": heave_amp, "pitch_amplitude": pitch_amp, "png": png,
            "wall_time": wall}


# ------------------------------------------------------------------------------ main
def main(argv=None) -> int:
    args = parse_args(argv)
    out = Path(args.out)
    if not out.is_absolute():
        out = Path.cwd() / out
    hull_file = Path(args.hull_file)
    if not hull_file.is_absolute() and not hull_file.exists() and (ROOT / hull_file).exists():
        hull_file = ROOT / hull_file
    t_start = time.perf_counter()
    try:
        if args.database:
            database = Path(args.database)
            from fmu_src.database import load_database  # noqa: PLC0415
            load_database(database)                                # validates the schema
            _say("1/4", f"using the database {database}")
        else:
            if not hull_file.is_file():
                print(f"error: hull file {hull_file} not found", file=sys.stderr)
                return 2
            _say("1/4", f"hull {hull_file}")
            options = grid_options(args)
            if args.cross_check:               # FMUs <= 10 MB: the grid without the tails
                options.update(tail_encounter_frequency=0.0, tail_wavenumber=0.0)
            database = build_or_reuse_database(hull_file, options, args.workers,
                                               use_cache=not args.no_cache)
    except (ValueError, OSError) as exc:      # HullFileError / DatabaseError are ValueErrors
        print(f"error: {exc}", file=sys.stderr)
        return 2

    shim = False if args.no_shim else None
    if args.cross_check:
        return write_cross_check(database, Path(args.cross_check), shim, t_start)
    _say("2/4", f"building {MODEL_NAME}.fmu (pythonfmu, modelDescription post-processing"
         f"{'' if args.no_shim else ', status shim'})")
    t0 = time.perf_counter()
    fmu = build_catamaran_fmu(database, out, shim=shim)
    check_fmu(fmu)
    _say("2/4", f"wrote {fmu} ({fmu.stat().st_size / 1e6:.1f} MB, modelDescription valid: "
         f"fmpy + FMI 2.0 schema) in {time.perf_counter() - t0:.1f} s")

    if not args.no_native:
        _say("2/4", "building CatamaranMotionsNative.fmu (C99 kernel, native/)")
        t0 = time.perf_counter()
        native = build_native_fmu(database, out)
        if native is not None:
            check_fmu(native)
            _say("2/4", f"wrote {native} ({native.stat().st_size / 1e6:.1f} MB, "
                 f"modelDescription valid) in {time.perf_counter() - t0:.1f} s")
            _say("2/4", "building CatamaranMotionsNative3.fmu (FMI 3.0, the same kernel, "
                 "native/fmi3)")
            t0 = time.perf_counter()
            native3 = build_native_fmu3(database, out)
            _say("2/4", f"wrote {native3} ({native3.stat().st_size / 1e6:.1f} MB, "
                 f"modelDescription valid: fmpy + FMI 3.0 schema) in "
                 f"{time.perf_counter() - t0:.1f} s")
    else:
        _say("2/4", "CatamaranMotionsNative.fmu skipped (--no-native)")

    if not args.no_ride_control:
        _say("3/4", "building RideControl.fmu (heave_force = -heave_gain*heave_velocity, "
             "pitch_moment = -pitch_gain*pitch_velocity)")
        rc = build_ride_control_fmu(out, shim=shim)
        check_fmu(rc)
        _say("3/4", f"wrote {rc}; coupled run: python examples/cosim_ride_control.py")
        write_system_packages(out, database)                  # SSP + OSP (fmu_tools/ssp.py)
    else:
        _say("3/4", "RideControl.fmu skipped (--no-ride-control)")

    if args.no_demo:
        _say("4/4", "demo skipped (--no-demo)")
    else:
        run_demo(fmu, database, out, args)
    _say("done", f"{time.perf_counter() - t_start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
