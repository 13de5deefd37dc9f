"""A second, tiny co-simulation FMU: ride control feeding back a force and moment.

    heave_force  = -heave_gain * heave_velocity
    pitch_moment = -pitch_gain * pitch_velocity

The outputs are updated in ``fmi2DoStep`` from the inputs held at the start of the step (and at
initialisation from the inputs' start values), so they do not depend directly on the inputs within
one communication point (``depends_on=()``): no algebraic loop for the master.
"""
from __future__ import annotations

from fmu_src.fmi_slave import FmuVariable, GuardedSlave

VARIABLES = (
    FmuVariable("heave_gain", "parameter", "tunable",
                "Heave damping gain c3 of heave_force = -c3 * heave_velocity", unit="N.s/m",
                start=5.0, min=0.0),
    FmuVariable("pitch_gain", "parameter", "tunable",
                "Pitch damping gain c5 of pitch_moment = -c5 * pitch_velocity", unit="N.m.s/rad",
                start=0.0, min=0.0),
    FmuVariable("heave_velocity", "input", "continuous", "Measured heave velocity, positive up",
                unit="m/s", start=0.0),
    FmuVariable("pitch_velocity", "input", "continuous", "Measured pitch velocity (rate), positive bow down",
                unit="rad/s", start=0.0),
    FmuVariable("heave_force", "output", "continuous",
                "Control heave force on the hull, positive up", unit="N", depends_on=()),
    FmuVariable("pitch_moment", "output", "continuous",
                "Control pitch moment on the hull, positive bow down", unit="N.m", depends_on=()),
)


class RideControl(GuardedSlave):
    VARIABLES = VARIABLES
    DEFAULT_EXPERIMENT = {"startTime": 0.0, "stopTime": 10.0, "stepSize": 0.01}
    description = "Ride control: force/moment proportional to heave velocity / pitch rate"
    author = "catamaran-motions project"
    version = "0.1.0"

    def model_initialize(self):
        self._update()

    def model_step(self, t, dt):
        self._update()

    def _update(self):
        self.heave_force = -self.heave_gain * self.heave_velocity
        self.pitch_moment = -self.pitch_gain * self.pitch_velocity
