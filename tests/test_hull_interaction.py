"""hull_interaction (fmu_src.hull_interaction): the arrival criterion, speed_dependent = full at
zero speed, no narrow gap-resonance spikes at Fn 0.677, and the isolated demi-hull coefficients
of the database against a monohull solve (the 3D comparison is in test_rao_capytaine.py)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import find_peaks, peak_widths

from fmu_src.frequency_domain import linear_raos
from fmu_src.hull_interaction import interaction_weight
from fmu_src.model import HullModel, Simulator, wave_frequency_range


def speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def narrow_peaks(nd, a, max_width=0.1, min_prominence=0.02):
    """Peaks of a(nd) with prominence > min_prominence * max(a) and width at half prominence
    below max_width (in the units of nd): (position, value, width) tuples."""
    pk, _ = find_peaks(a, prominence=min_prominence * a.max())
    if pk.size == 0:
        return []
    width = peak_widths(a, pk, rel_height=0.5)[0] * (nd[1] - nd[0])
    return [(nd[p], a[p], w) for p, w in zip(pk, width) if w < max_width]


def test_interaction_weight_criterion():
    """w = 1 at U = 0; at speed 0 at the bow rising to 1 aft, where (x_bow - x)/U exceeds
    1.5 times the gap crossing time 2 w_e s / g; w = 1/2 exactly where they are equal."""
    x = np.linspace(-1.5, 1.5, 301)
    assert np.all(interaction_weight(x, 1.5, 0.6, 0.0, 9.0, 9.81) == 1.0)
    U, we, s, g = 1.2, 5.0, 0.6, 9.81
    w = interaction_weight(x, 1.5, s, U, we, g)
    assert w[-1] == 0.0 and np.all(np.diff(w) <= 0) and np.all((0 <= w) & (w <= 1))
    x_half = 1.5 - U * s * 2 * we / g            # the wave front arrives here
    assert float(interaction_weight(np.array([x_half]), 1.5, s, U, we, g)[0]) == \
        pytest.approx(0.5)
    assert interaction_weight(np.array([1.5 - 1.5 * U * s * 2 * we / g]), 1.5, s, U, we, g)[0] \
        == pytest.approx(1.0)


def test_speed_dependent_equals_full_at_zero_speed(wigley_db):
    db = wigley_db
    w0 = np.linspace(1.0, 7.4, 40)
    full = linear_raos(db, w0, 0.0)
    sd = linear_raos(db, w0, 0.0, hull_interaction="speed_dependent")
    assert np.array_equal(full.heave, sd.heave) and np.array_equal(full.pitch, sd.pitch)
    none = linear_raos(db, w0, 0.0, hull_interaction="none")
    assert np.abs(none.heave - full.heave).max() > 0.02       # the option does something




def test_no_narrow_spikes_at_high_speed(wigley_db_undamped):
    """Fn 0.677, undamped sections (gap_damping = 0): the twin-section RAOs have gap-resonance
    spikes narrower than 0.1 in w0 sqrt(L/g) (near 2.1-2.3); speed_dependent (and none) have
    none. (The default damping lid widens the 2D spikes themselves: tests/test_gap_damping.py.)"""
    db = wigley_db_undamped
    U = speed(db, 0.677)
    gl = math.sqrt(db.g / db.length)
    lo, hi = wave_frequency_range(db, U)
    nd = np.arange(0.75, 4.0, 0.005)
    nd = nd[(nd * gl >= lo) & (nd * gl <= hi)]
    found = {}
    for form in ("full", "speed_dependent", "none"):
        r = linear_raos(db, nd * gl, U, hull_interaction=form)
        found[form] = (narrow_peaks(nd, np.abs(r.heave))
                       + narrow_peaks(nd, np.abs(r.pitch) / r.wavenumber))
        print(form, [(round(p, 2), round(v, 2), round(w, 3)) for p, v, w in found[form]])
    assert any(2.0 <= p <= 2.35 for p, _, _ in found["full"])
    assert found["speed_dependent"] == [] and found["none"] == []


def test_damping_lid_removes_the_narrow_spikes_of_full_interaction(wigley_db):
    """Fn 0.677 with the default damping lid on the gap (gap_damping > 0): the full
    twin-section RAOs have no spike narrower than 0.1 in w0 sqrt(L/g) either (undamped: 8,
    test above)."""
    db = wigley_db
    assert float(db.attrs["gap_damping"]) > 0
    U = speed(db, 0.677)
    gl = math.sqrt(db.g / db.length)
    lo, hi = wave_frequency_range(db, U)
    nd = np.arange(0.75, 4.0, 0.005)
    nd = nd[(nd * gl >= lo) & (nd * gl <= hi)]
    r = linear_raos(db, nd * gl, U, hull_interaction="full")
    assert narrow_peaks(nd, np.abs(r.heave)) + narrow_peaks(nd, np.abs(r.pitch) / r.wavenumber) \
        == []


def test_isolated_coefficients_are_a_demi_hull_alone(wigley_db, wigley_mono_db):
    """The catamaran database's *_isolated = 2 x the Wigley monohull's (the same demi-hull
    solved alone, built from examples/wigley_monohull.toml on the same grid)."""
    cat, mono = wigley_db, wigley_mono_db
    assert np.allclose(cat.added_mass_isolated, 2 * mono.added_mass, rtol=1e-9, atol=1e-9)
    assert np.allclose(cat.radiation_damping_isolated, 2 * mono.radiation_damping, rtol=1e-9,
                       atol=1e-9)
    assert np.allclose(cat.diffraction_isolated, 2 * mono.diffraction, rtol=1e-9, atol=1e-9)
    # the monohull database's isolated variables are its own coefficients
    assert np.array_equal(mono.added_mass_isolated, mono.added_mass)


def test_hull_interaction_bad_input_and_state(syn_db):
    with pytest.raises(ValueError, match="hull_interaction = 'half' is not one of"):
        Simulator(syn_db, hull_interaction="half")
    with pytest.raises(ValueError, match="hull_interaction = 'x' is not one of"):
        HullModel(syn_db, hull_interaction="x")
    a = Simulator(syn_db, forward_speed=1.0, hull_interaction="speed_dependent")
    for _ in range(20):
        a.step(0.01)
    b = Simulator(syn_db, forward_speed=1.0)
    b.set_state(a.serialize_state())
    assert b.radiation.hull_interaction == "speed_dependent"
    a.step(0.05)
    b.step(0.05)
    assert np.array_equal(a.state, b.state)
