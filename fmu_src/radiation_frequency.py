"""The frequency radiation model as a strategy of the one simulator (issue 19):
:class:`FrequencyRadiation`, the paper's coefficients A(w_e), B(w_e) at the encounter frequency
of one regular wave (eqs. 6-13, both ``radiation_form``s), its stage (eq. 25), its tables, its
wave phase (its own extra state) and its part of get/set_state.

The simulator (:class:`fmu_src.simulator_base.StripSimulator`; :class:`fmu_src.model.Simulator`
picks this strategy) owns the state, the parameters, the step driver, the ramp, the outputs;
this object reads them through its one back-reference ``sim``.  Conventions and equations:
fmu_src/model.py, docs/time_domain.md.
"""
from __future__ import annotations

import json
import math

import numpy as np

from .database import SectionDatabase, load_database
from .hull_tables import (_COL, _Q, WAVE_COLUMNS, Y_NAMES, HullModel, LinearSystem,
                          fractional_rows, lookup)
from .hydrostatic_rows import hydrostatic_force
from .physical_range import SimulationError, physical_range_of
from .ranges import _check_finite
from .sea_state import elevation_at, make_sea, one_component
from .section_densities import (diffraction, froude_krylov, hydrostatic, hydrostatic_linear,
                                radiation, radiation_split_inertia, wave_factor)
from .simulator_base import RadiationModel, force_detail
from .state_layout import STATE_LAYOUT
from .simulator_parameters import checked_forms, checked_motion_parameters
from .station_forces import StationForces, strip_station_forces
from .strip_theory import radiation_inertia_split
from .validity import ValidityMonitor, regular_steepness
from .viscous_damping import ViscousDamping

__all__ = ["FrequencyRadiation", "RADIATION_FORMS", "STATE_VERSION"]

RADIATION_FORMS = ("stabilised", "paper")
#: the layout of get_state (fmu_src.state_layout; this model's states before it: version 1)
STATE_VERSION = STATE_LAYOUT


