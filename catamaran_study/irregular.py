"""Irregular-sea cases of the memory-radiation model (fmu_src.sea_simulator.SeaSimulator):
resumable local / Dask runs with statistics per case, as a labelled xarray Dataset (NetCDF),
and the report page ``docs/validation/irregular.md``.

Quick start::

    from catamaran_study.irregular import IrregularSweep, IrregularSettings
    sw = IrregularSweep("wigley.nc", froude_number=[0.0], significant_wave_height=[0.01, 0.08],
                        peak_period=[1.4], mode=["linear", "quasi_nonlinear"],
                        results_dir="irregular_results")
    ds = sw.run(output="irregular.nc")     # 2 local processes; scheduler="tcp://..." for Dask

    python -m catamaran_study.irregular --database wigley.nc --out docs/validation

The running, storing and resuming machinery is :class:`catamaran_study.sweep.Sweep`'s (one
``.npz`` per case named by a hash of everything that determines it; a rerun skips stored
cases); this module only defines the case grid, the runner and the statistics.

Statistics per analysed signal (after the ramp and ``settle_periods``):
``std`` (sigma), ``significant_amplitude`` (2 sigma, the significant single amplitude of a
narrow-band Gaussian record), ``maximum``, ``minimum``, ``crest_mean`` / ``trough_mean`` (mean of
the largest / smallest value between successive zero up-crossings of the de-meaned record,
measured from the mean; troughs as positive depths), ``mean``.  Plus RMS vertical acceleration
at the bow and at ``point_x``, and two crossing rates of the bow relative motion
r = zeta(x_bow) - (xi3 - x_bow xi5) (positive: water above the hull's at-rest bow waterline):

* ``bow_emergence_rate`` [1/s]: the keel at the bow leaves the water when the bow draught
  d_bow + r < 0, i.e. r < -d_bow (d_bow the at-rest draught of the bow station): the rate of
  down-crossings of r through -d_bow (up-crossings of -r through d_bow);
* ``bow_wetness_rate`` [1/s]: water over the top of the bow section (the database's top level,
  the freeboard f_bow = top - d_bow): the rate of up-crossings of r through f_bow.

For a Gaussian r both follow Rice's formula nu = (1/2 pi) sqrt(m2/m0) exp(-a^2 / (2 m0)).

Loads and wet-deck impacts (issue 20; catamaran_study.irregular_loads): the wave-induced
bending moment and shear force at ``load_x`` (sigma, hogging and sagging peak means and their
ratio, the linear spectral sigma) and the wet-deck impacts per hour at the bow with Rice's
estimate.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fmu_src.memory_speed import MEMORY_SPEED_TERMS

from .irregular_loads import LOAD_SCALARS, LOAD_SIGNALS, irregular_load_values
from .load_statistics import wave_peaks
from .runners import ENGINES
from .sweep import STATUS, CaseResult, Sweep, _as_floats, _simulation_error_types, write_netcdf

__all__ = ["IrregularCase", "IrregularSettings", "IrregularSweep", "record_statistics",
           "crossing_rate", "rice_rate", "simulate_irregular_case", "spectral_std", "main"]

IRREGULAR_VERSION = 5          # bump when the runner or the statistics change (case keys)
#: IrregularSettings.memory_speed_terms: a form of fmu_src.memory_speed, or "auto" - the FMUs'
#: default where they accept it at the case's speed, else "convected" (what their refusal
#: message proposes: the default "stf" diverges statically in pitch above Fn ~0.52 on the
#: shipped database, docs/validation/between_samples.md)
MEMORY_SPEED_CHOICES = ("auto",) + tuple(MEMORY_SPEED_TERMS)
SIGNAL_STATISTICS = {
    "std": "standard deviation",
    "significant_amplitude": "significant amplitude 2 sigma",
    "maximum": "largest value",
    "minimum": "smallest value",
    "crest_mean": "mean crest height above the mean (zero up-crossing analysis)",
    "trough_mean": "mean trough depth below the mean (zero up-crossing analysis)",
    "mean": "mean",
}
# signals recorded from SeaSimulator.outputs() (the FMU variable names) and their units
SIGNALS = {
    "heave": ("m", "heave, positive up"),
    "pitch": ("rad", "pitch, positive bow down"),
    "bow_relative_motion": ("m", "wave elevation minus vertical displacement at the bow"),
    "bow_vertical_acceleration": ("m/s2", "vertical acceleration of the bow, up +"),
    "point_vertical_acceleration": ("m/s2", "vertical acceleration at point_x, up +"),
    "wave_elevation_cg": ("m", "incident wave elevation at the centre of gravity"),
    **LOAD_SIGNALS,                     # issue 20: the loads, the wet-deck clearance
}
CASE_SCALARS = {
    "bow_vertical_acceleration_rms": ("m/s2", "RMS vertical acceleration at the bow"),
    "point_vertical_acceleration_rms": ("m/s2", "RMS vertical acceleration at point_x"),
    "bow_emergence_rate": ("1/s", "down-crossings of the bow relative motion through -d_bow "
                                  "(keel emergence at the bow)"),
    "bow_wetness_rate": ("1/s", "up-crossings of the bow relative motion through the bow "
                                "freeboard (top of the section)"),
    "bow_emergence_rate_rice": ("1/s", "Rice's formula for bow_emergence_rate from the "
                                       "record's m0 = var(r), m2 = var(dr/dt) (Gaussian r)"),
    "bow_wetness_rate_rice": ("1/s", "Rice's formula for bow_wetness_rate (Gaussian r)"),
    "heave_std_spectral": ("m", "sqrt(int |RAO|^2 S dw0), database RAO (frequency domain)"),
    "pitch_std_spectral": ("rad", "sqrt(int |RAO|^2 S dw0), database RAO (frequency domain)"),
    "heave_std_spectral_form": ("m", "sqrt(int |RAO|^2 S dw0), frequency domain of the case's "
                                     "memory_speed_terms form (memory_raos, database "
                                     "coefficients)"),
    "pitch_std_spectral_form": ("rad", "sqrt(int |RAO|^2 S dw0), frequency domain of the "
                                       "case's memory_speed_terms form"),
    "heave_std_components_form": ("m", "sqrt(sum a_j^2 |RAO_fit(w_j)|^2 / 2) over the "
                                       "components the forces use, RAO_fit = memory_raos of "
                                       "the fitted coefficients (the linear memory model's "
                                       "steady state): the long-record limit of the linear "
                                       "record's sigma"),
    "pitch_std_components_form": ("rad", "sqrt(sum a_j^2 |RAO_fit(w_j)|^2 / 2), as heave"),
    "heave_std_quarter_spread": ("1", "(max - min) / mean of the heave sigma of the record's "
                                      "four quarters (stationarity)"),
    "pitch_std_quarter_spread": ("1", "(max - min) / mean of the pitch sigma of the record's "
                                      "four quarters (stationarity)"),
    "memory_speed_terms": ("1", "forward-speed form run: index into "
                                f"{tuple(MEMORY_SPEED_TERMS)}"),
    "heave_std_components": ("m", "sqrt(sum a_j^2 |RAO(w_j)|^2 / 2) over the sea's components"),
    "pitch_std_components": ("rad", "sqrt(sum a_j^2 |RAO(w_j)|^2 / 2) over the sea's "
                                    "components"),
    "bow_draught": ("m", "at-rest draught of the bow station d_bow"),
    "bow_freeboard": ("m", "top of the bow section above the at-rest waterline f_bow"),
    "dropped_wave_energy_fraction": ("1", "wave energy outside the database range"),
    "growth_rate": ("1/s", "largest real part of the frozen linear system's eigenvalues"),
    "record_duration": ("s", "analysed record length"),
    "record_start": ("s", "time of the first analysed sample (after ramp and settling)"),
    "diverged_at": ("s", "time the run stopped as diverged (NaN: it did not)"),
    "wall_time": ("s", "run time of the case"),
    **LOAD_SCALARS,                     # issue 20: catamaran_study.irregular_loads
}


# ----------------------------------------------------------------------------------------------
# Statistics of a record
# ----------------------------------------------------------------------------------------------

def crossing_rate(t, y, level, direction="up"):
    """Crossings per unit time of ``y`` through ``level`` ("up": from below, "down")."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    above = y > level
    n = (np.count_nonzero(~above[:-1] & above[1:]) if direction == "up"
         else np.count_nonzero(above[:-1] & ~above[1:]))
    return float(n / (t[-1] - t[0]))


