"""FMI 2.0 co-simulation slave of the catamaran heave-pitch model (DESIGN.md section 7).

This module is the pythonfmu slave of the FMU ``CatamaranMotions`` (built by ``build.py`` at the
repository root).  It ships in the FMU as ``resources/fmu_src/catamaran_slave.py`` with the rest of
the ``fmu_src`` package and the hull's sectional database (``resources/database.nc``); the FMU's
entry script is the thin ``fmu_src/catamaran_fmu_script.py`` (``resources/catamaran_motions_fmu.py``),
which imports the class from here once: pythonfmu re-executes the entry script at every
instantiation and would otherwise leak a new class each time (issue 8, D9).

One table (``VARIABLES``) gives every FMU variable: it registers the variables with pythonfmu and
is used by the build to rewrite the modelDescription (units, ranges, ModelStructure).  The FMU
variable names are the keys of :meth:`fmu_src.simulator_base.StripSimulator.outputs` (outputs)
and the keyword arguments of :func:`fmu_src.simulator.make_simulator` (parameters): the slave
drives either radiation model through that one interface.

Conventions: x forward from the centre of gravity, z up; heave positive up; pitch positive BOW
DOWN, so a hull point at x moves vertically by heave - x*pitch; incident wave
zeta(x, t) = zeta0 cos(w_e t + k x), t counted from the start time of the experiment.

Design choices (docs/fmu.md):

* ``forward_speed`` is a continuous *input* with a start value: leave it unconnected for a
  constant speed (set its start value like a parameter), or let the host drive it.  It is held
  over a communication step; when it changes, the speed-dependent coefficients are re-evaluated
  (quasi-steady) and the wave phase stays continuous.
* ``heave_force_external`` / ``pitch_moment_external`` are inputs held over a communication step.
* Outputs are updated in ``fmi2DoStep`` only (no direct feed-through, no algebraic loops).
"""
from __future__ import annotations

import math
from pathlib import Path

from fmu_src.database import load_database
from fmu_src.fit_resource import FIT_RESOURCE, load_fit_resource
from fmu_src.fmi_slave import FmuVariable, GuardedSlave, ModelError
from fmu_src.memory_speed import MEMORY_SPEED_TERMS, MEMORY_SPEED_TERMS_DEFAULT
from fmu_src.sea_state import SEA_STATES
from fmu_src.physical_range import parameter_problem
from fmu_src.validity import PITCH_LIMIT, VALIDITY_MODES
from fmu_src.exciting_forces import FROUDE_KRYLOV_FORMS
from fmu_src.model import MODES
from fmu_src.ranges import forward_speed_range, wave_frequency_range
from fmu_src.simulator import RADIATION_MODELS, configuration_problem, make_simulator
from fmu_src.excitation import EXCITATION_FORMS
from fmu_src.radiation_speed import RADIATION_SPEED_TERMS
from fmu_src.hull_interaction import HULL_INTERACTION
from fmu_src.viscous_damping import VISCOUS_DAMPING
from fmu_src.hull_tables import HullModel
from fmu_src.time_domain_loads import (LOAD_OUTPUTS, WET_DECK_OUTPUTS, default_load_x,
                                       wet_deck_height)

#: file name of the sectional database inside the FMU's resources folder (the memory fit
#: computed at build time: fmu_src.fit_resource.FIT_RESOURCE next to it)
DATABASE_RESOURCE = "database.nc"

PITCH_CONVENTION = ("positive BOW DOWN; a hull point at x (m forward of the centre of gravity) "
                    "moves vertically by heave - x*pitch")


def _par(name, variability, description, **kw):
    return FmuVariable(name, "parameter", variability, description, **kw)


def _out(name, description, unit, **kw):
    return FmuVariable(name, "output", "continuous", description, unit=unit, depends_on=(), **kw)


