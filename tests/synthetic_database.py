"""A synthetic sectional database in the architecture.md schema, from analytic sections.

Used by the time-domain tests until (and besides) the database of the real 2D BEM builder.
The geometry and hydrostatics are exact for Wigley-type sections (y ~ (1 - (z'/T)^2),
wall-sided above the waterline); the Froude-Krylov force is the exact integral
rho*g*int e^{k(z-d)} n3 dl of that contour; the radiation coefficients are smooth plausible
models (not a BEM solution):

* a33 = n * rho * pi/8 * Bw^2 * (1 + 1.2 S/(Bw d)) * (0.85 + 0.5 exp(-omega^2 d/g))
* b33 = n * omega * X^2 / (4 rho g^2), X = demi-hull f_FK at the 2D wave number omega^2/g
  (the 2D Haskind relation for a symmetric section; -> rho*omega*Bw^2/4 per hull as omega -> 0)
* f_D = -(omega^2 a33 + i omega b33) exp(-k S/Bw)  (the long-wave "relative motion" form of
  the diffraction force in the exp(-i omega t) convention; -> 0 as omega, k -> 0).

``transom=True`` gives a hull whose stern station keeps ~56 % of the maximum beam (a transom)
and a pointed bow; x is shifted so that the LCB (trapezoidal rule) is at x = 0.
"""
from __future__ import annotations

import numpy as np
from scipy.io import netcdf_file

__all__ = ["synthetic_database_arrays", "write_synthetic_database", "wigley_like_geometry",
           "write_small_wigley_database"]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)


def _beam_distribution(x, L, B, transom):
    if not transom:
        return np.clip(B * (1.0 - (2.0 * x / L) ** 2), 0.0, None)
    x_stern, x_bow = x[0], x[-1]
    xm = x_stern + 0.4 * (x_bow - x_stern)
    h = x_bow - xm
    return np.clip(B * (1.0 - ((x - xm) / h) ** 2), 0.0, None)


def wigley_like_geometry(bx, T, d):
    """Demi-hull Bw, S, first moment M1 = S*zc at draught(s) d for max beam(s) bx (broadcast)."""
    bx = np.asarray(bx, float)
    d = np.asarray(d, float)
    dd = np.minimum(d, T)
    u = (dd - T) / T
    bw = bx * (1.0 - u ** 2)
    s = bx * T * (u - u ** 3 / 3.0 + 2.0 / 3.0)
    F = lambda v: v + v ** 2 / 2.0 - v ** 3 / 3.0 - v ** 4 / 4.0  # noqa: E731
    m1 = bx * T ** 2 * (F(u) - F(-1.0))
    above = np.maximum(d - T, 0.0)
    s = s + bx * above
    m1 = m1 + bx * (np.maximum(d, T) ** 2 - T ** 2) / 2.0
    bw = np.where(d >= T, bx, bw)
    bw = np.where(d <= 0, 0.0, bw)
    s = np.where(d <= 0, 0.0, s)
    m1 = np.where(d <= 0, 0.0, m1)
    return bw, s, m1


def _fk_demi(bx, T, d, k, rho, g):
    """rho g int_0^{min(d,T)} e^{k(h-d)} dBw/dh dh for one demi-hull. Shapes broadcast."""
    bx = np.asarray(bx, float)[..., None]
    d = np.asarray(d, float)[..., None]
    k = np.asarray(k, float)[..., None]
    top = np.minimum(d, T)
    h = 0.5 * top * (_GL_X + 1.0)
    w = 0.5 * top * _GL_W
    dbw = bx * 2.0 * (T - h) / T ** 2
    val = np.sum(w * np.exp(k * (h - d)) * dbw, axis=-1)
    return rho * g * val


