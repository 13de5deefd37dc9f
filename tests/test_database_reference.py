"""The database builder keeps its numbers: every variable of the three example hulls' databases
on a reduced grid (tests/make_database_reference.py: 4 draughts, encounter frequencies and wave
numbers up to the irregular-sea tails at 60 rad/s and 60 rad/m, the gap damping lid, isolated
demi-hulls, a33 at infinite frequency, Froude-Krylov moments) equals, to 1e-12 of the variable's
largest magnitude, the database the builder wrote before its speed work (issue 21: the
reference file was written by commit 00885c8's builder), built here with the worker pool.

Round-off allowance (docs/database.md, "Conditioning"): a section value that comes from a linear
system of condition number κ (`database.condition_numbers`) may differ by c·κ·ε·M where that
exceeds 1e-12 of the variable's largest magnitude (M: the entry's magnitude, |a33 + i b33/ω| for
a33, ω times it for b33, |f_D| for f_D; ε = 2.2e-16). c = 4 from the perturbation experiment of
benchmarks/database_conditioning.py (each element of A multiplied by 1 + δ, |δ| ≤ ε/2, 20
samples of each of three sections, the worst and a well-conditioned one of this reference set and
the worst of the example database: the largest spread / (κ ε M) was 0.94 and 1.35), about 3x the
largest observed ratio as a margin for the sampling, not from any cut's result: a builder that
only rounds differently stays inside; every well-conditioned entry
(κ ε < 1e-12 relative) keeps the plain 1e-12."""
import numpy as np
import pytest

from database_builder.database import condition_numbers
from database_builder.hull import load_hull
from make_database_reference import HULLS, OUT, ROOT, build, reference_grid

TOL = 1e-12
C_ROUNDOFF = 4.0                # c of the round-off allowance (module docstring)
EPS = np.finfo(float).eps
# variable -> (which systems' kappa, how its entry magnitude M is formed)
CONDITIONED = {"added_mass": "twin", "radiation_damping": "twin", "diffraction": "twin",
               "added_mass_isolated": "isolated", "radiation_damping_isolated": "isolated",
               "diffraction_isolated": "isolated"}


@pytest.fixture(scope="module")
def reference():
    with np.load(OUT) as f:
        return {k: f[k] for k in f.files}


def allowance(name, key, ref, reference, kappa):
    """The largest |new - ref| allowed per entry: 1e-12 of the variable's largest magnitude, or
    c kappa eps M where the entry's system makes that larger."""
    plain = TOL * np.abs(ref).max()
    part = CONDITIONED.get(key)
    if part is None:
        return np.full(ref.shape, plain)
    suffix = "_isolated" if part == "isolated" else ""
    omega = reference[f"{name}/omega"]
    c3 = np.hypot(reference[f"{name}/added_mass{suffix}"],
                  reference[f"{name}/radiation_damping{suffix}"] / omega)
    k = kappa[part]
    if key.startswith("added_mass"):
        m = c3
    elif key.startswith("radiation_damping"):
        m = omega * c3
    else:
        m, k = np.abs(ref), k[..., None]
    return np.maximum(plain, C_ROUNDOFF * k * EPS * m)


def compare(name, db, reference, kappa):
    """Every variable of the reference against db: a list of the failures (empty: equal)."""
    keys = [k.split("/", 1)[1] for k in reference if k.startswith(name + "/")]
    # every variable of the reference (a later builder may add variables of its own)
    assert set(keys) <= set(db["data"]) | {"x", "draught", "omega", "wavenumber"}
    failures = []
    for key in keys:
        ref = reference[f"{name}/{key}"]
        new = db[key] if key in ("x", "draught", "omega", "wavenumber") else db["data"][key]
        assert new.shape == ref.shape and new.dtype == ref.dtype, key
        err = np.abs(new - ref)
        allowed = allowance(name, key, ref, reference, kappa)
        if not np.all(err <= allowed):
            i = np.unravel_index(np.argmax(err / allowed), err.shape)
            failures.append(f"{name} {key}{list(map(int, i))}: |new - ref| {err[i]:.3g} > "
                            f"{allowed[i]:.3g} (1e-12 x {np.abs(ref).max():.3g} or c kappa eps M)")
    return failures


@pytest.fixture(scope="module")
def built():
    return {}


def _build(name, built):
    if name not in built:
        hull = load_hull(ROOT / "examples" / f"{name}.toml")
        built[name] = (build(name, workers=2), condition_numbers(hull, reference_grid(hull)))
    return built[name]


@pytest.mark.parametrize("name", HULLS)
def test_database_equals_the_builder_before_the_speed_work(reference, built, name):
    db, kappa = _build(name, built)
    failures = compare(name, db, reference, kappa)
    assert not failures, "\n".join(failures)


def test_an_error_in_a_well_conditioned_entry_is_caught(reference, built):
    """The allowance is no blanket: 1e-9 of its variable's max added to one entry of a
    well-conditioned system (kappa eps M below 1e-12 of the max) fails the comparison, for a33,
    b33 and f_D of the twin section, the isolated demi-hull's a33, and a33 at infinite frequency."""
    name = "round_bilge_catamaran"
    db, kappa = _build(name, built)
    assert not compare(name, db, reference, kappa)
    for key in ("added_mass", "radiation_damping", "diffraction", "added_mass_isolated",
                "added_mass_infinite"):
        ref = reference[f"{name}/{key}"]
        allowed = allowance(name, key, ref, reference, kappa)
        plain = TOL * np.abs(ref).max()
        candidates = np.argwhere((allowed <= plain) & (np.abs(ref) > 0))
        assert len(candidates), key
        i = tuple(candidates[len(candidates) // 2])
        bad = {**db, "data": {**db["data"], key: db["data"][key].copy()}}
        bad["data"][key][i] += 1e-9 * np.abs(ref).max()
        failures = compare(name, bad, reference, kappa)
        assert len(failures) == 1 and failures[0].startswith(f"{name} {key}["), (key, failures)


def test_identical_stations_are_solved_once_and_get_the_section_solvers_numbers(monkeypatch):
    """A fore-aft symmetric hull: each distinct contour x draught is one task (counted), and a
    station that shares its contour with another gets exactly what the section solver gives
    for it on its own."""
    from database_builder import database
    from database_builder.database import build_database, default_grid
    from database_builder.hull import wigley_catamaran
    from database_builder.section import solve_section

    hull = wigley_catamaran(n_stations=7)
    grid = default_grid(hull, n_draughts=4, n_omega=3, n_wavenumber=2, n_panels=8)
    contours = {(st.y.tobytes(), st.z.tobytes()) for st in hull.stations if st.y.any()}
    assert len(contours) < len(hull.stations) - 2          # the ±x pairs are bitwise equal
    calls = []
    real = database._solve_task
    monkeypatch.setattr(database, "_solve_task", lambda a: calls.append(a) or real(a))
    db = build_database(hull, grid, workers=1, progress=False)
    assert len(calls) == len(contours) * grid.draught.size
    i, j = 1, 2                                             # station 1 shares station 5's contour
    assert np.array_equal(hull.stations[1].y, hull.stations[5].y)
    r = solve_section(hull.stations[i].y, hull.stations[i].z, grid.draught[j], hull.separation,
                      grid.omega, grid.wavenumber, rho=hull.rho, g=hull.g,
                      n_panels=grid.n_panels, gap_damping=grid.gap_damping)
    for k in (1, 5):
        assert np.array_equal(db["data"]["added_mass"][k, j], r.added_mass)
        assert np.array_equal(db["data"]["diffraction"][k, j], r.diffraction)