class FrequencyRadiation(RadiationModel):
    """The frequency radiation model of :class:`fmu_src.simulator_base.StripSimulator`: the
    parameters of :class:`fmu_src.model.Simulator` (which documents them); ``sim`` the
    simulator (the one back-reference: its state, parameters, hull, ramp)."""

    radiation_model = "frequency"
    _stage4_at_next_start = False       # StripSimulator.step: the 4th stage at t + h

    def __init__(self, sim, db, wave_amplitude=0.03, wave_frequency=5.0, forward_speed=0.0,
                 mode="quasi_nonlinear", ramp_periods=5.0, sinkage=0.0, trim=0.0,
                 max_step_fraction=0.01, start_from_linear=False, point_x=0.0,
                 draught_refinement=8, draught_interpolation="pchip",
                 radiation_form="stabilised", froude_krylov_form="complete",
                 viscous_damping="off", viscous_damping_factor=1.0, hull_interaction="full",
                 excitation_form="paper", validity="warn", radiation_speed_terms="stf",
                 on_validity_warning=None, load_x=None, loads=True):
        self.sim = sim
        if not isinstance(db, SectionDatabase):
            db = load_database(db)
        self.sim.db = db
        self._refinement = int(draught_refinement)
        self._interpolation = draught_interpolation
        if radiation_form not in RADIATION_FORMS:
            raise ValueError(f"radiation_form = {radiation_form!r} is not one of "
                             f"{RADIATION_FORMS}")
        self.radiation_form = radiation_form
        self.froude_krylov_form = froude_krylov_form
        self._set_viscous(viscous_damping, viscous_damping_factor)
        self._set_parameters(wave_amplitude, wave_frequency, forward_speed, mode, ramp_periods,
                             sinkage, trim, max_step_fraction, start_from_linear, point_x)
        self.sim._hull = HullModel(db, self.sim.sinkage, self.sim.trim, self._refinement,
                                   self._interpolation, froude_krylov_form, hull_interaction,
                                   excitation_form, radiation_speed_terms)
        self.hull_interaction = hull_interaction
        self.excitation_form = excitation_form
        self.radiation_speed_terms = radiation_speed_terms
        self.sim._set_load_x(load_x, loads)
        self.sim._ramp_duration = None
        self._prepare()
        self.sim._start_at_rest()
        self._phase = one_component(self.sea)[2]     # the regular wave's phase: a state
        # validity checks once per step (fmu_src/validity.py): warn / error / ignore
        self.sim.validity = ValidityMonitor(validity, on_validity_warning).bind(db)
        if self.sim.start_from_linear:
            self._init_from_linear()

    # -- parameters ---------------------------------------------------------------------------
    def _set_parameters(self, wave_amplitude, wave_frequency, forward_speed, mode, ramp_periods,
                        sinkage, trim, max_step_fraction, start_from_linear, point_x):
        p = checked_motion_parameters(wave_amplitude, wave_frequency, forward_speed, mode,
                                      ramp_periods, sinkage, trim, max_step_fraction, point_x,
                                      "fraction of the encounter period")
        # the regular wave: a sea of one component (fmu_src.sea_state, as the memory model's
        # sea_state = "regular"); sim.wave_amplitude, sim.wave_frequency read it
        self.sea = make_sea("regular", None, p.pop("wave_amplitude"), p.pop("wave_frequency"))
        self._zeta0 = one_component(self.sea)[0]    # its amplitude as a float (the stages')
        for name, value in p.items():
            setattr(self.sim, name, value)
        self.sim.start_from_linear = bool(start_from_linear)

    def _set_viscous(self, viscous_damping, factor):
        p = checked_forms(viscous_damping=viscous_damping, viscous_damping_factor=factor)
        self.viscous_damping = p["viscous_damping"]
        self.viscous_damping_factor = p["viscous_damping_factor"]

    def _prepare_viscous(self):
        """Cross-flow drag (fmu_src.viscous_damping): quadratic in quasi-non-linear mode,
        Lorentz-linearised at the wave amplitude in linear mode (then also in the linear
        system, so that the linear steady state equals the frequency-domain solution)."""
        self._visc = None
        if self.viscous_damping == "off":
            return
        p = self._prep
        v = ViscousDamping(self.sim._hull, self.sim.wave_frequency, self.sim.forward_speed,
                           p.omega_e, p.k,
                           self.viscous_damping_factor)
        if self._linear:
            beq, bv, cv, fv, _ = v.lorentz(self._lin, self.sim.wave_amplitude)
            v.set_linear(beq)
            from dataclasses import replace
            self._lin = replace(self._lin, B_V=bv, C_V=cv, F_V=fv)
        self._visc = v

    def _prepare(self):
        hull = self.sim._hull
        self._prep = hull.prepare(self.sim.wave_frequency, self.sim.forward_speed)
        p = self._prep
        self.omega_e = p.omega_e
        self.k = p.k
        self.encounter_period = 2.0 * math.pi / p.omega_e
        if self.sim._ramp_duration is None:     # fixed by the first preparation (encounter period)
            self.sim._ramp_duration = self.sim.ramp_periods * self.encounter_period
        self._ramp_end = 0.0 if self.sim.start_from_linear else self.sim._ramp_duration
        self._linear = self.sim.mode == "linear"
        self._mass = hull.mass
        self._inertia = hull.inertia
        self._lin = hull.linear_system(self.sim.wave_frequency, self.sim.forward_speed, p)
        y = dict(zip(Y_NAMES, p.y_rest))
        self._h3_rest = y["h3"]
        self._h5_rest = y["h5"]
        L = self._lin
        y = dict(zip(Y_NAMES, p.y_rest))
        self._stabilised = self.radiation_form == "stabilised"
        self._w2 = p.omega_e * p.omega_e
        self._steep = regular_steepness(self._zeta0, self.k)   # fmu_src.validity
        self._lin_coeffs = tuple(float(v) for v in (
            L.A[0, 0], L.A[0, 1], L.A[1, 0], L.A[1, 1],
            L.B[0, 0], L.B[0, 1], L.B[1, 0], L.B[1, 1],
            L.C[0, 0], L.C[0, 1], L.C[1, 0], L.C[1, 1],
            L.F_FK[0].real, L.F_FK[0].imag, L.F_FK[1].real, L.F_FK[1].imag,
            L.F_D[0].real, L.F_D[0].imag, L.F_D[1].real, L.F_D[1].imag,
            y["A33_0"], y["A35_0"], y["A55_0"]))
        self._prepare_viscous()   # hook: viscous cross-flow drag (default off)

    def _init_from_linear(self):
        H = self._lin.response() * self.sim.wave_amplitude
        e = complex(math.cos(self._phase), -math.sin(self._phase))
        w = self.omega_e
        self.sim._y = [(H[0] * e).real, (H[1] * e).real, (-1j * w * H[0] * e).real,
                   (-1j * w * H[1] * e).real]

    # -- speed and wave changes (StripSimulator.set_forward_speed, set_wave) -------------------
    def _check_new_speed(self, U):
        self.sim._hull.check_frequency_and_speed(self.sim.wave_frequency, U)

    def _prepare_speed(self):
        self._prepare()

    def _set_wave_amplitude(self, amp):
        """After StripSimulator.set_wave changed the sea's amplitude to amp."""
        self._zeta0 = amp
        self._steep = regular_steepness(amp, self.k)
        if self._visc is not None and self._linear:
            self._prepare_viscous()     # Lorentz linearisation depends on zeta0

    def _set_wave_frequency(self, w0):
        """After StripSimulator.set_wave changed the sea's frequency to w0."""
        self._prepare()

    # -- state ----------------------------------------------------------------------------------
    def _state_extras(self):
        """This model's part of the state (fmu_src.state_layout, under "radiation"): the
        regular wave's phase and the parameters (the tables are derived from them)."""
        sim = self.sim
        return {
            "phase": self._phase, "wave_amplitude": sim.wave_amplitude,
            "wave_frequency": sim.wave_frequency, "forward_speed": sim.forward_speed,
            "mode": sim.mode, "ramp_periods": sim.ramp_periods, "sinkage": sim.sinkage,
            "trim": sim.trim, "max_step_fraction": sim.max_step_fraction,
            "start_from_linear": sim.start_from_linear, "point_x": sim.point_x,
            "draught_refinement": self._refinement,
            "draught_interpolation": self._interpolation, "radiation_form": self.radiation_form,
            "froude_krylov_form": self.froude_krylov_form,
            "viscous_damping": self.viscous_damping, "hull_interaction": self.hull_interaction,
            "excitation_form": self.excitation_form,
            "radiation_speed_terms": self.radiation_speed_terms,
            "viscous_damping_factor": self.viscous_damping_factor,
        }

    def _restore_extras(self, s, ramp_duration):
        """Restore :meth:`_state_extras` ``s`` (StripSimulator.set_state; ``ramp_duration``
        [s] the state's, before the tables are prepared; a missing key raises KeyError)."""
        self._set_parameters(s["wave_amplitude"], s["wave_frequency"], s["forward_speed"],
                             s["mode"], s["ramp_periods"], s["sinkage"], s["trim"],
                             s["max_step_fraction"], s["start_from_linear"], s["point_x"])
        if (int(s["draught_refinement"]) != self._refinement
                or s["draught_interpolation"] != self._interpolation
                or self.sim._hull.sinkage != self.sim.sinkage
                or self.sim._hull.trim != self.sim.trim
                or s.get("froude_krylov_form", "complete") != self.sim._hull.froude_krylov_form
                or s.get("hull_interaction", "full") != self.sim._hull.hull_interaction
                or s.get("excitation_form", "paper") != self.sim._hull.excitation_form
                or s.get("radiation_speed_terms", "stf")
                != self.sim._hull.radiation_speed_terms):
            self._refinement = int(s["draught_refinement"])
            self._interpolation = s["draught_interpolation"]
            self.froude_krylov_form = s.get("froude_krylov_form", "complete")
            self.hull_interaction = s.get("hull_interaction", "full")
            self.excitation_form = s.get("excitation_form", "paper")
            self.radiation_speed_terms = s.get("radiation_speed_terms", "stf")
            self.sim._hull = HullModel(self.sim.db, self.sim.sinkage, self.sim.trim,
                                       self._refinement, self._interpolation,
                                       self.froude_krylov_form, self.hull_interaction,
                                       self.excitation_form, self.radiation_speed_terms)
        if s["radiation_form"] not in RADIATION_FORMS:
            raise ValueError(f"radiation_form {s['radiation_form']!r} is not one of "
                             f"{RADIATION_FORMS}")
        self.radiation_form = s["radiation_form"]
        self._set_viscous(s.get("viscous_damping", "off"), s.get("viscous_damping_factor", 1.0))
        self.sim._ramp_duration = ramp_duration
        self._prepare()
        self._phase = _check_finite("phase", s["phase"], "rad")

    def _restored(self):
        """After StripSimulator.set_state restored the motion (nothing kept to forget)."""

    # -- dynamics -------------------------------------------------------------------------------
    def _rhs(self, t, theta, y3, y5, v3, v5, X=None, detail=False):
        """Accelerations (heave, pitch) of eq. (25) at time t, wave phase theta (and None: no
        extra states; X unused)."""
        sim = self.sim
        if t >= self._ramp_end:
            zr = self._zeta0
        else:
            zr = self._zeta0 * sim._ramp(t)
        a = zr * math.cos(theta)
        b = zr * math.sin(theta)
        if self._linear:
            (A33, A35, A53, A55, B33, B35, B53, B55, C33, C35, C53, C55,
             f3c, f3s, f5c, f5s, d3c, d3s, d5c, d5s, A33_0, A35_0, A55_0) = self._lin_coeffs
            h3 = -C33 * y3 - C35 * y5
            h5 = -C53 * y3 - C55 * y5
            ncl = ncs = 0.0
        else:
            (A33, A35, A53, A55, B33, B35, B53, B55, f3c, f3s, f5c, f5s, d3c, d3s, d5c, d5s,
             H3, H5, HL, HQ3, HQ5, ncl, ncs, A33_0, A35_0, A55_0) = lookup(self._prep, y3, y5, a, b)
            h3, h5 = hydrostatic_force(H3, H5, HL, HQ3, HQ5, y5, self._h3_rest, self._h5_rest)
            if ncl:
                sim.clamp_events += int(round(ncl))
        fk3 = f3c * a + f3s * b
        fk5 = f5c * a + f5s * b
        fd3 = d3c * a + d3s * b
        fd5 = d5c * a + d5s * b
        M = self._mass
        I55 = self._inertia
        if self._stabilised:
            m11, m12, m21, m22, r11, r12, r21, r22 = radiation_inertia_split(
                M, I55, A33, A35, A53, A55, A33_0, A35_0, A55_0)
            w2 = self._w2
            k3 = w2 * (r11 * y3 + r12 * y5)
            k5 = w2 * (r21 * y3 + r22 * y5)
        else:
            m11 = M + A33
            m12 = A35
            m21 = A53
            m22 = I55 + A55
            k3 = k5 = 0.0
        if self._visc is not None:     # hook: viscous cross-flow drag (fmu_src.viscous_damping)
            fv3, fv5 = self._visc.force(y5, v3, v5, a, b)
        else:
            fv3 = fv5 = 0.0
        r3 = fk3 + fd3 + h3 + sim._ext3 - B33 * v3 - B35 * v5 + k3 + fv3
        r5 = fk5 + fd5 + h5 + sim._ext5 - B53 * v3 - B55 * v5 + k5 + fv5
        det = m11 * m22 - m12 * m21
        if not det > 0.0:
            raise SimulationError(f"singular or non-positive mass matrix at t = {t:.6g} s "
                                  f"(det = {det:.6g}); radiation_form = {self.radiation_form!r}")
        acc3 = (m22 * r3 - m12 * r5) / det
        acc5 = (m11 * r5 - m21 * r3) / det
        if not detail:
            return acc3, acc5, None
        d = force_detail(
            acc3, acc5, (fk3, fk5), (fd3, fd5), (h3, h5), (sim._ext3, sim._ext5),
            (-((m11 - M) * acc3 + m12 * acc5 + B33 * v3 + B35 * v5) + k3,
             -(m21 * acc3 + (m22 - I55) * acc5 + B53 * v3 + B55 * v5) + k5), (fv3, fv5),
            round(ncl), round(ncs),
            zr / self._zeta0 if self._zeta0 > 0 else sim._ramp(t))
        # for station_forces (not an output): what the "stabilised" split clips
        d["_clipped_inertia"] = (self._clipped_inertia(m11, m12, m22, A33_0, A35_0, A55_0)
                                 if self._stabilised else None)
        return d

    def _step_plan(self):
        """What :meth:`StripSimulator.step` needs: h_max = max_step_fraction T_e, the stage
        :meth:`_rhs` (no extra states), the phase rate omega_e and the phase now."""
        return (self.sim.max_step_fraction * self.encounter_period, self._rhs, None, None,
                self.omega_e, self._phase, physical_range_of(self.sim), self._zeta0)

    # -- outputs --------------------------------------------------------------------------------
    def _time_terms(self, t, phase):
        """cs = R zeta0 (cos theta, sin theta) at time t and phase theta (fmu_src.sea_state.
        elevation_at; a, b of :func:`lookup`)."""
        zr = self._zeta0 * self.sim._ramp(t)
        return np.array((zr * math.cos(phase), zr * math.sin(phase)))

    def wave_elevation(self, x=0.0, t=None):
        """Incident wave elevation (ramped) at x [m] (scalar or array) at time t (default now;
        the phase now, eq. 2)."""
        return elevation_at(x, np.array((self.k,)),
                            self._time_terms(self.sim.time if t is None else t, self._phase))

    def validity_wave(self, t, phase):
        """For fmu_src.validity: (the bound of |zeta|, the elevation at the stations (function),
        None or the steepness message (function)) at time t and phase ``phase``."""
        zr = self._zeta0 * self.sim._ramp(t)
        return zr, (lambda: elevation_at(self.sim._hull.x, np.array((self.k,)),
                                         self._time_terms(t, phase))), self._steep

    def _detail(self):
        """The accelerations and force parts of eq. (25) at the current state (outputs)."""
        y3, y5, v3, v5 = self.sim._y
        return self._rhs(self.sim.time, self._phase, y3, y5, v3, v5, detail=True)

    def _elevations(self, xs):
        """The (ramped) incident elevation at the points xs [m] now (eq. 2)."""
        return self.wave_elevation(np.array(xs))

    def _output_frequencies(self):
        return self.omega_e, self.k

    def _clipped_inertia(self, m11, m12, m22, A33_0, A35_0, A55_0):
        """(d11, d12, d22): the "stabilised" split's inertia minus M + A(U = 0), exactly 0
        where radiation_inertia_split does not clip."""
        M, I55 = self._mass, self._inertia
        return (0.0 if m11 == M + A33_0 else m11 - M - A33_0,
                0.0 if m12 == A35_0 else m12 - A35_0,
                0.0 if m22 == I55 + A55_0 else m22 - I55 - A55_0)

    def _station_rest_values(self):
        """What station_forces needs at rest, kept per prepared table (self._prep): the
        lookup's values at rest, the rest buoyancy n rho g S(d_rest), the restoring's Bw, S,
        M1 at rest (linear mode), the linear system's added masses, the end vector e."""
        c = getattr(self, "_rest_cache", None)
        if c is not None and c[0] is self._prep:
            return c[1]
        hull, p = self.sim._hull, self._prep
        sv = hull.section_values(p)
        d_r = hull.d_rest
        e = np.zeros(hull.x.size)
        e[0], e[-1] = -1.0, 1.0
        A = dict(zip(("A33", "A35", "A53", "A55"), self._lin_coeffs[:4]))
        A.update(zip(("A33_0", "A35_0", "A55_0"), self._lin_coeffs[20:23]))
        rest = {"values": sv, "buoyancy": hull.rho * hull.g * hull.n_hulls * sv["S"],
                "Bw": hull._interp_rows(hull.Bw_levels, d_r),
                "S": hull._interp_rows(hull.S_fine, d_r),
                "M1": hull._interp_rows(hull.M1_fine, d_r), "A": A, "e": e}
        self._rest_cache = (p, rest)
        return rest

    def _section_rows(self, heave, pitch, a, b):
        """The per-station values of HullModel.section_values at a state (the same rows and
        interpolation: hull_tables.fractional_rows, as :func:`lookup`), as views: column c of the wave rows
        (draught of eq. 3) or of the static rows (calm-water draught) by name."""
        p, n = self._prep, self.sim._hull.n_x
        u = fractional_rows(p, heave, pitch, a, b)
        u[n:] -= n * self.sim._hull.fine.size
        j = u.astype(np.intp)
        G = p.values.take(j, axis=0)
        V = G[:, _Q:] * (u - j)[:, None]
        V += G[:, :_Q]
        wave, static = V[:n], V[n:]
        return {c: (wave[:, i] if c in WAVE_COLUMNS else static[:, i]) for c, i in _COL.items()}

    def station_forces(self, detail=None) -> StationForces:
        """Per-station force densities at the current state (fmu_src.station_forces,
        docs/loads.md s. 6): the sectional values of :meth:`_rhs`'s lookup (at the draught of
        eq. 3 in quasi-non-linear mode, at rest in linear mode) through
        fmu_src.section_densities, so ``resultant(part)`` equals the heave_force_<part> /
        pitch_moment_<part> outputs to round-off (tests/test_station_forces.py).  Radiation
        (eqs. 6-13 or Gerritsma-Beukelman): "paper" the frequency-form density with the U xi5
        of V written as -U xi5''/w_e^2 (as the coefficients carry it); "stabilised" the same
        density of the harmonic motion (xi'' -> -w_e^2 xi) plus the zero-speed inertia
        -a33 (E3 - x E5), E = xi'' + w_e^2 xi (and, if the split clips its inertia, the
        clipped part's force spread uniformly).  ``detail``: :meth:`_detail` if the caller
        has it."""
        d = self._detail() if detail is None else detail
        a3, a5 = d["heave_acceleration"], d["pitch_acceleration"]
        y3, y5, v3, v5 = self.sim._y
        hull, p = self.sim._hull, self._prep
        x, U, w, k, th = hull.x, self.sim.forward_speed, self.omega_e, self.k, self._phase
        zr = self._zeta0 * self.sim._ramp(self.sim.time)
        a, b = zr * math.cos(th), zr * math.sin(th)
        rest = self._station_rest_values()
        wave = wave_factor(x, k, zr, th)
        if self._linear:
            sv = rest["values"]
            qh, mh = hydrostatic_linear(rest["Bw"], rest["S"], rest["M1"], hull.zg,
                                        hull.n_hulls, hull.rho, hull.g, x, y3, y5)
            y = rest["A"]
        else:
            sv = self._section_rows(y3, y5, a, b)
            qh, mh = hydrostatic(sv["S"], sv["M1"], sv["SP"], sv["M1P"], hull.zg, hull.n_hulls,
                                 hull.rho, hull.g, y5)
            qh -= rest["buoyancy"]                                  # minus the rest buoyancy
            y = (dict(zip(Y_NAMES, lookup(p, y3, y5, a, b)))
                 if self._stabilised and d.get("_clipped_inertia") is None else None)
        qk, mk = froude_krylov(sv["fk"], sv["fkm"], k, wave,
                               complete=hull.froude_krylov_form == "complete", real=True)
        qd, Gd = diffraction(sv["fdre"] + 1j * sv["fdim"], w, U, wave, real=True,
                             form=hull.excitation_form, omega_0=self.sim.wave_frequency)
        st = hull.radiation_speed_terms
        zero = np.zeros(x.size)
        mr = zero
        if self._stabilised:        # the split of eq. (1): radiation_inertia_split
            w2 = self._w2
            qr, Gr = radiation(sv["a"], sv["b"], w, U, x, v3, v5, y5, -w2 * y3, -w2 * y5, st)
            e3, e5 = a3 + w2 * y3, a5 + w2 * y5
            qr = qr + radiation_split_inertia(sv["a"], x, e3, e5)
            if d.get("_clipped_inertia") is not None:     # _rhs's, of this very state
                d11, d12, d22 = d["_clipped_inertia"]
            else:
                m11, m12, _, m22 = radiation_inertia_split(
                    self._mass, self._inertia, y["A33"], y["A35"], y["A53"], y["A55"],
                    y["A33_0"], y["A35_0"], y["A55_0"])[:4]
                d11, d12, d22 = self._clipped_inertia(m11, m12, m22, y["A33_0"], y["A35_0"],
                                                      y["A55_0"])
            if d11 or d12 or d22:   # the clipped inertia's force, spread uniformly
                f3, f5 = -(d11 * e3 + d12 * e5), -(d12 * e3 + d22 * e5)
                wt = hull.weights.sum()
                qr = qr + f3 / wt
                mr = zero + (f5 + f3 * hull.weights.dot(x) / wt) / wt
        else:
            qr, Gr = radiation(sv["a"], sv["b"], w, U, x, v3, v5, -a5 / self._w2, a3, a5, st)
        qv = zero
        if self._visc is not None:  # fmu_src.viscous_damping: -c |v_r| v_r (c has the weight)
            v = self._visc
            vr = v.relative_velocity(y5, v3, v5, a, b)
            qv = -(v.linear * vr if v.linear is not None else v.c * np.abs(vr) * vr) / hull.weights
        return strip_station_forces(x, hull.weights, rest["e"], (qh, mh), (qk, mk), (qd, Gd),
                                    (qr, Gr, mr), qv)

    # -- diagnostics ----------------------------------------------------------------------------
    @property
    def linear_system(self) -> LinearSystem:
        return self._lin

    @property
    def growth_rate(self):
        """Largest eigenvalue real part [1/s] of the frozen linear system in this
        radiation_form (> 0: free motions grow; see LinearSystem.growth_rate)."""
        return self._lin.growth_rate(self.radiation_form)

    def coefficients(self):
        """A, B (2x2) and the hydrostatic force terms at the current state (diagnostics)."""
        y3, y5, v3, v5 = self.sim._y
        zr = self._zeta0 * self.sim._ramp(self.sim.time)
        if self.sim.mode == "linear":
            return {"A": self._lin.A.copy(), "B": self._lin.B.copy(), "C": self._lin.C.copy()}
        y = dict(zip(Y_NAMES, lookup(self._prep, y3, y5, zr * math.cos(self._phase),
                                     zr * math.sin(self._phase))))
        return {"A": np.array([[y["A33"], y["A35"]], [y["A53"], y["A55"]]]),
                "B": np.array([[y["B33"], y["B35"]], [y["B53"], y["B55"]]]), "y": y}
