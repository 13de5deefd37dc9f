"""Time-domain vertical shear force, bending moment and wet-deck clearance of the simulators
(issue 20; docs/loads.md s. 7): the outputs of :class:`fmu_src.simulator_base.StripSimulator`
from the simulator's per-station densities (``station_forces()``, fmu_src.station_forces),
its accelerations and external force, and the database's weight curve, through
:class:`fmu_src.section_loads.LoadOperator` (numpy only).

Loads at the cut x0 = ``load_x`` (m forward of the centre of gravity), of the whole craft,
IACS UR S11 signs (fmu_src.section_loads: Q the net upward load on the part forward of the cut,
M hogging positive), split as

* **still water**: calm water at the running sinkage/trim (no motion, no wave: every speed
  term is zero, so the same at every forward speed): the rest buoyancy n rho g S(d_rest) minus
  the weight m g.  With a sinkage/trim other than the static equilibrium the rest buoyancy does
  not balance the weight; the model's equations hold the hull there by the steady force
  (weight - rest buoyancy), which is distributed like the rest buoyancy, linearly in x,
  b(x) (c0 + c1 x), so that it has the residual's force and moment (:func:`still_water_density`:
  zero at the static equilibrium to round-off).  Computed once per hull (attitude);
* **wave-induced**: everything else - the model's force parts (hydrostatic about the rest
  buoyancy, Froude-Krylov, diffraction, radiation, viscous), the inertia m a_z and the external
  force at the centre of gravity (a point load at x = 0: with a constant external force in
  calm water it is "wave-induced" too);
* **total** = still water + wave-induced (computed in that order: the large still-water terms
  are not subtracted again from the total).

Wet-deck clearance at x (fmu_src.wet_deck (W1)): h_wd - d(x, t), d the instantaneous draught of
eq. (3) with the incident (ramped) elevation and the hull's motion (fmu_src.kinematics), at x_bow
and point_x.  A hull without a wet-deck (a monohull, or ``wetdeck_height`` <= 0 / absent in the
database: :func:`wet_deck_height` None) has no clearance: NaN in the simulator's outputs, and
the FMU built for it has no wet_deck_clearance_* variables (fmu_src.catamaran_slave
hull_variables).
"""
from __future__ import annotations

import math

import numpy as np

from .kinematics import instantaneous_draught
from .section_loads import LoadOperator
from .wet_deck import wet_deck_clearance

__all__ = ["LOAD_OUTPUTS", "WET_DECK_OUTPUTS", "default_load_x", "checked_load_x",
           "wet_deck_height", "rest_draught_at", "still_water_density", "TimeDomainLoads"]

#: the simulators' load outputs (fmu_src.simulator_base.OUTPUT_NAMES, at the end, this order)
LOAD_OUTPUTS = ("vertical_shear_force", "vertical_bending_moment", "still_water_shear_force",
                "still_water_bending_moment", "wave_induced_shear_force",
                "wave_induced_bending_moment", "wet_deck_clearance_bow",
                "wet_deck_clearance_point")
#: the outputs a hull without a wet-deck does not have
WET_DECK_OUTPUTS = ("wet_deck_clearance_bow", "wet_deck_clearance_point")


def _static_draught(hull):
    """d = T + s0 + t0 x: the draught at the static equilibrium (HullModel.static_offset)."""
    s0, t0 = hull.static_offset
    return hull.db.design_draught + s0 + t0 * hull.x


def default_load_x(hull) -> float:
    """The station nearest the longitudinal centre of flotation (the centroid of the
    waterplane Bw(x) at the static equilibrium, trapezoidal rule): the default cut, the same
    for every running sinkage/trim (the FMU's start value of ``load_x``)."""
    x = hull.x
    Bw = hull._interp_rows(hull.Bw_levels, _static_draught(hull))
    wb = hull.weights * Bw
    lcf = float(wb.dot(x) / wb.sum())
    return float(x[int(np.argmin(np.abs(x - lcf)))])


def checked_load_x(hull, load_x) -> float:
    """``load_x`` [m] as a float inside [stern, bow] (the database's station range), None ->
    :func:`default_load_x`; ValueError naming the range otherwise."""
    if load_x is None:
        return default_load_x(hull)
    x = hull.x
    try:
        v = float(load_x)
    except (TypeError, ValueError):
        v = math.nan
    if not (math.isfinite(v) and x[0] <= v <= x[-1]):
        raise ValueError(f"load_x = {load_x!r} m is outside the allowed range [{x[0]:.6g}, "
                         f"{x[-1]:.6g}] m (the database's stations, stern to bow, m forward of "
                         f"the centre of gravity)")
    return v


