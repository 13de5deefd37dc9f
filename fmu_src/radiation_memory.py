"""The memory radiation model as a strategy of the one simulator (issue 19):
:class:`MemoryRadiation`, Cummins with memory states, in regular or irregular head seas.
The simulator (:class:`fmu_src.simulator_base.StripSimulator`; :class:`fmu_src.sea_simulator.
SeaSimulator` picks this strategy) owns the rigid-body state, the parameters (``params``), the
step driver, the ramp and the outputs; this object owns the sea, the memory fit, its tables,
the stage functions and the memory states (its extra states), and reads the simulator's through
its one back-reference ``sim``.

Runs inside the FMU: numpy (and the scipy-based reader) only.  Same conventions, hull data and
hydrostatics as :mod:`fmu_src.model` (pitch positive BOW DOWN; a hull point at x moves vertically
by heave - x*pitch); the waves are a sum of components (:mod:`fmu_src.sea_state`), the exciting
force their sum (:mod:`fmu_src.irregular_excitation`) and the radiation force the Cummins form
with the forward-speed operator (:mod:`fmu_src.memory_radiation`, docs/time_domain.md):

    V(x,t) = xi3' - x xi5' + U xi5,  f = -d/dt (a_inf V + mu) + U d/dx P_c     (per station)
    F3 = -int (a_inf V' + r) dx + U [P_c]_L
    F5 =  int x (a_inf V' + r) dx - U [x P_c]_L + U int P_c dx       (r = d mu/dt)

mu the memory momentum of the input V - (1 - s) U xi5 and P_c = a_inf V (+ mu when convected),
the switches s and the convection of the forward-speed form ``memory_speed_terms``
(:mod:`fmu_src.memory_speed`; default "stf": s = 1, mu convected; "convected": s = 0).

The a_inf V' part with V' = xi3'' - x xi5'' + U xi5' is moved to the left-hand side: the inertia
matrix M + A_inf (A_inf = int a_inf (1, -x; -x, x^2) dx) is symmetric and positive.  Linear mode:
every coefficient at the at-rest draught; quasi-non-linear: a_inf, the residues of the memory
fit and the exciting-force coefficients at the instantaneous draught d = d_rest + zeta - (xi3 -
x xi5) of every station with zeta the summed elevation (paper eq. 3), the hydrostatic force the
exact buoyancy integral of :func:`fmu_src.model.hydrostatic_force_terms`.

"""
from __future__ import annotations

import json
import math
import weakref

import numpy as np

try:            # np.interp without its Python wrapper (the same C function; numpy >= 2 / 1.x)
    from numpy._core.multiarray import interp as _interp
except ImportError:  # pragma: no cover
    try:
        from numpy.core.multiarray import interp as _interp
    except ImportError:
        _interp = np.interp

from .database import SectionDatabase, load_database
from .hydrostatic_rows import HYDROSTATIC_SLICE, HydrostaticRows, hydrostatic_force
from .irregular_excitation import excitation_tables, exciting_forces, station_weight_rows
from .memory_radiation import (fit_database, memory_fit_problem, memory_pole_layout,
                               memory_pole_rates, memory_readout, per_distinct_pole,
                               station_states)
from .memory_speed import (MEMORY_SPEED_TERMS, MEMORY_SPEED_TERMS_DEFAULT, memory_speed_form,
                           static_pitch_stiffness, static_stiffness_problem,
                           zero_frequency_readout)
from .model import (OUTPUT_NAMES, Y_NAMES, HullModel, SimulationError,
                    _check_choice, _check_finite, lookup, wave_frequency_range,
                    forward_speed_range)
from .simulator_base import RadiationModel, force_detail
from .simulator_parameters import checked_forms, checked_motion_parameters
from .station_forces import StationForces, strip_station_forces
from .sea_options import (CrossFlowDrag, component_diffraction, has_speed_terms,
                          memory_speed_terms_problem, radiation_coefficients,
                          with_candidate_poles)
from .sea_state import SEA_STATES, elevation_at, make_sea
from .state_layout import STATE_LAYOUT
from .step_rule import etd_coefficients, force_frequency, internal_step
from .physical_range import physical_range_of
from .validity import (SEA_STATE_STEEPNESS, ValidityMonitor, breaking_steepness_problem,
                       regular_steepness)

__all__ = ["MemoryRadiation", "RADIATION_MODELS", "SEA_OUTPUT_NAMES", "radiation_fit",
           "install_fits"]


RADIATION_MODELS = ("frequency", "memory")
#: the layout of get_state (fmu_src.state_layout; this model's states before it: version 2,
#: the memory states per distinct pole and input signal, issue 21; 1: per station, refused)
SEA_STATE_VERSION = STATE_LAYOUT
SEA_OUTPUT_NAMES = OUTPUT_NAMES          # the same names as the regular-wave Simulator

_FITS = weakref.WeakKeyDictionary()
MEMORY_INTEGRATOR_MISSING = ("the memory fit has no integrator state (pole 0, the last state of "
                             "every station): the exponential RK4 of the memory states reads "
                             "each station's forcing there")
#: speed_dependent fits kept per database (the most recent speeds)
_SPEED_FITS_KEPT = 8


def radiation_fit(db: SectionDatabase, hull: HullModel, hull_interaction="full",
                  forward_speed=0.0, memory_fit="smooth"):
    """The memory fit of ``db`` (computed once per database object, hull_interaction and
    memory_fit, at load); "speed_dependent": once per forward speed, on kernels that do not
    change with the speed (the full candidate pole set, fmu_src.sea_options), so the memory
    states carry over a speed change; the last few speeds kept."""
    fits = _FITS.setdefault(db, {})
    key = (hull_interaction, float(forward_speed) if hull_interaction == "speed_dependent"
           else None, memory_fit)
    if key not in fits:
        a, b, ainf = radiation_coefficients(db, hull, hull_interaction, forward_speed)
        fit = fit_database(db, hull.levels, hull._pad, added_mass=a, radiation_damping=b,
                           added_mass_infinite=ainf, method=memory_fit)
        if hull_interaction == "speed_dependent":
            fit = with_candidate_poles(fit, float(db.omega[-1]))
            old = [k for k in fits if k[0] == "speed_dependent" and k[2] == memory_fit]
            for k in old[:max(0, len(old) - _SPEED_FITS_KEPT + 1)]:
                del fits[k]
        fits[key] = fit
    return fits[key]


def install_fits(db: SectionDatabase, fits):
    """Put precomputed memory fits of ``db`` in :func:`radiation_fit`'s cache, ``fits`` =
    {(hull_interaction, None, memory_fit): RadiationFit} (the FMU's shipped fits,
    fmu_src/fit_resource.py); a SeaSimulator on this database object then uses them instead of
    fitting."""
    _FITS.setdefault(db, {}).update(fits)


