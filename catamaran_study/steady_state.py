"""Steady-state values of a periodic time history (regular-wave response).

A response y(t) to a regular wave of encounter frequency w_e is analysed over an integer number
of encounter periods T_e = 2 pi / w_e ending at the last sample (after the ramp and the
transients):

* ``mean``               the average over the window,
* ``amplitude``/``phase``  first harmonic, y ~ mean + amplitude cos(w_e t + phase) with the
  phase in degrees as a LEAD over the reference signal (the wave elevation at the centre of
  gravity); same convention as ``fmu_src.frequency_domain.phase_lead_deg``,
* ``second_harmonic``    amplitude of the 2 w_e component (a measure of the non-linearity),
* ``subharmonic``        the largest amplitude at j w_e / n, n = 2, 3, 4, 0 < j < n (over
  the window when its length is a multiple of n): a response that is not periodic with the
  encounter period (period doubling/tripling, quasi-periodic motion) shows here,
* ``maximum``/``minimum`` the per-period extremes (3-point parabolic refinement between the
  samples), averaged over the periods of the window,
* ``crest`` = maximum - mean and ``trough`` = mean - minimum: the crest and trough amplitudes
  measured from the mean (equal for a linear, harmonic response),
* ``half_height`` = (maximum - minimum) / 2, the "amplitude" read off a time trace,
* ``highest``/``lowest`` the extreme values over the whole window,
* ``change``             transient check: the window is split into two blocks (the last two
  blocks of ``block_periods`` periods); ``change`` is the largest difference between the
  blocks of mean, first-harmonic amplitude, maximum and minimum, divided by
  max(amplitude, atol).  ``converged`` is ``change <= tol``.

Harmonic integrals use the trapezoidal rule on the samples, exact for a trigonometric polynomial
of order below the number of samples per period when the sampling is commensurate with T_e; the
window ends are linearly interpolated otherwise.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["SteadyState", "STATISTICS", "harmonics", "extremes", "steady_state",
           "wrap_degrees"]

_trapz = getattr(np, "trapezoid", None) or np.trapz  # numpy >= 2 / numpy 1.x

# name -> (unit kind, description); unit kind "signal" = the unit of the analysed signal
STATISTICS = {
    "mean": ("signal", "mean over the steady-state window"),
    "amplitude": ("signal", "first-harmonic amplitude"),
    "phase": ("deg", "first-harmonic phase lead over the wave elevation at the CG"),
    "second_harmonic": ("signal", "second-harmonic amplitude"),
    "subharmonic": ("signal", "largest amplitude at j w_e / n (n = 2, 3, 4; 0 < j < n): "
                              "non-zero when the response is not periodic with T_e"),
    "maximum": ("signal", "per-period maximum, averaged over the window"),
    "minimum": ("signal", "per-period minimum, averaged over the window"),
    "crest": ("signal", "crest amplitude: maximum - mean"),
    "trough": ("signal", "trough amplitude: mean - minimum"),
    "half_height": ("signal", "(maximum - minimum) / 2"),
    "highest": ("signal", "largest value in the window"),
    "lowest": ("signal", "smallest value in the window"),
    "change": ("1", "transient check: largest relative difference between the last two "
                    "blocks of periods"),
}


@dataclass(frozen=True)
class SteadyState:
    mean: float
    amplitude: float
    phase: float            # deg, lead over the reference (NaN without a reference)
    second_harmonic: float
    subharmonic: float
    maximum: float
    minimum: float
    crest: float
    trough: float
    half_height: float
    highest: float
    lowest: float
    change: float
    converged: bool
    n_periods: int
    t_start: float
    t_end: float

    def as_dict(self):
        return asdict(self)


def wrap_degrees(a):
    """Wrap angles [deg] to (-180, 180]."""
    a = np.asarray(a, dtype=float)
    w = -((-a + 180.0) % 360.0 - 180.0)
    return float(w) if w.ndim == 0 else w


def _window(t, y, t0, t1):
    """Samples of y on [t0, t1] with the end points linearly interpolated."""
    inside = (t > t0) & (t < t1)
    tt = np.concatenate(([t0], t[inside], [t1]))
    yy = np.concatenate(([np.interp(t0, t, y)], y[inside], [np.interp(t1, t, y)]))
    return tt, yy


def harmonics(t, y, omega, t0, t1, orders=(1, 2)):
    """Mean and complex harmonic coefficients c_n of y over [t0, t1] (an integer number of
    periods of ``omega``): y ~ mean + sum_n Re[c_n exp(-i n omega t)], so that the n-th harmonic
    is |c_n| cos(n omega t - arg c_n)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    tt, yy = _window(t, y, t0, t1)
    span = t1 - t0
    mean = float(_trapz(yy, tt) / span)
    out = []
    for n in orders:
        c = 2.0 / span * _trapz(yy * np.exp(1j * n * omega * tt), tt)
        out.append(complex(c))
    return mean, out


