"""Hydrodynamic interaction between the demi-hulls of a catamaran at forward speed.

Strip theory solves each station's twin section as a 2D problem at the encounter frequency, so
the waves radiated (and scattered) by one demi-hull always reach the other one: the 2D
coefficients carry the gap resonance between the demi-hulls, which at speed sweeps through the
encounter frequencies and makes sharp spikes in the RAOs.  At high speed this overpredicts the
interaction: in the frame of the ship the flow carries a wave generated at one demi-hull aft
while it crosses the gap, so it reaches the other demi-hull only downstream (Ohkusu & Faltinsen
1990; Faltinsen, Hydrodynamics of High-Speed Marine Vehicles, 2005, catamaran chapters: the
2.5D picture, in which the section at x feels only what was generated upstream of it, i.e.
during the time (x_bow - x)/U since the bow passed).

``hull_interaction``:

* ``"full"`` -- the twin-section coefficients (the paper's strip theory; default);
* ``"none"`` -- two isolated demi-hulls (the database's ``*_isolated`` variables);
* ``"speed_dependent"`` -- per station a smooth blend, weight w(x) on the twin coefficients:

      tau(x) = (x_bow - x) / U                 time since the bow passed the station
      t_c(x) = s(x) / c_g,  c_g = g / (2 w_e)  time for a wave of the 2D problem's frequency w_e
                                               to cross the gap s = separation - Bw(x) between
                                               the demi-hulls' inner waterlines (deep-water
                                               group velocity: the energy of the radiated wave)
      r = tau / t_c,  w = smoothstep((r - 1/2) / 1)  (0 for r <= 1/2, 1 for r >= 3/2, C1)

  i.e. interaction only where the wave from the other demi-hull, generated at the upstream
  stations, has had time to arrive; at U = 0 r is infinite and w = 1 (= ``"full"``).
  Coefficients a33, b33, f_D are blended, f_FK (no waves) is the same in all three.
"""
from __future__ import annotations

import numpy as np

__all__ = ["HULL_INTERACTION", "interaction_weight", "blend_interaction"]

HULL_INTERACTION = ("full", "none", "speed_dependent")


def _smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def interaction_weight(x, x_bow, gap, forward_speed, omega_e, g):  # 2.5D arrival criterion
    """Weight w(x) in [0, 1] of the twin-section (interacting) coefficients at each station:
    1 where the radiated wave from the other demi-hull has had time to cross the gap since the
    bow passed, 0 where it has not (module docstring)."""
    x = np.asarray(x, float)
    gap = np.clip(np.asarray(gap, float), 0.0, None)
    if forward_speed <= 0.0:
        return np.ones_like(x)
    tau = np.clip(x_bow - x, 0.0, None) / forward_speed
    t_cross = gap * 2.0 * omega_e / g
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(t_cross > 0.0, tau / np.where(t_cross > 0.0, t_cross, 1.0), np.inf)
    return _smoothstep(r - 0.5)


def blend_interaction(form, twin, isolated, weight):
    """Per-station coefficient arrays (stations first) for ``form``: twin, isolated, or
    w twin + (1 - w) isolated.  ``weight`` (n_x,), or (n_x, n) per station and frequency of the
    2D problem, applied along the first and the LAST axis of the arrays (the memory model's
    omega axis or wave components)."""
    if form == "full":
        return twin
    if form == "none":
        return isolated
    w = np.asarray(weight)
    if w.ndim == 2:
        w = w.reshape(w.shape[:1] + (1,) * (np.ndim(twin) - 2) + w.shape[1:])
    else:
        w = w.reshape((-1,) + (1,) * (np.ndim(twin) - 1))
    return w * twin + (1.0 - w) * isolated