class MemoryRadiation(RadiationModel):
    """The memory radiation model of :class:`fmu_src.simulator_base.StripSimulator`: the
    parameters of :class:`fmu_src.sea_simulator.SeaSimulator` (which documents them); ``sim``
    the simulator (the one back-reference: its state, parameters, hull, ramp)."""

    PARAMETERS = ("sea_state", "wave_amplitude", "wave_frequency", "significant_wave_height",
                  "peak_period", "peak_enhancement", "wave_seed", "wave_components",
                  "wave_table", "forward_speed", "mode", "ramp_periods", "sinkage", "trim",
                  "max_step_fraction", "point_x", "froude_krylov_form", "validity",
                  "viscous_damping", "viscous_damping_factor", "hull_interaction",
                  "excitation_form", "radiation_speed_terms", "memory_speed_terms", "load_x",
                  "loads")

    #: quasi-non-linear stages by :meth:`_rhs_fast` (False: the reference :meth:`_rhs`, the
    #: equations as written; the same results to round-off, benchmarks/bench_irregular.py)
    fused_stage = True
    #: the memory states by the exponential RK4 of Cox & Matthews (False: classical RK4 on them
    #: too, the integrator before issue 21, stable only for |p| h <= 2.6; benchmarks)
    exponential_memory = True
    _preparing = False
    radiation_model = "memory"

    def __init__(self, sim, db, sea_state="regular", wave_amplitude=0.03, wave_frequency=5.0,
                 significant_wave_height=0.0, peak_period=1.0, peak_enhancement=3.3,
                 wave_seed=1, wave_components=150, wave_table="", forward_speed=0.0,
                 mode="quasi_nonlinear", ramp_periods=5.0, sinkage=0.0, trim=0.0,
                 max_step_fraction=0.02, point_x=0.0, froude_krylov_form="complete",
                 validity="warn", viscous_damping="off", viscous_damping_factor=1.0,
                 hull_interaction="full", excitation_form="paper", radiation_speed_terms="stf",
                 memory_fit="smooth", memory_speed_terms=MEMORY_SPEED_TERMS_DEFAULT,
                 on_validity_warning=None, load_x=None, loads=True):
        self.sim = sim
        if not isinstance(db, SectionDatabase):
            db = load_database(db)
        self.sim.db = db
        if sea_state not in SEA_STATES:
            raise ValueError(f"sea_state = {sea_state!r} is not one of {SEA_STATES}")
        forms = checked_forms(froude_krylov_form, viscous_damping, viscous_damping_factor,
                              hull_interaction, excitation_form, radiation_speed_terms)
        problem = memory_fit_problem(memory_fit)
        if problem:
            raise ValueError(problem)
        _check_choice("memory_speed_terms", memory_speed_terms, MEMORY_SPEED_TERMS)
        self._speed_form = memory_speed_form(memory_speed_terms)
        problem = memory_speed_terms_problem(radiation_speed_terms)
        if problem:
            raise ValueError(problem)
        motion = checked_motion_parameters(wave_amplitude, wave_frequency, forward_speed, mode,
                                           ramp_periods, sinkage, trim, max_step_fraction,
                                           point_x)
        self.sim.params = dict(
            sea_state=sea_state, wave_amplitude=motion["wave_amplitude"],
            wave_frequency=motion["wave_frequency"],
            significant_wave_height=_check_finite("significant_wave_height",
                                                  significant_wave_height, "m"),
            peak_period=_check_finite("peak_period", peak_period, "s"),
            peak_enhancement=_check_finite("peak_enhancement", peak_enhancement),
            wave_seed=int(wave_seed), wave_components=int(wave_components),
            wave_table=str(wave_table),
            forward_speed=motion["forward_speed"], mode=mode,
            ramp_periods=motion["ramp_periods"], sinkage=motion["sinkage"],
            trim=motion["trim"], max_step_fraction=motion["max_step_fraction"],
            point_x=motion["point_x"],
            froude_krylov_form=froude_krylov_form, validity=validity,
            viscous_damping=viscous_damping,
            viscous_damping_factor=forms["viscous_damping_factor"],
            hull_interaction=hull_interaction, excitation_form=excitation_form,
            radiation_speed_terms=radiation_speed_terms, memory_fit=memory_fit,
            memory_speed_terms=memory_speed_terms)
        # validity checks once per step (fmu_src/validity.py), as in the regular Simulator
        self.sim.validity = ValidityMonitor(validity, on_validity_warning).bind(db)
        p = self.sim.params
        self.sim.mode = mode
        self.sim.point_x = p["point_x"]
        self.sim._hull = hull = HullModel(db, p["sinkage"], p["trim"])
        self.sim._set_load_x(load_x, loads)        # the cut of the load outputs (simulator_base)
        self.x = hull.x
        self._fit_speed = p["forward_speed"]
        self.fit = radiation_fit(db, hull, hull_interaction, self._fit_speed, memory_fit)
        self._wb = station_weight_rows(self.x)                 # (4, n_x): w, wx, e, ex
        self._wbuf = np.empty((4, 2 * self.x.size))
        self._wbuf[:, 0::2] = self._wb
        self._wxx = self._wb[0] * self.x * self.x
        # the stage's draughts d = (1, xi3, xi5) . (d_rest + zeta, -1, x): row 0 per time
        self._Md = np.stack((np.zeros(self.x.size), -np.ones(self.x.size), self.x))
        self._yv = np.ones(3)
        self._levels = hull.levels
        self._lev_index = np.arange(hull.levels.size, dtype=float)
        self._radiation_tables()
        self.sim.forward_speed = p["forward_speed"]
        self._make_sea()
        self._prepare_speed()
        tp = 2.0 * math.pi / self._peak_we
        self.sim._ramp_duration = p["ramp_periods"] * tp
        self._Y = np.zeros((2, self._poles.size), dtype=complex)   # (Y_a, Y_b) per pole
        self.sim._start_at_rest()
        self._set_phase_reference(0.0, self.sea.phase)

    # -- preparation ----------------------------------------------------------------------------
    def _radiation_tables(self):
        """Rows (station, level): a_inf, the read-out rho (n_u) and m (n_u) on the distinct
        poles of the memory states (fmu_src.memory_radiation.memory_pole_layout), value and
        slope along the draught (linear interpolation between the levels)."""
        f = self.fit
        n_x, n_lev, _ = f.weights.shape
        if not np.all(f.state_poles[:, -1] == 0):        # the step reads N there
            raise ValueError(MEMORY_INTEGRATOR_MISSING)
        poles, self._pole_index = memory_pole_layout(f.state_poles)
        self._poles = poles
        self._i0 = int(np.flatnonzero(poles == 0)[0])    # the integrator's pole
        rho, m = (per_distinct_pole(v, self._pole_index, poles.size) for v in f.readout())
        self._readout_u = rho, m
        v = np.concatenate((f.a_inf[..., None].astype(complex), rho, m), axis=2)
        sl = np.zeros_like(v)
        sl[:, :-1] = v[:, 1:] - v[:, :-1]
        self._nr = v.shape[2]
        self._rad_table = np.ascontiguousarray(
            np.concatenate((v, sl), axis=2).reshape(n_x * n_lev, 2 * self._nr))
        self._row0 = np.arange(n_x) * n_lev
        j, t = self._level_index(self.sim._hull.d_rest)
        self._rad_rest = self._radiation_readout(j, t)
        if hasattr(self, "_fast_rows") and not self._preparing:
            self._fast_tables()

    def _radiation_readout(self, j, t):
        """(a_inf, rho, m) at fractional level index j + t of every station (rho, m (n_x, n_u)
        on the distinct poles)."""
        nr = self._nr
        G = self._rad_table.take(self._row0 + j, axis=0)
        V = G[:, :nr] + t[:, None] * G[:, nr:]
        P1 = (nr - 1) // 2
        return V[:, 0].real, V[:, 1:1 + P1], V[:, 1 + P1:]

    def _level_index(self, d):
        u = np.fmax(np.interp(d, self._levels, self._lev_index), 0.0)   # NaN -> 0, as in C
        j = np.minimum(u.astype(np.intp), self._levels.size - 2)
        return j, u - j

    def _omega_range(self, U):
        return wave_frequency_range(self.sim.db, U)

    def _make_sea(self):
        p = self.sim.params
        lo, hi = self._omega_range(self.sim.forward_speed)
        self.sea = make_sea(p["sea_state"], (lo, hi), p["wave_amplitude"], p["wave_frequency"],
                            p["significant_wave_height"], p["peak_period"],
                            p["peak_enhancement"], p["wave_seed"], p["wave_components"],
                            p["wave_table"])
        if p["sea_state"] == "regular":
            self.sim._hull.check_frequency_and_speed(p["wave_frequency"], self.sim.forward_speed)

    def _prepare_speed(self):
        """Everything that depends on the forward speed: encounter frequencies, excitation
        tables, static lookup tables, time step."""
        U = self.sim.forward_speed
        g = self.sim.db.g
        sea = self.sea
        p = self.sim.params
        if p["hull_interaction"] == "speed_dependent" and U != self._fit_speed:
            # hook: blended coefficients refitted at the new speed (same poles: X carries over)
            self.fit = radiation_fit(self.sim.db, self.sim._hull, "speed_dependent", U,
                                     self.sim.params["memory_fit"])
            self._fit_speed = U
            self._preparing = True             # the fast tables follow at the end
            poles = self._poles
            try:
                self._radiation_tables()
            finally:
                self._preparing = False
            if not np.array_equal(poles, self._poles):       # with_candidate_poles keeps them
                raise ValueError("the memory fit at the new speed has other poles than the "
                                 "memory states")
        lo, hi = self._omega_range(U)
        w0 = sea.frequency
        outside = (w0 < lo * (1 - 1e-9)) | (w0 > hi * (1 + 1e-9))
        bad = np.flatnonzero(outside)
        if bad.size and p["sea_state"] in ("regular", "table"):
            raise ValueError(f"forward_speed = {U:.6g} m/s: {bad.size} wave component(s) lie "
                             f"outside the database range [{lo:.6g}, {hi:.6g}] rad/s (e.g. "
                             f"{w0[bad[0]]:.6g} rad/s); the allowed forward_speed range is "
                             f"[0, {forward_speed_range(self.sim.db, float(w0.max()))[1]:.6g}] m/s")
        self.k = sea.wavenumber(g)
        self.we = sea.encounter_frequency(U, g)
        self._we2 = np.concatenate((self.we, self.we))
        self._amp2 = np.concatenate((sea.amplitude, sea.amplitude))
        self._set_speed_term_vector()
        kx = np.outer(self.x, self.k)
        self._E = np.concatenate((np.cos(kx), -np.sin(kx)), axis=1)       # zeta = E @ cs
        fd = None
        if p["hull_interaction"] != "full" or p["excitation_form"] != "paper":
            # hook: per-component coefficient forms (fmu_src.sea_options), not in the hot path
            fd = component_diffraction(self.sim.db, self.sim._hull, self.k, self.we,
                                       sea.frequency, U,
                                       p["hull_interaction"], p["excitation_form"])
        rows = excitation_tables(self.sim.db, self.sim._hull._pad, self.x, self.k, self.we,
                                 p["froude_krylov_form"], diffraction=fd)
        self._forced = self._force_components(outside)
        rows[..., np.tile(outside, rows.shape[2] // outside.size)] = 0.0
        n_x, n_lev, L = rows.shape
        sl = np.zeros_like(rows)
        sl[:, :-1] = rows[:, 1:] - rows[:, :-1]
        self._wave_table = np.ascontiguousarray(
            np.concatenate((rows, sl), axis=2).reshape(n_x * n_lev, 2 * L))
        j, t = self._level_index(self.sim._hull.d_rest)
        G = self._wave_table[self._row0 + j]
        self._Y_rest = self._wb @ (G[:, :L] + t[:, None] * G[:, L:])
        self._L = L
        ipk = int(np.argmin(np.abs(sea.frequency - sea.peak_frequency)))
        self._peak_we = float(sea.encounter_frequency(U, g)[ipk]) if sea.frequency.size else 1.0
        self.omega_e = self._peak_we
        self.k_peak = float(sea.peak_frequency ** 2 / g)
        flo, fhi = wave_frequency_range(self.sim.db, U)
        self._static = self.sim._hull.prepare(0.5 * (flo + fhi), U)
        y = dict(zip(Y_NAMES, self._static.y_rest))
        self._h3_rest, self._h5_rest = y["h3"], y["h5"]
        self._C = self.sim._hull.restoring_matrix()
        self._hmax = self._step_rule()
        self._drag = None          # hook: viscous cross-flow drag (fmu_src.sea_options)
        if p["viscous_damping"] == "on":
            self._drag = CrossFlowDrag(self.sim._hull, U, sea.frequency, self.k,
                                       p["viscous_damping_factor"])
        self._steepness_check()
        self._fast_tables()

    def _step_rule(self):
        """The internal step h_max (fmu_src/step_rule.py, docs/time_domain.md 13.5)."""
        ainf = self._rad_rest[0]
        inertia = (self.sim._hull.mass + self._wb[0].dot(ainf),
                   self.sim._hull.inertia + self._wxx.dot(ainf))
        q = (self.sim.forward_speed / self.we if has_speed_terms(self.sim.params["excitation_form"])
             else np.zeros(self.we.size))
        stiffness = (self._C[0, 0], self._C[1, 1])
        self.omega_force = force_frequency(self.we, self.sea.amplitude, self._Y_rest, q,
                                           stiffness, inertia, self._forced)
        return internal_step(self.sim.params["max_step_fraction"], self.omega_force, stiffness,
                             inertia)

    def _force_components(self, outside):
        """The components the forces use (bool (n,)): those inside the database's omega and
        wavenumber axes at this speed; the others are carried by the waves (elevation outputs,
        relative motions, quasi-non-linear draughts, the viscous drag's wave velocity) but have
        no exciting-force coefficients (their table columns are 0, docs/time_domain.md 11.1).
        Sets :attr:`dropped_energy_fraction`, their share of the sea's energy (at the initial
        speed the spectrum's energy outside the range: make_sea's whole sea)."""
        e = self.sea.amplitude ** 2
        total = float(e.sum())
        kept = 1.0 - float(e[outside].sum()) / total if total > 0 else 1.0
        self.sim.dropped_energy_fraction = 1.0 - (1.0 - self.sea.dropped_energy_fraction) * kept
        return ~outside

    def _fast_tables(self):
        """Tables of the fast stage (:meth:`_rhs_fast`, quasi-non-linear): the station weights,
        the speed terms and the linear interpolation along the draught folded into the rows, so a
        stage needs only the two sums F3, F5 of each part.  Per (station, level) row, value then
        slope (the next level minus this one):

        * waves (2, 2, 2n): the heave and pitch exciting force per (a cos theta, a sin theta):
          w (FK + D) + e Dq and -wx (FK + D) + w FKm + (w - ex) Dq, Dq = (q Im D, -q Re D) the
          speed terms q_j = U/omega_e_j of eqs. 18-20 (0 without them; model.exciting_force_
          coefficients), FKm the horizontal Froude-Krylov moment ("complete");
        * memory (2, 2 n_u): (Re, -Im) of h = -w rho + c U e m and wx rho + c U (w - ex) m
          (c = 1 when the form convects the memory, else 0) on the distinct poles, so that the
          memory force Re sum_ip h_ip x_ip (the -int r dx + U [mu]_L, int x r dx - U [x mu]_L +
          U int mu dx of section 13.2) is Re sum_p (sum_i h_ip) Y_a,p - (sum_i x_i h_ip) Y_b,p;
        * a_inf (2, 7): a_inf times w, wx, wxx, e, ex, w - ex, (w - ex) x.

        Linear mode: the same rows at the at-rest draught summed over the stations once per
        speed (:meth:`_stage_linear`: one product with the time vector, one with the memory
        states per stage).
        """
        self._invalidate_caches()
        n = self.we.size
        n2 = 2 * n
        wb = self._wb
        self._xneg = -self.x
        w, wx, e, ex = (v[:, None, None] for v in wb)
        n_x = self.x.size
        rows = self._wave_table.reshape(n_x, -1, 2, self._L)[:, :, 0]      # values
        FK, D = rows[..., :n2], rows[..., n2:2 * n2]
        q = (self.sim.forward_speed / self.we if has_speed_terms(self.sim.params["excitation_form"])
             else np.zeros(n))
        Dq = np.concatenate((q * D[..., n:], -q * D[..., :n]), axis=-1)
        heave = w * (FK + D) + e * Dq
        pitch = -wx * (FK + D) + (w - ex) * Dq
        if self._L > 2 * n2:                   # froude_krylov_form "complete"
            pitch = pitch + w * rows[..., 2 * n2:]
        wave = self._with_slopes(np.stack((heave, pitch), axis=2))
        rho, m = self._readout_u                                   # (n_x, n_lev, n_u)
        U = self.sim.forward_speed
        Uc = U if self._speed_form.convect_memory else 0.0
        h = np.stack((-w * rho + Uc * e * m, wx * rho + Uc * (w - ex) * m), axis=2)
        mem = np.stack((h.real, -h.imag), axis=-1).reshape(h.shape[:2] + (-1,))
        w, wx, e, ex = wb
        K = np.stack((w, wx, wx * self.x, e, ex, w - ex, (w - ex) * self.x), axis=1)
        ainf = self.fit.a_inf[..., None] * K[:, None, :]
        # per (station, level): the wave rows (2, 2, 2n) in one table (their product with the
        # time vector is one matrix-vector product over the gathered stations), the a_inf (7)
        # and memory rows (2 forces x (Re, -Im) x n_u) in the other, value then slope: one
        # product with the level weights and the level weights times -x gives every a_inf sum
        # and the memory force's coefficients of Y_a and Y_b
        self._fast_wave = np.ascontiguousarray(wave.reshape(wave.shape[0], -1))
        rows = self._with_slopes(np.concatenate((ainf, mem), axis=2))
        self._fast_rows = np.ascontiguousarray(rows.reshape(rows.shape[0], -1))
        # level weights: row 0 [1, t_0, 1, t_1, ...] (value + t * slope), row 1 the same
        # times -x_i (the coefficients of Y_b)
        self._tt = np.ones((2, 2 * n_x))
        self._tt2 = self._tt[0]
        self._xneg2 = np.repeat(self._xneg, 2)
        self._row0l = self._row0.tolist()
        # the hydrostatic rows of hull_tables.lookup at the calm-water draughts (fmu_src.
        # hydrostatic_rows; their rest values by the same arithmetic: 0 at rest)
        self._hydro = HydrostaticRows(self._static, n_x)
        self._hydrostatic_terms = self._hydro.terms       # bound once (the stage's hot path)
        self._mass, self._inertia = self.sim._hull.mass, self.sim._hull.inertia
        if self.sim.mode == "linear":             # every row at rest, summed over the stations
            j, t = self._level_index(self.sim._hull.d_rest)
            self._tt2[1::2] = t
            np.multiply(self._tt2, self._xneg2, out=self._tt[1])
            self._gather_rows(j.tolist())
            self._lin_wave = self._tt2.dot(self._Gw.reshape(2 * n_x, -1)).reshape(2, -1)
            c = self._tt.dot(self._G2)
            self._lin_ainf = c[0, :7].tolist()
            self._lin_mem = np.ascontiguousarray(
                c[:, 7:].reshape(2, 2, -1).transpose(1, 0, 2).reshape(2, -1))
        self._invalidate_caches()

    @staticmethod
    def _with_slopes(v):
        """(n_x, n_lev, ...) -> (n_x n_lev, 2, ...) rows of the value and the slope to the next
        level (0 at the top: clamped)."""
        sl = np.zeros_like(v)
        sl[:, :-1] = v[:, 1:] - v[:, :-1]
        out = np.stack((v, sl), axis=2)
        return np.ascontiguousarray(out.reshape((-1,) + out.shape[2:]))

    def _set_speed_term_vector(self):
        """(U/omega_e)(-a, a) of the diffraction speed terms (0 for the forms without them)."""
        if has_speed_terms(self.sim.params["excitation_form"]):
            U = self.sim.forward_speed
            self._uq = np.concatenate((-U / self.we, U / self.we)) * self._amp2
        else:
            self._uq = np.zeros_like(self._amp2)

    def _steepness_check(self):
        """None, or the function giving the steepness message of the sea (fmu_src.validity):
        regular wave H/lambda > 1/7 (as the Simulator); irregular sea the significant steepness
        Hs/lambda_p = 2 pi Hs/(g Tp^2) > 1/15 (DNV-RP-C205), Hs = 4 sqrt(m0) for a table."""
        p, sea, g = self.sim.params, self.sea, self.sim.db.g
        self._steep = None
        if sea.regular:
            self._steep = regular_steepness(sea.amplitude[0], self.k[0])
            return
        hs = (p["significant_wave_height"] if p["sea_state"] != "table"
              else 4.0 * math.sqrt(sea.variance))
        lam = 2.0 * math.pi * g / sea.peak_frequency ** 2 if sea.peak_frequency > 0 else 0.0
        if lam > 0 and hs / lam > SEA_STATE_STEEPNESS:
            self._steep = lambda: breaking_steepness_problem(
                hs, lam, what="the sea state", limit=SEA_STATE_STEEPNESS, limit_text="1/15",
                symbols=("Hs", "lambda_p"),
                consequence="a sea state this steep breaks (DNV-RP-C205 limit)")

    def validity_wave(self, t, phase=None):
        """For fmu_src.validity: (an upper bound of |zeta| at every station, the elevation at the
        stations (function), None or the steepness message (function)) at time t (the phases
        are the sea's at t: ``phase`` unused)."""
        zeta = self._time_terms(t)[1] - self.sim._hull.d_rest
        return float(np.abs(zeta).max()), (lambda: zeta), self._steep

    # -- parameters -----------------------------------------------------------------------------
    # -- speed and wave changes (StripSimulator.set_forward_speed, set_wave) -------------------
    def _check_new_speed(self, U):
        _, uhi = forward_speed_range(self.sim.db)
        if not 0.0 <= U <= uhi * (1 + 1e-9):
            raise ValueError(f"forward_speed = {U:.6g} m/s is outside the allowed range "
                             f"[0, {uhi:.6g}] m/s")

    def _hold_phases(self):
        self._set_phase_reference(self.sim.time, self._theta(self.sim.time))

    def _speed_changed(self, U):
        self.sim.params["forward_speed"] = U

    def _set_wave_amplitude(self, amp):
        """After StripSimulator.set_wave changed the sea's amplitude to amp."""
        self.sim.params["wave_amplitude"] = amp
        self._amp2[:] = amp
        self._set_speed_term_vector()
        self._steepness_check()
        self._invalidate_caches()

    def _set_wave_frequency(self, w0):
        """After StripSimulator.set_wave changed the sea's frequency to w0."""
        self.sim.params["wave_frequency"] = w0
        self._prepare_speed()

    # -- dynamics -------------------------------------------------------------------------------
    def _theta(self, t):
        return self.we * (t - self._t_ref) + self._theta_ref

    def _time_vectors(self, t):
        """cs = R (a cos theta, a sin theta), cq = R (U/omega_e)(-a sin, a cos)."""
        n = self.we.size
        c = np.cos(self._we2 * (t - self._t_ref) + self._phase0)
        R = self.sim._ramp(t)
        cs = c * (self._amp2 * R if R != 1.0 else self._amp2)
        cq = c.take(self._swap) * (self._uq * R if R != 1.0 else self._uq)
        return cs, cq

    def _set_phase_reference(self, t_ref, theta_ref):
        """Phases theta_j(t) = omega_e_j (t - t_ref) + theta_ref_j (continuous through changes
        of speed or frequency)."""
        self._t_ref = float(t_ref)
        self._theta_ref = np.asarray(theta_ref, float).copy()
        self._phase0 = np.concatenate((self._theta_ref, self._theta_ref - 0.5 * math.pi))
        n = self._theta_ref.size
        self._swap = np.concatenate((np.arange(n, 2 * n), np.arange(n)))
        self._invalidate_caches()

    def _invalidate_caches(self):
        """Forget the kept time terms and gathered rows (after any change of the sea, the
        phases, the tables or the state)."""
        self._cache_t = None
        self._jc = None
        self._zmax = None

    def _time_terms(self, t):
        """(cs, d_rest + zeta at the stations, the drag's wave velocity or None) at time t, kept
        for the next call at the same t (RK4 stages 2 and 3; stage 4 and the next stage 1).
        cs = R (a cos theta, a sin theta) as :meth:`_time_vectors`."""
        c = self._cache_t
        if c is not None and c[0] == t:
            return c[1]
        cs = self._we2 * (t - self._t_ref)
        cs += self._phase0
        np.cos(cs, out=cs)
        R = self.sim._ramp(t)
        cs *= self._amp2 if R == 1.0 else self._amp2 * R
        dz = self._Md[0]                    # row 0 of the stage's draught matrix
        np.dot(self._E, cs, out=dz)
        dz += self.sim._hull.d_rest
        terms = (cs, dz, None if self._drag is None else self._drag.W.dot(cs))
        self._cache_t = (t, terms)
        self._Rt = None                     # the rows times the time vector: to be recomputed
        return terms

    def _station_rows(self, j, cs, t):
        """The fast-table rows of every station at level index j (kept per station: only the
        stations whose level changed are copied again, :meth:`_gather_rows`): the wave rows
        times cs (n_x, 4; kept per time, always the product of all rows, so the result does not
        depend on the history) and a (2 n_x, 7 + 4 n_u) view of the a_inf and memory rows
        (value, slope per station)."""
        jl = j.tolist()
        if jl != self._jc:
            self._gather_rows(jl)
        if self._Rt != t:
            np.dot(self._Gw2, cs, out=self._Rflat)
            self._Rt = t
        return self._Rbuf, self._G2

    def _gather_rows(self, jl):
        """Copy the rows of the stations whose level index changed (all at the first call after
        :meth:`_invalidate_caches`; a few per stage, one slice copy each: cheaper than a fancy
        gather for the typical 0-8 of 21)."""
        n_x = len(jl)
        if self._jc is None:
            rows = self._row0 + np.array(jl, dtype=np.intp)
            self._Gw = self._fast_wave.take(rows, axis=0)
            self._G = G = self._fast_rows.take(rows, axis=0)
            self._Gw2 = self._Gw.reshape(4 * n_x, -1)               # (4 n_x, 2n) views
            self._G2 = G.reshape(2 * n_x, -1)
            self._Rbuf = np.empty((n_x, 4))
            self._Rflat = self._Rbuf.reshape(4 * n_x)
            self._R2 = self._Rbuf.reshape(2 * n_x, 2)
        else:
            Gw, G, fw, fr, r0 = self._Gw, self._G, self._fast_wave, self._fast_rows, self._row0l
            for i, (a, b) in enumerate(zip(jl, self._jc)):
                if a != b:
                    Gw[i] = fw[r0[i] + a]
                    G[i] = fr[r0[i] + a]
        self._jc = jl
        self._Rt = None

    def _hydrostatic_terms(self, y3, y5):  # eqs. (21)-(23), fmu_src.hydrostatic_rows
        """(h3, h5, hl, hq3, hq5) at the calm-water draughts of (heave, pitch) (the timing hook
        of benchmarks/bench_sea_step.py; each instance binds ``self._hydro.terms`` under this
        name when it prepares its tables, this method is its fallback)."""
        return self._hydro.terms(y3, y5)

    def _rhs_fast(self, t, y3, y5, v3, v5, Y):  # eqs. of _rhs, fused
        """Accelerations and memory-state derivatives as :meth:`_rhs` (the same equations to
        round-off, tested): :meth:`_stage_fused` (quasi-non-linear) or :meth:`_stage_linear`
        and Y' = p Y + N."""
        stage = self._stage_linear if self.sim.mode == "linear" else self._stage_fused
        a3, a5, N = stage(t, None, y3, y5, v3, v5, Y)
        Yd = self._poles * Y
        Yd += N
        return a3, a5, Yd

    def _rhs_forcing(self, t, theta, y3, y5, v3, v5, Y):
        """(a3, a5, N) of the reference stage :meth:`_rhs`: N (2, 1) the forcing of the
        per-pole states, read as Y' of the integrator's pole (0)."""
        a3, a5, Yd = self._rhs(t, y3, y5, v3, v5, Y)
        i = self._i0
        return a3, a5, Yd[:, i:i + 1].real

    def _stage_fused(self, t, theta, y3, y5, v3, v5, Y):  # eqs. of _rhs, quasi-non-linear, fused
        """(a3, a5, N): the accelerations as :meth:`_rhs` and the forcing N (2, 1) real of the
        per-pole memory states, Y' = p Y + N, N = (xi3' + s U xi5, xi5') (quasi-non-linear
        mode; the same equations to round-off, tested): the weights folded into the tables
        (:meth:`_fast_tables`), the rows of a station gathered again only when its level
        changes, one product with the time vector per time, one with the level weights for
        the a_inf sums and the memory force's coefficients."""
        cs, dz, wcs = self._time_terms(t)
        U = self.sim.forward_speed
        yv = self._yv
        yv[1] = y3
        yv[2] = y5
        u = _interp(yv.dot(self._Md), self._levels, self._lev_index)   # d = dz - y3 + x y5
        np.fmax(u, 0.0, out=u)          # a NaN draught (a diverged stage) -> 0, as in C
        j = np.minimum(u.astype(np.intp), self._levels.size - 2)
        tt, tt2 = self._tt, self._tt2
        np.subtract(u, j, out=tt2[1::2])
        np.multiply(tt2, self._xneg2, out=tt[1])
        R, G2 = self._station_rows(j, cs, t)
        f3, f5 = tt2.dot(self._R2).tolist()                 # R as (2 n_x, 2)
        c = tt.dot(G2)            # (2, 7 + 4 n_u): a_inf sums | coefficients of Y_a; of Y_b
        sums = c[0, :7].tolist()
        # memory force (heave, pitch) = sum over (Y_a, Y_b) and (Re, Im) of c Y
        m3, m5 = (c[:, 7:].reshape(2, 2, -1).transpose(1, 0, 2).reshape(2, -1)
                  .dot(Y.view(float).reshape(-1)).tolist())
        H3, H5, HL, HQ3, HQ5 = self._hydrostatic_terms(y3, y5)
        vu = v3 + U * y5
        if wcs is not None:             # hook: quadratic cross-flow drag on v_r = V - w
            V = self._xneg * v5
            V += vu
            vr = V - wcs
            g = np.abs(vr)
            g *= vr
            fv3, fv5 = self._drag.G.dot(g).tolist()
        else:
            fv3 = fv5 = 0.0
        q3, q5 = hydrostatic_force(H3, H5, HL, HQ3, HQ5, y5, *self._hydro.rest, f3, f5)
        return self._stage_solution(t, q3 + self.sim._ext3 + fv3, q5 + self.sim._ext5 + fv5,
                                    sums, m3, m5, v3, v5, vu)

    def _stage_solution(self, t, q3, q5, sums, m3, m5, v3, v5, vu):  # eqs. of 13.2
        """(a3, a5, N) of a fused stage: the forces q3, q5 without the radiation, the a_inf
        sums (A0, A1, A2, Se, Sex, Sw, Swx of :meth:`_fast_tables`) and the memory force m3, m5
        give the radiation force's speed terms and, with M + A_inf on the left-hand side, the
        accelerations (2 x 2 solve); N = (xi3' + s U xi5, xi5') the memory states' forcing."""
        A0, A1, A2, Se, Sex, Sw, Swx = sums
        U = self.sim.forward_speed
        r3 = q3 - U * A0 * v5 + U * (vu * Se - v5 * Sex) + m3
        r5 = q5 + U * A1 * v5 + U * (vu * Sw - v5 * Swx) + m5
        m11 = self._mass + A0
        m22 = self._inertia + A2
        det = m11 * m22 - A1 * A1
        if not det > 0.0:
            raise SimulationError(f"singular inertia matrix at t = {t:.6g} s (det = {det:.6g})")
        N = np.array(((vu if self._speed_form.input_speed == 1.0 else v3,), (v5,)))
        return (m22 * r3 + A1 * r5) / det, (m11 * r5 + A1 * r3) / det, N

    def _stage_linear(self, t, theta, y3, y5, v3, v5, Y):  # eqs. of _rhs, linear mode, summed at rest
        """(a3, a5, N) as :meth:`_stage_fused` in linear mode (no viscous drag): every
        coefficient at the at-rest draught, the station sums of the wave rows, a_inf and the
        memory read-out made once per speed (:meth:`_fast_tables`), the restoring force C xi;
        the same equations as :meth:`_rhs` to round-off (tested)."""
        cs = self._time_terms(t)[0]
        f3, f5 = self._lin_wave.dot(cs).tolist()
        m3, m5 = self._lin_mem.dot(Y.view(float).reshape(-1)).tolist()
        C = self._C
        return self._stage_solution(t, f3 - C[0, 0] * y3 - C[0, 1] * y5 + self.sim._ext3,
                                    f5 - C[1, 0] * y3 - C[1, 1] * y5 + self.sim._ext5,
                                    self._lin_ainf, m3, m5, v3, v5,
                                    v3 + self.sim.forward_speed * y5)

    def _fast_stage(self):
        """The fused stage of the mode (None: the reference :meth:`_rhs`, with ``fused_stage``
        False or the viscous drag in linear mode)."""
        if not self.fused_stage:
            return None
        if self.sim.mode == "linear":
            return self._stage_linear if self._drag is None else None
        return self._stage_fused

    def _rhs(self, t, y3, y5, v3, v5, Ym, detail=False):
        """Accelerations and the derivatives of the per-pole memory states Ym (2, n_u) at time
        t (the equations as written, docs/time_domain.md 13.2)."""
        cs, cq = self._time_vectors(t)
        x = self.x
        U = self.sim.forward_speed
        L = self._L
        if self.sim.mode == "linear":
            Y = self._Y_rest
            ainf, rho, mm = self._rad_rest
            h3 = -self._C[0, 0] * y3 - self._C[0, 1] * y5
            h5 = -self._C[1, 0] * y3 - self._C[1, 1] * y5
            ncl = ncs = 0
        else:
            zeta = self._E.dot(cs)
            d = self.sim._hull.d_rest + zeta - (y3 - x * y5)
            ncl = int(np.count_nonzero((d < 0.0) | (d > self._levels[-1])))
            j, tt = self._level_index(d)
            rows = self._row0 + j
            G = self._wave_table.take(rows, axis=0)
            np.multiply(self._wb, tt, out=self._wbuf[:, 1::2])
            Y = self._wbuf.dot(G.reshape(2 * x.size, L))
            ainf, rho, mm = self._radiation_readout(j, tt)
            ys = lookup(self._static, y3, y5, 0.0, 0.0)
            ncs = int(round(ys[22]))
            h3, h5 = hydrostatic_force(*ys[HYDROSTATIC_SLICE], y5, self._h3_rest, self._h5_rest)
        f3k, f3d, f5k, f5d = exciting_forces(Y, cs, cq)
        W = v3 - x * v5                 # the zero-speed section velocity w
        V = W + U * y5
        if self._drag is not None:      # hook: quadratic cross-flow drag on v_r = V - w
            fv3, fv5 = self._drag.force(V, cs)
        else:
            fv3 = fv5 = 0.0
        sf = self._speed_form
        # the memory input V_i = (xi3' + s U xi5) - x_i xi5' as its two signals
        Yd = memory_pole_rates(self._poles, Ym, v3 + U * y5 if sf.input_speed == 1.0 else v3,
                               v5)
        mu, r = memory_readout(rho, mm, Ym, x)
        P = ainf * V + mu if sf.convect_memory else ainf * V      # the convected momentum
        wb = self._wb
        A0, A1 = wb[:2].dot(ainf)
        A2 = self._wxx.dot(ainf)
        wr, wxr = wb[:2].dot(r)
        wP, eP, exP = wb[0].dot(P), wb[2].dot(P), wb[3].dot(P)
        rad3 = -U * A0 * v5 - wr + U * eP            # radiation force without -A_inf xi''
        rad5 = U * A1 * v5 + wxr - U * exP + U * wP
        r3 = f3k + f3d + h3 + self.sim._ext3 + rad3 + fv3
        r5 = f5k + f5d + h5 + self.sim._ext5 + rad5 + fv5
        m11 = self.sim._hull.mass + A0
        m12 = -A1
        m22 = self.sim._hull.inertia + A2
        det = m11 * m22 - m12 * m12
        if not det > 0.0:
            raise SimulationError(f"singular inertia matrix at t = {t:.6g} s (det = {det:.6g})")
        a3 = (m22 * r3 - m12 * r5) / det
        a5 = (m11 * r5 - m12 * r3) / det
        if not detail:
            return a3, a5, Yd
        return force_detail(a3, a5, (f3k, f5k), (f3d, f5d), (h3, h5),
                            (self.sim._ext3, self.sim._ext5),
                            (rad3 - A0 * a3 + A1 * a5, rad5 + A1 * a3 - A2 * a5), (fv3, fv5),
                            ncl, ncs, self.sim._ramp(t))

    def _step_plan(self):
        """What :meth:`StripSimulator.step` needs: h_max (fmu_src/step_rule.py), the stage (the
        fused one of the mode, :meth:`_fast_stage`, or the reference :meth:`_rhs`), the
        per-pole memory states and their exponential RK4 coefficients (classical RK4 on them
        with ``exponential_memory`` False: the stage then gives N = X'), no regular-wave
        phase."""
        fast = self._fast_stage()
        if self.exponential_memory:     # N (2, 1) real: the forcing of Y' = p Y + N
            stage = self._rhs_forcing if fast is None else fast
        else:                           # classical RK4 on the memory states too: N = x'
            stage = self._rhs_classical if fast is None else self._rhs_fast_classical
        return (self._hmax, stage, self._Y, self._etd_coefficients, None, None,
                physical_range_of(self.sim, memory=True), self._zeta_max)

    def _rhs_classical(self, t, theta, y3, y5, v3, v5, Y):
        """The reference stage :meth:`_rhs` in the step's stage signature."""
        return self._rhs(t, y3, y5, v3, v5, Y)

    def _rhs_fast_classical(self, t, theta, y3, y5, v3, v5, Y):
        """The fused stage :meth:`_rhs_fast` in the step's stage signature."""
        return self._rhs_fast(t, y3, y5, v3, v5, Y)

    def _etd_coefficients(self, h):
        """The exponential RK4 coefficients of the memory states for the sub-step h (kept for
        the last h and poles)."""
        if not self.exponential_memory:
            return 1.0, 1.0, 0.5 * h, h / 6.0, h / 3.0, h / 6.0
        c = getattr(self, "_etd", None)
        if c is None or c[0] != h or c[1] is not self._poles:
            c = self._etd = (h, self._poles, etd_coefficients(self._poles, h))
        return c[2]

    @property
    def _zeta_max(self):
        """An upper bound of the wave elevation: the sum of the component amplitudes (kept
        until :meth:`_invalidate_caches`)."""
        if self._zmax is None:
            self._zmax = float(np.abs(self.sea.amplitude).sum())
        return self._zmax

    # -- state ----------------------------------------------------------------------------------
    @property
    def memory_state(self):
        """Memory states x_ik of every station (n_x, P + 1) complex, x_ik = Y_a,p - x_i Y_b,p of
        the per-pole states (a new array; fmu_src.memory_radiation.station_states)."""
        return station_states(self._Y, self._pole_index, self.x)

    @property
    def memory_pole_state(self):
        """The memory states per distinct pole (2, n_u) complex (copy): Y_a of xi3' + s U xi5,
        Y_b of xi5' (fmu_src.memory_radiation.memory_pole_layout; poles :attr:`_poles`)."""
        return self._Y.copy()

    def _state_extras(self):
        """This model's part of the state (fmu_src.state_layout, under "radiation"): the
        parameters (the tables and the sea are derived from them), the phase reference, the
        memory states per distinct pole."""
        return {"params": dict(self.sim.params), "t_ref": self._t_ref,
                "theta_ref": self._theta_ref.tolist(),
                "memory_re": self._Y.real.ravel().tolist(),
                "memory_im": self._Y.imag.ravel().tolist()}

    def _restore_extras(self, s, ramp_duration):
        """Restore :meth:`_state_extras` ``s`` (StripSimulator.set_state; ``ramp_duration``
        [s] the state's; a missing key raises KeyError)."""
        if s["params"] != self.sim.params:
            self.__init__(self.sim, self.sim.db, **s["params"],     # this strategy again
                          on_validity_warning=self.sim.validity.on_warning)
        th = np.array(s["theta_ref"], dtype=float)
        X = np.array(s["memory_re"], float) + 1j * np.array(s["memory_im"], float)
        if th.shape != self._theta_ref.shape or X.size != self._Y.size:
            raise ValueError("state does not match the sea/memory dimensions")
        self._set_phase_reference(_check_finite("t_ref", s["t_ref"], "s"), th)
        self._Y = X.reshape(self._Y.shape)
        self.sim._ramp_duration = ramp_duration

    def _restored(self):
        """After StripSimulator.set_state restored the motion: forget the kept time terms."""
        self._invalidate_caches()

    # -- outputs --------------------------------------------------------------------------------
    @property
    def encounter_period(self):
        return 2.0 * math.pi / self._peak_we

    def wave_elevation(self, x=0.0, t=None):
        """Incident (ramped) elevation at x [m] (scalar or array) at time t (default now)."""
        cs, _ = self._time_vectors(self.sim.time if t is None else t)
        return elevation_at(x, self.k, cs)

    def _detail(self):
        """The accelerations and force parts at the current state (outputs)."""
        y3, y5, v3, v5 = self.sim._y
        return self._rhs(self.sim.time, y3, y5, v3, v5, self._Y, detail=True)

    def _elevations(self, xs):
        """The (ramped) incident elevation at the points xs [m] now."""
        return self.wave_elevation(np.array(xs))

    def _output_frequencies(self):
        """The spectral peak's encounter frequency and wave number."""
        return self._peak_we, self.k_peak

    def station_forces(self, detail=None) -> StationForces:
        """Per-station force densities at the current state (fmu_src.station_forces): the same
        sectional values as :meth:`_rhs` (the equations as written) before its sums over the
        stations, so ``resultant(part)`` equals the heave_force_<part> / pitch_moment_<part>
        outputs to round-off (tested).  Radiation: -(a_inf (xi3'' - x xi5'' + U xi5') + r) per
        unit length, U P_c at the ends and U P_c as a moment; hydrostatic: n rho g (S(d_s) -
        S(d_rest)) + n rho g/2 (M1' - z_G S') xi5^2 (quasi-non-linear; linear: the restoring
        -n rho g Bw (xi3 - x xi5) at rest), moment -n rho g (M1 - z_G S) xi5.  ``detail``: the
        dict of :meth:`_detail` at the current state if the caller has it (outputs)."""
        t = self.sim.time
        y3, y5, v3, v5 = self.sim._y
        d = self._rhs(t, y3, y5, v3, v5, self._Y, detail=True) if detail is None else detail
        a3, a5 = d["heave_acceleration"], d["pitch_acceleration"]
        cs, cq = self._time_vectors(t)
        x, U, L, hull = self.x, self.sim.forward_speed, self._L, self.sim._hull
        rgn = hull.rho * hull.g * hull.n_hulls
        zero = np.zeros(x.size)
        if self.sim.mode == "linear":
            j, tt = self._level_index(hull.d_rest)
            ainf, rho, mm = self._rad_rest
            sv = hull.section_values(self._static)
            Bw = hull._interp_rows(hull.Bw_levels, hull.d_rest)
            qh = -rgn * Bw * (y3 - x * y5)
            mh = -rgn * (sv["M1"] - hull.zg * sv["S"]) * y5
        else:
            zeta = self._E.dot(cs)
            j, tt = self._level_index(hull.d_rest + zeta - (y3 - x * y5))
            ainf, rho, mm = self._radiation_readout(j, tt)
            sv, s0 = hull.section_values(self._static, y3, y5), hull.section_values(self._static)
            qh = rgn * (sv["S"] - s0["S"]) + 0.5 * rgn * (sv["M1P"] - hull.zg * sv["SP"]) * y5 * y5
            mh = -rgn * (sv["M1"] - hull.zg * sv["S"]) * y5
        G = self._wave_table.take(self._row0 + j, axis=0)
        V = G[:, :L] + tt[:, None] * G[:, L:]                  # (n_x, L) sectional rows
        n2 = cs.size
        fk, dif, difq = V[:, :n2].dot(cs), V[:, n2:2 * n2].dot(cs), V[:, n2:2 * n2].dot(cq)
        fkm = V[:, 2 * n2:].dot(cs) if L > 2 * n2 else zero
        e = self._wb[2]
        Vs = v3 - x * v5 + U * y5
        sf = self._speed_form
        mu, r = memory_readout(rho, mm, self._Y, x)
        Pc = ainf * Vs + mu if sf.convect_memory else ainf * Vs
        qv = zero
        if self._drag is not None:
            vr = Vs - self._drag.W.dot(cs)
            qv = -(self._drag.c / self._wb[0]) * np.abs(vr) * vr
        UPc = U * Pc
        return strip_station_forces(x, self._wb[0], e, (qh, mh), (fk, fkm), (dif, difq),
                                    (-ainf * (a3 - x * a5 + U * v5) - r, UPc, None), qv)

    # -- diagnostics ----------------------------------------------------------------------------
    def state_matrix(self, columns=None):
        """Matrix of the frozen linear system (linear mode, no waves) in the real state of the
        simulator (xi3, xi5, xi3', xi5', Re Y, Im Y), Y the memory states per distinct pole
        (Y_a then Y_b, :func:`fmu_src.memory_radiation.memory_pole_layout`).  The rigid-body
        columns (and any listed in ``columns``) are evaluated from the right-hand side (it is
        linear in the state); the memory-state columns by :meth:`_memory_columns`, which equals
        the right-hand side's response to a unit memory state (tested column by column)."""
        nX = self._Y.size
        n = 4 + 2 * nX
        A = np.zeros((n, n))
        A[:, 4:] = self._memory_columns()
        cols = range(4) if columns is None else columns
        A[:, list(cols)] = self._rhs_columns(cols)
        return A

    def _rhs_columns(self, columns):
        """Columns ``columns`` of the frozen linear system from the right-hand side (linear
        mode, waves and external forces set to zero for the evaluation)."""
        if self.sim.mode != "linear":
            raise ValueError("state_matrix needs mode = 'linear'")
        shape = self._Y.shape
        nX = self._Y.size
        amp = self._amp2.copy()
        self._amp2[:] = 0.0
        ext = (self.sim._ext3, self.sim._ext5)
        self.sim._ext3 = self.sim._ext5 = 0.0
        n = 4 + 2 * nX
        out = np.zeros((n, len(columns)))
        try:
            for c, i in enumerate(columns):
                z = np.zeros(n)
                z[i] = 1.0
                X = (z[4:4 + nX] + 1j * z[4 + nX:]).reshape(shape)
                a3, a5, Xd = self._rhs(self.sim.time, z[0], z[1], z[2], z[3], X)
                out[:, c] = np.concatenate(([z[2], z[3], a3, a5], Xd.real.ravel(),
                                            Xd.imag.ravel()))
        finally:
            self._amp2[:] = amp
            self.sim._ext3, self.sim._ext5 = ext
        return out

    def _memory_accelerations(self):
        """The rows (xi3'', xi5'') of the memory-state columns (Re Y, then Im Y): the memory
        force Re sum_ip h_ip x_ip = Re sum_p (sum_i h_ip) Y_a,p - (sum_i x_i h_ip) Y_b,p (h =
        (-w rho + c U e m, wx rho + c U (w - ex) m), c = 1 when the form convects the memory,
        :meth:`_fast_tables`) through the inverse inertia matrix."""
        ainf, rho, m = self._rad_rest
        w, wx, e, ex = self._wb
        x = self.x
        Uc = self.sim.forward_speed if self._speed_form.convect_memory else 0.0
        h3 = -w[:, None] * rho + Uc * e[:, None] * m
        h5 = wx[:, None] * rho + Uc * (w - ex)[:, None] * m
        h3 = np.concatenate((h3.sum(axis=0), -(x @ h3)))              # of Y_a, of Y_b
        h5 = np.concatenate((h5.sum(axis=0), -(x @ h5)))
        M = np.array([[self.sim._hull.mass + w @ ainf, -(wx @ ainf)],
                      [-(wx @ ainf), self.sim._hull.inertia + self._wxx @ ainf]])
        return np.linalg.solve(M, np.stack((np.concatenate((h3.real, -h3.imag)),
                                            np.concatenate((h5.real, -h5.imag)))))

    def _memory_columns(self):
        """Columns of the memory states (Re Y, then Im Y) of the frozen linear system: the
        accelerations of :meth:`_memory_accelerations` and Y' = p Y."""
        acc = self._memory_accelerations()
        p = np.broadcast_to(self._poles, self._Y.shape).ravel()
        nX = p.size
        out = np.zeros((4 + 2 * nX, 2 * nX))
        out[2:4] = acc
        k = np.arange(nX)
        out[4 + k, k], out[4 + k, nX + k] = p.real, -p.imag          # Re Y' = pr Yr - pi Yi
        out[4 + nX + k, k], out[4 + nX + k, nX + k] = p.imag, p.real  # Im Y' = pi Yr + pr Yi
        return out

    def reduced_state_matrix(self):
        """(A, T): the frozen linear system (linear mode, no waves) in the simulator's state,
        which since issue 21 is the reduced realisation itself: every station's memory state
        of pole p has the input V_i = (xi3' + s U xi5) - x_i xi5' (s = 1 for "stf", else 0), a
        combination of two signals, so two states per distinct pole stand for all of them
        (:meth:`state_matrix`; the per-station states x_ip = Y_a,p - x_i Y_b,p left out of it
        have the eigenvalues p, Re p <= 0).  T maps this state to the per-station one
        (xi3, xi5, xi3', xi5', Re x, Im x) of :attr:`memory_state` (n_x (P + 1) states)."""
        A = self.state_matrix()
        n_u = self._poles.size
        idx = self._pole_index
        nx = idx.size
        rows = np.arange(nx)
        Tc = np.zeros((nx, 2 * n_u))
        Tc[rows, idx.ravel()] = 1.0                                   # x_ik = Y_a,p(ik)
        Tc[rows, n_u + idx.ravel()] = -np.repeat(self.x, idx.shape[1])   # - x_i Y_b,p(ik)
        T = np.zeros((4 + 2 * nx, A.shape[0]))
        T[:4, :4] = np.eye(4)
        T[4:4 + nx, 4:4 + 2 * n_u] = Tc
        T[4 + nx:, 4 + 2 * n_u:] = Tc
        return A, T

    def static_pitch_stiffness(self, name=None):
        """(C55 - U^2 int c dx [N m/rad], "a(0)" or "a_inf") of the form ``name`` (default the
        simulator's) at the current speed, at-rest draught (fmu_src.memory_speed)."""
        ainf, _, m = self._rad_rest
        a0 = zero_frequency_readout(ainf, m, self._poles)
        return static_pitch_stiffness(name or self.sim.params["memory_speed_terms"],
                                      float(self._C[1, 1]), self.sim.forward_speed, self._wb,
                                      ainf, a0)

    def static_stiffness_problem(self):
        """None, or the FMUs' refusal of the current speed: the form's static pitch stiffness
        is <= 0 (fmu_src.memory_speed.static_stiffness_problem)."""
        ainf, _, m = self._rad_rest
        U = self.sim.forward_speed
        return static_stiffness_problem(
            self.sim.params["memory_speed_terms"], U,
            U / math.sqrt(self.sim.db.g * self.sim.db.length),
            float(self._C[1, 1]), self._wb, ainf, zero_frequency_readout(ainf, m, self._poles))

    @property
    def growth_rate(self):
        """Largest real part [1/s] of the eigenvalues of the frozen linear system (> 0: free
        motions grow), from :meth:`state_matrix` (the per-pole states) and the poles of the
        per-station states it leaves out."""
        A = self.state_matrix()
        return float(max(np.linalg.eigvals(A).real.max(), np.real(self._poles).max()))