def _fk_moment_demi(bx, T, d, k, zg, rho, g):
    """rho g int_0^d (h - z_G) e^{k(h-d)} Bw(h) dh for one demi-hull (Gauss-Legendre on the
    Wigley part below T and the wall-sided part above). Shapes broadcast."""
    bx = np.asarray(bx, float)[..., None]
    d = np.asarray(d, float)[..., None]
    k = np.asarray(k, float)[..., None]
    total = 0.0
    for lo, hi in ((0.0, np.minimum(d, T)), (np.minimum(d, T), d)):
        h = lo + 0.5 * (hi - lo) * (_GL_X + 1.0)
        w = 0.5 * (hi - lo) * _GL_W
        bw = np.where(h < T, bx * (1.0 - ((h - T) / T) ** 2), bx)
        total = total + np.sum(w * (h - zg) * np.exp(k * (h - d)) * bw, axis=-1)
    return rho * g * total


def synthetic_database_arrays(n_stations=21, n_draught=18, omega=None, wavenumber=None,
                              L=3.0, B=0.3, T=0.1875, deck_above_wl=0.15, separation=0.9,
                              rho=1000.0, g=9.81, transom=False, max_froude_number=0.8):
    """Return (coords, data_vars, attrs) of the synthetic database (plain numpy arrays)."""
    n = 2 if separation > 0 else 1
    x = np.linspace(-L / 2, L / 2, n_stations)
    bx = _beam_distribution(x, L, B, transom)
    deck = T + deck_above_wl
    draught = np.linspace(deck / n_draught, deck, n_draught)
    omega = np.linspace(0.2, 30.0, 60) if omega is None else np.asarray(omega, float)
    wavenumber = np.linspace(0.0, 8.0, 41) if wavenumber is None else np.asarray(wavenumber, float)

    BX = bx[:, None]
    D = draught[None, :]
    bw, s, m1 = wigley_like_geometry(BX, T, D)                  # (x, d)
    with np.errstate(invalid="ignore", divide="ignore"):
        zc = np.where(s > 0, m1 / np.where(s > 0, s, 1.0), 0.0)
        dbar = np.where(bw > 0, s / np.where(bw > 0, bw, 1.0), 0.0)
        fill = np.where(bw > 0, s / np.where(bw > 0, bw * D, 1.0), 0.0)

    W = omega[None, None, :]
    a33 = (n * rho * np.pi / 8.0 * (bw ** 2 * (1.0 + 1.2 * fill))[..., None]
           * (0.85 + 0.5 * np.exp(-W ** 2 * D[..., None] / g)))
    k2d = omega ** 2 / g
    x_demi = _fk_demi(BX[..., None], T, D[..., None], k2d[None, None, :], rho, g)  # (x,d,omega)
    b33 = n * W * x_demi ** 2 / (4.0 * rho * g ** 2)
    fk = n * _fk_demi(BX[..., None], T, D[..., None], wavenumber[None, None, :], rho, g)
    fkm = n * _fk_moment_demi(BX[..., None], T, D[..., None], wavenumber[None, None, :], T,
                              rho, g)
    K = wavenumber[None, None, None, :]
    fd = (-(W ** 2 * a33 + 1j * W * b33)[..., None]
          * np.exp(-K * dbar[:, :, None, None]))

    mass = rho * n * np.trapezoid(wigley_like_geometry(bx, T, T)[1], x)
    # centre of buoyancy at the design draught -> x measured from it (LCG = LCB)
    s_T = wigley_like_geometry(bx, T, T)[1]
    lcb = np.trapezoid(x * s_T, x) / np.trapezoid(s_T, x)
    x = x - lcb
    coords = {"x": x, "draught": draught, "omega": omega, "wavenumber": wavenumber}
    data = {
        "added_mass": a33, "radiation_damping": b33, "froude_krylov": fk,
        "froude_krylov_moment": fkm,
        "diffraction_re": fd.real.copy(), "diffraction_im": fd.imag.copy(),
        # the analytic models have no demi-hull interaction: isolated = whole section
        "added_mass_isolated": a33.copy(), "radiation_damping_isolated": b33.copy(),
        "diffraction_isolated_re": fd.real.copy(), "diffraction_isolated_im": fd.imag.copy(),
        "waterline_beam": bw, "section_area": s, "section_centroid_z": zc,
    }
    attrs = {
        "hull_name": "synthetic_wigley" + ("_transom" if transom else ""),
        "n_hulls": n, "separation": float(separation), "design_draught": float(T),
        "deck_height": float(deck), "wetdeck_height": -1.0, "mass": float(mass), "lcg": 0.0,
        "vcg": float(T), "pitch_radius_of_gyration": 0.25 * L, "rho": float(rho),
        "g": float(g), "max_froude_number": float(max_froude_number), "length": float(L),
        "builder_version": "tests.synthetic_database", "time_dependence": "exp(-i omega t)",
        "created": "synthetic",
    }
    return coords, data, attrs


