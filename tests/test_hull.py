"""Tests of database_builder.hull: Wigley generator against the analytic hydrostatics, the TOML
round trip, the realistic example and every validation rule of docs/hull_format.md."""
from pathlib import Path

import numpy as np
import pytest

from database_builder.hull import (
    Hull, HullFileError, Station, centre_of_buoyancy_x, displaced_volume, froude_krylov_moment,
    hull_length,
    load_hull, mirror_half_contour, section_area, section_centroid_z, waterline_beam,
    wetted_contour, wigley_catamaran, wigley_monohull, write_hull,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
L, B, T = 3.0, 0.3, 0.1875


# ----------------------------------------------------------------------------------------------
# (a) Wigley generator against the analytic values
# ----------------------------------------------------------------------------------------------
#
# Each half contour has m = n_points - 1 segments uniform in z, so the polyline area under the
# parabola y = b(2e - e^2) (e = z/T) is its trapezoidal rule, whose error for a quadratic is
# exactly (interval) h^2 f''/12: the polyline area is (2/3) B(x) T (1 - 1/(4 m^2)).  Likewise
# the trapezoidal rule over K = n_stations - 1 uniform intervals of A(x) ~ 1 - (2x/L)^2 gives
# V = (4/9) L B T (1 - 1/(4 m^2)) (1 - 1/K^2).  Both are checked exactly, and the analytic
# values within these (justified) discretisation bounds.

def wigley_b(x):
    return B * (1.0 - (2.0 * x / L) ** 2)


@pytest.mark.parametrize("n_points", [5, 25])
def test_wigley_section_area_matches_analytic(n_points):
    hull = wigley_catamaran(n_points=n_points)
    m = n_points - 1
    for st in hull.stations:
        exact = 2.0 / 3.0 * wigley_b(st.x) * T
        area = section_area(st, T)
        assert area == pytest.approx(exact * (1 - 1 / (4 * m * m)), rel=1e-12, abs=1e-15)
        assert abs(area - exact) <= exact / (4 * m * m) + 1e-15


def test_wigley_waterline_beam_and_centroid():
    m = 24
    hull = wigley_catamaran()
    for st in hull.stations:
        b = wigley_b(st.x)
        assert waterline_beam(st, T) == pytest.approx(b, abs=1e-15)  # the waterline is a vertex
        assert waterline_beam(st, T + 0.1) == pytest.approx(b, abs=1e-15)  # wall-sided
        for d in (0.3 * T, 0.71 * T):          # linear interpolation: error <= |y''| h^2 / 8
            e = d / T
            assert abs(waterline_beam(st, d) - b * (2 * e - e * e)) <= b / (4 * m * m) + 1e-15
        if b > 0:  # centroid of y ~ 2e - e^2 at e = 5/8
            assert section_centroid_z(st, T) == pytest.approx(5 / 8 * T, rel=2 / m ** 2)


def test_wigley_displaced_volume_and_mass_properties():
    m, k = 24, 20
    cat, mono = wigley_catamaran(), wigley_monohull()
    exact = 4.0 / 9.0 * L * B * T
    v_demi = displaced_volume(mono)
    assert v_demi == pytest.approx(exact * (1 - 1 / (4 * m * m)) * (1 - 1 / k ** 2), rel=1e-12)
    assert abs(v_demi - exact) / exact <= 1 / (4 * m * m) + 1 / k ** 2
    assert displaced_volume(cat) == pytest.approx(2 * v_demi, rel=1e-14)
    assert cat.mass == pytest.approx(1000.0 * 2 * v_demi, rel=1e-14)
    assert mono.mass == pytest.approx(1000.0 * v_demi, rel=1e-14)
    assert cat.n_hulls == 2 and mono.n_hulls == 1 and mono.separation == 0.0
    assert cat.separation == 0.9 and cat.wetdeck_height is None
    assert cat.lcg == 0.0 and abs(centre_of_buoyancy_x(cat)) < 1e-12
    assert cat.vcg == T and cat.design_draught == T
    assert cat.deck_height == pytest.approx(T + 0.15)
    assert cat.pitch_radius_of_gyration == pytest.approx(0.25 * L)
    assert hull_length(cat) == pytest.approx(L)


def test_wigley_end_stations_are_zero_beam():
    hull = wigley_catamaran()
    for st in (hull.stations[0], hull.stations[-1]):
        assert np.all(st.y == 0.0) and not np.any(np.signbit(st.y))
        assert section_area(st, T) == 0.0 and waterline_beam(st, T) == 0.0
        assert section_centroid_z(st, T) == 0.0
    x = [s.x for s in hull.stations]
    assert x[0] == -L / 2 and x[-1] == L / 2 and np.allclose(np.diff(x), L / 20)


def test_contour_ordering_and_wetted_contour():
    st = wigley_catamaran().stations[10]
    n = st.y.size
    assert n == 2 * 26 - 1
    assert st.y[0] < 0 < st.y[-1] and st.z[0] == st.z[-1] == T + 0.15
    assert st.z[n // 2] == 0.0 and st.y[n // 2] == 0.0
    yw, zw = wetted_contour(st, 0.1)
    assert zw[0] == zw[-1] == 0.1 and np.all(zw <= 0.1)
    assert yw[-1] - yw[0] == pytest.approx(waterline_beam(st, 0.1))
    assert wetted_contour(st, 0.0)[0].size == 0        # keel at the waterline: dry
    assert section_area(st, -0.1) == 0.0 and waterline_beam(st, 0.0) == 0.0


def test_vectorised_helpers_equal_scalar_calls():
    st = load_hull(EXAMPLES / "round_bilge_catamaran.toml").stations[5]
    d = np.linspace(0.0, 0.4, 9).reshape(3, 3)
    for fn in (waterline_beam, section_area, section_centroid_z):
        out = fn(st, d)
        assert out.shape == (3, 3)
        assert np.array_equal(out.ravel(), [fn(st, v) for v in d.ravel()])


def test_hydrostatics_are_consistent_on_a_realistic_hull():
    """dS/dd = Bw and d(S z_b)/dd = d Bw (exact relations) by central differences."""
    hull = load_hull(EXAMPLES / "round_bilge_catamaran.toml")
    h = 1e-6
    for st in hull.stations[::3]:
        for d in (0.07, 0.123, 0.2, 0.33, 0.36):
            area = lambda dd: section_area(st, dd)
            moment = lambda dd: section_area(st, dd) * section_centroid_z(st, dd)
            bw = waterline_beam(st, d)
            assert (area(d + h) - area(d - h)) / (2 * h) == pytest.approx(bw, rel=1e-6, abs=1e-9)
            assert (moment(d + h) - moment(d - h)) / (2 * h) == pytest.approx(
                d * bw, rel=1e-5, abs=1e-9)


def test_rectangle_and_triangle_exact():
    rect = Station(0.0, *mirror_half_contour([0.0, 0.5, 0.5], [0.0, 0.0, 2.0]))
    assert section_area(rect, 1.0) == pytest.approx(1.0)
    assert section_centroid_z(rect, 1.0) == pytest.approx(0.5)
    assert waterline_beam(rect, 3.0) == pytest.approx(1.0)          # wall above the top
    assert section_area(rect, 3.0) == pytest.approx(3.0)
    vee = Station(0.0, [-1.0, 0.0, 1.0], [1.0, 0.0, 1.0])
    assert section_area(vee, 0.5) == pytest.approx(0.25)
    assert section_centroid_z(vee, 0.5) == pytest.approx(1 / 3)
    assert waterline_beam(vee, 0.5) == pytest.approx(1.0)


def test_froude_krylov_moment_exact_for_rectangle_and_vee():
    """int int (z - z_G) e^{k(z-d)} dA (horizontal FK pitch-moment quantity) against the
    closed-form integrals over the rectangle (width 1) and the 45-degree vee (width 2z)."""
    rect = Station(0.0, *mirror_half_contour([0.0, 0.5, 0.5], [0.0, 0.0, 2.0]))
    vee = Station(0.0, [-1.0, 0.0, 1.0], [1.0, 0.0, 1.0])
    d, zg = 0.8, 0.3
    k = np.array([0.0, 0.5, 3.0, 12.0])
    z = np.linspace(0.0, d, 200001)
    for st, width in ((rect, np.ones_like(z)), (vee, 2.0 * z)):
        f = (z[None] - zg) * np.exp(k[:, None] * (z[None] - d)) * width[None]
        exact = np.trapezoid(f, z, axis=1)      # 2e5 intervals: exact to ~1e-11
        # 8-point Gauss per edge: exact to 1e-12 for k*edge <= 3, 3e-8 at k*edge = 9.6
        np.testing.assert_allclose(froude_krylov_moment(st, d, k, zg), exact, rtol=1e-7,
                                   atol=1e-12)
    assert np.all(froude_krylov_moment(vee, 0.0, k, zg) == 0.0)       # dry


def test_froude_krylov_moment_long_wave_limit_is_the_area_moment():
    """k -> 0: S (z_c - z_G), from the shoelace area and centroid (an independent formula)."""
    for st in wigley_catamaran().stations[1:-1]:
        for d in (0.05, T, T + 0.1):
            want = section_area(st, d) * (section_centroid_z(st, d) - T)
            assert froude_krylov_moment(st, d, [0.0], T)[0] == pytest.approx(want, rel=1e-10,
                                                                            abs=1e-14)


# ----------------------------------------------------------------------------------------------
# (b) round trip and committed examples
# ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("make", [wigley_catamaran, wigley_monohull])
def test_write_load_round_trip_generated(tmp_path, make):
    hull = make()
    path = tmp_path / "h.toml"
    write_hull(hull, path, comment="round trip\nsecond line")
    assert load_hull(path) == hull
    assert path.read_text().startswith("# round trip\n# second line\n")


def test_write_load_round_trip_asymmetric_with_wetdeck(tmp_path):
    st = [Station(x, [-0.05, -0.1, 0.0, 0.12, 0.15], [0.4, 0.1, 0.0, 0.1, 0.5]) for x in
          (0.0, 0.3, 0.7)]
    hull = Hull(name='odd "name" \\ é', stations=tuple(st), separation=0.6,
                design_draught=0.123456789, deck_height=0.5, wetdeck_height=0.35,
                mass=12.3, lcg=0.31, vcg=0.2, pitch_radius_of_gyration=0.18, rho=1025.0, g=9.80665)
    path = tmp_path / "h.toml"
    write_hull(hull, path)
    again = load_hull(path)
    assert again == hull
    assert hash(again) == hash(hull)
    assert "symmetric" not in path.read_text()


@pytest.mark.parametrize("name,make", [("wigley_catamaran", wigley_catamaran),
                                       ("wigley_monohull", wigley_monohull)])
def test_committed_wigley_examples_match_generator(name, make):
    assert load_hull(EXAMPLES / f"{name}.toml") == make()


def test_defaults_of_optional_fields(tmp_path):
    path = tmp_path / "minimal.toml"
    path.write_text(MINIMAL)
    hull = load_hull(path)
    assert hull.separation == 0.0 and hull.n_hulls == 1 and hull.wetdeck_height is None
    assert hull.rho == 1025.0 and hull.g == 9.81
    assert hull.deck_height == 0.5                          # max z of the contours
    area = 2 * 0.2 * 0.25                                   # box 0.4 wide, 0.25 draught
    assert hull.mass == pytest.approx(1025.0 * area * 2.0)  # stations at x = 0, 1, 2
    assert hull.lcg == pytest.approx(1.0)
    assert hull.vcg == 0.25
    assert hull.pitch_radius_of_gyration == pytest.approx(0.5)


# ----------------------------------------------------------------------------------------------
# (c) realistic example
# ----------------------------------------------------------------------------------------------

def test_round_bilge_example_is_plausible():
    hull = load_hull(EXAMPLES / "round_bilge_catamaran.toml")
    t = hull.design_draught
    st = hull.stations
    assert len(st) == 21 and hull.n_hulls == 2 and hull.rho == 1000.0
    beams = np.array([waterline_beam(s, t) for s in st])
    areas = np.array([section_area(s, t) for s in st])
    x = np.array([s.x for s in st])
    wet = x[areas > 1e-6]
    lwl = wet[-1] - wet[0] + 0.5 * (x[1] - x[0])           # ends within half a station
    bw = beams.max()
    v_demi = displaced_volume(hull) / 2
    cb = v_demi / (lwl * bw * t)
    assert 2.5 <= hull_length(hull) <= 3.5
    assert 10 <= lwl / bw <= 12 and 1.5 <= bw / t <= 2.0
    assert 0.35 <= cb <= 0.6
    assert 0.25 <= hull.separation / hull_length(hull) <= 0.3
    assert hull.mass == pytest.approx(hull.rho * displaced_volume(hull))
    assert hull.lcg == pytest.approx(centre_of_buoyancy_x(hull))
    assert 0.35 * hull_length(hull) < hull.lcg < 0.5 * hull_length(hull)
    assert t < hull.wetdeck_height < hull.deck_height
    # immersed transom: the aft station has finite beam and draught
    assert beams[0] > 0.5 * bw and t - st[0].z.min() > 0.5 * t
    # raked stem: keel of the forward stations rises; fine bow: zero beam at the waterline
    keel = np.array([s.z.min() for s in st])
    assert keel[-1] > t and np.all(np.diff(keel[-4:]) > 0) and beams[-1] == 0.0
    # flare: wider at the deck than at the waterline, more so at the bow
    flare = np.array([waterline_beam(s, hull.deck_height) for s in st]) - beams
    assert np.all(flare[:-2] > 0) and flare[17] > flare[8]


# ----------------------------------------------------------------------------------------------
# (d) validation: each bad input raises HullFileError naming file, station and problem
# ----------------------------------------------------------------------------------------------

MINIMAL = """name = "box"
design_draught = 0.25
[[station]]
x = 0.0
symmetric = true
y = [0.0, 0.2, 0.2]
z = [0.0, 0.0, 0.5]
[[station]]
x = 1.0
symmetric = true
y = [0.0, 0.2, 0.2]
z = [0.0, 0.0, 0.5]
[[station]]
x = 2.0
symmetric = true
y = [0.0, 0.2, 0.2]
z = [0.0, 0.0, 0.5]
"""


def toml_file(top: str, stations: list[dict]) -> str:
    """Hull file text: top-level lines, then [[station]] tables given as dicts of TOML texts."""
    parts = [top]
    for s in stations:
        parts.append("[[station]]\n" + "\n".join(f"{k} = {v}" for k, v in s.items()))
    return "\n".join(parts) + "\n"


GOOD_HALF = {"symmetric": "true", "y": "[0.0, 0.1, 0.15, 0.15]", "z": "[0.0, 0.05, 0.15, 0.4]"}
CAT = 'name = "cat"\nseparation = 0.9\ndesign_draught = 0.15\n'


def stations(*xs, **override):
    out = []
    for i, x in enumerate(xs):
        s = {"x": repr(x), **GOOD_HALF}
        s.update(override.get(f"s{i}", {}))
        out.append({k: v for k, v in s.items() if v is not None})
    return out


BAD_CASES = {
    "missing_name": ('separation = 0.9\ndesign_draught = 0.15\n', stations(0.0, 0.5, 1.0),
                     ["missing required field 'name'"]),
    "missing_draught": ('name = "cat"\nseparation = 0.9\n', stations(0.0, 0.5, 1.0),
                        ["missing required field 'design_draught'"]),
    "missing_station_z": (CAT, stations(0.0, 0.5, 1.0, s1={"z": None}),
                          ["station 1 (x = 0.500 m)", "missing required field 'z'"]),
    "missing_station_x": (CAT, stations(0.0, 0.5, 1.0, s2={"x": None}),
                          ["station 2:", "missing required field 'x'"]),
    "missing_stations": (CAT, [], ["missing required field 'station'"]),
    "non_monotonic": (CAT, stations(0.0, 0.45, 1.0, s1={
        "symmetric": None, "y": "[-0.15, -0.1, 0.0, 0.1, 0.12, 0.15]",
        "z": "[0.4, 0.1, 0.0, 0.1, 0.05, 0.4]"}),
        ["station 1 (x = 0.450 m)", "not single-valued in z",
         "rises between points 2-3 and falls again between points 3-4"]),
    "reversed_contour": (CAT, stations(0.0, 0.45, 1.0, s1={
        "symmetric": None, "y": "[0.15, 0.1, 0.0, -0.1, -0.15]", "z": "[0.4, 0.1, 0.0, 0.1, 0.4]"}),
        ["station 1 (x = 0.450 m)", "y increases overall"]),
    "self_intersecting": (CAT, stations(0.0, 0.45, 1.0, s1={
        "symmetric": None, "y": "[0.2, -0.1, 0.0, 0.1, -0.2]", "z": "[1.0, 0.5, 0.0, 0.5, 1.0]"}),
        ["station 1 (x = 0.450 m)", "contour intersects itself between points 0-1 and 3-4"]),
    "touching_bottom": (CAT, stations(0.0, 0.45, 1.0, s1={
        "symmetric": None, "y": "[-0.1, -0.1, 0.1, -0.05, 0.1]",
        "z": "[0.4, 0.0, 0.0, 0.0, 0.4]"}),
        ["station 1 (x = 0.450 m)", "contour intersects itself between points 1-2 and 3-4"]),
    "folding_back": (CAT, stations(0.0, 0.45, 1.0, s1={
        "symmetric": None, "y": "[-0.1, -0.15, -0.05, 0.0, 0.1]",
        "z": "[0.4, 0.4, 0.4, 0.0, 0.4]"}),
        ["station 1 (x = 0.450 m)",
         "contour intersects itself between points 0-1 and 1-2 (folds back)"]),
    "crossing_centre_plane": ('name = "cat"\nseparation = 0.2\ndesign_draught = 0.15\n',
                              stations(0.0, 0.5, 1.0),
                              ["station 0 (x = 0.000 m)",
                               "demi-hull crosses the centre plane of the ship"]),
    "stations_out_of_order": (CAT, stations(0.0, 1.0, 0.5, 2.0),
                              ["station 2 (x = 0.500 m)", "x is not strictly increasing"]),
    "duplicate_station_x": (CAT, stations(0.0, 1.0, 1.0),
                            ["station 2 (x = 1.000 m)", "x is not strictly increasing"]),
    "negative_separation": ('name = "cat"\nseparation = -0.5\ndesign_draught = 0.15\n',
                            stations(0.0, 0.5, 1.0), ["separation must be >= 0"]),
    "zero_draught": ('name = "cat"\nseparation = 0.9\ndesign_draught = 0.0\n',
                     stations(0.0, 0.5, 1.0), ["design_draught must be positive"]),
    "negative_draught": ('name = "cat"\nseparation = 0.9\ndesign_draught = -0.1\n',
                         stations(0.0, 0.5, 1.0), ["design_draught must be positive"]),
    "draught_above_deck": ('name = "cat"\nseparation = 0.9\ndesign_draught = 0.5\n',
                           stations(0.0, 0.5, 1.0),
                           ["design_draught (0.5000 m) is not below the deck_height (0.4000 m)"]),
    "wetdeck_below_draught": (CAT + "wetdeck_height = 0.1\n", stations(0.0, 0.5, 1.0),
                              ["wetdeck_height (0.1000 m) is not above the design_draught"]),
    "monohull_not_symmetric": ('name = "mono"\ndesign_draught = 0.15\n', stations(
        0.0, 0.5, 1.0, s1={"symmetric": None, "y": "[-0.1, 0.0, 0.12]", "z": "[0.4, 0.0, 0.4]"}),
        ["station 1 (x = 0.500 m)", "monohull contour is not symmetric"]),
    # further rules of docs/hull_format.md
    "zero_beam_interior": (CAT, stations(0.0, 0.5, 1.0, s1={"y": "[0.0, 0.0, 0.0, 0.0]"}),
                           ["station 1 (x = 0.500 m)", "zero-beam contour (all y = 0)"]),
    "repeated_point": (CAT, stations(0.0, 0.5, 1.0, s0={"y": "[0.0, 0.1, 0.1, 0.15]",
                                                        "z": "[0.0, 0.05, 0.05, 0.4]"}),
                       ["station 0 (x = 0.000 m)", "zero-length segment between points 1-2",
                        "mirrored full contour"]),
    "below_baseline": (CAT, stations(0.0, 0.5, 1.0, s2={"z": "[-0.01, 0.05, 0.15, 0.4]"}),
                       ["station 2 (x = 1.000 m)", "below the baseline"]),
    "ends_below_waterline": (CAT, stations(0.0, 0.5, 1.0, s1={"y": "[0.0, 0.1, 0.15, 0.15]",
                                                              "z": "[0.0, 0.05, 0.1, 0.12]"}),
                             ["station 1 (x = 0.500 m)", "contour ends below the design "
                                                         "waterline"]),
    "half_not_on_centre_plane": (CAT, stations(0.0, 0.5, 1.0, s1={"y": "[0.02, 0.1, 0.15, 0.15]"}),
                                 ["station 1 (x = 0.500 m)", "must start at the keel on the "
                                                             "centre plane"]),
    "length_mismatch": (CAT, stations(0.0, 0.5, 1.0, s1={"y": "[0.0, 0.1, 0.15]"}),
                        ["station 1 (x = 0.500 m)", "y and z have different lengths (3 and 4)"]),
    "not_a_number": (CAT.replace("0.15", '"deep"'), stations(0.0, 0.5, 1.0),
                     ["field 'design_draught' must be a finite number"]),
    "unknown_field": (CAT + "design_draft = 0.1\n", stations(0.0, 0.5, 1.0),
                      ["unknown field 'design_draft'"]),
    "deck_above_contours": (CAT + "deck_height = 0.6\n", stations(0.0, 0.5, 1.0),
                            ["deck_height (0.6000 m) is above the top of every contour"]),
    "wetdeck_above_deck": (CAT + "wetdeck_height = 0.5\n", stations(0.0, 0.5, 1.0),
                           ["wetdeck_height (0.5000 m) is above the deck_height"]),
    "wetdeck_on_monohull": ('name = "m"\ndesign_draught = 0.15\nwetdeck_height = 0.3\n',
                            stations(0.0, 0.5, 1.0), ["wetdeck_height is given for a monohull"]),
    "negative_mass": (CAT + "[mass]\nmass = -3.0\n", stations(0.0, 0.5, 1.0),
                      ["[mass]: mass must be positive"]),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_input_raises_hull_file_error(tmp_path, case):
    top, sts, phrases = BAD_CASES[case]
    path = tmp_path / f"bad_{case}.toml"
    path.write_text(toml_file(top, sts))
    with pytest.raises(HullFileError) as err:
        load_hull(path)
    message = str(err.value)
    assert message.startswith(f"{path}: "), message
    for phrase in phrases:
        assert phrase in message, message


def test_good_variant_of_bad_cases_loads(tmp_path):
    path = tmp_path / "good.toml"
    path.write_text(toml_file(CAT, stations(0.0, 0.5, 1.0)))
    hull = load_hull(path)
    assert hull.n_hulls == 2 and hull.deck_height == 0.4


def test_invalid_toml_names_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("name = \n")
    with pytest.raises(HullFileError, match=r"broken\.toml: invalid TOML"):
        load_hull(path)


def test_symmetric_note_on_mirrored_point_numbers(tmp_path):
    path = tmp_path / "bad_mirror.toml"
    # the half folds back across y = 0 after mirroring: its outboard side crosses the inboard
    path.write_text(toml_file(CAT, stations(0.0, 0.5, 1.0, s1={
        "y": "[0.0, 0.1, 0.05, 0.0]", "z": "[0.0, 0.05, 0.15, 0.4]"})))
    with pytest.raises(HullFileError, match="mirrored full contour"):
        load_hull(path)


def test_write_refuses_invalid_hull(tmp_path):
    hull = wigley_catamaran()
    bad = Hull(**{**hull.__dict__, "design_draught": 0.5})
    with pytest.raises(HullFileError, match="is not below the deck_height"):
        write_hull(bad, tmp_path / "x.toml")
