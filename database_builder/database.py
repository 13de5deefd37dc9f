"""The sectional hydrodynamic database: grid, parallel build and NetCDF file.

For every station × draught level the 2D section problem (`section.solve_section`) is solved
at every encounter frequency of the `omega` axis, with the diffraction problem at every incident
wave number of the `wavenumber` axis, so that any forward speed up to `max_froude_number` can be
looked up at run time. Hydrostatic section properties come from `hull`. The file layout is
documented in docs/architecture.md and docs/database.md.
"""
from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
from scipy.io import netcdf_file

from . import __version__
from .hull import (Hull, Station, froude_krylov_moment, hull_length, is_zero_beam,
                   isolated_demi_hull_contour, section_area, section_centroid_z,
                   station_mass_per_length, waterline_beam)
# the schema: one definition, used by the reader too
from fmu_src.database import OPTIONAL_VARIABLES, VARIABLES

from .expint import _tables as expint_tables
from .section import check_gap_damping, solve_section, system_condition

# Damping-lid ε on the free surface between the demi-hulls (section.py eq. S2g) when neither the
# hull file nor the command line gives one; calibrated against capytaine 3D at Fn 0
# (benchmarks/calibrate_gap_damping.py, docs/validation/gap_damping.md). 0 = the paper's
# undamped 2D sections.
DEFAULT_GAP_DAMPING = 0.1
GAP_DAMPING_CALIBRATION = ("default eps 0.1, from eps = 0, 0.01, 0.02, 0.05, 0.1, 0.2 against "
                           "capytaine 3D at Fn 0 (w0 1.5-7.5 rad/s; largest heave/pitch RAO "
                           "error in % of capytaine's peak): Wigley catamaran 8.6/7.8 -> "
                           "7.2/6.4 % (0.2: 7.1/5.8 %), round-bilge check 8.1/6.0 -> 8.2/5.3 % "
                           "(0.2 makes its heave worse: 8.6 %); every b33 peak of the twin "
                           "sections wider than the database's omega spacing "
                           "(benchmarks/calibrate_gap_damping.py, docs/validation/gap_damping.md)")


@dataclass(frozen=True)
class Grid:
    """Axes of the database. Draughts are waterline heights above the baseline [m]."""

    draught: np.ndarray
    omega: np.ndarray          # encounter frequency [rad/s]
    wavenumber: np.ndarray     # incident wave number [rad/m]
    max_froude_number: float
    n_panels: int = 20
    gap_damping: float = 0.0   # damping-lid ε on the gap between the demi-hulls (eq. S2g)
    omega_axis: str = "uniform"   # how the omega samples are spaced (OMEGA_AXES)


#: the spacings of the omega axis (``omega_axis``, CLI --omega-axis, database attribute):
#: "uniform" equally spaced; "graded" equally spaced below the knee GRADED_KNEE x w0_max (where
#: a33, b33 turn: the heave, pitch and gap resonances), above it spacings growing in proportion
#: to omega (uniform in the knee's log), the same number of samples
OMEGA_AXES = ("uniform", "graded")
GRADED_KNEE = 0.8
#: number of omega_e of the regular-wave range when none is given, per axis (the graded
#: default: 44 + the tail = 54 on the example, as many as the uniform 40 + its longer tail)
DEFAULT_N_OMEGA = {"uniform": 40, "graded": 44}


def check_omega_axis(kind):
    """ValueError naming the choices unless ``kind`` is one of OMEGA_AXES."""
    if kind not in OMEGA_AXES:
        raise ValueError(f"omega_axis must be one of {OMEGA_AXES}, got {kind!r}")


def omega_axis(lo, hi, n, kind="uniform", knee=None):
    """``n`` encounter frequencies from ``lo`` to ``hi`` [rad/s] (both included), spaced as
    ``kind`` (OMEGA_AXES): "graded" is uniform in s(w) = w below ``knee`` and in
    s(w) = knee (1 + ln(w / knee)) above it (continuous, with its slope), so that the spacing
    grows like w / knee there; no knee (or one above ``hi``): uniform."""
    check_omega_axis(kind)
    if n < 2 or not (0 < lo < hi):
        raise ValueError(f"an omega axis needs n >= 2 and 0 < lo < hi, got {n}, {lo}, {hi}")
    if kind == "uniform" or knee is None or knee >= hi:
        return np.linspace(lo, hi, n)
    knee = max(float(knee), float(lo))
    s = np.linspace(lo, knee * (1.0 + np.log(hi / knee)), n)
    w = np.where(s <= knee, s, knee * np.exp(s / knee - 1.0))
    w[0], w[-1] = lo, hi
    return w