def rice_rate(m0, m2, level):
    """Rice's up-crossing rate of a zero-mean Gaussian process with spectral moments m0, m2."""
    return math.sqrt(m2 / m0) / (2.0 * math.pi) * math.exp(-level * level / (2.0 * m0))


def record_statistics(y):
    """SIGNAL_STATISTICS of one record (dict name -> float)."""
    y = np.asarray(y, float)
    if not np.all(np.isfinite(y)):      # e.g. the wet-deck clearance of a hull without one
        return {k: float("nan") for k in SIGNAL_STATISTICS}
    m = float(y.mean())
    z = y - m
    s = float(z.std())
    crests, troughs = wave_peaks(z)               # per wave: zero up-crossing to the next
    nan = float("nan")
    return {"std": s, "significant_amplitude": 2.0 * s, "maximum": float(y.max()),
            "minimum": float(y.min()),
            "crest_mean": float(np.mean(crests)) if crests.size else nan,
            "trough_mean": float(np.mean(troughs)) if troughs.size else nan, "mean": m}


def spectral_std(db, settings, case, sea=None, sim=None):
    """sqrt(int |RAO(w0)|^2 S(w0) dw0) of heave and pitch over the database range (the linear
    frequency-domain RAO of the database, eqs. 6-20) and, given the sea's components, the
    discrete sqrt(sum a_j^2 |RAO(w_j)|^2 / 2) over the components inside the range (the others
    exert no force): the long-record limit of the linear record's sigma for those components (the integral also carries the sampling of S by the
    components, large for a lightly damped resonance in the spectrum's tail)."""
    from fmu_src.frequency_domain import linear_raos
    from fmu_src.model import wave_frequency_range
    from fmu_src.sea_state import jonswap_spectrum
    from .reference_cache import cached, frequencies_key, simulator_key
    lo, hi = wave_frequency_range(db, case.forward_speed)
    w = np.linspace(lo, hi, 200)          # 200 frequencies: ~1.5 s (eqs. 6-20 per frequency)
    S = jonswap_spectrum(w, case.significant_wave_height, case.peak_period,
                         settings.peak_enhancement)
    U = case.forward_speed
    r = cached("linear_raos", db, (frequencies_key(w), U), lambda: linear_raos(db, w, U))
    out = {"heave_std_spectral": math.sqrt(np.trapezoid(np.abs(r.heave) ** 2 * S, w)),
           "pitch_std_spectral": math.sqrt(np.trapezoid(np.abs(r.pitch) ** 2 * S, w))}
    if sim is not None:       # the frequency domain of the form the memory model runs
        from fmu_src.memory_speed import memory_raos
        h3, h5 = cached("memory_raos_database", db, (frequencies_key(w), simulator_key(sim)),
                        lambda: memory_raos(sim, w, coefficients="database"))
        out["heave_std_spectral_form"] = math.sqrt(np.trapezoid(np.abs(h3) ** 2 * S, w))
        out["pitch_std_spectral_form"] = math.sqrt(np.trapezoid(np.abs(h5) ** 2 * S, w))
        forced = sim.radiation._forced                  # the components that exert a force
        a2 = sim.radiation.sea.amplitude[forced] ** 2 / 2.0
        wf = sim.radiation.sea.frequency[forced]
        for q, h in zip(("heave", "pitch"), cached(
                "memory_raos_fit", db, (frequencies_key(wf), simulator_key(sim)),
                lambda: memory_raos(sim, wf))):
            out[f"{q}_std_components_form"] = math.sqrt(np.sum(a2 * np.abs(h) ** 2))
    if sea is not None:       # the components the forces use (inside the range, 13.1)
        inside = (sea.frequency >= lo * (1 - 1e-9)) & (sea.frequency <= hi * (1 + 1e-9))
        wi = sea.frequency[inside]
        rj = cached("linear_raos", db, (frequencies_key(wi), U), lambda: linear_raos(db, wi, U))
        a2 = sea.amplitude[inside] ** 2 / 2.0
        out["heave_std_components"] = math.sqrt(np.sum(a2 * np.abs(rj.heave) ** 2))
        out["pitch_std_components"] = math.sqrt(np.sum(a2 * np.abs(rj.pitch) ** 2))
    return out


