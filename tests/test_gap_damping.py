"""The damping lid on the free surface between the demi-hulls (`gap_damping`, ε;
database_builder/section.py eq. S2g): ε = 0 is today's solver, the lid's dissipation closes the
energy balance, the gap spikes of the twin sections become wider than the database's ω spacing,
and the option is read, checked and recorded by the hull file, the CLI and the database."""
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from database_builder.__main__ import main as builder_cli
from database_builder.database import (DEFAULT_GAP_DAMPING, build_database, default_grid,
                                       omega_axis, write_database)
from database_builder.hull import HullFileError, load_hull, wigley_catamaran, write_hull
from database_builder.section import solve_section
from database_builder.spikes import local_spacing, spike_widths, spikes
from build_script import load_build_script

ROOT = Path(__file__).resolve().parents[1]
WIGLEY = ROOT / "examples" / "wigley_catamaran.toml"


@pytest.fixture(scope="module")
def hull():
    return load_hull(WIGLEY)


def _rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(b)), 1e-300)


def test_eps0_reproduces_the_sections_of_the_solver_before_the_lid(hull):
    """gap_damping = 0 against coefficients written by the builder before the lid existed
    (tests/eps0_sections.json, commit b8bb1e3), through the gap resonances."""
    ref = json.loads((ROOT / "tests" / "eps0_sections.json").read_text())
    for case in ref["cases"]:
        st = hull.stations[case["station"]]
        r = solve_section(st.y, st.z, case["draught"], hull.separation, ref["omega"],
                          ref["wavenumber"], rho=hull.rho, g=hull.g, gap_damping=0.0)
        assert r.panels.n_gap == 0
        for ours, theirs in ((r.added_mass, case["added_mass"]),
                             (r.radiation_damping, case["radiation_damping"]),
                             (r.diffraction.real, case["diffraction_re"]),
                             (r.diffraction.imag, case["diffraction_im"])):
            assert _rel(ours, theirs) < 1e-12
        assert abs(r.added_mass_infinite / case["added_mass_infinite"] - 1) < 1e-12


def test_gap_panels_with_eps0_are_exactly_neutral(hull):
    """With ε = 0 the gap sources solve 2πσ = 0: the lid panels, when present, change nothing
    (so the solution is continuous in ε at 0)."""
    st = hull.stations[10]
    w = np.array([2.0, 4.4, 4.6, 7.0, 10.4])
    plain = solve_section(st.y, st.z, 0.1875, hull.separation, w, [1.0, 4.0], rho=hull.rho)
    lid = solve_section(st.y, st.z, 0.1875, hull.separation, w, [1.0, 4.0], rho=hull.rho,
                        gap_damping=0.0, n_gap=12)
    assert lid.panels.n_gap == 12
    for a, b in ((lid.added_mass, plain.added_mass),
                 (lid.radiation_damping, plain.radiation_damping),
                 (lid.diffraction, plain.diffraction)):
        assert _rel(a, b) < 1e-12


@pytest.mark.parametrize("eps", [0.02, 0.2])
def test_lid_dissipation_closes_the_energy_balance(hull, eps):
    """Power into the fluid = radiated + absorbed by the lid: b33 (pressure on the body) =
    ρω|φ(∞)|² (far-field waves) + ρωKε∫_gap|φ3|²dy, within 2 % of the peak, also at the gap
    resonances; the lid absorbs (ε > 0 damps for e^{-iωt})."""
    st = hull.stations[10]
    w = np.array([2.0, 3.0, 4.0, 4.5, 6.0, 8.0, 10.4, 12.0])
    r = solve_section(st.y, st.z, 0.1875, hull.separation, w, rho=hull.rho, gap_damping=eps,
                      far_field=True)
    lid = r.gap_dissipation_damping
    assert np.all(lid > 0)
    b = r.radiation_damping
    assert np.max(np.abs(b - r.far_field_damping - lid)) < 0.02 * b.max()