def default_grid(hull: Hull, n_draughts=12, wave_frequency_range=(1.5, 7.5), n_omega=None,
                 n_wavenumber=24, max_froude_number=0.7, n_panels=20, gap_damping=None,
                 omega_axis_kind="uniform") -> Grid:
    """Grid for wave frequencies ω0 in `wave_frequency_range` [rad/s] and speeds up to
    `max_froude_number`: ωe from ω0_min to ω0_max + k_max U_max (head seas), k from ω0²/g.
    omega_axis_kind: the spacing of the ωe samples (:func:`omega_axis`, knee GRADED_KNEE ω0_max);
    n_omega: their number (None: DEFAULT_N_OMEGA of the kind).
    gap_damping (damping-lid ε): None takes the hull file's `gap_damping`, else
    DEFAULT_GAP_DAMPING; a monohull has no gap (ε is then recorded as 0).

    Draught levels run from 15 % of the design draught to the deck edge or the underside of
    the cross-deck, whichever is lower, with the design draught itself a level.
    """
    w0_min, w0_max = (float(v) for v in wave_frequency_range)
    if not (0 < w0_min < w0_max):
        raise ValueError(f"wave_frequency_range must be 0 < min < max, got {wave_frequency_range}")
    check_omega_axis(omega_axis_kind)
    if n_omega is None:
        n_omega = DEFAULT_N_OMEGA[omega_axis_kind]
    if n_draughts < 4 or n_omega < 2 or n_wavenumber < 2:
        raise ValueError("need at least 4 draught levels, 2 frequencies and 2 wave numbers")
    if max_froude_number < 0:
        raise ValueError(f"max_froude_number must be >= 0, got {max_froude_number}")
    g = hull.g
    u_max = max_froude_number * np.sqrt(g * hull_length(hull))
    k_min, k_max = w0_min**2 / g, w0_max**2 / g
    omega = omega_axis(w0_min, w0_max + k_max * u_max, n_omega, omega_axis_kind,
                       GRADED_KNEE * w0_max)
    wavenumber = np.linspace(k_min, k_max, n_wavenumber)
    T = hull.design_draught
    top = hull.deck_height if hull.wetdeck_height is None else min(hull.deck_height,
                                                                   hull.wetdeck_height)
    n_below = max(2, int(round(n_draughts * 0.5)))
    below = np.linspace(0.15 * T, T, n_below)
    above = np.linspace(T, top, n_draughts - n_below + 1)[1:]
    if gap_damping is None:
        gap_damping = DEFAULT_GAP_DAMPING if hull.gap_damping is None else hull.gap_damping
    check_gap_damping(gap_damping)
    if hull.separation <= 0:
        gap_damping = 0.0
    return Grid(np.concatenate([below, above]), omega, wavenumber, float(max_froude_number),
                int(n_panels), float(gap_damping), omega_axis_kind)


def _solve_task(args):
    """One section at one draught (a task of the worker pool): the whole (twin) section and,
    for a catamaran, one isolated demi-hull (times 2: the two demi-hulls without interaction,
    for hull_interaction = "none" / "speed_dependent"). Returns (a, b, f_FK, f_D, a_inf) of
    the whole section, then (a, b, f_D, a_inf) without interaction."""
    y, z, draught, separation, omega, wavenumber, rho, g, n_panels, gap_damping = args
    r = solve_section(y, z, draught, separation, omega, wavenumber, rho=rho, g=g,
                      n_panels=n_panels, gap_damping=gap_damping)
    out = (r.added_mass, r.radiation_damping, r.froude_krylov, r.diffraction,
           r.added_mass_infinite)
    if separation <= 0.0:
        return out + (r.added_mass, r.radiation_damping, r.diffraction, r.added_mass_infinite)
    yi, zi = isolated_demi_hull_contour(Station(0.0, y, z))
    # the isolated demi-hull is symmetric: its half is panelled, so n_panels per side as the twin
    iso = solve_section(yi, zi, draught, 0.0, omega, wavenumber, rho=rho, g=g,
                        n_panels=n_panels)
    return out + (2.0 * iso.added_mass, 2.0 * iso.radiation_damping, 2.0 * iso.diffraction,
                  2.0 * iso.added_mass_infinite)


