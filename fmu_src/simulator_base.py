"""The one heave-pitch simulator of both radiation models (issue 19): :class:`StripSimulator`
owns the time-step driver (RK4 on the rigid body, the exponential RK4 of a radiation model's own
states, the physical-range and validity checks), the ramp, the rigid-body state, the
parameters, the external force, the speed change with its rollback, the state's JSON bytes,
the masses, the force parts and the named outputs, the loads; its radiation force is a strategy
object ``self.radiation`` (:class:`RadiationModel`, HydroDyn's RdtnMod shape):

* :class:`fmu_src.radiation_frequency.FrequencyRadiation` (radiation_model "frequency": the
  paper's coefficients at the encounter frequency, one regular wave) and
* :class:`fmu_src.radiation_memory.MemoryRadiation` (radiation_model "memory": Cummins, a sea
  of one or more components).

:class:`fmu_src.model.Simulator` and :class:`fmu_src.sea_simulator.SeaSimulator` are thin
subclasses whose ``__init__`` picks the strategy (their arguments and attributes kept);
:func:`fmu_src.simulator.make_simulator` builds either from one set of parameters (the FMU
slaves); the parameters both take are checked in fmu_src.simulator_parameters.  The loads at
``load_x`` and the wet-deck clearances are computed here from the strategy's per-station
densities, once per output (fmu_src.time_domain_loads; never in the RK4 stages).
"""
from __future__ import annotations

import inspect
import json
import math

import numpy as np

from .kinematics import ramp_factor
from .physical_range import DRY, PITCH_MAX, SUBMERGED
from .ranges import _check_finite, checked_amplitude
from .sea_state import one_component, set_regular_wave
from .state_layout import STATE_LAYOUT, upgraded
from .time_domain_loads import LOAD_OUTPUTS, TimeDomainLoads, checked_load_x

__all__ = ["OUTPUT_NAMES", "RadiationModel", "StripSimulator", "SimulatorBase",
           "force_detail"]

OUTPUT_NAMES = (
    "time", "heave", "pitch", "heave_velocity", "pitch_velocity", "heave_acceleration",
    "pitch_acceleration", "wave_elevation_cg", "bow_vertical_displacement",
    "bow_vertical_velocity", "bow_vertical_acceleration", "bow_relative_motion",
    "point_vertical_displacement", "point_vertical_velocity", "point_vertical_acceleration",
    "point_relative_motion", "point_wave_elevation", "encounter_frequency", "wavenumber",
    "ramp", "heave_force_froude_krylov", "heave_force_diffraction", "heave_force_radiation",
    "heave_force_hydrostatic", "heave_force_external", "pitch_moment_froude_krylov",
    "pitch_moment_diffraction", "pitch_moment_radiation", "pitch_moment_hydrostatic",
    "pitch_moment_external", "heave_force_viscous", "pitch_moment_viscous",
    "clamped_sections", "clamped_sections_static",
    "dropped_wave_energy_fraction",     # irregular seas (sea_simulator); 0 for the regular wave
) + LOAD_OUTPUTS                        # issue 20: loads at load_x, wet-deck clearances


def force_detail(a3, a5, froude_krylov, diffraction, hydrostatic, external, radiation, viscous,
                 clamped, clamped_static, ramp):
    """The accelerations and the force parts of eq. (25) as named outputs (each part a (heave
    force, pitch moment) pair; ``clamped``: the sections outside the draught tables at the
    stage's and at the calm-water draughts; ``ramp`` R(t) of eq. 27)."""
    d = {"heave_acceleration": a3, "pitch_acceleration": a5}
    for part, (f3, f5) in (("froude_krylov", froude_krylov), ("diffraction", diffraction),
                           ("hydrostatic", hydrostatic), ("external", external),
                           ("radiation", radiation), ("viscous", viscous)):
        d["heave_force_" + part] = f3
        d["pitch_moment_" + part] = f5
    d["clamped_sections"] = float(clamped)
    d["clamped_sections_static"] = float(clamped_static)
    d["ramp"] = ramp
    return d