# ----------------------------------------------------------------------------------------------
# Cases, settings, the runner
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class IrregularCase:
    """One irregular-sea run: forward speed [m/s], JONSWAP Hs [m] and Tp [s], mode, seed."""
    forward_speed: float
    significant_wave_height: float
    peak_period: float
    mode: str
    wave_seed: int

    def label(self):
        return (f"U{self.forward_speed:.4f}_Hs{self.significant_wave_height:.5f}_"
                f"Tp{self.peak_period:.4f}_{self.mode}_s{self.wave_seed}")


@dataclass(frozen=True)
class IrregularSettings:
    """How each irregular case is run (all part of the case key).

    record_periods     analysed record, peak (encounter) periods
    ramp_periods       ramp of the sea, peak encounter periods
    settle_periods     discarded after the ramp
    sample_interval    communication step = sample interval [s]
    max_step_fraction  internal RK4 step fraction (SeaSimulator)
    peak_enhancement   JONSWAP gamma
    wave_components    number of components
    point_x            the point of ``point_vertical_acceleration`` [m from the CG, bow +]
    divergence_limit   |pitch| [rad] above which the run stops as diverged (then the frozen
                       linear system's growth rate is measured and stored, ~10 s)
    memory_speed_terms MEMORY_SPEED_CHOICES: the forward-speed form of the memory radiation;
                       "auto" (default) runs the FMUs' default "stf" where the FMUs accept it
                       and "convected" where they refuse "stf" (static pitch stiffness <= 0;
                       the refusal is kept in the case's message); a form given explicitly is
                       run as it is, also where the FMUs refuse it (then it diverges)
    store_time_series  keep the run's time history (from the start, ramp included) in the
                       case file (spectra, exceedance curves, the divergence)
    """
    record_periods: float = 200.0
    ramp_periods: float = 5.0
    settle_periods: float = 10.0
    sample_interval: float = 0.05
    max_step_fraction: float = 0.15
    peak_enhancement: float = 3.3
    wave_components: int = 150
    point_x: float = 0.0
    divergence_limit: float = 0.5
    store_time_series: bool = True
    memory_speed_terms: str = "auto"

    def __post_init__(self):
        for name in ("record_periods", "sample_interval", "divergence_limit"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v} must be a positive finite number")
        for name in ("ramp_periods", "settle_periods"):
            v = float(getattr(self, name))
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} = {v} must be >= 0")
        if self.memory_speed_terms not in MEMORY_SPEED_CHOICES:
            raise ValueError(f"memory_speed_terms = {self.memory_speed_terms!r} is not one of "
                             f"{MEMORY_SPEED_CHOICES}")

    def key_dict(self):
        return dataclasses.asdict(self)


