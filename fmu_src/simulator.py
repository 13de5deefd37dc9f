"""One entry point to the heave-pitch simulator for every radiation model (issue 19).

``radiation_model`` selects how the radiation force is computed:

* ``"frequency"``: the paper's coefficients A(w_e), B(w_e) at the encounter frequency (eqs.
  6-13, both ``radiation_form``s) - one regular wave only, :class:`fmu_src.model.Simulator`;
* ``"memory"``: the Cummins form with memory states (fmu_src.memory_radiation) - a sea of any
  number of components, the regular wave being a sea of one, :class:`fmu_src.sea_simulator.
  SeaSimulator`.

Both are the one simulator :class:`fmu_src.simulator_base.StripSimulator` (state, parameters,
step driver, external force, state bytes, outputs written once) with the radiation strategy
their ``__init__`` picks (fmu_src.radiation_frequency, fmu_src.radiation_memory), so they have
the same interface (step, outputs, get/set/serialize
state, set_forward_speed, set_wave, set_external_force, static_stiffness_problem,
dropped_energy_fraction).  :func:`make_simulator` builds either from one set of parameters and
:func:`configuration_problem` says why a combination is not allowed (one message, used by the
FMU slave and by :func:`make_simulator`).
"""
from __future__ import annotations

from .memory_speed import MEMORY_SPEED_TERMS_DEFAULT
from .model import Simulator
from .sea_options import memory_speed_terms_problem, speed_form_frequency_problem
from .sea_simulator import RADIATION_MODELS, SeaSimulator
from .sea_state import ONE_COMPONENT_REASON

__all__ = ["RADIATION_MODELS", "SIMULATORS", "SEA_PARAMETERS", "make_simulator",
           "configuration_problem"]

#: radiation_model -> simulator class
SIMULATORS = {"frequency": Simulator, "memory": SeaSimulator}
#: the parameters of an irregular sea (unused by a regular wave, so by radiation_model
#: "frequency", which needs sea_state = "regular")
SEA_PARAMETERS = ("significant_wave_height", "peak_period", "peak_enhancement", "wave_seed",
                  "wave_components", "wave_table")
#: parameters of one radiation model only; with the other one they must keep their default
_FREQUENCY_ONLY = ("start_from_linear", "draught_refinement", "draught_interpolation",
                   "radiation_form")
_MEMORY_ONLY = ("memory_fit", "memory_speed_terms")


def configuration_problem(radiation_model, sea_state="regular", radiation_speed_terms="stf",
                          memory_speed_terms=MEMORY_SPEED_TERMS_DEFAULT):
    """None, or why this combination of radiation model, sea and forward-speed forms is not
    allowed (the message of the FMU's fmi2ExitInitializationMode)."""
    if radiation_model not in RADIATION_MODELS:
        return f"radiation_model = {radiation_model!r} is not one of {RADIATION_MODELS}"
    if sea_state != "regular" and radiation_model != "memory":
        return (f"radiation_model = {radiation_model!r} is not allowed with sea_state = "
                f"{sea_state!r}: irregular seas need radiation_model = 'memory' "
                f"({ONE_COMPONENT_REASON})")
    if radiation_model == "memory":
        return memory_speed_terms_problem(radiation_speed_terms)
    return speed_form_frequency_problem(memory_speed_terms)


def make_simulator(db, radiation_model="frequency", sea_state="regular",
                   radiation_speed_terms="stf", memory_speed_terms=MEMORY_SPEED_TERMS_DEFAULT,
                   start_from_linear=False, **parameters):
    """The simulator of ``radiation_model`` for ``db`` (a SectionDatabase or a path) with the
    parameters of :class:`fmu_src.model.Simulator` / :class:`fmu_src.sea_simulator.
    SeaSimulator`.  The sea parameters (SEA_PARAMETERS) are those of an irregular sea and are
    not used by a regular wave; ``start_from_linear`` (a frequency-domain start) is used by
    radiation_model "frequency" only (the memory model starts at rest, as the FMU does).
    Raises ValueError naming the problem (:func:`configuration_problem`, the parameters'
    checks of the simulator)."""
    problem = configuration_problem(radiation_model, sea_state, radiation_speed_terms,
                                    memory_speed_terms)
    if problem:
        raise ValueError(problem)
    if radiation_model == "memory":
        other = [k for k in _FREQUENCY_ONLY if k in parameters]
        if other:
            raise ValueError(f"{other[0]} is a parameter of radiation_model = 'frequency' only")
        return SeaSimulator(db, sea_state=sea_state, radiation_speed_terms=radiation_speed_terms,
                            memory_speed_terms=memory_speed_terms, **parameters)
    other = [k for k in _MEMORY_ONLY if k in parameters]
    if other:
        raise ValueError(f"{other[0]} is a parameter of radiation_model = 'memory' only")
    for k in SEA_PARAMETERS:
        parameters.pop(k, None)
    return Simulator(db, radiation_speed_terms=radiation_speed_terms,
                     start_from_linear=start_from_linear, **parameters)