# the schema's one definition
from fmu_src.database import OPTIONAL_VARIABLES, VARIABLES  # noqa: E402

_DIMS = {**VARIABLES, **OPTIONAL_VARIABLES}


def write_database_file(path, coords, data, attrs, drop=()):
    """Write arrays in the schema with scipy.io.netcdf_file (64-bit offset). ``drop``: names
    of variables to leave out (for reader tests)."""
    f = netcdf_file(str(path), "w", version=2)
    try:
        for k, v in attrs.items():
            # plain Python floats would be written as 32-bit NC_FLOAT by scipy: force double
            setattr(f, k, np.float64(v) if isinstance(v, float) else v)
        for name, arr in coords.items():
            f.createDimension(name, arr.size)
            if name in drop:
                continue
            var = f.createVariable(name, "d", (name,))
            var[:] = arr
        for name, arr in data.items():
            if name in drop:
                continue
            var = f.createVariable(name, "d", _DIMS[name])
            var[:] = arr
    finally:
        f.close()
    return path


def write_synthetic_database(path, **kwargs):
    coords, data, attrs = synthetic_database_arrays(**kwargs)
    return write_database_file(path, coords, data, attrs)


def write_small_wigley_database(path):
    """A small real database of the Wigley catamaran for the FMU tests (database_builder:
    11 stations, 6 draughts, 12 frequencies, 8 wave numbers, 8 panels; < 1 s).  Built once per
    test session and copied to ``path`` (tests/shared_builds.py)."""
    import shared_builds
    shared_builds.small_wigley_database(path, _build_small_wigley_database)
    return path


def _build_small_wigley_database(path):
    from database_builder.database import build_database, default_grid, write_database
    from database_builder.hull import wigley_catamaran
    hull = wigley_catamaran(n_stations=11, n_points=9)
    grid = default_grid(hull, n_draughts=6, n_omega=12, n_wavenumber=8, n_panels=8)
    write_database(build_database(hull, grid, workers=1, progress=False), path)
    return path


# ----------------------------------------------------------------------------------------------
# The real Wigley catamaran database (database_builder), built once and cached
# ----------------------------------------------------------------------------------------------

WIGLEY_GRID = dict(n_draughts=12, wave_frequency_range=(0.5, 7.5), n_omega=60,
                   n_wavenumber=24, max_froude_number=0.7)


def wigley_database_path(cache_dir, hull_file=None, grid_kwargs=None):
    """Path of the Wigley catamaran database built by ``database_builder`` from
    examples/wigley_catamaran.toml (wave frequencies 0.5-7.5 rad/s, Fn <= 0.7), cached in
    ``cache_dir`` under a key of the hull file, the builder sources and the grid.  Returns None
    when the builder is not importable."""
    import hashlib
    import os
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    hull_file = Path(hull_file or root / "examples" / "wigley_catamaran.toml")
    grid_kwargs = dict(WIGLEY_GRID if grid_kwargs is None else grid_kwargs)
    try:
        from database_builder.database import build_database, default_grid, write_database
        from database_builder.hull import load_hull
    except Exception:  # noqa: BLE001 - builder missing or broken: physics tests are skipped
        return None
    if not hull_file.is_file():
        return None
    h = hashlib.sha256(hull_file.read_bytes())
    for src in sorted((root / "database_builder").glob("*.py")):
        h.update(src.read_bytes())
    h.update(repr(sorted(grid_kwargs.items())).encode())
    cache_dir = Path(cache_dir)
    cache_dir.mkdir(parents=True, exist_ok=True)
    path = cache_dir / f"{hull_file.stem}_{h.hexdigest()[:16]}.nc"
    from shared_builds import file_lock
    with file_lock(path.with_name(path.name + ".lock")):   # pytest-xdist: one worker builds
        if not path.is_file():
            hull = load_hull(hull_file)
            grid = default_grid(hull, **grid_kwargs)
            db = build_database(hull, grid, workers=min(2, os.cpu_count() or 1), progress=False)
            tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
            write_database(db, tmp)
            os.replace(tmp, path)         # atomic: an interrupted build leaves no half file
    return path


