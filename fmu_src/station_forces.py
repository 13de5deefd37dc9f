"""Per-station force densities of the strip model, before the sum over the stations (issue 19;
the sectional shear force and bending moment of issue 20 are built on them).

The heave force and pitch moment of each part (hydrostatic, Froude-Krylov, diffraction,
radiation, viscous) are the resultants of three distributions over the stations x_i:

* ``q``: a vertical line load [N/m], up positive;
* ``m``: a distributed bow-down moment [N m/m] (the pitch moment of the horizontal
  Froude-Krylov force, the buoyancy moment xi5 int (M1 - z_G S), the U/(i w) int h of the
  diffraction speed terms, the U int P of the convected radiation momentum);
* ``P``: point forces [N] at the stations, non-zero at the bow and stern only (the end terms
  [.]_L of the forward-speed operator, paper eqs. 6-20),

so that, with the hull's trapezoidal weights w (fmu_src.hull_tables.integration_weights),

    F3 = sum_i w_i q_i + sum_i P_i,     F5 = -sum_i w_i x_i q_i - sum_i x_i P_i + sum_i w_i m_i

(pitch positive bow down: a force up at x > 0 gives a bow-up, negative, moment).

For the section loads (fmu_src.section_loads, docs/loads.md) the end forces and part of ``m``
are not what acts inside the hull: the forward-speed terms are a force density dG/dx along the
hull (the U d/dx part of the strip-theory pressure), whose resultants are the end values
P = e G (e = -1 at the stern, +1 at the bow: [G]_L) and the moment int G dx (in ``m``).
``G`` holds that derivative density per part [N] (zero for the parts without one), so

    P[part] = e G[part],   m[part] = mu[part] + G[part]

with mu the true distributed moment; :meth:`load_densities` gives (f, G, mu) summed over the
parts, the input of :class:`fmu_src.section_loads.LoadOperator`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PARTS", "StationForces", "strip_station_forces"]

#: the force parts, named as the outputs heave_force_<part> / pitch_moment_<part>
PARTS = ("hydrostatic", "froude_krylov", "diffraction", "radiation", "viscous")


@dataclass(frozen=True)
class StationForces:
    x: np.ndarray              # (n_x,) station abscissae [m], forward of the centre of gravity
    weights: np.ndarray        # (n_x,) trapezoidal quadrature weights [m]
    q: dict                    # part -> (n_x,) vertical line load [N/m]
    m: dict                    # part -> (n_x,) distributed bow-down moment [N m/m]
    P: dict                    # part -> (n_x,) point forces [N] (bow and stern only)
    G: dict = None             # part -> (n_x,) derivative density [N]: P = e G, m = mu + G

    def resultant(self, part):
        """(heave force [N], bow-down pitch moment [N m]) of ``part``."""
        w, x = self.weights, self.x
        q, m, P = self.q[part], self.m[part], self.P[part]
        return (float(w.dot(q) + P.sum()), float(-(w * x).dot(q) - x.dot(P) + w.dot(m)))

    def load_densities(self):
        """(f, G, mu) summed over the parts [N/m, N, N m/m]: the upward line load, the
        derivative density (fmu_src.section_loads eq. L3) and the true distributed moment
        m - G, for :meth:`fmu_src.section_loads.LoadOperator.evaluate`."""
        if self.G is None:
            raise ValueError("these StationForces have no derivative densities G (the forward-"
                             "speed terms along the hull): the section loads need them")
        q, G, m = self.q, self.G, self.m
        f = np.add.reduce([q[p] for p in PARTS])
        Gs = np.add.reduce([G[p] for p in PARTS])
        mu = np.add.reduce([m[p] for p in PARTS])
        mu -= Gs
        return f, Gs, mu


def strip_station_forces(x, weights, e, hydrostatic, froude_krylov, diffraction, radiation,
                         viscous):
    """The StationForces of the strip model from its parts, the one assembly of both radiation
    models: ``hydrostatic`` (q, m), ``froude_krylov`` (q, m), ``diffraction`` (q, G) and
    ``radiation`` (q, G, m_extra) with the forward-speed density G of each (P = e G, m = G +
    m_extra), ``viscous`` q; e the end vector (-1 stern, +1 bow)."""
    zero = np.zeros(x.size)
    qh, mh = hydrostatic
    qk, mk = froude_krylov
    qd, Gd = diffraction
    qr, Gr, mr = radiation
    return StationForces(
        x=x.copy(), weights=weights.copy(),
        q={"hydrostatic": qh, "froude_krylov": qk, "diffraction": qd, "radiation": qr,
           "viscous": viscous},
        m={"hydrostatic": mh, "froude_krylov": mk, "diffraction": Gd,
           "radiation": Gr if mr is None else mr + Gr, "viscous": zero},
        P={"hydrostatic": zero, "froude_krylov": zero, "diffraction": e * Gd,
           "radiation": e * Gr, "viscous": zero},
        G={"hydrostatic": zero, "froude_krylov": zero, "diffraction": Gd, "radiation": Gr,
           "viscous": zero})