def build_database(hull: Hull, grid: Grid | None = None, workers: int | None = None,
                   progress: bool = True) -> dict:
    """Solve every station × draught and return the database as a dict of arrays and attrs."""
    grid = grid or default_grid(hull)
    nx, nd, nw, nk = len(hull.stations), grid.draught.size, grid.omega.size, grid.wavenumber.size
    data = {
        "added_mass": np.zeros((nx, nd, nw)),
        "radiation_damping": np.zeros((nx, nd, nw)),
        "froude_krylov": np.zeros((nx, nd, nk)),
        "diffraction": np.zeros((nx, nd, nw, nk), complex),
        "added_mass_isolated": np.zeros((nx, nd, nw)),
        "radiation_damping_isolated": np.zeros((nx, nd, nw)),
        "diffraction_isolated": np.zeros((nx, nd, nw, nk), complex),
        "added_mass_infinite": np.zeros((nx, nd)),
        "added_mass_infinite_isolated": np.zeros((nx, nd)),
    }
    # One task per distinct section and draught: stations with the same contour (a fore-aft
    # symmetric hull, a parallel middle body) are solved once, their results copied - the same
    # inputs give the same numbers to the last bit.
    tasks, where, index = [], [], {}
    for i, st in enumerate(hull.stations):
        if is_zero_beam(st):
            continue          # zero-beam end station: nothing to solve
        contour = (st.y.tobytes(), st.z.tobytes())
        for j in range(nd):   # one task per section and draught: even load on the workers
            key = (contour, float(grid.draught[j]))
            if key not in index:
                index[key] = len(tasks)
                tasks.append((st.y, st.z, grid.draught[j], hull.separation, grid.omega,
                              grid.wavenumber, hull.rho, hull.g, grid.n_panels,
                              grid.gap_damping))
                where.append([])
            where[index[key]].append((i, j))
    workers = workers or min(2, os.cpu_count() or 1)
    t0 = time.perf_counter()
    results = _map(tasks, workers, progress)
    for places, (a, b, fk, fd, a_inf, ai, bi, fdi, a_inf_i) in zip(where, results):
        for i, j in places:
            data["added_mass"][i, j] = a
            data["radiation_damping"][i, j] = b
            data["froude_krylov"][i, j] = fk
            data["diffraction"][i, j] = fd
            data["added_mass_isolated"][i, j] = ai
            data["radiation_damping_isolated"][i, j] = bi
            data["diffraction_isolated"][i, j] = fdi
            data["added_mass_infinite"][i, j] = a_inf
            data["added_mass_infinite_isolated"][i, j] = a_inf_i
    for name, fn in (("waterline_beam", waterline_beam), ("section_area", section_area),
                     ("section_centroid_z", section_centroid_z)):
        data[name] = np.array([fn(st, grid.draught) for st in hull.stations])
    # horizontal Froude-Krylov pitch-moment quantity of the whole section (geometry only)
    data["froude_krylov_moment"] = hull.n_hulls * hull.rho * hull.g * np.array(
        [[froude_krylov_moment(st, d, grid.wavenumber, hull.vcg) for d in grid.draught]
         for st in hull.stations])
    # weight curve of the whole craft at the stations (docs/hull_format.md, docs/loads.md)
    data["mass_per_length"], mass_attrs = station_mass_per_length(hull)
    x_file = np.array([st.x for st in hull.stations])
    return {
        "x": x_file - hull.lcg, "draught": grid.draught, "omega": grid.omega,
        "wavenumber": grid.wavenumber, "data": data, "build_seconds": time.perf_counter() - t0,
        "attrs": {**_attributes(hull, grid), **mass_attrs},
    }


