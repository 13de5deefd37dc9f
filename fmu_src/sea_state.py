"""Long-crested irregular head seas as a sum of wave components (DESIGN.md section 8).

Runs inside the FMU: numpy only.  Elevation in the frame moving with the ship (x forward, head
seas, deep water):

    zeta(x, t) = sum_j a_j cos(omega_e_j t + k_j x + phi_j),  k_j = omega0_j^2 / g,
    omega_e_j = omega0_j + k_j U                                          (paper eq. 2, summed)

* :func:`jonswap_spectrum`   S(omega0) [m^2 s/rad], alpha normalised numerically so that
  4 sqrt(m0) = Hs for the whole spectrum (Pierson-Moskowitz / ITTC: gamma = 1)
* :func:`spectrum_components` the part of S over the frequency range the database can
  represent (and, for the simulator, ``whole``: the energy outside it as components of their
  own, so that the waves are the whole spectrum, :data:`WHOLE_SPECTRUM`; the forces leave them
  out) cut into n bins of equal integral of sqrt(S) (:func:`_square_root_bins`: a component
  density proportional to sqrt(S), denser than equal-energy bins in the spectrum's flanks,
  where a resonance of the ship at speed can lie), one component per bin at the median of the
  bin's energy with the bin's energy E_j = int_bin S dw as its own (a_j = sqrt(2 E_j)), and a
  phase drawn uniformly in [0, 2 pi) from ``wave_seed`` (the seed is the sea: its phases).  The
  frequencies are fixed by the spectrum and the range: a midpoint rule in the energy
  coordinate, so that a linear response's variance sum_j a_j^2 |H(w_j)|^2 / 2 equals
  int |H|^2 S dw for every seed alike (within 1.2 % at the example's sharpest resonance, Fn
  0.677; a random frequency inside equal-energy bins, as before issue 18 s. 3, scattered by
  -8 % .. +15 % between seeds; docs/time_domain.md 13.1).  Not evenly spaced, so the record does
  not repeat within a run (a regular spacing d_omega would repeat after 2 pi / d_omega).  The
  energy of S outside the range is ``dropped_energy_fraction`` (logged above 1 %; 0 with
  ``whole``).
* :func:`table_components`   a user table (frequency rad/s, amplitude m, phase rad) from a text
  file; components outside the database range are an error that lists them.
* :func:`regular_component`  the regular wave: one component, phase 0 (``regular`` True: its
  amplitude and frequency are the ones :meth:`StripSimulator.set_wave` changes,
  :func:`set_regular_wave`); :func:`one_component` reads it for the frequency radiation model,
  which refuses a sea of more components (:data:`ONE_COMPONENT_REASON`).
* :func:`elevation_at`        the elevation of the components at points from their time terms
  (eq. 2 summed): the one formula of both radiation models' wave outputs.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["SEA_STATES", "WHOLE_SPECTRUM", "WaveComponents", "jonswap_spectrum", "spectrum_components",
           "table_components", "regular_component", "make_sea", "one_component",
           "set_regular_wave", "elevation_at", "ONE_COMPONENT_REASON"]

SEA_STATES = ("regular", "jonswap", "pierson_moskowitz", "table")
LOG = logging.getLogger(__name__)
#: dropped energy fraction above which a warning is logged
DROPPED_ENERGY_WARNING = 0.01
#: the whole spectrum, in multiples of omega_p: the range of the normalisation (_shape_m0); the
#: energy outside it is below 5e-7 of m0 (above 40 omega_p: 1.25/40^4 for gamma = 1)
WHOLE_SPECTRUM = (0.2, 40.0)
#: at most this many components for the energy outside the database range
MAX_OUTSIDE_COMPONENTS = 5000
#: why radiation_model "frequency" takes one wave component (fmu_src.simulator too)
ONE_COMPONENT_REASON = ("the frequency-domain coefficients hold for one encounter frequency "
                        "only")


@dataclass(frozen=True)
class WaveComponents:
    """Wave components: absolute frequency omega0 [rad/s], amplitude [m], phase [rad]."""
    frequency: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    dropped_energy_fraction: float = 0.0
    peak_frequency: float = 0.0          # omega_p of the spectrum (regular: the frequency)
    regular: bool = False                # the regular wave (set_wave changes it)

    def wavenumber(self, g):          # eq. (2): k = omega0^2 / g
        return self.frequency ** 2 / g

    def encounter_frequency(self, forward_speed, g):   # eq. (2), head seas
        return self.frequency + self.frequency ** 2 / g * forward_speed

    @property
    def variance(self):
        """sum a_j^2 / 2 [m^2]: the variance of the elevation record."""
        return float(np.sum(self.amplitude ** 2) / 2.0)

    def elevation(self, x, t, forward_speed, g):
        """zeta(x, t) (no ramp) for scalar t and scalar or array x."""
        we = self.encounter_frequency(forward_speed, g)
        k = self.wavenumber(g)
        x = np.asarray(x, dtype=float)
        th = we * t + k * x[..., None] + self.phase
        return np.sum(self.amplitude * np.cos(th), axis=-1)


def _shape(omega, tp, gamma):
    """Un-normalised JONSWAP shape omega^-5 exp(-1.25 (wp/w)^4) gamma^r."""
    wp = 2.0 * math.pi / tp
    w = np.asarray(omega, dtype=float)
    out = np.zeros_like(w)
    pos = w > 0
    wv = w[pos]
    sigma = np.where(wv <= wp, 0.07, 0.09)
    r = np.exp(-((wv - wp) ** 2) / (2.0 * sigma ** 2 * wp ** 2))
    out[pos] = wv ** -5 * np.exp(-1.25 * (wp / wv) ** 4) * gamma ** r
    return out


def _shape_m0(tp, gamma):
    """int_0^inf of the shape (fine trapezoid on WHOLE_SPECTRUM [0.2 wp, 40 wp]; the rest is
    < 5e-7 of it)."""
    wp = 2.0 * math.pi / tp
    w = np.linspace(WHOLE_SPECTRUM[0] * wp, WHOLE_SPECTRUM[1] * wp, 200001)
    return float(np.trapezoid(_shape(w, tp, gamma), w))


def jonswap_spectrum(omega, significant_wave_height, peak_period, peak_enhancement=3.3):
    """JONSWAP S(omega0) [m^2 s/rad] (DESIGN.md s. 8); alpha from 4 sqrt(m0) = Hs numerically.
    ``peak_enhancement`` = 1 gives the Pierson-Moskowitz / ITTC spectrum."""
    hs, tp, g = significant_wave_height, peak_period, peak_enhancement
    alpha = (hs / 4.0) ** 2 / _shape_m0(tp, g)
    return alpha * _shape(omega, tp, g)


def _check(name, value, lo, hi, unit, lo_open=False):
    v = float(value)
    ok = math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi
    if not ok:
        br = "(" if lo_open else "["
        raise ValueError(f"{name} = {value!r} is outside the allowed range {br}{lo:g}, {hi:g}]"
                         f"{' ' + unit if unit else ''}")
    return v


def spectrum_components(significant_wave_height, peak_period, peak_enhancement, n_components,
                        seed, omega_range, whole=False) -> WaveComponents:
    """Components of a JONSWAP sea in ``omega_range`` = (lo, hi) rad/s (see module doc); with
    ``whole`` the energy outside the range follows as components of its own
    (:func:`_outside_components`), so that the sea is the whole spectrum."""
    hs = _check("significant_wave_height", significant_wave_height, 0.0, 1e3, "m")
    tp = _check("peak_period", peak_period, 0.0, 1e4, "s", lo_open=True)
    gam = _check("peak_enhancement", peak_enhancement, 1.0, 20.0, "")
    n = int(_check("wave_components", n_components, 1, 5000, ""))
    lo, hi = (float(v) for v in omega_range)
    wp = 2.0 * math.pi / tp
    if not lo < hi:
        raise ValueError(f"no wave frequency lies inside the database range at this "
                         f"forward_speed (range [{lo:.6g}, {hi:.6g}] rad/s)")
    rng = np.random.default_rng(int(seed))
    m0 = (hs / 4.0) ** 2
    w = np.linspace(lo, hi, 20001)
    S = jonswap_spectrum(w, 1.0, tp, gam)           # unit Hs: m0 = 1/16 over (0, inf)
    E = np.concatenate(([0.0], np.cumsum(0.5 * (S[1:] + S[:-1]) * np.diff(w))))
    frac_in = float(E[-1]) * 16.0
    if not frac_in > 1e-12:
        raise ValueError(f"the spectrum (peak_period = {tp:g} s, omega_p = {wp:.4g} rad/s) has no "
                         f"energy inside the database range [{lo:.6g}, {hi:.6g}] rad/s")
    dropped = max(0.0, 1.0 - frac_in)
    m0_in = frac_in * m0
    freq, energy = _square_root_bins(n, w, S, E)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    amp = np.sqrt(2.0 * m0_in * energy)
    if whole:
        f2, a2, p2 = _outside_components(rng, n, dropped, m0, tp, gam, lo, hi)
        return WaveComponents(np.concatenate((freq, f2)), np.concatenate((amp, a2)),
                              np.concatenate((phase, p2)), 0.0, wp)
    if dropped > DROPPED_ENERGY_WARNING and hs > 0:
        LOG.warning("sea state: %.2f %% of the spectrum's energy (Hs = %g m, Tp = %g s) lies "
                    "outside the database range [%.4g, %.4g] rad/s and is dropped",
                    100 * dropped, hs, tp, lo, hi)
    return WaveComponents(freq, amp, phase, float(dropped), wp)


def _outside_components(rng, n, dropped, m0, tp, gam, lo, hi):
    """The spectrum's energy outside (lo, hi) (the fraction ``dropped`` of m0) as
    m = ceil(n dropped / (1 - dropped) - 1e-3) components (at most MAX_OUTSIDE_COMPONENTS) of
    (nearly) the inside components' mean energy:
    equal-energy bins of S over WHOLE_SPECTRUM x omega_p without (lo, hi) (two grids of 20001
    points, below lo and above hi), one frequency per bin drawn with density S inside it (they
    exert no force, so no response variance depends on where), the draws continuing ``rng``
    after the inside phases; amplitudes sqrt(2 dropped m0 / m), so that the sea holds m0."""
    none = np.zeros(0), np.zeros(0), np.zeros(0)
    m = min(MAX_OUTSIDE_COMPONENTS, int(math.ceil(n * dropped / (1.0 - dropped) - 1e-3)))
    wp = 2.0 * math.pi / tp
    a, b = WHOLE_SPECTRUM[0] * wp, WHOLE_SPECTRUM[1] * wp
    parts = [np.linspace(a, lo, 20001)] if a < lo else []
    parts += [np.linspace(hi, b, 20001)] if hi < b else []
    if m <= 0 or not parts:           # less than 1e-3 of a component's energy outside
        return none
    inc = []
    for wv in parts:                                  # trapezoids of each grid; 0 across the gap
        S = jonswap_spectrum(wv, 1.0, tp, gam)
        inc.append(0.5 * (S[1:] + S[:-1]) * np.diff(wv))
    w = np.concatenate(parts)
    E = np.concatenate(([0.0], np.cumsum(np.concatenate(
        [inc[0]] + [np.concatenate(([0.0], v)) for v in inc[1:]]))))
    if not E[-1] > 0.0:
        return none
    freq, phase = _equal_energy_draw(rng, m, E, w)
    return freq, np.full(m, math.sqrt(2.0 * dropped * m0 / m)), phase


def _square_root_bins(n, w, S, E):
    """n bins of equal int sqrt(S) dw over the grid w (S >= 0 on it, E its cumulative energy,
    trapezoids), one component per bin at the median of the bin's energy: (frequency, energy
    fraction E_j / E[-1] of each bin).  Trapezoids and the inverses by linear interpolation, as
    the energy itself (native/sea_state.c: the same operations)."""
    r = np.sqrt(S)
    R = np.concatenate(([0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * np.diff(w))))
    edges = np.interp(np.arange(n + 1) / n, R / R[-1], w)
    P = E / E[-1]
    p = np.interp(edges, w, P)                 # the energy fraction below each edge
    return np.interp(0.5 * (p[:-1] + p[1:]), P, w), np.diff(p)


def _equal_energy_draw(rng, m, E, w):
    """m equal-energy bins of the cumulative energy E(w), one random frequency per bin drawn
    with the spectral density inside it (the inverse of E/E[-1] at (j + u_j)/m, u_j uniform in
    [0, 1)), and m random phases: (frequency, phase), the draws in this order."""
    u = rng.random(m)
    freq = np.interp((np.arange(m) + u) / m, E / E[-1], w)
    return freq, rng.uniform(0.0, 2.0 * math.pi, m)


def table_components(path, omega_range) -> WaveComponents:
    """Components from a text file: one line per component 'frequency amplitude phase'
    (rad/s, m, rad), '#' comments; every frequency must lie inside ``omega_range``."""
    p = Path(str(path))
    if not str(path) or not p.is_file():
        raise ValueError(f"wave_table = {str(path)!r} is not a readable file (a text file of "
                         f"'frequency[rad/s] amplitude[m] phase[rad]' lines)")
    try:
        data = np.loadtxt(p, comments="#", ndmin=2, dtype=float)
    except ValueError as exc:
        raise ValueError(f"wave_table = {str(path)!r}: cannot read the columns "
                         f"'frequency amplitude phase' ({exc})") from None
    if data.shape[1] != 3 or data.shape[0] < 1:
        raise ValueError(f"wave_table = {str(path)!r}: need 3 columns 'frequency amplitude "
                         f"phase' and at least one line, got shape {data.shape}")
    if not np.all(np.isfinite(data)) or np.any(data[:, 1] < 0):
        raise ValueError(f"wave_table = {str(path)!r}: values must be finite and amplitudes >= 0")
    lo, hi = (float(v) for v in omega_range)
    bad = np.flatnonzero((data[:, 0] < lo * (1 - 1e-9)) | (data[:, 0] > hi * (1 + 1e-9)))
    if bad.size:
        listing = ", ".join(f"line {i + 1}: {data[i, 0]:.6g} rad/s" for i in bad[:20])
        raise ValueError(f"wave_table = {str(path)!r}: {bad.size} component(s) outside the "
                         f"database range [{lo:.6g}, {hi:.6g}] rad/s at this forward_speed: "
                         f"{listing}")
    i = int(np.argmax(data[:, 1]))
    return WaveComponents(data[:, 0].copy(), data[:, 1].copy(), data[:, 2].copy(), 0.0,
                          float(data[i, 0]))


def regular_component(amplitude, frequency) -> WaveComponents:
    """The regular wave zeta0 cos(omega_e t + k x): one component, phase 0."""
    return WaveComponents(np.array([float(frequency)]), np.array([float(amplitude)]),
                          np.zeros(1), 0.0, float(frequency), regular=True)


def one_component(sea: WaveComponents):
    """(amplitude [m], frequency [rad/s], phase [rad]) of a sea of one component (the regular
    wave of the frequency radiation model); ValueError naming the reason for more."""
    n = sea.frequency.size
    if n != 1:
        raise ValueError(f"radiation_model = 'frequency' takes a sea of one wave component (the "
                         f"regular wave), not {n}: {ONE_COMPONENT_REASON} (use "
                         f"radiation_model = 'memory')")
    return float(sea.amplitude[0]), float(sea.frequency[0]), float(sea.phase[0])


def set_regular_wave(sea: WaveComponents, amplitude=None, frequency=None):
    """Change the regular wave's amplitude [m] and/or frequency [rad/s] in place (its phase
    stays; the caller re-prepares what depends on them)."""
    if not sea.regular:
        raise ValueError("only the regular wave (sea_state = 'regular') has one amplitude and "
                         "frequency to change")
    if amplitude is not None:
        sea.amplitude[:] = amplitude
    if frequency is not None:
        sea.frequency[:] = frequency
        object.__setattr__(sea, "peak_frequency", float(frequency))


def elevation_at(x, k, cs):  # eq. (2) summed: zeta(x) = sum_j a_j cos(theta_j + k_j x)
    """The elevation at the points x [m] (scalar or array) of components of wavenumbers k
    [1/m] from their time terms cs = R (a cos theta, a sin theta) (2 n: the ramp R, the
    amplitudes a and the phases theta now): sum_j c_j cos(k_j x) - s_j sin(k_j x)."""
    kx = np.outer(np.atleast_1d(np.asarray(x, float)), k)
    z = np.concatenate((np.cos(kx), -np.sin(kx)), axis=1).dot(cs)
    return float(z[0]) if np.ndim(x) == 0 else z


def make_sea(sea_state, omega_range, wave_amplitude=0.0, wave_frequency=1.0,
             significant_wave_height=0.0, peak_period=1.0, peak_enhancement=3.3, wave_seed=1,
             wave_components=150, wave_table="") -> WaveComponents:
    """The components of ``sea_state`` (one of SEA_STATES): a spectrum's ``wave_components``
    inside ``omega_range`` (the database range at the forward speed) and the rest of the whole
    spectrum outside it (the simulator leaves those out of the forces), a table's components
    inside ``omega_range``."""
    if sea_state == "regular":
        return regular_component(wave_amplitude, wave_frequency)
    if sea_state in ("jonswap", "pierson_moskowitz"):
        gam = peak_enhancement if sea_state == "jonswap" else 1.0
        return spectrum_components(significant_wave_height, peak_period, gam, wave_components,
                                   wave_seed, omega_range, whole=True)
    if sea_state == "table":
        return table_components(wave_table, omega_range)
    raise ValueError(f"sea_state = {sea_state!r} is not one of {SEA_STATES}")