# ----------------------------------------------------------------------------------------------
# Helpers of the time-domain tests
# ----------------------------------------------------------------------------------------------

def steady_state(sim, n_periods, n_fit=5, steps_per_period=100, record=False):
    """Run ``sim`` for ``n_periods`` encounter periods and fit the last ``n_fit`` periods of
    heave and pitch with the first harmonic: returns complex amplitudes (H3, H5) in the model's
    convention xi = Re[H exp(-i theta)] (and the recorded samples if ``record``)."""
    dt = sim.encounter_period / steps_per_period
    n = int(round(n_periods * steps_per_period))
    keep = int(round(n_fit * steps_per_period))
    rows = []
    for i in range(n):
        sim.step(dt)
        if i >= n - keep:
            rows.append((sim.time, sim.get_state()["radiation"]["phase"], *sim.state[:2]))
    r = np.array(rows)
    th = r[:, 1]
    X = np.stack([np.cos(th), np.sin(th), np.ones_like(th), np.cos(2 * th), np.sin(2 * th)], 1)
    c, *_ = np.linalg.lstsq(X, r[:, 2:], rcond=None)
    H = c[0] + 1j * c[1]
    return (H, r) if record else H


def complex_ratio_errors(H_td, H_fd):
    """(relative amplitude error, phase error in degrees) of H_td against H_fd."""
    q = H_td / H_fd
    return abs(q) - 1.0, float(np.degrees(np.angle(q)))


BOX_BARGE = (2.0, 0.4, 0.1)     # L, B, T [m] of write_box_barge_database


def write_box_barge_database(path, n_omega, n_wavenumber, n_panels):
    """A prismatic box monohull (L 2 m, B 0.4 m, T 0.1 m, deck 0.3 m, 41 stations) with a
    uniform weight curve whose station-rule radius of gyration is the hull's (so the curve
    stays uniform), G on the waterline, built by database_builder down to w0 = 0.3 rad/s
    (a few seconds); returns ``path``."""
    from database_builder.database import build_database, default_grid, write_database
    from database_builder.hull import Hull, MassDistribution, Station
    from fmu_src.model import integration_weights
    L, B, T = BOX_BARGE
    xs = np.linspace(0.0, L, 41)
    w = integration_weights(xs)
    kyy = float(np.sqrt(w @ (xs - 1.0) ** 2 / w.sum()))
    st = [Station(x, [-0.5 * B, -0.5 * B, 0.5 * B, 0.5 * B], [0.3, 0.0, 0.0, 0.3]) for x in xs]
    hull = Hull(name="box", stations=tuple(st), separation=0.0, design_draught=T,
                deck_height=0.3, wetdeck_height=None, mass=1000.0 * B * T * L, lcg=1.0, vcg=T,
                pitch_radius_of_gyration=kyy, rho=1000.0,
                mass_distribution=MassDistribution([0.0, L], [1000.0 * B * T] * 2))
    grid = default_grid(hull, n_draughts=4, wave_frequency_range=(0.3, 2.0), n_omega=n_omega,
                        n_wavenumber=n_wavenumber, n_panels=n_panels, max_froude_number=0.0)
    write_database(build_database(hull, grid, workers=1, progress=False), path)
    return path