def condition_numbers(hull: Hull, grid: Grid) -> dict:
    """κ of the systems behind each stored section value (`section.system_condition`), shape
    (stations, draughts, frequencies): "twin" for the whole section's a33, b33, f_D and
    "isolated" for the demi-hull's (for a monohull both are the section's). Zero-beam stations
    and dry sections: 0. Serial; for the reference check (tests/test_database_reference.py)."""
    nx, nd, nw = len(hull.stations), grid.draught.size, grid.omega.size
    out = {"twin": np.zeros((nx, nd, nw)), "isolated": np.zeros((nx, nd, nw))}
    for i, st in enumerate(hull.stations):
        if is_zero_beam(st):
            continue
        for j, d in enumerate(grid.draught):
            out["twin"][i, j] = system_condition(st.y, st.z, d, hull.separation, grid.omega,
                                                 g=hull.g, n_panels=grid.n_panels,
                                                 gap_damping=grid.gap_damping)
            if hull.separation <= 0.0:
                out["isolated"][i, j] = out["twin"][i, j]
            else:
                yi, zi = isolated_demi_hull_contour(Station(0.0, st.y, st.z))
                out["isolated"][i, j] = system_condition(yi, zi, d, 0.0, grid.omega, g=hull.g,
                                                         n_panels=grid.n_panels)
    return out


def _single_threaded_blas():
    """Worker set-up: one BLAS thread per worker process (the workers already use every core,
    and OpenBLAS threads on top of them only contend; measured: 11.5 s → 8.9 s for the Wigley
    database), and `_keep_freed_memory`."""
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)
    _keep_freed_memory()


def _keep_freed_memory():
    """glibc only (elsewhere nothing): serve the section solver's arrays (up to ~6 MB each,
    allocated and freed many times per task) from the heap and keep freed memory there, instead
    of fresh mmap pages that the kernel faults in and zeroes at every allocation (measured: ~5000
    page faults per twin-section system assembly, none with this)."""
    import ctypes
    try:
        libc = ctypes.CDLL("libc.so.6")
        libc.mallopt(-3, 32 * 2**20)      # M_MMAP_THRESHOLD: 32 MB (glibc's largest)
        libc.mallopt(-1, 512 * 2**20)     # M_TRIM_THRESHOLD: keep up to 512 MB
    except (OSError, AttributeError):
        pass


def _map(tasks, workers, progress):
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(tasks), desc="distinct sections x draughts", unit="section")
    out = []
    if workers <= 1:
        for t in tasks:
            out.append(_solve_task(t))
            if bar:
                bar.update()
    else:
        expint_tables()       # built once here, inherited by forked workers (0.2 s each)
        with ProcessPoolExecutor(max_workers=workers, initializer=_single_threaded_blas) as pool:
            # one task per message: the last tasks spread over both workers (~0.1 s each)
            for r in pool.map(_solve_task, tasks, chunksize=1):
                out.append(r)
                if bar:
                    bar.update()
    if bar:
        bar.close()
    return out


def _attributes(hull: Hull, grid: Grid) -> dict:
    return {
        "hull_name": hull.name, "n_hulls": hull.n_hulls, "separation": hull.separation,
        "design_draught": hull.design_draught, "deck_height": hull.deck_height,
        "wetdeck_height": -1.0 if hull.wetdeck_height is None else hull.wetdeck_height,
        "mass": hull.mass, "lcg": hull.lcg, "vcg": hull.vcg,
        "pitch_radius_of_gyration": hull.pitch_radius_of_gyration, "rho": hull.rho,
        "g": hull.g, "max_froude_number": grid.max_froude_number,
        "length": hull_length(hull), "n_panels": grid.n_panels,
        "gap_damping": grid.gap_damping, "omega_axis": grid.omega_axis,
        "gap_damping_solver": ("none (undamped 2D sections)" if grid.gap_damping == 0 else
                               "damping lid on the free surface between the demi-hulls: source "
                               "panels from the inner waterline to y = 0 with dphi/dz - "
                               "K(1 + i gap_damping) phi = 0 (Chen 2007; Pauw, Huijsmans & "
                               "Voogt 2007), whole-section coefficients only (the isolated "
                               "demi-hulls have no gap)"),
        "gap_damping_calibration": GAP_DAMPING_CALIBRATION,
        "builder_version": __version__, "time_dependence": "exp(-i omega t)",
        "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "Conventions": "CF-1.8 (partial)",
        "title": f"Sectional hydrodynamic database of {hull.name}",
    }


