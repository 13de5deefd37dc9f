"""Time-domain heave-pitch in regular or irregular head seas with memory-effect radiation:
:class:`SeaSimulator`, the one simulator (fmu_src.simulator_base.StripSimulator) with the
memory radiation strategy (:mod:`fmu_src.radiation_memory`, which documents the equations;
docs/time_domain.md).  The names other code imports from here are re-exported.
"""
from __future__ import annotations

from .database import SectionDatabase, load_database  # noqa: F401
from .memory_speed import MEMORY_SPEED_TERMS_DEFAULT  # noqa: F401
from .radiation_memory import (MEMORY_INTEGRATOR_MISSING, RADIATION_MODELS,  # noqa: F401
                               SEA_OUTPUT_NAMES, SEA_STATE_VERSION, MemoryRadiation,
                               install_fits, radiation_fit)
from .simulator_base import StripSimulator, _strategy_signature

__all__ = ["SeaSimulator", "RADIATION_MODELS", "SEA_OUTPUT_NAMES", "radiation_fit",
           "install_fits"]


class SeaSimulator(StripSimulator):
    """Heave-pitch simulation with memory radiation in a regular or irregular head sea.

    Parameters as :class:`fmu_src.model.Simulator`, plus ``sea_state`` (SEA_STATES),
    ``significant_wave_height`` [m], ``peak_period`` [s], ``peak_enhancement`` [1],
    ``wave_seed``, ``wave_components``, ``wave_table`` (path).  ``max_step_fraction`` is the
    largest internal step as a fraction of 2 pi / max(omega_F, the heave and pitch natural
    frequencies), omega_F the highest encounter frequency among the components whose exciting
    force matters (fmu_src/step_rule.py: the highest ones whose estimated response stays
    within 0.5 % of the total are left out); the memory fit's poles do not limit it (the memory
    states by the exponential RK4, :meth:`step`).  0.04 (the FMU's start value, issue 21)
    keeps the heave and pitch records within 0.02 % of their sigma of a 4x finer step, 0.08
    within 0.5 % (1 % in the quasi-non-linear run at the heave resonance at speed),
    docs/time_domain.md 13.5 (the shipped database; 0.15: ~1-7 %).  ``ramp_periods`` counts
    encounter periods of the regular wave or of the spectral peak.  ``memory_fit`` (Python API
    only, not in PARAMETERS): "smooth", the one kernel fit of fmu_src.memory_radiation
    (docs/time_domain.md 13.3; "resolved" was removed in issue 18 and is refused).
    ``memory_speed_terms`` (an FMU parameter too): the forward-speed form of the radiation,
    :mod:`fmu_src.memory_speed` (default "stf": the model of issue 9, statically unstable in
    pitch at Fn 0.677, :meth:`static_stiffness_problem`; "convected" is stable at every speed).

    A thin subclass of the one simulator :class:`fmu_src.simulator_base.StripSimulator` whose
    ``__init__`` picks the radiation strategy :class:`fmu_src.radiation_memory.MemoryRadiation`
    (its code: the sea, the memory fit and states, the stages, its part of the state,
    diagnostics: ``sim.radiation.state_matrix()``, ``sim.radiation.static_pitch_stiffness()``;
    ``sim.growth_rate`` is the simulator's property).
    """

    PARAMETERS = MemoryRadiation.PARAMETERS
    radiation_model = "memory"

    def __init__(self, *args, **kwargs):
        super().__init__(MemoryRadiation, *args, **kwargs)

    # the arguments, their order and defaults are the strategy's (written once, there)
    __init__.__signature__ = _strategy_signature(MemoryRadiation)
