"""The one entry point (fmu_src.simulator.make_simulator): either radiation model from one set
of parameters, the refusals of a combination named in one message (the FMU's), and the common
interface of SimulatorBase that the FMU slave drives without looking at the class."""
import numpy as np
import pytest

from fmu_src.model import Simulator
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.simulator import configuration_problem, make_simulator
from fmu_src.simulator_base import OUTPUT_NAMES, SimulatorBase

SEA = dict(significant_wave_height=0.05, peak_period=1.4, peak_enhancement=3.3, wave_seed=1,
           wave_components=150, wave_table="")


def test_both_models_from_one_parameter_set(shipped_db):
    """The same parameters (the FMU's, sea ones included) give the class of the radiation model,
    and its run equals the class built directly with its own arguments."""
    common = dict(wave_amplitude=0.03, wave_frequency=5.0, forward_speed=1.0, ramp_periods=2.0)
    for model, cls, own in (("frequency", Simulator, dict(start_from_linear=False)),
                            ("memory", SeaSimulator, {})):
        sim = make_simulator(shipped_db, radiation_model=model, sea_state="regular",
                             start_from_linear=False, **common, **SEA)
        assert type(sim) is cls and isinstance(sim, SimulatorBase)
        assert sim.radiation_model == model
        ref = cls(shipped_db, **common, **own)
        for s in (sim, ref):
            s.set_external_force(12.0, -3.0)
            for _ in range(10):
                s.step(0.05)
        assert list(sim.outputs()) == list(OUTPUT_NAMES)
        assert sim.outputs() == ref.outputs()
        assert sim.static_stiffness_problem() is None and sim.dropped_energy_fraction == 0.0


@pytest.mark.parametrize("args, words", [
    (dict(radiation_model="frequency", sea_state="jonswap"),
     ("radiation_model = 'frequency'", "irregular seas need radiation_model = 'memory'")),
    (dict(radiation_model="memory", radiation_speed_terms="gerritsma_beukelman"),
     ("radiation_speed_terms = 'gerritsma_beukelman'", "radiation_model = 'memory'")),
    (dict(radiation_model="frequency", memory_speed_terms="convected"),
     ("memory_speed_terms = 'convected' needs radiation_model = 'memory'",)),
    (dict(radiation_model="cummins"), ("radiation_model = 'cummins' is not one of",)),
])
def test_refused_combinations_are_named(shipped_db, args, words):
    problem = configuration_problem(**args)
    assert problem and all(w in problem for w in words), problem
    with pytest.raises(ValueError) as exc:
        make_simulator(shipped_db, **args)
    assert str(exc.value) == problem


def test_parameters_of_the_other_model_are_refused(shipped_db):
    with pytest.raises(ValueError, match="radiation_form is a parameter of radiation_model = "
                                         "'frequency' only"):
        make_simulator(shipped_db, radiation_model="memory", radiation_form="paper")
    with pytest.raises(ValueError, match="memory_fit is a parameter of radiation_model = "
                                         "'memory' only"):
        make_simulator(shipped_db, radiation_model="frequency", memory_fit="resolved")


def test_memory_model_refuses_a_statically_unstable_speed_through_the_interface(shipped_db):
    """static_stiffness_problem (SimulatorBase: None) is the memory model's refusal at a speed
    where the stf form's static pitch stiffness is <= 0 (Fn 0.68 on this hull)."""
    U = 0.68 * np.sqrt(shipped_db.g * shipped_db.length)
    sim = make_simulator(shipped_db, radiation_model="memory", forward_speed=U,
                         wave_frequency=3.0)
    assert "static pitch stiffness" in sim.static_stiffness_problem()
    freq = make_simulator(shipped_db, radiation_model="frequency", forward_speed=U,
                          wave_frequency=3.0)
    assert freq.static_stiffness_problem() is None


def test_the_strategy_attributes_are_the_strategy_s_not_the_simulator_s(shipped_db):
    """The simulator forwards none of its radiation strategy's attributes (issue 19: no second
    way in): the fit, the sea, the poles, the stage switches are ``sim.radiation.<name>``;
    writing ``sim.radiation.fused_stage`` changes the strategy's stage, and the one shared
    diagnostic ``growth_rate`` is the strategy's own number."""
    mem = make_simulator(shipped_db, radiation_model="memory", wave_frequency=4.0,
                         mode="linear")
    freq = make_simulator(shipped_db, radiation_model="frequency", wave_frequency=4.0,
                          mode="linear")
    for sim, names in ((mem, ("fit", "sea", "_poles", "fused_stage", "_hmax", "we")),
                       (freq, ("_prep", "_lin", "linear_system", "radiation_form", "omega_e"))):
        for name in names:
            assert hasattr(sim.radiation, name), name
            assert not hasattr(sim, name), f"{type(sim).__name__}.{name} is forwarded"
        assert sim.growth_rate == sim.radiation.growth_rate
    mem.radiation.fused_stage = False
    assert "fused_stage" not in vars(mem) and mem.radiation._fast_stage() is None


