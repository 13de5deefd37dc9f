"""Widths of the peaks of a sampled curve (the gap-resonance spikes of the 2D twin sections).

The half-power width of a local maximum b_i is the length of the ω interval around it on which
b stays above b_i / 2 (crossings linearly interpolated). A side on which b never falls below
half the peak (a ripple on a rising flank, or the end of the range) does not bound the peak:
the width is then twice the half-width of the other side, or infinite if neither side bounds it.
"""
from __future__ import annotations

import numpy as np


def _crossing(w, b, i, level, step):
    """ω where b first falls below `level` going from sample i in direction step, or None."""
    j = i
    while 0 <= j + step < b.size:
        if b[j + step] < level:
            t = (b[j] - level) / (b[j] - b[j + step])
            return w[j] + t * (w[j + step] - w[j])
        j += step
    return None


def spikes(omega, b):
    """(ω of every interior local maximum of b, its half-power width), two arrays [unit of
    omega], in increasing ω."""
    w = np.asarray(omega, dtype=float)
    b = np.asarray(b, dtype=float)
    if w.shape != b.shape or w.ndim != 1 or w.size < 3 or np.any(np.diff(w) <= 0):
        raise ValueError("spike_widths needs 1-D omega (increasing, >= 3 samples) and b of the "
                         "same shape")
    peaks = np.nonzero((b[1:-1] > b[:-2]) & (b[1:-1] >= b[2:]) & (b[1:-1] > 0))[0] + 1
    out = []
    for i in peaks:
        lo = _crossing(w, b, i, 0.5 * b[i], -1)
        hi = _crossing(w, b, i, 0.5 * b[i], +1)
        if lo is not None and hi is not None:
            out.append(hi - lo)
        elif lo is not None or hi is not None:
            out.append(2.0 * abs((hi if hi is not None else lo) - w[i]))
        else:
            out.append(np.inf)
    return w[peaks], np.array(out)


def spike_widths(omega, b):
    """Half-power widths [same unit as omega] of every interior local maximum of b."""
    return spikes(omega, b)[1]


def local_spacing(axis, omega):
    """Spacing of the sampled ``axis`` (increasing) at each ``omega`` in [axis[0], axis[-1]]:
    the length of the axis interval that holds it (the upper one at a sample, the last one at
    axis[-1])."""
    axis = np.asarray(axis, dtype=float)
    w = np.asarray(omega, dtype=float)
    if axis.ndim != 1 or axis.size < 2 or np.any(np.diff(axis) <= 0):
        raise ValueError("local_spacing needs a 1-D increasing axis of >= 2 samples")
    if np.any(w < axis[0]) or np.any(w > axis[-1]):
        raise ValueError(f"local_spacing: omega outside the axis [{axis[0]}, {axis[-1]}]")
    j = np.clip(np.searchsorted(axis, w, side="right") - 1, 0, axis.size - 2)
    return np.diff(axis)[j]
