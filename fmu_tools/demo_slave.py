"""Stand-in physics for the FMU infrastructure: a damped oscillator driven by a sine force.

    m z'' + c z' + k z = F0 sin(w t) + heave_force(t)

``DemoModel`` plays the role of ``fmu_src.model.Simulator`` (same method names: ``step``,
``time``, ``state``, ``outputs()``, ``set_external_force``, ``get_state``/``set_state``) and
``DemoOscillator`` the role of the real slave: the real slave is the same file with a different
variable table and model.  The model's internal state (RK4 state vector, sub-step counter,
accumulated work of the external force) is deliberately *not* all in FMU variables, so that the
FMU-state tests check that the full internal state is saved.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fmu_src.fmi_slave import FmuVariable, GuardedSlave, ModelError


class DemoModel:
    """Plain-Python reference model (the 'direct Python API')."""

    def __init__(self, mass=2.0, damping=0.8, stiffness=50.0, force_amplitude=10.0,
                 force_frequency=4.0, max_internal_step=0.002, initial_heave=0.0,
                 resource_scale=1.0, integrator="rk4"):
        if not mass > 0:
            raise ModelError(f"mass = {mass!r} must be > 0 kg")
        if not max_internal_step > 0:
            raise ModelError(f"max_internal_step = {max_internal_step!r} must be > 0 s")
        if integrator not in ("rk4", "euler"):
            raise ModelError(f"integrator = {integrator!r} must be 'rk4' or 'euler'")
        self.integrator = integrator
        self.m = float(mass)
        self.c = float(damping)
        self.k = float(stiffness)
        self.f0 = float(force_amplitude) * float(resource_scale)
        self.w = float(force_frequency)
        self.h = float(max_internal_step)
        self.time = 0.0
        self.state = np.array([float(initial_heave), 0.0])
        self.external_force = 0.0
        self.n_substeps = 0          # internal, not an FMU variable
        self.external_work = 0.0     # internal, not an FMU variable (integral of F_ext * v dt)

    def excitation(self, t):
        return self.f0 * math.sin(self.w * t)

    def _rhs(self, t, y):
        z, v = y
        a = (self.excitation(t) + self.external_force - self.c * v - self.k * z) / self.m
        return np.array([v, a])

    def set_external_force(self, heave_force, pitch_moment=0.0):
        self.external_force = float(heave_force)

    def step(self, dt):
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"step dt = {dt!r} must be > 0")
        n = max(1, math.ceil(dt / self.h - 1e-12))
        h = dt / n
        t, y = self.time, self.state
        for i in range(n):
            k1 = self._rhs(t, y)
            if self.integrator == "euler":
                y_new = y + h * k1
            else:
                k2 = self._rhs(t + h / 2, y + h / 2 * k1)
                k3 = self._rhs(t + h / 2, y + h / 2 * k2)
                k4 = self._rhs(t + h, y + h * k3)
                y_new = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            self.external_work += self.external_force * 0.5 * (y[1] + y_new[1]) * h
            y = y_new
            t = self.time + (i + 1) * h
        self.time = t
        self.state = y
        self.n_substeps += n

    def outputs(self):
        z, v = self.state
        a = self._rhs(self.time, self.state)[1]
        return {"heave": z, "heave_velocity": v, "heave_acceleration": a,
                "excitation_force": self.excitation(self.time),
                "external_work": self.external_work}

    def get_state(self):
        return {"time": self.time, "state": self.state.copy(), "external_force": self.external_force,
                "n_substeps": self.n_substeps, "external_work": self.external_work}

    def set_state(self, s):
        self.time = float(s["time"])
        self.state = np.array(s["state"], dtype=float)
        self.external_force = float(s["external_force"])
        self.n_substeps = int(s["n_substeps"])
        self.external_work = float(s["external_work"])


def V(*args, **kwargs):
    return FmuVariable(*args, **kwargs)


#: The single table of the FMU interface: registration *and* modelDescription post-processing.
VARIABLES = (
    V("mass", "parameter", "fixed", "Oscillating mass", unit="kg", start=2.0, min=0.0,
      min_exclusive=True),
    V("damping", "parameter", "fixed", "Linear damping coefficient", unit="N.s/m", start=0.8,
      min=0.0),
    V("stiffness", "parameter", "fixed", "Linear restoring stiffness", unit="N/m", start=50.0,
      min=0.0),
    V("force_amplitude", "parameter", "tunable", "Amplitude F0 of the sine excitation force",
      unit="N", start=10.0, min=0.0),
    V("force_frequency", "parameter", "fixed", "Circular frequency of the excitation",
      unit="rad/s", start=4.0, min=0.0, min_exclusive=True, max=100.0),
    V("max_internal_step", "parameter", "fixed", "Largest internal RK4 sub-step", unit="s",
      start=0.002, min=0.0, min_exclusive=True, max=1.0),
    V("initial_heave", "parameter", "fixed", "Heave at the start time", unit="m", start=0.0),
    V("integrator", "parameter", "fixed", "Internal time integrator: 'rk4' or 'euler'",
      type="String", start="rk4", choices=("rk4", "euler")),
    V("natural_frequency", "calculatedParameter", "fixed",
      "Undamped natural frequency sqrt(stiffness/mass)", unit="rad/s"),
    V("heave_force", "input", "continuous",
      "External heave force (positive up), held constant over a communication step", unit="N",
      start=0.0),
    V("heave", "output", "continuous", "Heave displacement of the mass, positive up", unit="m",
      depends_on=()),
    V("heave_velocity", "output", "continuous", "Heave velocity, positive up", unit="m/s",
      depends_on=()),
    V("heave_acceleration", "output", "continuous",
      "Heave acceleration, positive up, with the input force of the last step", unit="m/s2",
      depends_on=()),
    V("excitation_force", "output", "continuous", "Sine excitation force F0 sin(w t)", unit="N",
      depends_on=()),
    V("substep_count", "output", "discrete", "Number of internal sub-steps since the start",
      type="Integer", depends_on=()),
)


class DemoOscillator(GuardedSlave):
    """Stand-in co-simulation slave (damped oscillator)."""

    VARIABLES = VARIABLES
    DEFAULT_EXPERIMENT = {"startTime": 0.0, "stopTime": 10.0, "stepSize": 0.01}
    MAX_COMMUNICATION_STEP = 100.0
    author = "catamaran-motions project"
    description = "Stand-in FMU: damped oscillator driven by a sine force (infrastructure test)"
    version = "0.1.0"

    def model_setup(self):
        self.model = None
        # a resource shipped with the FMU, opened from the resources directory at run time
        self.resource_scale = 1.0
        if self.resources:
            path = Path(self.resources) / "demo_resource.txt"
            if path.is_file():
                self.resource_scale = float(path.read_text().split()[0])
        self.natural_frequency = math.sqrt(self.stiffness / self.mass)

    # -- hooks -------------------------------------------------------------------------
    def model_check_parameters(self):
        return []

    def model_initialize(self):
        self.natural_frequency = math.sqrt(self.stiffness / self.mass)
        self.model = DemoModel(self.mass, self.damping, self.stiffness, self.force_amplitude,
                               self.force_frequency, self.max_internal_step, self.initial_heave,
                               self.resource_scale, self.integrator)
        self.model.time = self.fmu_start_time
        self._copy_outputs()

    def model_parameters_changed(self, names):
        if "force_amplitude" in names:
            self.model.f0 = self.force_amplitude * self.resource_scale

    def model_step(self, t, dt):
        self.model.set_external_force(self.heave_force)
        self.model.step(dt)
        self._copy_outputs()

    def model_get_state(self):
        return {} if self.model is None else self.model.get_state()

    def model_set_state(self, s):
        if s and self.model is not None:
            self.model.set_state(s)

    def _copy_outputs(self):
        out = self.model.outputs()
        self.heave = float(out["heave"])
        self.heave_velocity = float(out["heave_velocity"])
        self.heave_acceleration = float(out["heave_acceleration"])
        self.excitation_force = float(out["excitation_force"])
        self.substep_count = int(self.model.n_substeps)
