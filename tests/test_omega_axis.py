"""The database's omega axis (issue 18 s. 3): database_builder.database.omega_axis, the
--omega-axis option of build.py and python -m database_builder, the database attribute.
Why the graded axis is the shipped one: tests/test_memory_fit.py and
docs/validation/between_samples.md."""
import math

import numpy as np
import pytest

from database_builder.database import (DEFAULT_N_OMEGA, GRADED_KNEE, OMEGA_AXES, default_grid,
                                       omega_axis)
from database_builder.hull import hull_length, wigley_catamaran


def test_graded_axis_is_uniform_below_the_knee_and_spaced_like_omega_above():
    """n samples from lo to hi (both included, increasing); below the knee equally spaced, above
    it equally spaced in ln(omega) (each spacing / the local omega constant to second order),
    the spacing continuous across the knee (the mapping's slope is 1 on both sides)."""
    lo, hi, knee, n = 1.5, 29.27, 6.0, 44
    w = omega_axis(lo, hi, n, "graded", knee)
    assert w.size == n and w[0] == lo and w[-1] == hi and np.all(np.diff(w) > 0)
    h = np.diff(w)
    below = w[1:] <= knee
    np.testing.assert_allclose(h[below], h[0], rtol=1e-12)
    above = w[:-1] >= knee
    r = np.log(w[1:][above] / w[:-1][above])
    np.testing.assert_allclose(r, r[0], rtol=1e-9)
    np.testing.assert_allclose(r[0] * knee, h[0], rtol=0.01)      # continuous spacing
    # with the same count: twice the samples of the uniform axis below the knee
    u = omega_axis(lo, hi, n, "uniform")
    np.testing.assert_array_equal(u, np.linspace(lo, hi, n))
    assert (w <= knee).sum() >= 2 * (u <= knee).sum()


def test_grid_axis_option_default_and_errors():
    """default_grid keeps the uniform 40 (the builder's default, the tests' databases);
    "graded" takes 44 by default, its knee GRADED_KNEE x the top wave frequency; the range is
    the same; a wrong kind is refused by name."""
    hull = wigley_catamaran(n_stations=5)
    u = default_grid(hull)
    g = default_grid(hull, omega_axis_kind="graded")
    assert u.omega_axis == "uniform" and g.omega_axis == "graded"
    assert u.omega.size == DEFAULT_N_OMEGA["uniform"] == 40
    assert g.omega.size == DEFAULT_N_OMEGA["graded"] == 44
    assert (u.omega[0], u.omega[-1]) == (g.omega[0], g.omega[-1])
    np.testing.assert_allclose(np.diff(u.omega), np.diff(u.omega)[0], rtol=1e-9)
    knee = GRADED_KNEE * 7.5
    h = np.diff(g.omega)
    assert np.ptp(h[g.omega[1:] <= knee]) < 1e-9 and h[-1] > 3 * h[0]
    assert default_grid(hull, n_omega=30, omega_axis_kind="graded").omega.size == 30
    with pytest.raises(ValueError, match=r"omega_axis must be one of \('uniform', 'graded'\), "
                                         r"got 'log'"):
        default_grid(hull, omega_axis_kind="log")
    assert OMEGA_AXES == ("uniform", "graded")


def test_build_script_ships_the_graded_axis_and_keeps_the_uniform_one_a_flag_away():
    """build.py's default grid options are the graded axis; --omega-axis uniform gives the
    options of the axis shipped before (40 uniform + the tail); a bad value is refused by
    argparse with the choices named."""
    from build_script import load_build_script
    build = load_build_script()
    assert build.OMEGA_AXES == OMEGA_AXES
    opts = build.grid_options(build.parse_args([]))
    assert opts["omega_axis"] == "graded" and opts["frequencies"] is None
    old = build.grid_options(build.parse_args(["--omega-axis", "uniform"]))
    assert old["omega_axis"] == "uniform"
    hull = wigley_catamaran(n_stations=5)
    top = 7.5 + 7.5 ** 2 / hull.g * 0.7 * math.sqrt(hull.g * hull_length(hull))
    grid = default_grid(hull, omega_axis_kind=old["omega_axis"], n_omega=old["frequencies"])
    np.testing.assert_allclose(grid.omega, np.linspace(1.5, top, 40), rtol=1e-12)
    with pytest.raises(SystemExit):
        build.parse_args(["--omega-axis", "log"])


def test_database_builder_cli_records_the_axis(tmp_path):
    """python -m database_builder --omega-axis graded writes the graded axis (the one of
    omega_axis) and the attribute omega_axis, read back by the database reader."""
    import subprocess
    import sys
    from fmu_src.database import load_database
    out = tmp_path / "g.nc"
    p = subprocess.run([sys.executable, "-m", "database_builder", "examples/wigley_monohull.toml",
                        "-o", str(out), "--draughts", "4", "--frequencies", "5",
                        "--wavenumbers", "2", "--panels", "8", "--max-froude", "0.3",
                        "--omega-axis", "graded", "--quiet", "--workers", "1"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    db = load_database(out)
    assert db.attrs["omega_axis"] == "graded"
    w = np.asarray(db.omega)
    np.testing.assert_allclose(w, omega_axis(w[0], w[-1], 5, "graded", GRADED_KNEE * 7.5),
                               rtol=1e-12)