@pytest.mark.parametrize("model", ["frequency", "memory"])
def test_the_regular_wave_is_the_one_component_of_the_strategy_s_sea(shipped_db, model):
    """Both radiation models hold the regular wave as a sea of one component
    (fmu_src.sea_state, issue 19): set_wave changes that component, sim.wave_amplitude /
    wave_frequency read it, and the elevation output is eq. (2) zeta0 cos(w_e t + k x) at
    constant speed and frequency (w_e = w0 + w0^2 U / g, k = w0^2 / g: computed here, not by
    the simulator), after a change of amplitude and frequency too (the phase continuous)."""
    U, g = 1.0, shipped_db.g
    sim = make_simulator(shipped_db, radiation_model=model, wave_amplitude=0.03,
                         wave_frequency=5.0, forward_speed=U, ramp_periods=0.0)
    sea = sim.radiation.sea
    assert sea.regular and sea.frequency.size == 1
    assert (sim.wave_amplitude, sim.wave_frequency) == (0.03, 5.0)
    for _ in range(40):
        sim.step(0.01)
    t0, w0 = sim.time, 5.0
    we, k = w0 + w0 * w0 * U / g, w0 * w0 / g
    for x in (0.0, 0.4, -0.7):
        assert sim.wave_elevation(x) == pytest.approx(0.03 * np.cos(we * t0 + k * x), abs=1e-14)
    sim.set_wave(amplitude=0.02, frequency=4.0)
    assert (float(sea.amplitude[0]), float(sea.frequency[0])) == (0.02, 4.0)
    assert (sim.wave_amplitude, sim.wave_frequency) == (0.02, 4.0)
    for _ in range(30):
        sim.step(0.01)
    we2, k2 = 4.0 + 16.0 * U / g, 16.0 / g
    theta = we * t0 + we2 * (sim.time - t0)          # continuous through the change
    for x in (0.0, 0.4):
        assert sim.wave_elevation(x) == pytest.approx(0.02 * np.cos(theta + k2 * x), abs=1e-13)
    assert sim.outputs()["wave_elevation_cg"] == pytest.approx(0.02 * np.cos(theta), abs=1e-13)


def test_the_frequency_model_refuses_a_sea_of_more_components_with_the_reason(shipped_db):
    """A sea of more than one component has no frequency-model reading (one_component), with
    the reason configuration_problem gives too (one message, fmu_src.sea_state); an irregular
    sea has no one wave_amplitude."""
    from fmu_src.sea_state import ONE_COMPONENT_REASON, one_component
    mem = make_simulator(shipped_db, radiation_model="memory", sea_state="jonswap",
                         significant_wave_height=0.05, peak_period=1.4, wave_components=20)
    n = mem.radiation.sea.frequency.size
    with pytest.raises(ValueError, match=f"not {n}: {ONE_COMPONENT_REASON}"):
        one_component(mem.radiation.sea)
    assert ONE_COMPONENT_REASON in configuration_problem("frequency", "jonswap")
    with pytest.raises(AttributeError, match="irregular sea"):
        mem.wave_amplitude
    mem.set_wave(amplitude=1.0)                     # nothing for an irregular sea
    assert mem.radiation.sea.amplitude.max() < 0.1