class RadiationModel:
    """The interface of a radiation model of :class:`StripSimulator` (a strategy; its one
    back-reference ``sim``, the simulator, for the state and parameters they share):

    * ``_step_plan()``: what :meth:`StripSimulator.step` integrates (h_max, the stage function
      - a bound method, looked up once per step -, its extra states X and their integrator
      coefficients, the regular wave's phase rate and phase, the physical-range checker, the
      bound of |zeta|); the strategy keeps X in ``_Y`` and the phase in ``_phase``, which the
      step commits;
    * ``_detail()``: the accelerations and the force parts of eq. (25) at the current state
      (:func:`force_detail`); ``station_forces(detail)``: the per-station densities
      (fmu_src.station_forces); ``_elevations(xs)``, ``wave_elevation(x, t)``: the incident
      elevation; ``_output_frequencies()``: (encounter frequency, wavenumber) outputs;
    * ``_check_new_speed(U)``, ``_hold_phases()``, ``_prepare_speed()``, ``_speed_changed(U)``:
      a speed change (prepared for the speed and the draught tables);
      ``sea`` (fmu_src.sea_state.WaveComponents: the regular wave is a sea of one component,
      ``regular``), ``_set_wave_amplitude(a)``, ``_set_wave_frequency(w)``: the re-preparation
      after :meth:`StripSimulator.set_wave` changed the sea;
      ``validity_wave(t, phase)``: the sea's elevation terms for fmu_src.validity;
    * ``_state_extras()`` / ``_restore_extras(s, ramp_duration)``, ``_restored()``: its part
      of :meth:`StripSimulator.get_state` / ``set_state`` (fmu_src.state_layout);
      ``static_stiffness_problem()``.
    """

    #: "frequency" or "memory" (fmu_src.simulator.RADIATION_MODELS)
    radiation_model = None
    #: the time of a sub-step's 4th stage: True the next sub-step's start t0 + (i + 1) h (t0 +
    #: dt for the last: the memory model's kept time terms are shared with the next stage 1);
    #: False t + h (the frequency model, as recorded in its regression matrix; the two differ
    #: in round-off only)
    _stage4_at_next_start = True

    def _hold_phases(self):
        """Keep the wave phases continuous through a change of speed or frequency (the
        frequency model's phase is a state: nothing to do)."""

    def _speed_changed(self, U):
        """After a speed change (the memory model records it in its parameters)."""

    def static_stiffness_problem(self):
        """None, or why the current speed is refused (the memory model's static pitch
        stiffness, fmu_src.memory_speed); the frequency model refuses none."""
        return None


def _strategy_signature(strategy):
    """The signature of ``strategy.__init__`` without its ``self`` and ``sim``: the arguments of
    the thin subclass that picks it (``Simulator``, ``SeaSimulator``), written once."""
    sig = inspect.signature(strategy.__init__)
    return sig.replace(parameters=[p for n, p in sig.parameters.items() if n != "sim"])