def wet_deck_height(db):
    """The wet-deck's height above the baseline [m], or None when the hull has none (a
    monohull, or ``wetdeck_height`` absent / <= 0 in the database)."""
    h = db.attrs.get("wetdeck_height", None)
    try:
        h = float(h)
    except (TypeError, ValueError):
        return None
    return h if db.n_hulls > 1 and math.isfinite(h) and h > 0.0 else None


def rest_draught_at(hull, x):  # eq. (3) at rest: d(x, 0) = T + s0 + sinkage + (t0 + trim) x
    """The at-rest draught d(x, 0) [m] at any x (linear in x: HullModel.d_rest at the
    stations)."""
    s0, t0 = hull.static_offset
    return hull.db.design_draught + s0 + hull.sinkage + (t0 + hull.trim) * np.asarray(x, float)


def still_water_density(hull, mass_per_length):
    """Upward density [N/m] of the calm-water forces at the running attitude: the rest buoyancy
    b = n rho g S(d_rest) plus the steady force that holds the hull there, b (c0 + c1 x) with
    (c0, c1) such that the whole has the weight's force and moment (trapezoidal rule)."""
    rgn = hull.rho * hull.g * hull.n_hulls
    b = rgn * hull._interp_rows(hull.S_fine, hull.d_rest)
    w, x = hull.weights, hull.x
    mg = np.asarray(mass_per_length, float) * hull.g
    r = mg - b                                          # the residual to carry
    J = np.array([[w.dot(b), w.dot(b * x)], [w.dot(b * x), w.dot(b * x * x)]])
    c0, c1 = np.linalg.solve(J, [w.dot(r), w.dot(r * x)])
    return b * (1.0 + c0 + c1 * x)


class TimeDomainLoads:
    """The load and wet-deck outputs of a simulator at one cut (``load_x``) and point
    (``point_x``), prepared once per hull: the LoadOperator matrix and the still-water values.
    :meth:`outputs` per communication step (not in the RK4 stages)."""

    def __init__(self, hull, load_x, point_x):
        db = hull.db
        if db.mass_per_length is None:
            raise ValueError(f"{db.source}: the database has no mass_per_length (written before "
                             f"the mass distribution existed): rebuild it to get the loads")
        self.hull, self.load_x, self.point_x = hull, float(load_x), float(point_x)
        m = db.mass_per_length
        self._op = LoadOperator(hull.x, [self.load_x], m)
        zero = np.zeros(hull.x.size)
        q, mo = self._op.evaluate(still_water_density(hull, m), zero, zero, 0.0, 0.0, hull.g)
        self.still_water = (float(q[0]), float(mo[0]))
        self._wet_deck = wet_deck_height(db)
        self._d_rest = rest_draught_at(hull, [hull.x_bow, self.point_x])

    def loads(self, sf, heave_acceleration, pitch_acceleration, heave_force, pitch_moment):
        """(Q, M) wave-induced at load_x from StationForces ``sf``, the accelerations (up, bow
        down) and the external force at the centre of gravity."""
        f, G, mu = sf.load_densities()
        q, m = self._op.evaluate(f, G, mu, heave_acceleration, pitch_acceleration, 0.0,
                                 heave_force, pitch_moment)
        return float(q[0]), float(m[0])

    def clearances(self, heave, pitch, zeta_bow, zeta_point):  # (W1) with eq. (3)
        """(bow, point) wet-deck clearance [m], NaN without a wet-deck."""
        if self._wet_deck is None:
            return math.nan, math.nan
        x = np.array([self.hull.x_bow, self.point_x])
        d = instantaneous_draught(self._d_rest, x, heave, pitch,
                                  np.array([zeta_bow, zeta_point]))
        c = wet_deck_clearance(self._wet_deck, d)
        return float(c[0]), float(c[1])

    def outputs(self, sf, heave_acceleration, pitch_acceleration, heave_force, pitch_moment,
                heave, pitch, zeta_bow, zeta_point) -> dict:
        """The LOAD_OUTPUTS by name."""
        qw, mw = self.loads(sf, heave_acceleration, pitch_acceleration, heave_force,
                            pitch_moment)
        qs, ms = self.still_water
        cb, cp = self.clearances(heave, pitch, zeta_bow, zeta_point)
        return {"vertical_shear_force": qs + qw, "vertical_bending_moment": ms + mw,
                "still_water_shear_force": qs, "still_water_bending_moment": ms,
                "wave_induced_shear_force": qw, "wave_induced_bending_moment": mw,
                "wet_deck_clearance_bow": cb, "wet_deck_clearance_point": cp}