def _bow_point_outputs(prefix, where):
    return (
        _out(f"{prefix}_vertical_displacement",
             f"Vertical displacement of {where}, positive up: heave - x*pitch", "m"),
        _out(f"{prefix}_vertical_velocity",
             f"Vertical velocity of {where}, positive up: heave_velocity - x*pitch_velocity",
             "m/s"),
        _out(f"{prefix}_vertical_acceleration",
             f"Vertical acceleration of {where}, positive up: heave_acceleration - "
             f"x*pitch_acceleration", "m/s2"),
        _out(f"{prefix}_relative_motion",
             f"Relative motion at {where}: incident wave elevation there minus the vertical "
             f"displacement (positive = water above the at-rest waterline mark; large values "
             f"mean immersion, negative emergence)", "m"),
    )


_LOAD_NOTE = (": the hydrodynamic, hydrostatic and viscous forces, weight and inertia of the "
              "part forward of the cut (the external force is a point load at the centre of "
              "gravity)")

_FORCE_PARTS = (
    ("froude_krylov", "Froude-Krylov (incident-wave pressure) part"),
    ("diffraction", "diffraction part"),
    ("radiation", "radiation part (added mass, damping and forward-speed terms)"),
    ("hydrostatic", "hydrostatic restoring part about the at-rest equilibrium"),
    ("viscous", "viscous cross-flow drag part (0 unless viscous_damping = 'on')"),
)

