"""The physically possible range of the motion and of the wave parameters (issue 17, items 8, 9).

Unlike fmu_src/validity.py (where the *model* stops being valid; the FMU parameter ``validity``
decides what happens), a state outside the range below cannot be reached by a real hull in a real
sea: it is always an error, whatever ``validity`` says (docs/fmu.md, "Physically possible
range").  The simulators (fmu_src/model.py Simulator, fmu_src/sea_simulator.py SeaSimulator)
check it at the end of every internal RK4 sub-step, so a diverging motion is stopped long before
it overflows, and the step is not committed (the outputs stay those of the last valid step).
The C port is native/physical_range.c (the same bounds, the same messages).

Bounds (zeta_max = an upper bound of the wave elevation: the regular wave's amplitude, the sum
of the component amplitudes of a sea; D = the database's draught range, its top level;
x_max = the largest |x| of the stations):

* ``pitch``     - |pitch| > 45 deg (:data:`PITCH_MAX`);
* ``heave``     - |heave| > zeta_max + D + x_max * 45 deg: the hull is then entirely out of the
                  water or entirely under its top whatever the wave does (a motion this large is
                  the exponential growth of an instability, never a response to a wave);
* ``dry``       - every section out of the water (heave - x_max |pitch| > max d_rest + zeta_max,
                  so that d = d_rest + zeta - heave + x pitch < 0 at every station, eq. 3) at the
                  end of every sub-step of one step;
* ``submerged`` - every section immersed above the deck (the top database level where no
                  deck_height is given): -heave - x_max |pitch| > deck + zeta_max - min d_rest,
                  at the end of every sub-step of one step;
* ``finite``    - a non-finite motion (or memory state).

The likely cause named in the message: the external inputs when they exceed the hydrostatic
restoring scales (|heave_force_external| > C33 D, |pitch_moment_external| > C55 x 45 deg, C at
rest, eqs. 21-23: a static load that large pushes the hull through its whole draught range or
pitches it beyond 45 deg); else, with the memory radiation model at U > 0, the speed (and its
``memory_speed_terms``: the static test of fmu_src/memory_speed.py catches the static pitch
divergence earlier, this what it does not); else a
numerical or model instability.

:func:`parameter_problem` bounds the wave parameters where they are set (fmi2SetReal):
``wave_amplitude`` <= pi g / (7 w_lo^2) (the breaking limit H/lambda = 1/7 of Michell 1893 at the
longest wave of the database, w_lo its lowest wave frequency at any speed),
``significant_wave_height`` <= twice that, ``wave_frequency`` inside the database's wave
frequencies at some speed (the range at the actual speed is checked at initialisation).
"""
from __future__ import annotations

import math

from .ranges import forward_speed_range, wave_frequency_range

PITCH_MAX = math.radians(45.0)

#: the flags of the whole-step conditions (StripSimulator.step: ANDed over the sub-steps)
DRY, SUBMERGED = 1, 2


class SimulationError(RuntimeError):
    """The integration produced a non-finite state or a singular mass matrix (fmu_src.model
    re-exports it)."""


class PhysicalRangeError(SimulationError):
    """The motion left the physically possible range; the step was not committed."""


