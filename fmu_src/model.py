"""Quasi-non-linear time-domain heave-pitch strip model (Fang, Chan & Incecik 1997).

Runs inside the FMU: numpy (and the scipy-based reader) only.  Conventions (DESIGN.md s. 2):
x forward from the centre of gravity, z up; heave positive up; **pitch positive bow down**
(a hull point at x moves vertically by heave - x*pitch); pitch moments positive bow down;
head seas, deep water; incident wave zeta(x, t) = zeta0*cos(theta(t) + k*x) with
theta = omega_e*t while speed and frequency are constant (paper eq. 2); time dependence of the
complex amplitudes exp(-i*omega_e*t): a quantity q(t) = Re[q_hat*exp(-i*theta)].

Equation groups (one function each; the paper's equation numbers in the comments):

* :func:`wave_number`, :func:`encounter_frequency`, :func:`wave_elevation`   (eq. 2)
* :func:`instantaneous_draught`                                              (eq. 3)
* :func:`strip_theory_coefficients`  forward-speed A_jk, B_jk + transom terms (eqs. 6-13)
* :func:`exciting_force_coefficients` Froude-Krylov + diffraction             (eqs. 14-20)
* :func:`horizontal_froude_krylov_moment` pitch moment of the horizontal FK force (beyond eq. 16)
* :func:`hydrostatic_coefficients`   linear C_jk at the at-rest draught      (eqs. 21-23)
* :func:`hydrostatic_force_terms`    exact small-angle buoyancy integral     (eqs. 21-23)
* :func:`ramp_factor`                                                          (eq. 27)
* :class:`HullModel`                 at-rest draught, sectional lookup tables prepared once per
  (encounter frequency, wave number) and the vectorised per-stage lookup
* :class:`Simulator`                 the one simulator (fmu_src.simulator_base.StripSimulator:
  RK4, exact sub-stepping, paper s. 2.5) with the frequency radiation strategy
  (fmu_src.radiation_frequency: its stage, eq. 25)

docs/time_domain.md documents the equations as implemented, the sign derivations and choices.
"""
from __future__ import annotations

import json
import math

import numpy as np

from .database import SectionDatabase, load_database
from .physical_range import SimulationError, physical_range_of
from .validity import ValidityMonitor
from .viscous_damping import ViscousDamping
from .simulator_base import OUTPUT_NAMES, StripSimulator, _strategy_signature  # noqa: F401
from .simulator_parameters import MODES, checked_forms, checked_motion_parameters
from .station_forces import StationForces, strip_station_forces
from .section_densities import (diffraction, froude_krylov, hydrostatic, hydrostatic_linear,
                                radiation, radiation_split_inertia, wave_factor)
# the equation groups and the tables, one module per concern (issue 19), re-exported here: the
# names other code imports from fmu_src.model stay importable from it
from .kinematics import (encounter_frequency, instantaneous_draught, ramp_factor,  # noqa: F401
                         wave_elevation, wave_number)
from .strip_theory import radiation_inertia_split, strip_theory_coefficients  # noqa: F401
from .exciting_forces import (FROUDE_KRYLOV_FORMS, exciting_force_coefficients,  # noqa: F401
                              horizontal_froude_krylov_moment)
from .hydrostatics import hydrostatic_coefficients, hydrostatic_force_terms  # noqa: F401
from .ranges import (_check_choice, _check_finite, _fmt, checked_amplitude,  # noqa: F401
                     checked_factor, checked_ramp_periods, checked_step_fraction,
                     forward_speed_range, wave_frequency_range)
from .hull_tables import (COLUMNS, INTEGRAL_KEYS, STATIC_COLUMNS, WAVE_COLUMNS,  # noqa: F401
                          WEIGHT_ROWS, Y_NAMES, HullModel, LinearSystem, PreparedTables,
                          _axis_weights, _COL, _Q, fractional_rows, integration_weights, lookup,
                          output_operator, weight_rows)