class StripSimulator:
    """The heave-pitch simulator; its radiation force is the strategy ``self.radiation``.

    ``StripSimulator(radiation_class, *args, **kwargs)`` builds the strategy
    ``radiation_class(self, *args, **kwargs)`` (which sets the simulator's parameters, hull and
    state at rest).  The strategy's own attributes (its tables, sea, fit, stage functions,
    diagnostics) are the strategy's: ``sim.radiation.fit``, ``sim.radiation.sea``,
    ``sim.radiation.linear_system``, ``sim.radiation.fused_stage = False``; the simulator
    forwards none of them.  Its one diagnostic both strategies answer, ``growth_rate``, is a
    property here (the frozen linear system's largest eigenvalue real part, the name users
    call, docs/time_domain.md)."""

    #: share of the sea's energy the exciting forces leave out (a regular wave: none)
    dropped_energy_fraction = 0.0
    #: start from the frequency-domain solution without a ramp (the frequency model only)
    start_from_linear = False

    def __init__(self, radiation, *args, **kwargs):
        self.radiation = rad = radiation.__new__(radiation)
        rad.__init__(self, *args, **kwargs)

    @property
    def radiation_model(self):
        """"frequency" or "memory" (fmu_src.simulator.RADIATION_MODELS)."""
        return self.radiation.radiation_model

    @property
    def encounter_period(self):
        """The encounter period [s] of the regular wave or of the spectral peak (the strategy's;
        a property, read every step by the validity check)."""
        return self.radiation.encounter_period

    @property
    def growth_rate(self):
        """Largest eigenvalue real part [1/s] of the frozen linear system at the current speed
        (> 0: free motions grow): the strategy's (the frequency model's in its
        radiation_form, the memory model's with its memory states)."""
        return self.radiation.growth_rate

    @property
    def k(self):
        """The wavenumber(s) [1/m] of the sea's components (the strategy's)."""
        return self.radiation.k

    # -- ramp -----------------------------------------------------------------------------------
    def _ramp(self, t):
        """R(t) of eq. (27); its duration N T (encounter periods of the regular wave or of the
        spectral peak) is fixed at the first preparation; 1 without a ramp."""
        if self.start_from_linear or self._ramp_duration <= 0.0:
            return 1.0
        return ramp_factor(t, 1.0, self._ramp_duration)

    # -- time step (paper s. 2.5) ---------------------------------------------------------------
    def step(self, dt):
        """Advance by dt [s]: n = ceil(dt / h_max) equal sub-steps of classical RK4 on (xi, xi')
        and, for a radiation model with its own states (memory), the exponential RK4 of Cox &
        Matthews on them (fmu_src.step_rule.etd_coefficients; the same four stages).

        The radiation strategy supplies (``_step_plan()``, :class:`RadiationModel`) h_max, the stage function
        ``stage(t, theta, y3, y5, v3, v5, X) -> (a3, a5, N)`` (theta the regular wave's phase
        of the frequency model; N the forcing of the extra states X' = p X + N, None without
        them), the extra states X (or None) with their integrator coefficients, the phase rate
        and start phase (None: no regular-wave phase), the physical-range checker and the bound
        of |zeta|.  The state layout: ``_y`` the rigid body (xi3, xi5, xi3', xi5'), ``_Y`` the
        extra states, ``_phase`` the regular wave's phase.  Nothing is committed if a check
        raises."""
        dt = self._checked_step(dt)
        rad = self.radiation
        hmax, stage, X, coeffs, we, th0, rng, zmax = rad._step_plan()
        phased = th0 is not None            # the regular wave's phase (frequency model)
        if not phased:
            we = th0 = 0.0
        n = max(1, int(math.ceil(dt / hmax - 1e-9)))
        h = dt / n
        t0 = self.time
        y3, y5, v3, v5 = self._y
        lo, hi = rng.band(zmax)
        pm = PITCH_MAX
        whole = DRY | SUBMERGED
        t_next = t0
        extra = X is not None
        exact_end = rad._stage4_at_next_start
        if extra:
            E2, E, Q, F1, F2, F3 = coeffs(h)
        X2 = X3 = None
        mul = np.multiply
        hh = 0.5 * h
        h6 = h / 6.0
        for i in range(n):
            t = t_next
            # the end of the sub-step computed as the next one's start (the kept time terms)
            t_next = t0 + dt if i == n - 1 else t0 + (i + 1) * h
            th = th0 + we * (i * h)
            # rigid body: classical RK4; extra states X' = p X + N: exponential RK4 (Cox &
            # Matthews 2002) with N of the stage
            a1, b1, N1 = stage(t, th, y3, y5, v3, v5, X)
            if extra:
                EX = E2 * X                    # shared by X2 and X3
                X2 = mul(Q, N1)
                X2 += EX                       # X2 = E2 X + Q N1
            p3, p5, q3, q5 = y3 + hh * v3, y5 + hh * v5, v3 + hh * a1, v5 + hh * b1
            a2, b2, N2 = stage(t + hh, th + we * hh, p3, p5, q3, q5, X2)
            if extra:
                X3 = mul(Q, N2)
                X3 += EX                       # X3 = E2 X + Q N2
            r3, r5, s3, s5 = y3 + hh * q3, y5 + hh * q5, v3 + hh * a2, v5 + hh * b2
            a3, b3, N3 = stage(t + hh, th + we * hh, r3, r5, s3, s5, X3)
            if extra:
                X2 *= E2                       # X4 = E2 X2 + Q (2 N3 - N1)
                X2 += mul(Q, 2.0 * N3 - N1)
            u3, u5, w3, w5 = y3 + h * s3, y5 + h * s5, v3 + h * a3, v5 + h * b3
            a4, b4, N4 = stage(t_next if exact_end else t + h, th + we * h, u3, u5, w3, w5,
                               X2)
            y3 += h6 * (v3 + 2.0 * (q3 + s3) + w3)
            y5 += h6 * (v5 + 2.0 * (q5 + s5) + w5)
            v3 += h6 * (a1 + 2.0 * (a2 + a3) + a4)
            v5 += h6 * (b1 + 2.0 * (b2 + b3) + b4)
            if extra:
                Z = mul(F2, N2 + N3)           # E X + f1 N1 + f2 (N2 + N3) + f3 N4
                Z += mul(F1, N1)
                Z += mul(F3, N4)
                Z += E * X
                X = Z
            # fast path: inside the band, velocities finite (inf - inf and NaN are not 0)
            if lo < y3 < hi and -pm < y5 < pm and v3 - v3 == 0.0 and v5 - v5 == 0.0:
                whole = 0
            else:                                      # may raise: no commit
                whole &= rng.substep(self, y3, y5, v3, v5, t_next, zmax)
        if extra and not np.isfinite(X).all():
            rng.fail(self, t0 + dt, "the memory states are not finite (they overflowed)")
        if whole:
            rng.whole_step(self, whole, y3, y5, t0 + dt)
        th_end = th0 + we * dt
        self.validity.check_step(self, (y3, y5), t0 + dt, th_end if phased else None)  # may raise
        self._y = [y3, y5, v3, v5]
        self.time = t0 + dt
        if extra:
            rad._Y = X
        if phased:
            rad._phase = th_end

    # -- external force -------------------------------------------------------------------------
    def set_external_force(self, heave_force=0.0, pitch_moment=0.0):
        """External heave force [N, up +] and pitch moment [N m, bow down +], held constant over
        the following steps."""
        self._ext3 = _check_finite("heave_force", heave_force, "N")
        self._ext5 = _check_finite("pitch_moment", pitch_moment, "N m")

    # -- speed and wave changes ---------------------------------------------------------------
    def set_forward_speed(self, forward_speed):
        """Change the forward speed U [m/s]: the tables re-prepared, the wave phases continuous;
        a refused speed raises ValueError naming the range and leaves the simulator as it was.
        The radiation model checks the speed (``_check_new_speed``), holds its phases
        (``_hold_phases``) and prepares its tables (``_prepare_speed``)."""
        U = _check_finite("forward_speed", forward_speed, "m/s")
        if U == self.forward_speed:
            return
        rad = self.radiation
        rad._check_new_speed(U)
        rad._hold_phases()
        old = self.forward_speed
        self.forward_speed = U
        try:
            rad._prepare_speed()
        except ValueError:
            self.forward_speed = old
            rad._prepare_speed()
            raise
        rad._speed_changed(U)

    def set_wave(self, amplitude=None, frequency=None):
        """Change the regular wave's amplitude [m] and/or frequency [rad/s] (phase continuous):
        the one component of the strategy's sea (fmu_src.sea_state.set_regular_wave), then the
        strategy re-prepares what depends on it (``_set_wave_amplitude``,
        ``_set_wave_frequency``); nothing for an irregular sea."""
        rad = self.radiation
        sea = rad.sea
        if not sea.regular:
            return
        a_now, w_now, _ = one_component(sea)
        if amplitude is not None:
            a = checked_amplitude(amplitude)
            if a != a_now:
                set_regular_wave(sea, amplitude=a)
                rad._set_wave_amplitude(a)
        if frequency is not None:
            w0 = _check_finite("wave_frequency", frequency, "rad/s")
            if w0 != w_now:
                self._hull.check_frequency_and_speed(w0, self.forward_speed)
                rad._hold_phases()
                set_regular_wave(sea, frequency=w0)
                rad._set_wave_frequency(w0)

    @property
    def wave_amplitude(self):
        """The regular wave's amplitude [m]: the one component of the strategy's sea
        (AttributeError for an irregular sea: ``sim.radiation.sea`` has its components)."""
        return self._regular_wave()[0]

    @property
    def wave_frequency(self):
        """The regular wave's (absolute) frequency [rad/s], as :attr:`wave_amplitude`."""
        return self._regular_wave()[1]

    def _regular_wave(self):
        sea = self.radiation.sea
        if not sea.regular:
            raise AttributeError("an irregular sea has no one wave_amplitude or wave_frequency "
                                 "(sim.radiation.sea holds its components)")
        return one_component(sea)

    # -- state ----------------------------------------------------------------------------------
    @property
    def state(self):
        """np.ndarray [heave m, pitch rad (bow down +), heave_velocity, pitch_velocity]."""
        return np.array(self._y, dtype=float)

    @state.setter
    def state(self, value):
        v = np.asarray(value, dtype=float).ravel()
        if v.size != 4 or not np.all(np.isfinite(v)):
            raise ValueError("state must be 4 finite numbers [heave, pitch, heave_velocity, "
                             "pitch_velocity]")
        self._y = [float(q) for q in v]

    def _start_at_rest(self):
        """Time 0, the hull at rest in its running attitude, no external force, no clamped
        lookups (the radiation strategy sets its own states at rest)."""
        self.time = 0.0
        self._y = [0.0, 0.0, 0.0, 0.0]
        self._ext3 = self._ext5 = 0.0
        self.clamp_events = 0

    def _restore_motion(self, s):
        """The part of a stored state (:meth:`get_state`'s dict) every simulator has: time,
        (xi3, xi5, xi3', xi5'), external force, clamp count, validity episodes (a missing key
        raises KeyError, which set_state names)."""
        y = [_check_finite("state", v) for v in s["state"]]
        if len(y) != 4:
            raise ValueError("state must have 4 entries")
        self._y = y
        self.time = _check_finite("time", s["time"], "s")
        self._ext3, self._ext5 = (_check_finite("external_force", v) for v in
                                  s["external_force"])
        self.clamp_events = int(s["clamp_events"])
        self.validity.set_state(s.get("validity"))

    def serialize_state(self) -> bytes:
        """JSON bytes of :meth:`get_state` (no pickle)."""
        return json.dumps(self.get_state()).encode("utf-8")

    def deserialize_state(self, data: bytes):
        self.set_state(data)

    @staticmethod
    def _checked_step(dt):
        """dt [s] of :meth:`step`, a finite positive number."""
        dt = _check_finite("dt", dt, "s")
        if not dt > 0:
            raise ValueError(f"dt = {dt} s must be positive; allowed range (0, inf) s")
        return dt

    def static_stiffness_problem(self):
        """None, or why the current speed is refused (the radiation strategy's)."""
        return self.radiation.static_stiffness_problem()

    def get_state(self):
        """Full internal state as a plain, JSON-serialisable dict (fmu_src.state_layout): the
        motion part written once here, the radiation strategy's parameters, phases and extra
        states under "radiation" (new containers every call)."""
        rad = self.radiation
        return {"layout": STATE_LAYOUT, "radiation_model": rad.radiation_model,
                "time": self.time, "state": list(self._y),
                "external_force": [self._ext3, self._ext5], "clamp_events": self.clamp_events,
                "ramp_duration": self._ramp_duration, "validity": self.validity.get_state(),
                "radiation": rad._state_extras()}

    def set_state(self, s):
        """Restore a state from :meth:`get_state` (dict) or :meth:`serialize_state` (bytes);
        the states of the layouts before (fmu_src.state_layout.upgraded) load too."""
        s = upgraded(s, self.radiation.radiation_model)
        try:
            ramp = _check_finite("ramp_duration", s["ramp_duration"], "s")
            self.radiation._restore_extras(s["radiation"], ramp)
            self._restore_motion(s)
            self.radiation._restored()
        except KeyError as exc:
            raise ValueError(f"state dict is missing {exc}") from None

    def station_forces(self, detail=None):
        """Per-station force densities at the current state (fmu_src.station_forces; the
        strategy's; ``detail``: :meth:`outputs`'s force parts if the caller has them)."""
        return self.radiation.station_forces(detail)

    def wave_elevation(self, x=0.0, t=None):
        """Incident (ramped) elevation at x [m] at time t (default now)."""
        return self.radiation.wave_elevation(x, t)

    # -- hull -----------------------------------------------------------------------------------
    @property
    def mass(self):
        """Rigid-body mass M [kg]."""
        return self._hull.mass

    @property
    def pitch_inertia(self):
        """I55 = M k_yy^2 [kg m^2] about the centre of gravity."""
        return self._hull.inertia

    @property
    def hull(self):
        """The HullModel (fmu_src.hull_tables): the tables derived from the database."""
        return self._hull

    # -- loads (issue 20) -----------------------------------------------------------------------
    def _set_load_x(self, load_x, loads=True):
        """``load_x`` [m forward of the CG]: the cut of the load outputs, inside the station
        range (None: the station nearest the centre of flotation, time_domain_loads);
        ``loads`` False: the six load outputs are 0 and cost nothing (the wet-deck clearances
        are still computed)."""
        self.load_x = checked_load_x(self._hull, load_x)
        if not isinstance(loads, (bool, np.bool_)):
            raise ValueError(f"loads = {loads!r} must be True or False")
        self.loads = bool(loads)
        self._loads = None

    def _time_domain_loads(self):
        """The TimeDomainLoads of the current hull, load_x and point_x (prepared once, again
        after a change of any of them), or None if the database has no weight curve."""
        key = (self._hull, self.load_x, self.point_x)
        if getattr(self, "_loads", None) is None or self._loads[0] != key:
            loads = (TimeDomainLoads(self._hull, self.load_x, self.point_x)
                     if self.db.mass_per_length is not None else None)
            self._loads = (key, loads)
        return self._loads[1]

    # -- outputs --------------------------------------------------------------------------------
    def outputs(self):
        """Named outputs at the current state (names = FMU variable names, OUTPUT_NAMES).

        The loads (fmu_src.time_domain_loads) are 0 with ``loads = False``, NaN if the
        database has no weight curve
        (``mass_per_length``: databases written before issue 20; rebuild it), the wet-deck
        clearances NaN for a hull without a wet-deck (a monohull): the FMU built for such a
        database has no such variables (fmu_src.catamaran_slave.hull_variables)."""
        y3, y5, v3, v5 = self._y
        rad = self.radiation
        d = rad._detail()
        a3, a5 = d["heave_acceleration"], d["pitch_acceleration"]
        out = {"time": self.time, "heave": y3, "pitch": y5, "heave_velocity": v3,
               "pitch_velocity": v5}
        out.update(d)
        xb, xp = self._hull.x_bow, self.point_x
        z0, zb, zp = rad._elevations((0.0, xb, xp))
        out["wave_elevation_cg"] = z0
        for name, x, zeta in (("bow", xb, zb), ("point", xp, zp)):   # a point moves xi3 - x xi5
            out[f"{name}_vertical_displacement"] = y3 - x * y5
            out[f"{name}_vertical_velocity"] = v3 - x * v5
            out[f"{name}_vertical_acceleration"] = a3 - x * a5
            out[f"{name}_relative_motion"] = zeta - (y3 - x * y5)
        out["point_wave_elevation"] = zp
        out["encounter_frequency"], out["wavenumber"] = rad._output_frequencies()
        out["dropped_wave_energy_fraction"] = self.dropped_energy_fraction
        loads = self._time_domain_loads()
        if loads is None:
            out.update(dict.fromkeys(LOAD_OUTPUTS, float("nan")))
        elif self.loads:
            out.update(loads.outputs(rad.station_forces(d), a3, a5, self._ext3, self._ext5,
                                     y3, y5, zb, zp))
        else:                                           # loads off: 0, the clearances kept
            out.update(dict.fromkeys(LOAD_OUTPUTS[:6], 0.0))
            out.update(zip(LOAD_OUTPUTS[6:], loads.clearances(y3, y5, zb, zp)))
        return {k: float(out[k]) for k in OUTPUT_NAMES}


#: the name of the one simulator class before issue 19's composition (kept for imports)
SimulatorBase = StripSimulator
