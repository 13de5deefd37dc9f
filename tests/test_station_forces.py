"""Per-station force densities (fmu_src.station_forces; SeaSimulator.station_forces and
Simulator.station_forces): their resultants over the stations - the line load, the distributed
moment and the end point forces of the forward-speed terms - equal the heave forces and pitch
moments each simulator integrates itself (outputs), part by part, in both modes, both
radiation_forms of the frequency model, at speed, with the viscous drag and the forward-speed
options; the end forces are the end values of the derivative densities G (P = e G); and the line
loads are local (a station's hydrostatic load follows its own draught)."""
import numpy as np
import pytest

from fmu_src.model import Simulator
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.station_forces import PARTS

JONSWAP = dict(sea_state="jonswap", significant_wave_height=0.05, peak_period=1.4,
               wave_components=40)
CASES = {
    "quasi_nonlinear regular U1": dict(forward_speed=1.0),
    "linear jonswap U1 viscous": dict(mode="linear", forward_speed=1.0, viscous_damping="on",
                                      **JONSWAP),
    "quasi_nonlinear jonswap convected fk paper viscous": dict(
        forward_speed=1.5, memory_speed_terms="convected", froude_krylov_form="paper",
        viscous_damping="on", **JONSWAP),
    "quasi_nonlinear relative_motion U2": dict(forward_speed=2.0,
                                               excitation_form="relative_motion",
                                               wave_amplitude=0.05),
}


#: the frequency model (fmu_src.model.Simulator): both modes, both radiation_forms, at speed,
#: with the drag (quadratic and Lorentz), and the speed-term and excitation variants
FREQUENCY_CASES = {
    "quasi_nonlinear stabilised U1": dict(forward_speed=1.0),
    "quasi_nonlinear paper U1 large": dict(forward_speed=1.0, radiation_form="paper",
                                           wave_amplitude=0.05, wave_frequency=4.5),
    "linear stabilised U1 viscous": dict(mode="linear", forward_speed=1.0,
                                         viscous_damping="on"),
    "linear paper U0": dict(mode="linear", radiation_form="paper"),
    "quasi_nonlinear paper U1.5 viscous fk paper": dict(
        forward_speed=1.5, radiation_form="paper", viscous_damping="on",
        froude_krylov_form="paper"),
    "quasi_nonlinear stabilised gerritsma_beukelman wave_frequency": dict(
        forward_speed=1.2, radiation_speed_terms="gerritsma_beukelman",
        excitation_form="wave_frequency"),
    "linear paper relative_motion speed_dependent": dict(
        mode="linear", radiation_form="paper", forward_speed=1.2,
        excitation_form="relative_motion", hull_interaction="speed_dependent"),
    "quasi_nonlinear stabilised zero_speed": dict(forward_speed=0.8,
                                                  excitation_form="zero_speed"),
    "quasi_nonlinear paper no_speed_terms": dict(forward_speed=0.8, radiation_form="paper",
                                                 excitation_form="no_speed_terms"),
}


def _check_resultants(sim, db, case_parameters):
    sim.set_external_force(30.0, -4.0)
    scale = sim.mass * db.g                       # the weight: the scale of the forces
    e = np.zeros(db.x.size)
    e[0], e[-1] = -1.0, 1.0
    for _ in range(3):
        for _ in range(8):
            sim.step(0.05)
        sf = sim.station_forces()
        out = sim.outputs()
        for part in PARTS:
            f3, f5 = sf.resultant(part)
            ref3, ref5 = out[f"heave_force_{part}"], out[f"pitch_moment_{part}"]
            assert abs(f3 - ref3) <= 1e-12 * scale, (part, f3, ref3)
            assert abs(f5 - ref5) <= 1e-12 * scale * db.length, (part, f5, ref5)
            np.testing.assert_array_equal(sf.P[part], e * sf.G[part])  # end forces = [G]_L
        assert np.count_nonzero(sf.P["diffraction"][1:-1]) == 0     # end terms: ends only
        if case_parameters.get("viscous_damping") != "on":
            assert not np.any(sf.q["viscous"])
        f, G, mu = sf.load_densities()
        np.testing.assert_allclose(mu, sum(sf.m[p] - sf.G[p] for p in PARTS), rtol=0,
                                   atol=1e-12 * scale)
    assert abs(out["heave_force_radiation"]) > 1e-4 * scale      # the parts are not all ~0
    assert abs(out["heave_force_froude_krylov"]) > 1e-3 * scale
    if case_parameters.get("forward_speed", 0.0) > 0 and case_parameters.get(
            "excitation_form", "paper") == "paper":
        assert np.any(sf.G["diffraction"]) and np.any(sf.G["radiation"])


@pytest.mark.parametrize("case", CASES)
def test_station_force_resultants_equal_the_integrated_forces(shipped_db, case):
    _check_resultants(SeaSimulator(shipped_db, ramp_periods=1.0, **CASES[case]), shipped_db,
                      CASES[case])


@pytest.mark.parametrize("case", FREQUENCY_CASES)
def test_frequency_model_station_force_resultants_equal_the_integrated_forces(shipped_db, case):
    """The frequency model (Simulator.station_forces), during the ramp and after it (a
    transient: the "paper" form's U xi5 term written as -U xi5''/w_e^2 must hold at every
    instant, not only for a harmonic motion)."""
    _check_resultants(Simulator(shipped_db, ramp_periods=1.0, **FREQUENCY_CASES[case]),
                      shipped_db, FREQUENCY_CASES[case])


def test_stabilised_split_that_clips_keeps_exact_resultants(shipped_db, monkeypatch):
    """When the "stabilised" split clips its inertia (fmu_src.strip_theory.
    radiation_inertia_split keeps M + A33_0 >= mu M, I55 + A55_0 >= mu I55), the clipped part is
    not an a33 density: it is spread uniformly and the resultants still hold.  The clip is
    provoked with mu = 3 (the shipped hull's added mass never reaches the default 0.3)."""
    import functools
    import fmu_src.radiation_frequency as frequency    # the frequency radiation strategy
    monkeypatch.setattr(frequency, "radiation_inertia_split",
                        functools.partial(frequency.radiation_inertia_split, mu=3.0))
    sim = Simulator(shipped_db, forward_speed=0.5, ramp_periods=1.0)
    _check_resultants(sim, shipped_db, {"forward_speed": 0.5})
    sf = sim.station_forces()
    assert np.ptp(sf.m["radiation"] - sf.G["radiation"]) == 0.0     # the uniform spread ...
    assert np.any(sf.m["radiation"] - sf.G["radiation"])             # ... is there


def test_hydrostatic_line_load_is_sectional(shipped_db):
    """Pure heave down by dz at rest (no waves): each station's hydrostatic load is
    n rho g (S(d + dz) - S(d)) ~ n rho g Bw dz, its own section's only."""
    sim = SeaSimulator(shipped_db, wave_amplitude=0.0)
    dz = 1e-4
    sim.state = [-dz, 0.0, 0.0, 0.0]
    sf = sim.station_forces()
    hull = sim.hull
    Bw = hull._interp_rows(hull.Bw_levels, hull.d_rest)
    rgn = hull.rho * hull.g * hull.n_hulls
    np.testing.assert_allclose(sf.q["hydrostatic"], rgn * Bw * dz, rtol=2e-2,
                               atol=1e-3 * rgn * Bw.max() * dz)