#: The single table of the FMU interface.
VARIABLES = (
    # ----------------------------------------------------------------- parameters
    _par("wave_amplitude", "tunable",
         "Amplitude zeta0 of the regular head wave (may be changed during the simulation)",
         unit="m", start=0.03, min=0.0),
    _par("wave_frequency", "tunable",
         "Absolute (earth-frame) circular frequency w0 of the regular head wave; the allowed "
         "range follows from the database axes and forward_speed (the log names it)",
         unit="rad/s", start=5.0, min=0.0, min_exclusive=True),
    _par("mode", "fixed",
         "Hydrodynamic model: 'linear' (coefficients at the at-rest draught) or "
         "'quasi_nonlinear' (coefficients and forces at the instantaneous draught, Fang, Chan & "
         "Incecik 1997)", type="String", start="quasi_nonlinear", choices=MODES),
    _par("froude_krylov_form", "fixed",
         "Froude-Krylov pitch moment: 'complete' (default: eq. 16 plus the moment of the "
         "horizontal Froude-Krylov force, consistent with the rho g V (z_b - z_G) of C55, so "
         "pitch follows the wave slope in long waves) or 'paper' (eq. 16 of Fang, Chan & "
         "Incecik as written)", type="String", start="complete", choices=FROUDE_KRYLOV_FORMS),
    _par("hull_interaction", "fixed",
         "Hydrodynamic interaction between the demi-hulls: 'full' (default: twin-section 2D "
         "coefficients, the paper's), 'none' (two isolated demi-hulls) or 'speed_dependent' "
         "(per station, interaction only where the wave radiated by the other demi-hull has had "
         "time to cross the gap since the bow passed, at the group velocity g/(2 w_e); blended "
         "smoothly; equals 'full' at zero speed)", type="String", start="full",
         choices=HULL_INTERACTION),
    _par("excitation_form", "fixed",
         "Forward-speed diffraction force: 'paper' (default: eqs. 18-20, Salvesen-Tuck-Faltinsen "
         "with the speed and end terms) or a documented variant: 'wave_frequency' (the "
         "x-variation of the sectional potential neglected: pressure with w0), 'no_speed_terms' "
         "(the speed terms dropped), 'zero_speed' (the 2D diffraction at w0, no speed terms), "
         "'relative_motion' (Gerritsma-Beukelman relative-motion force: a33, b33 - U da33/dx "
         "at w_e on the Smith-corrected wave's orbital motion at w0)",
         type="String", start="paper", choices=EXCITATION_FORMS),
    _par("radiation_speed_terms", "fixed",
         "Forward-speed terms of the radiation coefficients: 'stf' (default: eqs. 6-13, "
         "Salvesen-Tuck-Faltinsen with end terms) or 'gerritsma_beukelman' (modified strip "
         "theory: relative-motion momentum, no Timman-Newman U/w_e^2 terms; not with "
         "radiation_model = 'memory', which has no causal time-domain form of it)",
         type="String", start="stf", choices=RADIATION_SPEED_TERMS),
    _par("viscous_damping", "fixed",
         "Viscous cross-flow damping per section (beyond the paper, whose part II has none): "
         "'off' (default) or 'on' (quadratic drag on the relative vertical velocity, C_D of a "
         "rounded rectangle after DNV-RP-C205 / Hoerner from each section's beam, draught and "
         "bilge radius; Lorentz-linearised at wave_amplitude in linear mode; with "
         "radiation_model = 'memory' quadratic in both modes, on the summed wave's velocity)",
         type="String", start="off", choices=VISCOUS_DAMPING),
    _par("viscous_damping_factor", "fixed",
         "Factor on the sectional cross-flow drag coefficients (with viscous_damping = 'on')",
         unit="1", start=1.0, min=0.0),
    _par("ramp_periods", "fixed",
         "Duration of the start-up ramp of the wave (1 - cos)/2, in encounter periods (0 = none)",
         unit="1", start=5.0, min=0.0),
    _par("sinkage", "fixed", "Mean running sinkage at the centre of gravity, positive DOWN "
         "(deeper)", unit="m", start=0.0),
    _par("trim", "fixed", "Mean running trim, positive BOW DOWN (as pitch)", unit="rad",
         display_unit="deg", start=0.0),
    _par("max_step_fraction", "fixed",
         "Largest internal RK4 step as a fraction of a period: radiation_model 'frequency' of "
         "the encounter period, 'memory' of 2 pi / max(the highest encounter frequency whose "
         "exciting force matters, the heave and pitch natural frequencies) (each communication "
         "step is split into equal sub-steps no longer than this). The start 0.04 keeps heave "
         "and pitch within 0.1 % of their sigma of a 4x finer step in both models "
         "(docs/time_domain.md 13.5); the lower bound keeps a step affordable",
         unit="1", start=0.04, min=1e-4, max=0.5),
    _par("start_from_linear", "fixed",
         "Start from the linear frequency-domain steady state instead of rest (no ramp)",
         type="Boolean", start=False),
    _par("validity", "fixed",
         "What to do when the motion leaves the validity range of the model (sections above the "
         "database, deck or wet-deck reached, wave steeper than breaking H/lambda > 1/7 "
         "(irregular seas: Hs/lambda_p > 1/15), "
         f"|pitch| > {math.degrees(PITCH_LIMIT):g} deg; docs/fmu.md): 'warn' logs one warning "
         "per episode and returns fmi2Warning from that fmi2DoStep, 'error' returns fmi2Error "
         "and rolls the step back, 'ignore' does neither", type="String", start="warn",
         choices=VALIDITY_MODES),
    _par("point_x", "fixed",
         "Longitudinal position of the user point of the point_* outputs, m forward of the "
         "centre of gravity", unit="m", start=0.0),
    # irregular seas and memory radiation (docs/time_domain.md "Irregular seas")
    _par("sea_state", "fixed",
         "Sea: 'regular' (the wave_amplitude/wave_frequency wave), 'jonswap' (significant_wave_"
         "height, peak_period, peak_enhancement), 'pierson_moskowitz' (ITTC, gamma = 1) or "
         "'table' (components from the text file wave_table); irregular seas need "
         "radiation_model = 'memory'", type="String", start="regular", choices=SEA_STATES),
    _par("significant_wave_height", "fixed", "Significant wave height Hs = 4 sqrt(m0) of the "
         "spectrum (jonswap, pierson_moskowitz)", unit="m", start=0.05, min=0.0),
    _par("peak_period", "fixed", "Peak period Tp = 2 pi / omega_p of the spectrum (absolute "
         "frequency)", unit="s", start=1.5, min=0.0, min_exclusive=True),
    _par("peak_enhancement", "fixed", "JONSWAP peak enhancement factor gamma", unit="1",
         start=3.3, min=1.0, max=20.0),
    _par("wave_seed", "fixed", "Seed of the random component phases (the frequencies and "
         "amplitudes follow from the spectrum): the same seed gives the same sea",
         type="Integer", start=1, min=0),
    _par("wave_components", "fixed", "Number of wave components of the spectrum",
         type="Integer", start=150, min=1, max=5000),
    _par("wave_table", "fixed", "Path of a text file of wave components 'frequency[rad/s] "
         "amplitude[m] phase[rad]' per line (sea_state = 'table')", type="String", start=""),
    _par("radiation_model", "fixed",
         "Radiation force: 'frequency' (coefficients at the encounter frequency of the regular "
         "wave, the paper's) or 'memory' (infinite-frequency added mass and retardation kernels "
         "fitted to the database, Cummins form with the forward-speed terms)", type="String",
         start="frequency", choices=RADIATION_MODELS),
    _par("memory_speed_terms", "fixed",
         "Forward-speed form of the memory radiation model (radiation_model = 'memory' only; "
         "docs/time_domain.md 13.2): 'stf' (default: the whole Salvesen-Tuck-Faltinsen "
         "operator with memory, eqs. 6-13 of the fitted coefficients, the paper's physics; "
         "statically unstable in pitch where C55 - U^2 int a(0) dx <= 0, about Fn 0.56 on the "
         "example, refused there with fmi2Error), 'convected' (the memory driven by the "
         "zero-speed velocity, the U xi5 momentum with a_inf, the memory momentum convected: "
         "stable at every speed, RAO up to 30-55 % of the peak from eqs. 6-13 at Fn 0.226-0.677) "
         "or 'infinite_frequency' (every speed term with a_inf, zero-speed memory: Fonseca & "
         "Guedes Soares 1998); all equal at zero speed", type="String",
         start=MEMORY_SPEED_TERMS_DEFAULT, choices=MEMORY_SPEED_TERMS),
    FmuVariable("x_bow", "calculatedParameter", "fixed",
                "Longitudinal position of the bow (foremost database station), m forward of the "
                "centre of gravity: the x of the bow_* outputs", unit="m"),
    # ----------------------------------------------------------------- inputs
    FmuVariable("forward_speed", "input", "continuous",
                "Forward speed U in head seas, held over a communication step.  Unconnected it "
                "keeps its start value (a constant speed); a change re-evaluates the "
                "speed-dependent coefficients (quasi-steady).  Allowed: 0 to the database's "
                "max_froude_number*sqrt(g L) and the encounter frequency inside the database",
                unit="m/s", display_unit="kn", start=0.0, min=0.0),
    FmuVariable("heave_force_external", "input", "continuous",
                "External heave force on the hull (foils, interceptors, moorings, other FMUs), "
                "positive up, held over a communication step", unit="N", start=0.0),
    FmuVariable("pitch_moment_external", "input", "continuous",
                "External pitch moment about the centre of gravity, positive BOW DOWN, held over "
                "a communication step", unit="N.m", start=0.0),
    # ----------------------------------------------------------------- outputs
    _out("heave", "Heave of the centre of gravity, positive up", "m"),
    _out("pitch", "Pitch angle, " + PITCH_CONVENTION, "rad", display_unit="deg"),
    _out("heave_velocity", "Heave velocity, positive up", "m/s"),
    _out("pitch_velocity", "Pitch velocity (rate), positive bow down", "rad/s",
         display_unit="deg/s"),
    _out("heave_acceleration", "Heave acceleration, positive up", "m/s2"),
    _out("pitch_acceleration", "Pitch acceleration, positive bow down", "rad/s2",
         display_unit="deg/s2"),
    _out("wave_elevation_cg", "Incident wave elevation (ramped) at the centre of gravity, "
         "positive up", "m"),
    *_bow_point_outputs("bow", "the bow (x = x_bow)"),
    *_bow_point_outputs("point", "the user point (x = point_x)"),
    _out("point_wave_elevation", "Incident wave elevation (ramped) at x = point_x", "m"),
    _out("encounter_frequency", "Encounter frequency w_e = w0 + w0^2 U / g (head seas)",
         "rad/s"),
    _out("wavenumber", "Wave number k = w0^2 / g (deep water)", "rad/m"),
    _out("ramp", "Start-up ramp factor of the wave, 0 to 1", "1"),
    *(_out(f"heave_force_{part}", f"Heave force on the hull, {text}, positive up", "N")
      for part, text in _FORCE_PARTS),
    *(_out(f"pitch_moment_{part}", f"Pitch moment about the centre of gravity, {text}, "
           f"positive bow down", "N.m") for part, text in _FORCE_PARTS),
    _out("dropped_wave_energy_fraction", "Fraction of the sea's energy in components outside "
         "the database's frequency range at the forward speed: carried by the waves, left out "
         "of the exciting forces (0 for regular and table seas)", "1"),
    FmuVariable("clamped_sections", "output", "discrete",
                "Number of sections whose instantaneous draught lies outside the database's "
                "draught range (values clamped: the motion exceeds the database)",
                type="Integer", depends_on=()),
    FmuVariable("clamped_sections_static", "output", "discrete",
                "Number of sections whose calm-water draught at the current heave/pitch lies "
                "outside the database's draught range (hydrostatics clamped)",
                type="Integer", depends_on=()),
    # ----------------------------------------------------------------- loads (issue 20)
    # appended: the value references above do not move; docs/loads.md, fmu_src/time_domain_loads.py
    _par("load_x", "fixed",
         "Longitudinal position of the cut where the vertical shear force and bending moment "
         "are given, m forward of the centre of gravity, inside the database's stations (stern "
         "to bow); start: the station nearest the longitudinal centre of flotation at the "
         "static equilibrium", unit="m", start=0.0),
    _out("vertical_shear_force", "Vertical shear force at x = load_x, total (still water + "
         "wave-induced), whole craft, IACS UR S11 sign: positive when the net load on the part "
         "aft of the cut is downward (= the net upward load on the part forward of it, inertia "
         "included)" + _LOAD_NOTE, "N"),
    _out("vertical_bending_moment", "Vertical bending moment at x = load_x, total (still "
         "water + wave-induced), whole craft, about the height of the centre of gravity, "
         "positive in HOGGING (deck in tension), IACS UR S11" + _LOAD_NOTE, "N.m"),
    _out("still_water_shear_force", "Still-water part of vertical_shear_force: calm water at "
         "the running sinkage/trim (rest buoyancy minus weight, plus the steady force that "
         "holds a running attitude, distributed like the buoyancy), the same at every speed",
         "N"),
    _out("still_water_bending_moment", "Still-water part of vertical_bending_moment (hogging "
         "positive): calm water at the running sinkage/trim, the same at every speed", "N.m"),
    _out("wave_induced_shear_force", "Wave-induced part of vertical_shear_force: total minus "
         "still water (waves, motions, inertia and the external force at the centre of "
         "gravity)", "N"),
    _out("wave_induced_bending_moment", "Wave-induced part of vertical_bending_moment "
         "(hogging positive): total minus still water", "N.m"),
    _out("wet_deck_clearance_bow", "Wet-deck clearance at the bow (x = x_bow): height of the "
         "cross-deck underside (wetdeck_height) above the incident (ramped) wave surface there, "
         "with the hull's motion: wetdeck_height - local instantaneous draught (eq. 3); "
         "negative = the water is above the wet-deck.  Only for hulls with a wet-deck", "m"),
    _out("wet_deck_clearance_point", "Wet-deck clearance at the user point (x = point_x): "
         "wetdeck_height - local instantaneous draught (eq. 3) there; negative = the water is "
         "above the wet-deck.  Only for hulls with a wet-deck", "m"),
    _par("loads", "fixed",
         "Compute the six load outputs (vertical_shear_force ... wave_induced_bending_moment) "
         "at every communication step (default); false: they stay 0 and the step costs what "
         "it did before the loads (about half at the default 0.01 s step of the frequency "
         "model: docs/fmu.md, Performance)", type="Boolean", start=True),
)