def test_spike_widths_of_a_lorentzian():
    """Half-power width of b = c/((ω-ω0)² + γ²) is 2γ, its maximum at ω0 (two well separated
    peaks)."""
    w = np.linspace(0.0, 10.0, 20001)
    b = 0.01 / ((w - 3.0) ** 2 + 0.05**2) + 0.05 / ((w - 7.0) ** 2 + 0.4**2)
    widths = spike_widths(w, b)
    np.testing.assert_allclose(widths, [0.1, 0.8], rtol=5e-3)
    at, widths2 = spikes(w, b)
    np.testing.assert_allclose(at, [3.0, 7.0], atol=w[1] - w[0])
    np.testing.assert_array_equal(widths2, widths)
    assert spike_widths(w, w).size == 0                       # no interior maximum
    with pytest.raises(ValueError, match="increasing"):
        spike_widths(w[::-1], b)


def test_local_spacing_is_the_interval_that_holds_the_frequency():
    """On the graded axis (uniform below the knee, spacing growing like ω above) the local
    spacing is the uniform step below the knee and d(ω)/ds = ω / knee times the step above."""
    knee, lo, hi, n = 6.0, 1.5, 29.0, 44
    axis = omega_axis(lo, hi, n, "graded", knee)
    ds = (knee * (1 + np.log(hi / knee)) - lo) / (n - 1)
    np.testing.assert_allclose(local_spacing(axis, [lo, 3.0, 5.5]), ds, rtol=1e-12)
    w = np.array([10.0, 20.0, 28.0])
    np.testing.assert_allclose(local_spacing(axis, w), w / knee * ds, rtol=0.1)
    assert local_spacing(axis, axis[3]) == axis[4] - axis[3]     # the upper interval
    assert local_spacing(axis, hi) == axis[-1] - axis[-2]
    with pytest.raises(ValueError, match="outside the axis"):
        local_spacing(axis, 30.0)


@pytest.fixture(scope="module")
def shipped(hull):
    """The omega axis of the database that `python build.py` ships (build.database_grid of its
    default options: graded, with the irregular-sea tail) and the top of its regular-wave
    range (the same axis without the tail)."""
    build = load_build_script()
    options = build.grid_options(build.parse_args([]))
    grid = build.database_grid(hull, options)
    regular = build.database_grid(hull, {**options, "tail_encounter_frequency": 0.0})
    assert grid.omega_axis == "graded" and grid.omega[:regular.omega.size].tolist() == \
        regular.omega.tolist()
    return grid, float(regular.omega[-1])


def _peaks(hull, grid, eps, station, draught, lo, hi, per_interval=20):
    """(ω, half-power width, local spacing of the shipped axis) of every b33 maximum of one twin
    section (the fine panels, no Richardson step), `per_interval` frequencies per interval of
    the shipped axis between lo and hi."""
    om = grid.omega[(grid.omega >= lo) & (grid.omega <= hi)]
    w = np.concatenate([np.linspace(om[i], om[i + 1], per_interval, endpoint=False)
                        for i in range(om.size - 1)] + [om[-1:]])
    st = hull.stations[station]
    r = solve_section(st.y, st.z, draught, hull.separation, w, rho=hull.rho, g=hull.g,
                      n_panels=grid.n_panels, gap_damping=eps, extrapolate=False)
    at, width = spikes(w, r.radiation_damping)
    return at, width, local_spacing(grid.omega, at)


@pytest.mark.slow
@pytest.mark.parametrize("station, draught", [(10, 0.1875), (3, 0.1875), (10, 0.05),
                                              (10, 0.26), (10, "top")])
def test_no_twin_section_spike_narrower_than_the_database_spacing(hull, shipped, station,
                                                                  draught):
    """Every local b33 maximum of the twin sections (midship and a fine bow-side station;
    design, shallow, deep and the top draught level), over the regular-wave range of the
    shipped (graded) omega axis, at least 10 frequencies per axis interval, is at least as wide
    (half power) as the shipped axis's local spacing at the maximum's frequency, at the
    shipped ε (issue 18 s. 1). The undamped midship section (ε = 0) has spikes narrower than
    a tenth of it (100 frequencies per interval)."""
    grid, top = shipped
    draught = grid.draught[-1] if draught == "top" else draught
    at, width, spacing = _peaks(hull, grid, grid.gap_damping, station, draught,
                                grid.omega[0], top)
    assert at.size > 0 and np.all(width >= spacing), list(zip(at, width, spacing))
    if (station, draught) == (10, 0.1875):
        at0, width0, spacing0 = _peaks(hull, grid, 0.0, station, draught, grid.omega[0], top,
                                       per_interval=100)
        assert np.min(width0 / spacing0) < 0.1, list(zip(at0, width0, spacing0))


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=(
    "measured (h18-close): in the shipped axis's irregular-sea tail (29.3-60 rad/s, spacing "
    "1.5-5.3 rad/s) the twin sections' b33 has many peaks narrower than the local spacing, "
    "e.g. midship draught 0.05 m: 45.9 rad/s width 0.083 (spacing 3.5), midship 0.1875 m: "
    "52.6 rad/s width 0.16 (spacing 4.6); the wave there (3.0 cm long at 45 rad/s, 2.3 cm at "
    "52) is as long as the largest gap-lid panels (2.9-3.7 cm near the centre plane)"))