def test_the_hydrostatic_force_is_one_for_both_models_and_tends_to_the_linear_restoring(
        shipped_db):
    """The hydrostatic force of eqs. (21)-(23) (fmu_src.hydrostatic_rows): the frequency
    model's (from its fused lookup of every column) and the memory model's (its rows gathered
    alone) are the same force at the same calm-water state, and for a small displacement it
    tends to the linear restoring -C xi of the frequency-domain system (C from the waterline
    integrals, fmu_src.hydrostatics.hydrostatic_coefficients: a second method)."""
    from fmu_src.hydrostatic_rows import HYDROSTATIC_SLICE, HydrostaticRows
    from fmu_src.hull_tables import lookup
    kw = dict(wave_amplitude=0.0, wave_frequency=4.0, forward_speed=1.0, ramp_periods=0.0)
    freq = make_simulator(shipped_db, radiation_model="frequency", **kw)
    mem = make_simulator(shipped_db, radiation_model="memory", **kw)
    C = freq.hull.linear_system(4.0, 1.0).C
    for xi in ((2e-3, 0.0), (0.0, 3e-3), (-4e-3, -2e-3), (0.02, 0.03)):
        f = []
        for sim in (freq, mem):
            sim.state = [xi[0], xi[1], 0.0, 0.0]
            o = sim.outputs()
            f.append(np.array((o["heave_force_hydrostatic"], o["pitch_moment_hydrostatic"])))
        scale = np.abs(C).max() * max(abs(xi[0]), abs(xi[1]))
        assert np.abs(f[0] - f[1]).max() <= 1e-12 * scale, xi
        lin = -C.dot(xi)
        err = np.abs(f[0] - lin).max() / scale
        assert (err < 0.02) if max(map(abs, xi)) < 5e-3 else (err > 1e-4), (xi, err)
    prep = freq.radiation._prep                         # the rows alone = lookup's columns
    rows = HydrostaticRows(prep, freq.hull.x.size)
    for y3, y5 in ((0.0, 0.0), (0.01, -0.02)):
        want = np.array(lookup(prep, y3, y5, 0.0, 0.0)[HYDROSTATIC_SLICE])
        got = np.array(rows.terms(y3, y5))          # round-off of the sums (h5 ~ 0 at rest)
        assert np.abs(got - want).max() <= 1e-13 * np.abs(want).max(), (got, want)


#: the keys of the states main (97eb7ce) wrote: Simulator.get_state (version 1) and
#: SeaSimulator.get_state (version 2), as their code listed them
MAIN_FREQUENCY_KEYS = {
    "version", "time", "phase", "state", "external_force", "wave_amplitude", "wave_frequency",
    "forward_speed", "mode", "ramp_periods", "sinkage", "trim", "max_step_fraction",
    "start_from_linear", "point_x", "clamp_events", "draught_refinement",
    "draught_interpolation", "radiation_form", "froude_krylov_form", "viscous_damping",
    "hull_interaction", "excitation_form", "radiation_speed_terms", "viscous_damping_factor",
    "ramp_duration", "validity"}
MAIN_MEMORY_KEYS = {
    "version", "kind", "params", "time", "t_ref", "theta_ref", "state", "memory_re",
    "memory_im", "external_force", "ramp_duration", "clamp_events", "validity"}


@pytest.mark.parametrize("model", ["frequency", "memory"])
def test_one_state_layout_and_the_states_main_wrote_still_load(shipped_db, model):
    """get_state: the motion part once, the strategy's part under "radiation"
    (fmu_src.state_layout); a state in the layout main wrote (every key at the top level, as
    listed above) loads into a simulator built with other parameters and continues
    bit-identically with the original; another model's state and an unknown version are
    refused with a message naming them."""
    import json
    kw = dict(wave_amplitude=0.03, wave_frequency=4.5, forward_speed=1.0, ramp_periods=1.0)
    a = make_simulator(shipped_db, radiation_model=model, **kw)
    a.set_external_force(3.0, -1.0)
    for _ in range(30):
        a.step(0.01)
    st = a.get_state()
    assert st["layout"] == 3 and st["radiation_model"] == model
    old = {k: v for k, v in st.items() if k not in ("layout", "radiation_model", "radiation")}
    old.update(st["radiation"])
    old.update({"version": 1} if model == "frequency" else {"version": 2, "kind": "SeaSimulator"})
    assert set(old) == (MAIN_FREQUENCY_KEYS if model == "frequency" else MAIN_MEMORY_KEYS)
    b = make_simulator(shipped_db, radiation_model=model, wave_frequency=3.0)
    b.set_state(json.dumps(old).encode())
    assert b.get_state() == st
    for _ in range(20):
        a.step(0.01)
        b.step(0.01)
    assert np.array_equal(a.state, b.state) and a.outputs() == b.outputs()
    other = make_simulator(shipped_db, radiation_model="memory" if model == "frequency"
                           else "frequency")
    with pytest.raises(ValueError, match=f"radiation_model = '{model}' cannot be restored"):
        other.set_state(st)
    with pytest.raises(ValueError, match="not a simulator state of layout 3.*version 7"):
        b.set_state(dict(old, version=7))