__all__ = [
    "MODES", "OUTPUT_NAMES", "SimulationError",
    "wave_number", "encounter_frequency", "wave_elevation", "instantaneous_draught",
    "ramp_factor", "strip_theory_coefficients", "exciting_force_coefficients",
    "horizontal_froude_krylov_moment",
    "hydrostatic_coefficients", "hydrostatic_force_terms", "wave_frequency_range",
    "forward_speed_range", "HullModel", "PreparedTables", "LinearSystem", "Simulator",
]

from .radiation_frequency import RADIATION_FORMS, STATE_VERSION, FrequencyRadiation  # noqa: F401


class Simulator(StripSimulator):
    """Time-domain heave-pitch simulation of the hull of a database in regular head waves.

    Parameters
    ----------
    db : SectionDatabase or path
    wave_amplitude : float, m (>= 0)
    wave_frequency : float, rad/s, absolute (earth-frame) circular frequency w0
    forward_speed : float, m/s (>= 0, head seas)
    mode : "linear" (coefficients at the at-rest draught) or "quasi_nonlinear" (the paper's)
    ramp_periods : float, N of eq. (27) in encounter periods (0 = no ramp)
    sinkage : float, m, mean running sinkage, positive DOWN (deeper)
    trim : float, rad, mean running trim, positive BOW DOWN (as pitch)
    max_step_fraction : float, internal RK4 step <= this fraction of the encounter period
    start_from_linear : bool, start from the linear frequency-domain solution (no ramp)
    point_x : float, m, x (from the CG, forward +) of the user point of the point_* outputs
    validity : "warn" | "error" | "ignore", what a step that leaves the model's validity range
        does (fmu_src/validity.py): warn once per episode through ``on_validity_warning(message)``
        (default: a ModelValidityWarning), raise ModelValidityError without taking the step, or
        nothing
    froude_krylov_form : "complete" (default: with the pitch moment of the horizontal
        Froude-Krylov force) or "paper" (eq. 16 as written)
    viscous_damping : "off" (default, the paper) or "on": cross-flow drag per section
        (fmu_src.viscous_damping; quadratic in quasi_nonlinear mode, Lorentz in linear mode)
    viscous_damping_factor : float >= 0, factor on the drag coefficients
    hull_interaction : "full" (default, the paper's twin sections), "none" (isolated
        demi-hulls) or "speed_dependent" (fmu_src.hull_interaction)
    excitation_form : "paper" (default, eqs. 18-20) or a documented variant of the
        forward-speed diffraction force (fmu_src.excitation)
    radiation_speed_terms : "stf" (default, eqs. 6-13) or "gerritsma_beukelman"
        (fmu_src.radiation_speed)
    load_x : float, m, x (from the CG, forward +) of the cut of the load outputs, in the
        station range; None (default): the station nearest the centre of flotation
        (fmu_src.time_domain_loads)
    loads : bool, compute the load outputs (default); False: they are 0 (the step without
        their cost, benchmarks/bench_loads_step.py)

    Heave/pitch are the motions about the running attitude; pitch positive bow down.
    radiation_model "frequency" (fmu_src.simulator.make_simulator builds either model).

    A thin subclass of the one simulator :class:`fmu_src.simulator_base.StripSimulator` whose
    ``__init__`` picks the radiation strategy
    :class:`fmu_src.radiation_frequency.FrequencyRadiation` (its code: stage, tables, phase,
    its part of the state, diagnostics: ``sim.radiation.linear_system``,
    ``sim.radiation.coefficients()``; ``sim.growth_rate`` is the simulator's property).
    """

    radiation_model = "frequency"

    def __init__(self, *args, **kwargs):
        super().__init__(FrequencyRadiation, *args, **kwargs)

    # the arguments, their order and defaults are the strategy's (written once, there)
    __init__.__signature__ = _strategy_signature(FrequencyRadiation)