@pytest.mark.parametrize("station, draught", [(10, 0.1875), (10, 0.05)])
def test_no_twin_section_spike_narrower_than_the_spacing_of_the_tail(hull, shipped, station,
                                                                     draught):
    """The same check on the shipped axis's irregular-sea tail (above the regular-wave
    range)."""
    grid, top = shipped
    at, width, spacing = _peaks(hull, grid, grid.gap_damping, station, draught, top,
                                grid.omega[-1])
    assert np.all(width >= spacing), list(zip(at, width, spacing))


def test_hull_file_key_cli_flag_and_errors(tmp_path):
    h = wigley_catamaran(n_stations=5)
    path = tmp_path / "h.toml"
    write_hull(dataclasses.replace(h, gap_damping=0.07), path)
    assert load_hull(path).gap_damping == 0.07
    assert default_grid(load_hull(path)).gap_damping == 0.07
    assert default_grid(load_hull(path), gap_damping=0.0).gap_damping == 0.0   # CLI wins
    assert default_grid(h).gap_damping == DEFAULT_GAP_DAMPING
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("gap_damping = 0.07", "gap_damping = -0.1"))
    with pytest.raises(HullFileError, match="gap_damping must be a finite number >= 0"):
        load_hull(bad)
    mono = tmp_path / "mono.toml"
    write_hull(wigley_catamaran(n_stations=5, separation=0.0), mono)
    mono.write_text(mono.read_text().replace("g = 9.81", "g = 9.81\ngap_damping = 0.1"))
    with pytest.raises(HullFileError, match="gap_damping is given for a monohull"):
        load_hull(mono)
    with pytest.raises(ValueError, match="gap_damping must be a finite number >= 0"):
        solve_section(h.stations[2].y, h.stations[2].z, 0.1, 0.9, [3.0], gap_damping=np.nan)


def test_cli_rejects_a_negative_gap_damping(tmp_path, capsys):
    path = tmp_path / "h.toml"
    write_hull(wigley_catamaran(n_stations=5), path)
    assert builder_cli([str(path), "-o", str(tmp_path / "x.nc"), "--gap-damping", "-1"]) == 2
    assert "gap_damping must be a finite number >= 0" in capsys.readouterr().err


def test_database_records_eps_and_whole_section_only(tmp_path):
    """The attributes say ε and the solver; the isolated demi-hulls have no gap: unchanged."""
    from fmu_src.database import load_database
    h = wigley_catamaran(n_stations=5)
    kw = dict(n_draughts=4, n_omega=6, n_wavenumber=2, max_froude_number=0.1, n_panels=8)
    dbs = {}
    for eps in (0.0, 0.1):
        db = build_database(h, default_grid(h, gap_damping=eps, **kw), workers=1,
                            progress=False)
        write_database(db, tmp_path / f"{eps}.nc")
        dbs[eps] = load_database(tmp_path / f"{eps}.nc")
    assert float(dbs[0.1].attrs["gap_damping"]) == 0.1
    assert "damping lid" in str(dbs[0.1].attrs["gap_damping_solver"])
    assert float(dbs[0.0].attrs["gap_damping"]) == 0.0
    assert "capytaine" in str(dbs[0.1].attrs["gap_damping_calibration"])
    np.testing.assert_array_equal(dbs[0.1].radiation_damping_isolated,
                                  dbs[0.0].radiation_damping_isolated)
    assert not np.allclose(dbs[0.1].radiation_damping, dbs[0.0].radiation_damping)