#: the load variables (absent from an FMU whose database has no weight curve) and the wet-deck
#: outputs (absent for a hull without a wet-deck): fmu_src.time_domain_loads
LOAD_VARIABLES = ("load_x", "loads") + LOAD_OUTPUTS[:6]


def hull_variables(db):
    """VARIABLES for the FMU of database ``db`` (the build and every instance use this one
    table): ``load_x`` with its start at the station nearest the centre of flotation and its
    range [stern, bow] (fmu_src.time_domain_loads.default_load_x); without a weight curve
    (``mass_per_length``) no load variables, without a wet-deck no wet_deck_clearance_*
    outputs.  The dropped variables follow every other but ``loads`` (the last), so the value
    references of the others do not move (``loads``'s moves with the wet-deck outputs)."""
    from dataclasses import replace  # noqa: PLC0415
    drop = set()
    if db.mass_per_length is None:
        drop.update(LOAD_VARIABLES)
    if wet_deck_height(db) is None:
        drop.update(WET_DECK_OUTPUTS)
    out = []
    for v in VARIABLES:
        if v.name in drop:
            continue
        if v.name == "load_x":
            x = db.x
            v = replace(v, start=default_load_x(HullModel(db)), min=float(x[0]),
                        max=float(x[-1]))
        out.append(v)
    return tuple(out)

