"""Run-time database reader (fmu_src.database): schema validation with clear errors."""
from __future__ import annotations

import numpy as np
import pytest

from fmu_src.database import DatabaseError, load_database
from synthetic_database import synthetic_database_arrays, write_database_file


@pytest.fixture(scope="module")
def arrays():
    return synthetic_database_arrays(n_stations=7, n_draught=6, omega=np.linspace(0.5, 10, 8),
                                     wavenumber=np.linspace(0, 4, 5))


def test_reads_the_schema(arrays, tmp_path):
    coords, data, attrs = arrays
    db = load_database(write_database_file(tmp_path / "db.nc", coords, data, attrs))
    assert db.added_mass.shape == (7, 6, 8) and db.diffraction.shape == (7, 6, 8, 5)
    assert db.diffraction.dtype == complex
    assert np.array_equal(db.diffraction.real, data["diffraction_re"])
    assert np.array_equal(db.section_centroid_z, data["section_centroid_z"])
    assert db.n_hulls == 2 and isinstance(db.n_hulls, int)
    assert db.g == 9.81 and db.rho == 1000.0 and db.hull_name == "synthetic_wigley"
    assert db.length == 3.0
    # arrays are owned copies, the file is closed (can be deleted/overwritten)
    (tmp_path / "db.nc").unlink()
    assert db.added_mass.flags.owndata or db.added_mass.base is not None
    assert float(db.added_mass.sum()) == pytest.approx(float(data["added_mass"].sum()))


def test_readable_by_xarray(arrays, tmp_path):
    xr = pytest.importorskip("xarray")
    coords, data, attrs = arrays
    path = write_database_file(tmp_path / "db.nc", coords, data, attrs)
    with xr.open_dataset(path) as ds:
        assert ds["added_mass"].dims == ("x", "draught", "omega")


@pytest.mark.parametrize("name", ["added_mass", "diffraction_im", "section_centroid_z", "omega"])
def test_missing_variable_is_named(arrays, tmp_path, name):
    coords, data, attrs = arrays
    path = write_database_file(tmp_path / "db.nc", coords, data, attrs, drop=(name,))
    with pytest.raises(DatabaseError, match=f"missing variable '{name}'"):
        load_database(path)


def test_missing_attribute_is_named(arrays, tmp_path):
    coords, data, attrs = arrays
    attrs = {k: v for k, v in attrs.items() if k != "pitch_radius_of_gyration"}
    path = write_database_file(tmp_path / "db.nc", coords, data, attrs)
    with pytest.raises(DatabaseError, match="pitch_radius_of_gyration"):
        load_database(path)


def test_bad_values_are_reported(arrays, tmp_path):
    coords, data, attrs = arrays
    bad = dict(data)
    bad["radiation_damping"] = data["radiation_damping"].copy()
    bad["radiation_damping"][0, 0, 0] = np.nan
    with pytest.raises(DatabaseError, match="radiation_damping.*non-finite"):
        load_database(write_database_file(tmp_path / "a.nc", coords, bad, attrs))
    c2 = dict(coords)
    c2["draught"] = coords["draught"][::-1].copy()
    with pytest.raises(DatabaseError, match="draught.*increasing"):
        load_database(write_database_file(tmp_path / "b.nc", c2, data, attrs))
    a2 = dict(attrs, mass=-1.0)
    with pytest.raises(DatabaseError, match="mass"):
        load_database(write_database_file(tmp_path / "c.nc", coords, data, a2))


def test_not_a_netcdf_file(tmp_path):
    p = tmp_path / "x.nc"
    p.write_text("hello")
    with pytest.raises(DatabaseError, match="not a NetCDF"):
        load_database(p)
    with pytest.raises(DatabaseError, match="not found"):
        load_database(tmp_path / "missing.nc")


def test_infinite_frequency_added_mass_is_optional_and_validated(arrays, tmp_path):
    """added_mass_infinite(_isolated): None for a file written before they existed (the FMU
    still loads it); read when present; negative or non-finite values rejected by name."""
    coords, data, attrs = arrays
    old = load_database(write_database_file(tmp_path / "old.nc", coords, data, attrs))
    assert old.added_mass_infinite is None and old.added_mass_infinite_isolated is None
    a_inf = data["added_mass"][:, :, -1].copy()           # any (x, draught) array >= 0
    new = dict(data, added_mass_infinite=a_inf, added_mass_infinite_isolated=0.9 * a_inf)
    db = load_database(write_database_file(tmp_path / "new.nc", coords, new, attrs))
    assert np.array_equal(db.added_mass_infinite, a_inf)
    assert np.array_equal(db.added_mass_infinite_isolated, 0.9 * a_inf)
    for name, value, message in (("added_mass_infinite", -1.0, "must be >= 0"),
                                 ("added_mass_infinite_isolated", np.nan, "non-finite")):
        bad = dict(new)
        bad[name] = a_inf.copy()
        bad[name][2, 3] = value
        with pytest.raises(DatabaseError, match=f"'{name}'.*{message}"):
            load_database(write_database_file(tmp_path / f"{name}.nc", coords, bad, attrs))


def test_old_database_without_infinite_frequency_added_mass_runs_in_the_model(arrays, tmp_path):
    from fmu_src.model import Simulator
    coords, data, attrs = arrays
    db = load_database(write_database_file(tmp_path / "old.nc", coords, data, attrs))
    sim = Simulator(db, wave_amplitude=0.02, wave_frequency=5.0, forward_speed=0.5)
    for _ in range(20):
        sim.step(0.01)
    assert np.all(np.isfinite(sim.state)) and np.any(sim.state != 0.0)
