"""The parameters both radiation models' simulators take, checked once (issue 19): the wave,
the speed, the mode, the ramp, the running attitude, the step, the user point and the option
forms.  Each check raises ValueError naming the parameter and its allowed range or choices
(fmu_src.ranges); :class:`fmu_src.model.Simulator` and :class:`fmu_src.sea_simulator.
SeaSimulator` call these and keep only their own model's parameters.
"""
from __future__ import annotations

from .excitation import EXCITATION_FORMS
from .exciting_forces import FROUDE_KRYLOV_FORMS
from .hull_interaction import HULL_INTERACTION
from .radiation_speed import RADIATION_SPEED_TERMS
from .ranges import (_check_choice, _check_finite, checked_amplitude, checked_factor,
                     checked_ramp_periods, checked_step_fraction)
from .viscous_damping import VISCOUS_DAMPING

__all__ = ["MODES", "checked_motion_parameters", "checked_forms"]

MODES = ("linear", "quasi_nonlinear")


def checked_motion_parameters(wave_amplitude, wave_frequency, forward_speed, mode, ramp_periods,
                              sinkage, trim, max_step_fraction, point_x, step_meaning=""):
    """{name: checked value} of the parameters every simulator has (``step_meaning``: what
    max_step_fraction is a fraction of, for its message)."""
    amp = checked_amplitude(wave_amplitude)
    if mode not in MODES:
        raise ValueError(f"mode = {mode!r} is not one of {MODES}")
    return dict(
        wave_amplitude=amp,
        wave_frequency=_check_finite("wave_frequency", wave_frequency, "rad/s"),
        forward_speed=_check_finite("forward_speed", forward_speed, "m/s"), mode=mode,
        ramp_periods=checked_ramp_periods(ramp_periods),
        sinkage=_check_finite("sinkage", sinkage, "m"),
        trim=_check_finite("trim", trim, "rad"),
        max_step_fraction=checked_step_fraction(max_step_fraction, step_meaning),
        point_x=_check_finite("point_x", point_x, "m"))


def checked_forms(froude_krylov_form="complete", viscous_damping="off",
                  viscous_damping_factor=1.0, hull_interaction="full", excitation_form="paper",
                  radiation_speed_terms="stf"):
    """{name: checked value} of the option forms every simulator has (the Froude-Krylov
    moment, the viscous drag and its factor, the twin-hull interaction, the diffraction
    force's form, the radiation's forward-speed terms)."""
    return dict(
        froude_krylov_form=_check_choice("froude_krylov_form", froude_krylov_form,
                                         FROUDE_KRYLOV_FORMS),
        viscous_damping=_check_choice("viscous_damping", viscous_damping, VISCOUS_DAMPING),
        viscous_damping_factor=checked_factor(viscous_damping_factor),
        hull_interaction=_check_choice("hull_interaction", hull_interaction, HULL_INTERACTION),
        excitation_form=_check_choice("excitation_form", excitation_form, EXCITATION_FORMS),
        radiation_speed_terms=_check_choice("radiation_speed_terms", radiation_speed_terms,
                                            RADIATION_SPEED_TERMS))