#: the FMU parameters that are make_simulator's arguments (fmu_src.simulator)
SIMULATOR_PARAMETERS = (
    "radiation_model", "sea_state", "wave_amplitude", "wave_frequency", "significant_wave_height",
    "peak_period", "peak_enhancement", "wave_seed", "wave_components", "wave_table",
    "forward_speed", "mode", "ramp_periods", "sinkage", "trim", "max_step_fraction", "point_x",
    "froude_krylov_form", "validity", "viscous_damping", "viscous_damping_factor",
    "hull_interaction", "excitation_form", "radiation_speed_terms", "memory_speed_terms")

#: FMU output name -> Simulator.outputs() key (identical by design): the Real outputs every FMU
#: has (the wet-deck outputs, which only an FMU of a hull with a wet-deck has, apart:
#: WET_DECK_OUTPUTS, hull_variables)
REAL_OUTPUTS = tuple(v.name for v in VARIABLES if v.causality == "output" and v.type == "Real"
                     and v.name not in WET_DECK_OUTPUTS)
INTEGER_OUTPUTS = tuple(v.name for v in VARIABLES
                        if v.causality == "output" and v.type == "Integer")


class CatamaranMotions(GuardedSlave):
    """Heave and pitch of a catamaran in regular head waves (quasi-non-linear strip theory)."""

    VARIABLES = VARIABLES
    DEFAULT_EXPERIMENT = {"startTime": 0.0, "stopTime": 20.0, "stepSize": 0.01}
    #: largest communication step accepted [s]; larger -> fmi2Error (the "huge step" check)
    MAX_COMMUNICATION_STEP = 60.0
    MODEL_STATE_IS_FRESH = True      # Simulator.get_state() builds new containers every call
    author = "catamaran-motions project"
    description = ("Heave and pitch of a catamaran (or monohull) in regular or irregular head "
                   "seas: quasi-non-linear time-domain strip theory (Fang, Chan & Incecik 1997) "
                   "on a sectional hydrodynamic database. Pitch " + PITCH_CONVENTION + ".")
    version = "0.1.0"

    def __init__(self, **kwargs):
        # the variable table of this FMU's database (hull_variables: load_x's start and range,
        # the load / wet-deck variables the hull has), at the build (pythonfmu instantiates the
        # slave with the staged resources) as at every instantiation; without a readable
        # database the full table, and model_setup reports the problem
        self._preloaded_db = None
        resources = kwargs.get("resources")
        if resources:
            try:
                self._preloaded_db = load_database(Path(resources) / DATABASE_RESOURCE)
                self.VARIABLES = hull_variables(self._preloaded_db)
                type(self)._state_variables = self.VARIABLES    # the stored states' check
            except Exception:  # noqa: BLE001  (reported by model_setup, at fmi2Instantiate)
                self._preloaded_db = None
        super().__init__(**kwargs)

    # ------------------------------------------------------------------ hooks
    def model_setup(self):
        self.sim = None
        self._validity_messages = []     # new validity episodes of the step (Simulator hook)
        self.db = None
        self.x_bow = 0.0
        self._fit_message = None
        if not self.resources:
            raise ModelError("no resources folder: the FMU's database cannot be found")
        path = Path(self.resources) / DATABASE_RESOURCE
        self.db = self._preloaded_db or load_database(path)
        self._preloaded_db = None
        self.x_bow = float(self.db.x[-1])
        # the memory fit computed at build time (fmu_src/fit_resource.py); a missing or stale
        # one (key: the database's content hash, the fit's version) is refitted at load; the
        # message is logged at the initialisation (not here: the host's logger may be NULL)
        _, self._fit_message = load_fit_resource(Path(self.resources) / FIT_RESOURCE, self.db)

    def _speed_message(self, U, w0):
        """None if (forward_speed, wave_frequency) are inside the database, else a message
        naming the variable and the allowed range."""
        db = self.db
        _, uhi = forward_speed_range(db)
        if not 0.0 <= U <= uhi * (1.0 + 1e-12):
            return (f"forward_speed = {U!r} m/s is outside the allowed range [0, {uhi:.6g}] m/s "
                    f"(Froude number 0 to the database's max_froude_number = "
                    f"{db.max_froude_number:.6g})")
        lo, hi = wave_frequency_range(db, U)
        if lo > hi:
            return (f"wave_frequency = {w0!r} rad/s: no wave frequency lies inside the database "
                    f"at forward_speed = {U!r} m/s; lower forward_speed")
        if not lo * (1.0 - 1e-12) <= w0 <= hi * (1.0 + 1e-12):
            lo0, hi0 = wave_frequency_range(db, 0.0)
            hint = ""
            if lo0 * (1.0 - 1e-12) <= w0 <= hi0 * (1.0 + 1e-12):   # (w0 > 0: k finite)
                _, u_w = forward_speed_range(db, w0)
                if u_w >= 0.0:
                    hint = (f"; at wave_frequency = {w0!r} rad/s forward_speed must be <= "
                            f"{u_w:.6g} m/s")
            return (f"wave_frequency = {w0!r} rad/s is outside the allowed range "
                    f"[{lo:.6g}, {hi:.6g}] rad/s at forward_speed = {U!r} m/s (the encounter "
                    f"frequency and the wave number must lie inside the database axes){hint}")
        return None

    def model_check_parameters(self):
        if self.db is None:
            return [f"the database resources/{DATABASE_RESOURCE} could not be loaded "
                    f"(see the instantiation log)"]
        problem = configuration_problem(self.radiation_model, self.sea_state,
                                        self.radiation_speed_terms, self.memory_speed_terms)
        if problem:
            return [problem]
        if self.sea_state != "regular":
            _, uhi = forward_speed_range(self.db)
            U = float(self.forward_speed)
            if not 0.0 <= U <= uhi * (1.0 + 1e-12):
                return [f"forward_speed = {U!r} m/s is outside the allowed range "
                        f"[0, {uhi:.6g}] m/s"]
            return []
        msg = self._speed_message(float(self.forward_speed), float(self.wave_frequency))
        return [msg] if msg else []

    def model_check_value(self, name, value):
        """The wave parameters' physical range (fmu_src/physical_range.py), where they are set."""
        return None if self.db is None else parameter_problem(self.db, name, value)

    def model_check_input(self, name, value):
        if name == "forward_speed" and self.sea_state != "regular":
            return None          # checked against every wave component by the simulator
        if name == "forward_speed":
            return self._speed_message(float(value), float(self.wave_frequency))
        return None

    def model_initialize(self):
        if self._fit_message and self.radiation_model == "memory":
            self.log(self._fit_message)
            self._fit_message = None
        try:
            self.sim = make_simulator(
                self.db, **{name: getattr(self, name) for name in SIMULATOR_PARAMETERS},
                start_from_linear=bool(self.start_from_linear),
                # the load parameters (absent from an FMU without a weight curve)
                load_x=getattr(self, "load_x", None), loads=bool(getattr(self, "loads", True)),
                on_validity_warning=self._validity_messages.append)
        except ValueError as exc:
            if self.radiation_model != "memory":
                raise              # "ValueError: ..." as the native FMU reports it
            raise ModelError(str(exc)) from None     # a sea's error (both FMUs: "ModelError")
        self._check_static_stiffness()
        dropped = self.sim.dropped_energy_fraction
        if dropped > 0.01:
            self.warn(f"sea_state = {self.sea_state!r}: {100 * dropped:.2f} % of the "
                      f"spectrum's energy lies outside the database range: the waves carry "
                      f"it, the exciting forces leave it out (output "
                      f"dropped_wave_energy_fraction)")
        self.sim.set_external_force(self.heave_force_external, self.pitch_moment_external)
        self._copy_outputs()

    def model_parameters_changed(self, names):
        sim = self.sim
        if sim is None:
            return
        sim.set_wave(amplitude=self.wave_amplitude, frequency=self.wave_frequency)

    def model_step(self, t, dt):
        sim = self.sim
        self._validity_messages.clear()
        if self.forward_speed != sim.forward_speed:
            sim.set_forward_speed(self.forward_speed)
            self._check_static_stiffness()       # refused: the step is rolled back
        sim.set_external_force(self.heave_force_external, self.pitch_moment_external)
        sim.step(dt)
        self._copy_outputs()
        if self._validity_messages:      # validity = 'warn': fmi2Warning from this doStep
            for message in self._validity_messages:
                self.warn(message)
            self._validity_messages.clear()

    def model_get_state(self):
        return {} if self.sim is None else self.sim.get_state()

    @classmethod
    def model_state_time(cls, model_state):
        """Simulator / SeaSimulator time (from the start time) in a stored model state."""
        return model_state["time"] if model_state else None

    def model_set_state(self, state):
        if state and self.sim is not None:
            self.sim.set_state(state)
            self._check_static_stiffness()       # a restored speed as a set one (issue 17)

    # ------------------------------------------------------------------ helpers
    def _check_static_stiffness(self):
        """Refuse a speed where the memory model's static pitch stiffness is <= 0
        (fmu_src.memory_speed.static_stiffness_problem; the frequency model refuses none)."""
        problem = self.sim.static_stiffness_problem()
        if problem:
            raise ModelError(problem)

    def _copy_outputs(self):
        out = self.sim.outputs()
        d = self.__dict__
        for name in self._real_output_attrs:      # this FMU's (hull_variables)
            d[name] = out[name]
        for name in INTEGER_OUTPUTS:
            value = out[name]
            d[name] = int(value) if math.isfinite(value) else -1