_UNITS = {
    "x": ("m", "station position relative to the centre of gravity, positive forward"),
    "draught": ("m", "local waterline height above the baseline"),
    "omega": ("rad/s", "encounter frequency of the 2D problems"),
    "wavenumber": ("rad/m", "incident wave number"),
    "added_mass": ("kg/m", "heave added mass a33 of the whole section"),
    "radiation_damping": ("kg/(m s)", "heave radiation damping b33 of the whole section"),
    "froude_krylov": ("N/m/m", "Froude-Krylov heave force per unit wave amplitude, whole section"),
    "froude_krylov_moment": ("N/m", "horizontal Froude-Krylov pitch-moment quantity rho g "
                             "int (z - vcg) e^{k(z-d)} dA, whole section; sectional bow-down "
                             "moment per unit wave amplitude = i k froude_krylov_moment e^{-ikx}"),
    "diffraction_re": ("N/m/m", "diffraction heave force per unit wave amplitude, real part"),
    "diffraction_im": ("N/m/m", "diffraction heave force per unit wave amplitude, imaginary part"),
    "added_mass_isolated": ("kg/m", "a33 of the demi-hulls without interaction (n_hulls x one "
                            "isolated demi-hull)"),
    "radiation_damping_isolated": ("kg/(m s)", "b33 of the demi-hulls without interaction"),
    "diffraction_isolated_re": ("N/m/m", "diffraction force of the demi-hulls without "
                                "interaction, real part"),
    "diffraction_isolated_im": ("N/m/m", "diffraction force of the demi-hulls without "
                                "interaction, imaginary part"),
    "added_mass_infinite": ("kg/m", "infinite-frequency heave added mass a33inf of the whole "
                            "section (2D solver with phi = 0 on the free surface)"),
    "added_mass_infinite_isolated": ("kg/m", "a33inf of the demi-hulls without interaction "
                                     "(n_hulls x one isolated demi-hull)"),
    "mass_per_length": ("kg/m", "mass per unit length of the whole craft (weight curve at the "
                        "stations; trapezoidal integrals = mass, lcg, pitch radius of gyration)"),
    "waterline_beam": ("m", "waterline beam of one demi-hull"),
    "section_area": ("m2", "submerged area of one demi-hull"),
    "section_centroid_z": ("m", "height of the centroid of the submerged area above the baseline"),
}

def write_database(db: dict, path) -> None:
    """Write the database as NetCDF classic (64-bit offset), readable by scipy and xarray."""
    variables = dict(db["data"])
    for name in ("diffraction", "diffraction_isolated"):
        fd = variables.pop(name)
        variables[name + "_re"] = fd.real
        variables[name + "_im"] = fd.imag
    tmp = f"{path}.part"
    f = netcdf_file(tmp, "w", version=2)
    try:
        for key, value in db["attrs"].items():
            # scipy stores a bare Python float as 32-bit: keep ρ, g and the masses exact
            if isinstance(value, float):
                value = np.float64(value)
            elif isinstance(value, (bool, int, np.integer)):
                value = np.int32(value)
            setattr(f, key, value)
        for axis in ("x", "draught", "omega", "wavenumber"):
            f.createDimension(axis, db[axis].size)
            v = f.createVariable(axis, "d", (axis,))
            v[:] = db[axis]
            v.units, v.long_name = _UNITS[axis]
        for name, dims in {**VARIABLES, **OPTIONAL_VARIABLES}.items():
            v = f.createVariable(name, "d", dims)
            v[:] = variables[name]
            v.units, v.long_name = _UNITS[name]
    finally:
        f.close()
    os.replace(tmp, path)