def simulate_irregular_case(case: IrregularCase, settings: IrregularSettings, database,
                            simulator_factory=None):
    """Run one irregular case with SeaSimulator and return its statistics (and record).
    ``simulator_factory(database, **parameters)``: what steps the record (default SeaSimulator;
    catamaran_study.runners.NativeSeaSimulator: the native FMU)."""
    from fmu_src.memory_speed import MEMORY_SPEED_TERMS_DEFAULT
    from fmu_src.sea_simulator import SeaSimulator
    t_wall = time.perf_counter()
    form = settings.memory_speed_terms
    note = ""
    make = simulator_factory or SeaSimulator

    def simulator(form):
        return make(database, sea_state="jonswap",
                            significant_wave_height=case.significant_wave_height,
                            peak_period=case.peak_period,
                            peak_enhancement=settings.peak_enhancement,
                            wave_seed=case.wave_seed, wave_components=settings.wave_components,
                            forward_speed=case.forward_speed, mode=case.mode,
                            ramp_periods=settings.ramp_periods,
                            max_step_fraction=settings.max_step_fraction,
                            point_x=settings.point_x, memory_speed_terms=form)
    try:
        sim = simulator(MEMORY_SPEED_TERMS_DEFAULT if form == "auto" else form)
        if form == "auto":
            refusal = sim.static_stiffness_problem()     # the FMUs' refusal of this speed
            form = MEMORY_SPEED_TERMS_DEFAULT
            if refusal:
                form = "convected"
                note = (f"memory_speed_terms {MEMORY_SPEED_TERMS_DEFAULT!r} refused by the "
                        f"FMUs ({refusal}): run with 'convected'")
                sim = simulator(form)
    except ValueError as exc:
        return CaseResult(status="out_of_range", message=str(exc))
    values = {"growth_rate": float("nan"),     # measured below if the run diverges
              "memory_speed_terms": float(MEMORY_SPEED_TERMS.index(form))}
    hull = sim.hull
    d_bow = float(hull.d_rest[-1])
    values["bow_draught"] = d_bow
    values["bow_freeboard"] = float(hull.levels[-1]) - d_bow
    values["dropped_wave_energy_fraction"] = float(sim.dropped_energy_fraction)
    values.update(spectral_std(sim.db, settings, case, sim.radiation.sea, sim))
    Te = sim.encounter_period
    dt = float(settings.sample_interval)
    t_start = (settings.ramp_periods + settings.settle_periods) * Te
    n_skip = int(math.ceil(t_start / dt))
    n_rec = int(math.ceil(settings.record_periods * Te / dt))
    names = tuple(SIGNALS)
    rec = np.empty((len(names) + 1, n_skip + n_rec))     # from t = dt; analysed from n_skip
    errors = _simulation_error_types()
    status, message, diverged_at = "ok", note, float("nan")
    n = 0
    try:
        with np.errstate(over="raise", invalid="raise"):
            for i in range(n_skip + n_rec):
                sim.step(dt)
                if not abs(sim.state[1]) < settings.divergence_limit:
                    raise FloatingPointError(f"|pitch| = {abs(sim.state[1]):.3g} rad above "
                                             f"divergence_limit {settings.divergence_limit}")
                o = sim.outputs()
                rec[0, n] = o["time"]
                for j, q in enumerate(names):
                    rec[1 + j, n] = o[q]
                n += 1
    except errors as exc:
        lin = SeaSimulator(sim.db, wave_amplitude=0.0, forward_speed=case.forward_speed,
                           mode="linear", max_step_fraction=settings.max_step_fraction,
                           memory_speed_terms=form)
        values["growth_rate"] = lin.growth_rate          # why: the frozen system's eigenvalue
        status, diverged_at = "diverged", float(sim.time)
        message = "; ".join(m for m in (note, (
            f"diverged at t = {sim.time:.2f} s ({sim.time / Te:.1f} peak periods): "
            f"{exc}; frozen linear growth rate {values['growth_rate']:.3g} 1/s")) if m)
    values["diverged_at"] = diverged_at
    a = slice(n_skip, n)
    values["record_start"] = float(rec[0, n_skip]) if n > n_skip else float("nan")
    values["record_duration"] = float(rec[0, n - 1] - rec[0, n_skip]) if n > n_skip else 0.0
    if status == "ok":
        for j, q in enumerate(names):
            for s, v in record_statistics(rec[1 + j, a]).items():
                values[f"{q}_{s}"] = v
        for q in ("heave", "pitch"):          # stationarity: sigma of each quarter
            sq = [float(np.std(x)) for x in np.array_split(rec[1 + names.index(q), a], 4)]
            values[f"{q}_std_quarter_spread"] = (max(sq) - min(sq)) / float(np.mean(sq))
        r = rec[1 + names.index("bow_relative_motion"), a]
        t = rec[0, a]
        values["bow_emergence_rate"] = crossing_rate(t, r, -d_bow, "down")
        values["bow_wetness_rate"] = crossing_rate(t, r, values["bow_freeboard"], "up")
        m0, m2 = float(np.var(r)), float(np.var(np.gradient(r, t)))
        values["bow_emergence_rate_rice"] = rice_rate(m0, m2, d_bow)    # Gaussian estimate
        values["bow_wetness_rate_rice"] = rice_rate(m0, m2, values["bow_freeboard"])
        for q in ("bow", "point"):
            acc = rec[1 + names.index(f"{q}_vertical_acceleration"), a]
            values[f"{q}_vertical_acceleration_rms"] = float(np.sqrt(np.mean(acc * acc)))
        values.update(irregular_load_values(sim, case, settings, t, {      # loads, impacts
            q: rec[1 + names.index(q), a] for q in LOAD_SIGNALS}, o))
    values["wall_time"] = time.perf_counter() - t_wall
    series = None
    if settings.store_time_series and n:       # the whole run (ramp included) up to its end
        series = {"time": rec[0, :n].copy()}
        series.update({q: rec[1 + j, :n].copy() for j, q in enumerate(names)})
    return CaseResult(values=values, series=series, status=status, message=message)


# ----------------------------------------------------------------------------------------------
# The sweep: Sweep's machinery on another grid
# ----------------------------------------------------------------------------------------------

def _model_fingerprint():
    """sha256 (16 hex digits) of the fmu_src/*.py sources the runner imports."""
    import hashlib
    import fmu_src
    h = hashlib.sha256()
    for src in sorted(Path(fmu_src.__file__).resolve().parent.glob("*.py")):
        h.update(src.name.encode())
        h.update(src.read_bytes())
    return h.hexdigest()[:16]