def _parabolic_peak(t, y, i, sign):
    """Refined extreme value near sample i (3-point parabola), sign = +1 max, -1 min."""
    if i <= 0 or i >= y.size - 1:
        return float(y[i])
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    den = y0 - 2.0 * y1 + y2
    if den == 0.0 or sign * den > 0:  # flat or not a proper extremum
        return float(y1)
    p = 0.5 * (y0 - y2) / den
    p = min(max(p, -1.0), 1.0)
    return float(y1 - 0.25 * (y0 - y2) * p)


def extremes(t, y, period, t0, n_periods):
    """Per-period maxima and minima (arrays of length n_periods) of y on [t0, t0 + n T]."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    mx = np.empty(n_periods)
    mn = np.empty(n_periods)
    eps = 1e-9 * period
    for j in range(n_periods):
        a = t0 + j * period
        sel = np.nonzero((t >= a - eps) & (t <= a + period + eps))[0]
        if sel.size == 0:
            mx[j] = mn[j] = np.interp(a, t, y)
            continue
        seg = y[sel]
        imax = sel[int(np.argmax(seg))]
        imin = sel[int(np.argmin(seg))]
        mx[j] = _parabolic_peak(t, y, imax, +1)
        mn[j] = _parabolic_peak(t, y, imin, -1)
    return mx, mn


def _block_stats(t, y, omega, period, t0, n):
    mean, (c1,) = harmonics(t, y, omega, t0, t0 + n * period, orders=(1,))
    mx, mn = extremes(t, y, period, t0, n)
    return mean, abs(c1), float(mx.mean()), float(mn.mean())


def steady_state(t, y, omega, reference=None, n_periods=10, block_periods=None, tol=0.01,
                 atol=0.0, t_end=None) -> SteadyState:
    """Steady-state values of y(t) over the last ``n_periods`` encounter periods.

    t, y        samples (t increasing; uniform sampling commensurate with 2 pi/omega is exact)
    omega       encounter frequency [rad/s]
    reference   samples of the reference signal (the wave elevation at the CG) at the same t,
                for the phase; None: the phase is relative to cos(omega t)
    n_periods   analysed window (integer number of periods, ending at ``t_end`` = t[-1])
    block_periods  periods per block of the transient check (default n_periods // 2; the
                last two blocks are compared)
    tol, atol   ``converged = change <= tol``; change is scaled by max(amplitude, atol)
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 4:
        raise ValueError("t and y must be 1-D arrays of the same length (>= 4 samples)")
    if not (omega > 0 and math.isfinite(omega)):
        raise ValueError(f"omega = {omega} must be a positive finite frequency [rad/s]")
    n_periods = int(n_periods)
    if n_periods < 2:
        raise ValueError(f"n_periods = {n_periods} must be >= 2 (two blocks are compared)")
    period = 2.0 * math.pi / omega
    t1 = float(t[-1] if t_end is None else t_end)
    t0 = t1 - n_periods * period
    if t0 < t[0] - 1e-9 * period:
        raise ValueError(f"the record ({t[0]:.6g} to {t[-1]:.6g} s) is shorter than "
                         f"{n_periods} periods of {period:.6g} s")
    mean, (c1, c2) = harmonics(t, y, omega, t0, t1)
    if reference is not None:
        _, (r1,) = harmonics(t, np.asarray(reference, dtype=float), omega, t0, t1, orders=(1,))
        phase = (wrap_degrees(math.degrees(np.angle(r1) - np.angle(c1)))
                 if abs(r1) > 0 and abs(c1) > 0 else float("nan"))
    else:
        phase = wrap_degrees(-math.degrees(np.angle(c1))) if abs(c1) > 0 else float("nan")
    mx, mn = extremes(t, y, period, t0, n_periods)
    maximum, minimum = float(mx.mean()), float(mn.mean())
    amp = abs(c1)
    sub = 0.0
    for nd in (2, 3, 4):
        if n_periods % nd:
            continue
        _, cs = harmonics(t, y, omega / nd, t0, t1, orders=tuple(range(1, nd)))
        sub = max(sub, max(abs(c) for c in cs))

    nb = n_periods // 2 if block_periods is None else int(block_periods)
    if nb < 1 or 2 * nb > n_periods:
        raise ValueError(f"block_periods = {block_periods} must be in [1, n_periods // 2]")
    b1 = _block_stats(t, y, omega, period, t1 - 2 * nb * period, nb)
    b2 = _block_stats(t, y, omega, period, t1 - nb * period, nb)
    scale = max(amp, float(atol))
    diff = max(abs(u - v) for u, v in zip(b1, b2))
    if scale > 0:
        change = diff / scale
    else:
        change = 0.0 if diff == 0 else float("inf")
    return SteadyState(
        mean=mean, amplitude=amp, phase=phase, second_harmonic=abs(c2), subharmonic=float(sub),
        maximum=maximum, minimum=minimum, crest=maximum - mean, trough=mean - minimum,
        half_height=0.5 * (maximum - minimum), highest=float(mx.max()), lowest=float(mn.min()),
        change=float(change),
        converged=bool(change <= tol), n_periods=n_periods, t_start=t0, t_end=t1)