class PhysicalRange:
    """The bounds of one hull (module docstring).  ``memory``: the simulator uses the memory
    radiation model (the cause named at U > 0)."""

    def __init__(self, db, hull, memory=False):
        self.hull = hull
        x = hull.x
        self.x_max = float(abs(x).max())
        self.d_rest_max = float(hull.d_rest.max())
        self.d_rest_min = float(hull.d_rest.min())
        self.top = float(hull.levels[-1])
        deck = float(db.attrs.get("deck_height", -1.0))
        self.deck, self.deck_name = ((deck, "the deck edge") if deck > 0.0 else
                                     (self.top, "the top database level"))
        C = hull.restoring_matrix()
        self.heave_force_scale = float(C[0, 0]) * self.top       # C33 D
        self.pitch_moment_scale = float(C[1, 1]) * PITCH_MAX     # C55 x 45 deg
        self.speed_scale = math.sqrt(db.g * db.length)
        self.memory = memory

    def band(self, zeta_max):
        """(heave_lo, heave_hi): inside the band, with |pitch| < 45 deg, no condition can hold
        (the fast test of every sub-step)."""
        return (self.d_rest_min - zeta_max - self.deck, self.d_rest_max + zeta_max)

    def substep(self, sim, y3, y5, v3, v5, t, zeta_max):
        """The end of a sub-step outside the band: raise PhysicalRangeError for the instantaneous
        conditions, else return the flags DRY | SUBMERGED that hold (the caller ANDs them over
        the step and calls :meth:`whole_step`)."""
        if not (math.isfinite(y3) and math.isfinite(y5) and math.isfinite(v3)
                and math.isfinite(v5)):
            self.fail(sim, t, "the motion is not finite (it overflowed)")
        if abs(y5) > PITCH_MAX:
            self.fail(sim, t, f"|pitch| = {math.degrees(abs(y5)):.4g} deg exceeds "
                              f"{math.degrees(PITCH_MAX):.4g} deg")
        bound = zeta_max + self.top + self.x_max * PITCH_MAX
        if abs(y3) > bound:
            self.fail(sim, t, f"|heave| = {abs(y3):.4g} m exceeds {bound:.4g} m (largest wave "
                              f"elevation {zeta_max:.4g} m + the database's draught range "
                              f"{self.top:.4g} m + x_max {self.x_max:.4g} m x 45 deg)")
        lift = self.x_max * abs(y5)
        flags = 0
        if y3 - lift > self.d_rest_max + zeta_max:
            flags |= DRY
        if -y3 - lift > self.deck + zeta_max - self.d_rest_min:
            flags |= SUBMERGED
        return flags

    def whole_step(self, sim, flags, y3, y5, t):
        """Raise for a condition that held at the end of every sub-step of the step."""
        where = f"heave = {y3:.4g} m, pitch = {math.degrees(y5):.2f} deg"
        if flags & DRY:
            self.fail(sim, t, f"every section is out of the water for the whole step ({where})")
        self.fail(sim, t, f"every section is immersed above {self.deck_name} "
                          f"({self.deck:.4g} m) for the whole step ({where})")

    def cause(self, sim):
        """The likely cause of a state outside the range (module docstring)."""
        f3, f5 = sim._ext3, sim._ext5
        if abs(f3) > self.heave_force_scale or abs(f5) > self.pitch_moment_scale:
            return (f"input force or moment out of scale (heave_force_external = {f3:.4g} N, "
                    f"pitch_moment_external = {f5:.4g} N m; the hydrostatic restoring scales "
                    f"are C33 x draught range = {self.heave_force_scale:.4g} N and C55 x 45 deg "
                    f"= {self.pitch_moment_scale:.4g} N m)")
        U = sim.forward_speed
        if self.memory and U > 0.0:
            return (f"forward speed beyond the stable range of the memory radiation model "
                    f"(forward_speed = {U:.4g} m/s, Froude number {U / self.speed_scale:.3g}, "
                    f"memory_speed_terms = {sim.params['memory_speed_terms']!r}; 'convected' has "
                    f"no static pitch divergence, docs/time_domain.md 13.2)")
        msf = sim.params["max_step_fraction"] if self.memory else sim.max_step_fraction
        return (f"a numerical or model instability (forward_speed = {U:.4g} m/s, "
                f"max_step_fraction = {msf:.4g})")

    def fail(self, sim, t, what):
        raise PhysicalRangeError(
            f"outside the physically possible range at t = {t:.6g} s: {what}; likely cause: "
            f"{self.cause(sim)}; the step is not taken (outputs kept at t = {sim.time:.6g} s)")


def physical_range_of(sim, memory=False) -> PhysicalRange:
    """The PhysicalRange of a simulator's current hull, kept on it and rebuilt with the hull
    (``memory``: the memory radiation model, whose speed is the cause named at U > 0)."""
    rng = getattr(sim, "_range", None)
    if rng is None or rng.hull is not sim._hull:
        rng = sim._range = PhysicalRange(sim.db, sim._hull, memory=memory)
    return rng


# ---------------------------------------------------------------------------- item 9
def wave_range(db):
    """(w_lo, w_hi) [rad/s]: the wave frequencies inside the database at some forward speed
    (the lowest at the top speed, the highest at rest: model.wave_frequency_range)."""
    lo0, hi0 = wave_frequency_range(db, 0.0)
    lo1, _ = wave_frequency_range(db, forward_speed_range(db)[1])
    return min(lo0, lo1), hi0


def parameter_problem(db, name, value):
    """None, or the message of a wave parameter out of its physical range (module docstring)."""
    if name not in ("wave_amplitude", "significant_wave_height", "wave_frequency"):
        return None
    v = float(value)
    if not math.isfinite(v):
        return None                           # the table check says it
    lo, hi = wave_range(db)
    if name == "wave_frequency":
        if lo <= v <= hi:
            return None
        return (f"wave_frequency = {v!r} rad/s is outside the allowed range [{lo:.6g}, "
                f"{hi:.6g}] rad/s at any forward speed (the database's wave frequencies; the "
                f"range at the actual forward_speed is checked at initialisation)")
    if lo <= 0.0:
        return None                           # no longest wave: no bound
    lam = 2.0 * math.pi * db.g / lo ** 2
    top = lam / 7.0 * (0.5 if name == "wave_amplitude" else 1.0)
    if v <= top:
        return None
    return (f"{name} = {v!r} m is out of range: allowed range [0, {top:.6g}] m (no wave of the "
            f"database's frequency range can be higher: the breaking limit H/lambda = 1/7 at its "
            f"longest wavelength {lam:.6g} m)")