class IrregularSweep(Sweep):
    """A grid forward_speed x significant_wave_height x peak_period x mode x wave_seed of
    irregular (JONSWAP) head-sea cases; ``run``, resuming, Dask and the case files are
    :class:`Sweep`'s."""

    DIMS = ("forward_speed", "significant_wave_height", "peak_period", "mode", "wave_seed")

    def __init__(self, database=None, *, significant_wave_height, peak_period,
                 forward_speed=None, froude_number=None, mode=("linear", "quasi_nonlinear"),
                 wave_seed=(1,), settings: IrregularSettings | None = None,
                 results_dir="irregular_results", run_case=None, runner_id=None,
                 engine="python"):
        if run_case is None:        # the engine's runner (catamaran_study.runners.ENGINES)
            from .runners import irregular_runner
            run_case, runner_id = irregular_runner(engine, database)
        super().__init__(database, wave_frequency=[1.0], wave_amplitude=[1.0],
                         forward_speed=forward_speed, froude_number=froude_number, mode=mode,
                         settings=settings or IrregularSettings(), results_dir=results_dir,
                         run_case=run_case or simulate_irregular_case, runner_id=runner_id)
        self.significant_wave_height = _as_floats(significant_wave_height,
                                                  "significant_wave_height")
        self.peak_period = _as_floats(peak_period, "peak_period")
        seeds = [wave_seed] if np.ndim(wave_seed) == 0 else list(wave_seed)
        self.wave_seed = [int(s) for s in seeds]
        if len(set(self.wave_seed)) != len(self.wave_seed):
            raise ValueError(f"wave_seed has repeated values: {wave_seed!r}")

    def _meta(self):
        # the model's sources are part of the case key: a changed memory fit or forward-speed
        # form (fmu_src/) recomputes the cases instead of reusing stale ones
        return dict(super()._meta(), version=f"irregular-{IRREGULAR_VERSION}",
                    model=_model_fingerprint())

    @property
    def shape(self):
        return tuple(len(getattr(self, d)) for d in self.DIMS)

    @property
    def cases(self):
        return [IrregularCase(u, h, tp, m, s) for u in self.forward_speed
                for h in self.significant_wave_height for tp in self.peak_period
                for m in self.mode for s in self.wave_seed]

    def time_series(self, case: IrregularCase):
        """The stored record of a case as an xarray Dataset."""
        import xarray as xr
        r = self.result(case)
        if r is None or not r[1].series:
            raise KeyError(f"case {case} has no stored record")
        s = r[1].series
        return xr.Dataset({k: ("time", v, {"units": SIGNALS[k][0], "long_name": SIGNALS[k][1]})
                           for k, v in s.items() if k != "time"},
                          coords={"time": ("time", s["time"], {"units": "s"})},
                          attrs={"status": r[1].status, **r[1].values})

    def assemble(self):
        """All stored results as an xarray Dataset (missing cases NaN, status 'missing')."""
        import xarray as xr
        shape = self.shape
        var = {f"{q}_{s}": (SIGNALS[q][0], f"{SIGNALS[q][1]}: {d}")
               for q in SIGNALS for s, d in SIGNAL_STATISTICS.items()}
        var.update(CASE_SCALARS)
        arrays = {v: np.full(shape, np.nan) for v in var}
        status = np.full(shape, STATUS["missing"], dtype=np.int32)
        messages = []
        for flat, case in enumerate(self.cases):
            ii = np.unravel_index(flat, shape)
            r = self.result(case)
            if r is None:
                continue
            res = r[1]
            status[ii] = STATUS.get(res.status, STATUS["diverged"])
            if res.message:
                messages.append(f"{case.label()}: {res.message}")
            for k, v in res.values.items():
                if k in arrays:
                    arrays[k][ii] = v
        data = {k: (self.DIMS, arrays[k], {"units": u, "long_name": d})
                for k, (u, d) in var.items()}
        flags = np.array(sorted(STATUS.values()), dtype=np.int32)
        inv = {v: k for k, v in STATUS.items()}
        data["status"] = (self.DIMS, status, {"long_name": "case status", "flag_values": flags,
                                              "flag_meanings": " ".join(inv[v] for v in flags)})
        coords = {
            "forward_speed": ("forward_speed", np.array(self.forward_speed),
                              {"units": "m/s", "long_name": "forward speed"}),
            "froude_number": ("forward_speed", np.array(self.froude_number),
                              {"units": "1", "long_name": "Froude number U / sqrt(g L)"}),
            "significant_wave_height": ("significant_wave_height",
                                        np.array(self.significant_wave_height),
                                        {"units": "m", "long_name": "JONSWAP Hs"}),
            "peak_period": ("peak_period", np.array(self.peak_period),
                            {"units": "s", "long_name": "JONSWAP Tp"}),
            "mode": ("mode", np.array(self.mode, dtype=str), {"long_name": "model mode"}),
            "wave_seed": ("wave_seed", np.array(self.wave_seed, dtype=np.int32),
                          {"long_name": "random seed of the component phases/frequencies"}),
        }
        meta = self._meta()
        attrs = {"title": "catamaran_study irregular head seas (SeaSimulator, memory radiation)",
                 "conventions": "heave up +, pitch bow down +; bow relative motion = zeta(x_bow)"
                                " - (xi3 - x_bow xi5)",
                 "database": os.fspath(self.database) if isinstance(self.database,
                                                                    (str, os.PathLike))
                 else str(getattr(self.database, "source", "")),
                 "database_fingerprint": meta["database"], "runner": self.runner_id,
                 "settings": json.dumps(meta["settings"]), "length": self.length, "g": self.g,
                 "n_cases": int(np.prod(shape)),
                 "n_missing": int(np.sum(status == STATUS["missing"])),
                 "messages": "\n".join(messages[:200])}
        return xr.Dataset(data, coords=coords, attrs=attrs)


# ----------------------------------------------------------------------------------------------
# The report page
# ----------------------------------------------------------------------------------------------

REPORT_FROUDE = (0.0, 0.677)
REPORT_HS = (0.01, 0.08)          # m: small (linear range) and large (Hs / lambda_p ~ 1/38)
REPORT_TP = 2 * math.pi / 4.5     # s: omega_p = 4.5 rad/s, near the heave resonance at Fn 0
REPO = Path(__file__).resolve().parents[1]


def shipped_database(progress=True) -> Path:
    """The database ``python build.py`` ships (its default options: the gap damping lid and the
    tails of the whole sea), built and cached in .cache/databases/ exactly as build.py does."""
    if str(REPO) not in sys.path:
        sys.path.insert(0, str(REPO))
    import build  # noqa: PLC0415 - the repository's build script (its cache key, its grid)
    return build.build_or_reuse_database(build.DEFAULT_HULL,
                                         build.grid_options(build.parse_args([])))


def _form_of(ds, u):
    """The memory_speed_terms form run at speed u (the first case's; "?" if none ran)."""
    v = ds["memory_speed_terms"].sel(forward_speed=u).values.ravel()
    v = v[np.isfinite(v)]
    return MEMORY_SPEED_TERMS[int(v[0])] if v.size else "?"


def _exceedance(y):
    """(sorted values, fraction of samples above each)."""
    s = np.sort(y)
    return s, 1.0 - (np.arange(s.size) + 0.5) / s.size


def _engine_name(runner_id):
    """What stepped the cases, for the page: the native FMU (its runner id names
    NativeCaseRunner) or the Python SeaSimulator."""
    if runner_id and "NativeCaseRunner" in str(runner_id):
        return "the native FMU (`CatamaranMotionsNative.fmu`, the C kernel of `SeaSimulator`)"
    return "`SeaSimulator`"


def write_page(sw: IrregularSweep, ds, out: Path, seconds,
               command="python -m catamaran_study.irregular --out docs/validation"):
    """docs/validation/irregular.md + irregular_spectra.png + irregular_exceedance.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.signal import welch
    out = Path(out)
    dt = sw.settings.sample_interval
    tp = sw.peak_period[0]
    seed = sw.wave_seed[0]

    def rec(u, hs, mode, analysed=True):
        """The analysed part of a stored record (None: no record or no analysed part)."""
        try:
            r = sw.time_series(IrregularCase(u, hs, tp, mode, seed))
        except KeyError:
            return None
        if not analysed:
            return r
        if r.attrs["status"] != "ok":
            return None
        return r.where(r.time >= r.attrs["record_start"], drop=True)
    from fmu_src.frequency_domain import linear_raos
    from fmu_src.model import wave_frequency_range
    from fmu_src.sea_state import jonswap_spectrum
    from .sweep import _load_database
    db = _load_database(sw.database)
    colors = {"linear": "tab:blue", "quasi_nonlinear": "tab:red"}
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), constrained_layout=True)
    for i, (u, fn) in enumerate(zip(sw.forward_speed, sw.froude_number)):
        hs = sw.significant_wave_height[-1]
        lo, hi = wave_frequency_range(db, u)
        w0 = np.linspace(lo, hi, 300)
        we = w0 + w0 ** 2 / db.g * u
        Se = jonswap_spectrum(w0, hs, tp, sw.settings.peak_enhancement) / (1 + 2 * w0 * u / db.g)
        fd = linear_raos(db, w0, u)                       # S_y(we) = |RAO|^2 S(w0) dw0/dwe
        form = _form_of(ds, u)
        fd_form = None
        if u > 0 and form not in ("stf", "?"):            # the form's own frequency domain
            from fmu_src.memory_speed import memory_raos
            from fmu_src.sea_simulator import SeaSimulator
            fd_form = memory_raos(SeaSimulator(db, wave_amplitude=0.0, forward_speed=u,
                                               memory_speed_terms=form), w0,
                                  coefficients="database")
        we_peak = 2 * math.pi / tp + (2 * math.pi / tp) ** 2 / db.g * u
        for j, q in enumerate(("heave", "pitch")):
            ax = axes[j, i]
            ax.plot(we, np.abs(getattr(fd, q)) ** 2 * Se, "k:", lw=1.2,
                    label="|RAO|²S (paper's frequency domain, eqs. 6-20)")
            if fd_form is not None:
                ax.plot(we, np.abs(fd_form[j]) ** 2 * Se, "k-.", lw=1.0,
                        label=f"|RAO|²S (frequency domain of '{form}')")
            for mode in sw.mode:
                r = rec(u, hs, mode)
                if r is None:
                    continue
                y = r[q].values
                f, P = welch(y - y.mean(), fs=1 / dt, nperseg=min(512, y.size))
                ax.plot(2 * math.pi * f, P / (2 * math.pi), color=colors.get(mode),
                        label=f"{mode}")
            ax.set_xlim(0, max(15.0, 1.5 * we_peak))
            ax.set_xlabel("encounter frequency [rad/s]")
            ax.set_ylabel(f"S_{q} [{SIGNALS[q][0]}²·s/rad]")
            st = ds["status"].sel(forward_speed=u, significant_wave_height=hs).values.ravel()
            note = "" if (st == 0).all() else "  (diverged: no record, see text)"
            ax.set_title(f"{q}, Fn {fn:g}, Hs {hs * 100:g} cm, memory_speed_terms "
                         f"'{form}'{note}", fontsize=9)
            if ax.lines:
                ax.legend(fontsize=8)
    fig.savefig(out / "irregular_spectra.png", dpi=80)
    plt.close(fig)
    from scipy.special import erfc
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for i, (u, fn) in enumerate(zip(sw.forward_speed, sw.froude_number)):
        ax = axes[i]
        for hs, lw in zip(sw.significant_wave_height, (0.8, 2.0)):
            for mode in sw.mode:
                r = rec(u, hs, mode)
                if r is None:
                    continue
                y = r["bow_relative_motion"].values
                for sign, ls, side in ((1, "-", "r"), (-1, "--", "-r")):
                    v, p = _exceedance(sign * (y - y.mean()))
                    ax.semilogy(v / hs, p, ls, lw=lw, color=colors.get(mode),
                                label=f"{side}, {mode}, Hs {hs * 100:g} cm")
                if mode == sw.mode[0]:
                    x = np.linspace(0, 6 * y.std(), 100)
                    ax.semilogy(x / hs, 0.5 * erfc(x / (y.std() * math.sqrt(2))), "k:",
                                lw=lw, label=f"Gaussian, same σ, Hs {hs * 100:g} cm")
        ax.set_xlim(0, None)
        ax.set_xlabel("level above (r) / below (-r) the mean bow relative motion, / Hs")
        ax.set_ylabel("fraction of time exceeded")
        ax.set_ylim(1e-4, 1)
        ax.set_title(f"Fn {fn:g}, memory_speed_terms '{_form_of(ds, u)}'", fontsize=9)
        if ax.lines:
            ax.legend(fontsize=7)
        else:
            ax.text(0.5, 0.5, "no record: the memory model diverges\n(static pitch divergence)",
                    ha="center", transform=ax.transAxes)
    fig.savefig(out / "irregular_exceedance.png", dpi=80)
    plt.close(fig)
    # the diverged runs: pitch until the stop, and its measured exponential growth
    growth = []
    fig, ax = plt.subplots(figsize=(8, 3.5), constrained_layout=True)
    for u, fn in zip(sw.forward_speed, sw.froude_number):
        for hs in sw.significant_wave_height:
            for mode in sw.mode:
                r = rec(u, hs, mode, analysed=False)
                if r is None or r.attrs["status"] == "ok":
                    continue
                t, y = r.time.values, np.abs(r.pitch.values)
                last = t > t[-1] - 3.0                  # the last 3 s: log|pitch| slope
                slope = float(np.polyfit(t[last], np.log(np.maximum(y[last], 1e-12)), 1)[0])
                growth.append((fn, hs, mode, slope, r.attrs["growth_rate"], t[-1]))
                ax.semilogy(t, y, color=colors.get(mode), ls="-" if hs == max(
                    sw.significant_wave_height) else "--",
                    label=f"Fn {fn:g}, Hs {hs * 100:g} cm, {mode}")
    if growth:
        ax.set_xlabel("time [s]")
        ax.set_ylabel("|pitch| [rad]")
        ax.legend(fontsize=7)
        fig.savefig(out / "irregular_divergence.png", dpi=80)
    plt.close(fig)
    write_netcdf(ds, out / "work" / "irregular.nc")
    from fmu_src.sea_simulator import SeaSimulator
    sea = SeaSimulator(db, sea_state="jonswap", significant_wave_height=hs, peak_period=tp,
                       wave_seed=seed, peak_enhancement=sw.settings.peak_enhancement,
                       wave_components=sw.settings.wave_components).radiation.sea
    lo_db = wave_frequency_range(db, 0.0)[0]     # the lowest component the forces use
    j = int(np.argmin(np.where(sea.frequency >= lo_db, sea.frequency, np.inf)))
    h = float(np.abs(linear_raos(db, [sea.frequency[j]], 0.0).heave[0]))
    low = (float(sea.frequency[j]), h, h * float(sea.amplitude[j]))
    s = sw.settings
    lines = [
        "# Irregular head seas: statistics, response spectra, exceedance of the bow relative "
        "motion",
        "",
        f"Generated by `{command}` "
        f"({seconds:.0f} s on 2 shared cores, {ds.attrs['cases_computed']} of "
        f"{ds.attrs['n_cases']} cases computed, {ds.attrs['cases_reused']} reused from the "
        f"results directory; the cases' own run times sum to "
        f"{float(np.nansum(ds['wall_time'].values)):.0f} s). Model: "
        f"{_engine_name(ds.attrs.get('runner'))} (memory radiation, docs/time_domain.md "
        "section 13), JONSWAP "
        f"Tp = {tp:.3f} s (ωp = {2 * math.pi / tp:.2f} rad/s), γ = {s.peak_enhancement}, "
        f"{s.wave_components} components, seed {seed}; record {s.record_periods:g} peak "
        f"encounter periods after a ramp of {s.ramp_periods:g} and {s.settle_periods:g} "
        f"discarded periods, sampled every {dt} s (short records: the statistics carry a "
        "sampling error of a few %; the test suite checks the estimators on analytic cases). "
        f"Database: `{Path(ds.attrs['database']).name}`.",
        "",
        "Definitions (catamaran_study/irregular.py): significant amplitude = 2σ; crest / trough "
        "mean = mean of the largest height above / depth below the mean between zero "
        "up-crossings; bow relative motion r = ζ(x_bow) − (ξ3 − x_bow ξ5); bow emergence rate = "
        "down-crossings of r through −d_bow (keel out of the water at the bow) per second; bow "
        "wetness rate = up-crossings of r through the bow freeboard f_bow (top of the section). "
        "σ spectral = √∫|RAO|²S dω0 with the database's frequency-domain RAO: the paper's "
        "(eqs. 6–20) / that of the memory model's forward-speed form (`memory_raos`, eqs. 6–20 "
        "with the form's radiation, the database's coefficients; = the paper's at Fn 0 and for "
        "'stf'). Quarter spread = (max − min)/mean of σ over the record's four quarters "
        "(stationarity: it also carries the sampling scatter of a quarter-length record of the "
        "150-component sea, so compare it between Fn 0, where the model is stable, and speed). "
        "σ components (fit) = √(Σ a_j²|RAO_fit(ω_j)|²/2) over the components the forces use, "
        "RAO_fit the steady state of the linear memory model (`memory_raos` of the fitted "
        "coefficients): the linear record's σ tends to it. Form = `memory_speed_terms` run: the FMUs' default 'stf' where the "
        "FMUs accept it, 'convected' where they refuse 'stf' (its static pitch stiffness "
        "C55 − U²∫a(0)dx ≤ 0, docs/time_domain.md 13.2–13.3; the refusal is quoted below).",
        "",
        "| Fn | Hs [cm] | mode | form | status | σ heave [mm] | σ spectral paper / form [mm] | "
        "σ components (fit) [mm] | σ pitch [mrad] | σ spectral paper / form [mrad] | "
        "σ components (fit) [mrad] | quarter spread heave / pitch | "
        "heave crest / trough [mm] | r crest / trough [mm] | "
        "RMS acc. bow [m/s²] | emergence / wetness [1/s] (Rice) | dropped energy |",
        "|" + "---|" * 17,
    ]
    inv = {v: k for k, v in STATUS.items()}
    for u, fn in zip(sw.forward_speed, sw.froude_number):
        for hs in sw.significant_wave_height:
            for mode in sw.mode:
                c = ds.sel(forward_speed=u, significant_wave_height=hs, mode=mode,
                           peak_period=tp, wave_seed=seed)
                v = {k: float(c[k]) for k in c.data_vars if k != "status"}
                f = v["memory_speed_terms"]
                lines.append(
                    f"| {fn:g} | {hs * 100:g} | {mode} | "
                    f"{MEMORY_SPEED_TERMS[int(f)] if math.isfinite(f) else '–'} | "
                    f"{inv[int(c['status'])]} | "
                    f"{v['heave_std'] * 1e3:.2f} | {v['heave_std_spectral'] * 1e3:.2f} / "
                    f"{v['heave_std_spectral_form'] * 1e3:.2f} | "
                    f"{v['heave_std_components_form'] * 1e3:.2f} | "
                    f"{v['pitch_std'] * 1e3:.2f} | {v['pitch_std_spectral'] * 1e3:.2f} / "
                    f"{v['pitch_std_spectral_form'] * 1e3:.2f} | "
                    f"{v['pitch_std_components_form'] * 1e3:.2f} | "
                    f"{v['heave_std_quarter_spread'] * 100:.1f} / "
                    f"{v['pitch_std_quarter_spread'] * 100:.1f} % | "
                    f"{v['heave_crest_mean'] * 1e3:.2f} / {v['heave_trough_mean'] * 1e3:.2f} | "
                    f"{v['bow_relative_motion_crest_mean'] * 1e3:.2f} / "
                    f"{v['bow_relative_motion_trough_mean'] * 1e3:.2f} | "
                    f"{v['bow_vertical_acceleration_rms']:.3f} | "
                    f"{v['bow_emergence_rate']:.3f} / {v['bow_wetness_rate']:.3f} "
                    f"({v['bow_emergence_rate_rice']:.2g} / {v['bow_wetness_rate_rice']:.2g})"
                    " | "
                    f"{v['dropped_wave_energy_fraction'] * 100:.1f} % |")
    lines += ["", "Bow at-rest draught d_bow = "
              f"{float(ds['bow_draught'].max()):.4f} m, freeboard f_bow = "
              f"{float(ds['bow_freeboard'].max()):.4f} m.", "",
              "Long runs (not part of this page): 1000 peak periods of this sea at Fn 0.677 "
              "(Hs 2 and 8 cm, both modes, 'convected') in the Python SeaSimulator and in both "
              "FMUs, `python benchmarks/bench_memory_speed_jonswap.py` and `python "
              "benchmarks/bench_memory_speed_fmus.py` (σ per quarter of the record; figures in "
              "docs/time_domain.md 13.2), short versions in tests/test_memory_speed.py (Python, 200 "
              "periods) and tests/test_memory_speed_fmus.py (each FMU, 100 periods).", ""]
    msgs = ds.attrs.get("messages", "")
    if msgs:
        notes = {}                            # one line per distinct note, with its cases
        for m in msgs.splitlines():
            label, _, text = m.partition(": ")
            notes.setdefault(text, []).append(label)
        lines += ["Run notes (refused forms, stopped runs):", ""] + [
            f"* {', '.join(labels)}: {text}" for text, labels in notes.items()] + [""]
    if growth:
        lines += [
            "**Diverged runs.** Growth of |pitch| over the last 3 s before the stop (fit of "
            "log|pitch|) against the largest real eigenvalue of the frozen linear memory "
            "system (no waves; docs/time_domain.md 13.3, the static pitch divergence):", "",
            "| Fn | Hs [cm] | mode | measured growth [1/s] | eigenvalue [1/s] | stopped at [s] |",
            "|---|---|---|---|---|---|"]
        lines += [f"| {fn:g} | {hs * 100:g} | {m} | {sl:.3f} | {g:.3f} | {te:.2f} |"
                  for fn, hs, m, sl, g, te in growth]
        lines += [
            "", "At these speeds the memory model gives no statistically stationary record on "
            "this hull, in either mode, so the spectra and exceedance curves there are empty "
            "(nothing is drawn that was not measured). The regular-wave frequency-radiation "
            "model (the paper's) is not an option for irregular seas: its coefficients belong "
            "to one encounter frequency.", "", "![divergence](irregular_divergence.png)", "",
            "|pitch| of the diverged runs from t = 0 (ramp included) to the stop "
            f"(|pitch| > {s.divergence_limit} rad).", ""]
    lines += [
        "![response spectra](irregular_spectra.png)",
        "",
        "Response spectra (Welch, 512-sample Hann segments) at the large Hs, linear vs "
        "quasi-non-linear, and the frequency-domain |RAO|²S of the database (per unit "
        "encounter frequency): the paper's (dotted) and, where the memory model runs another "
        "forward-speed form, that form's (dash-dotted).",
        "",
        f"The Welch estimate is smoothed by its window (resolution 2π/(512·{dt}) = "
        f"{2 * math.pi / (512 * dt):.2f} rad/s), which lowers the narrow peak against the "
        f"unsmoothed |RAO|²S. The sea's components sit at the energy medians of bins of "
        f"equal ∫√S dω (seed {seed}; lowest component at {low[0]:.2f} rad/s, where the heave "
        f"RAO is {low[1]:.2f}), so the record's spectrum follows S also in the tails "
        "(docs/time_domain.md 13.1); σ equals the superposed frequency-domain response of the "
        "same components within 2 % (tests/test_irregular_study.py).",
        "",
        "![exceedance](irregular_exceedance.png)",
        "",
        "Exceedance of the bow relative motion r about its mean (fraction of samples above a "
        "level: r solid, -r dashed; normalised by Hs) at the small (thin) and large (thick) "
        "Hs, with the Gaussian of the same σ (dotted).",
        "",
        "Dataset: `work/irregular.nc` (not committed; rerun the command, cases are reused).",
        "",
    ]
    (out / "irregular.md").write_text("\n".join(lines))


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m catamaran_study.irregular",
                                description="Irregular-sea cases (resumable) and the report "
                                            "page irregular.md.")
    p.add_argument("--database", default=None, help="sectional database (.nc); default: the "
                   "database `python build.py` ships (.cache/databases/, built if missing)")
    p.add_argument("--out", default="docs/validation")
    p.add_argument("--froude", type=float, nargs="+", default=list(REPORT_FROUDE))
    p.add_argument("--hs", type=float, nargs="+", default=list(REPORT_HS),
                   help="significant wave heights [m]")
    p.add_argument("--tp", type=float, default=REPORT_TP, help="peak period [s]")
    p.add_argument("--record-periods", type=float, default=200.0)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--memory-speed-terms", default="auto", choices=MEMORY_SPEED_CHOICES,
                   help="forward-speed form of the memory radiation (default auto: 'stf' where "
                   "the FMUs accept it, 'convected' where they refuse it)")
    p.add_argument("--workers", type=int, default=None, help="local processes (2)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address tcp://host:port")
    p.add_argument("--engine", default="auto", choices=ENGINES,
                   help="what steps the cases: the native FMU (built if needed: gcc) or the "
                   "Python SeaSimulator; default auto: native when available")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    out = Path(a.out)
    work = out / "work"
    work.mkdir(parents=True, exist_ok=True)
    if a.database:
        database = a.database
    else:
        database = shipped_database(not a.quiet)
    sw = IrregularSweep(os.fspath(database), froude_number=a.froude,
                        significant_wave_height=a.hs, peak_period=[a.tp], wave_seed=[a.seed],
                        settings=IrregularSettings(record_periods=a.record_periods,
                                                   memory_speed_terms=a.memory_speed_terms),
                        results_dir=work / "irregular_results", engine=a.engine)
    ds = sw.run(workers=a.workers, scheduler=a.scheduler, progress=not a.quiet)
    cmd = " ".join(["python -m catamaran_study.irregular"]
                   + [Path(x).name if x.endswith(".nc") else x
                      for x in (sys.argv[1:] if argv is None else argv)])
    write_page(sw, ds, out, time.perf_counter() - t0, cmd)
    print(f"wrote {out / 'irregular.md'} in {time.perf_counter() - t0:.0f} s "
          f"({ds.attrs['cases_computed']} cases run, {ds.attrs['cases_reused']} reused)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
