"""Validity checks of the time-domain model: is the simulated motion inside what it is valid for?

The quasi-non-linear strip model (Fang, Chan & Incecik 1997) integrates whatever it is given: at
a wave steeper than breaking, with sections above the sectional database or a pitch of 160 deg it
still returns numbers.  This module says when that happens (docs/fmu.md, "What the model is valid
for"); the Simulator calls :meth:`ValidityMonitor.check_step` once per ``step`` (a hook in
fmu_src/model.py), at the end of the step, before the new state is committed.

Conditions (each an *episode*: reported once when it starts; it ends when the condition has not
held for one encounter period, so a motion that exceeds a limit at every crest is one episode):

* ``database``   - a section's instantaneous draught (eq. 3) or calm-water draught at the current
                   heave/pitch lies above the top draught level of the database (values clamped
                   in quasi-non-linear mode; linear mode uses the at-rest draught);
* ``deck``       - the instantaneous waterline reaches the deck edge (``deck_height``);
* ``wetdeck``    - it reaches the underside of the cross-deck (``wetdeck_height``, catamarans);
* ``steepness``  - the wave is steeper than breaking, H/lambda > 1/7 (Michell 1893); an irregular
                   sea: its significant steepness Hs/lambda_p > 1/15 (:data:`SEA_STATE_STEEPNESS`);
* ``pitch``      - |pitch| exceeds the small-angle limit :data:`PITCH_LIMIT` (10 deg: tan and sin
                   differ from the angle by 1.0 % and 0.5 %; the strip model linearises them).

Modes (the FMU parameter ``validity``): ``warn`` (a new episode calls ``on_warning(message)``;
the FMU logs it and returns fmi2Warning from that fmi2DoStep), ``error`` (a new episode raises
:class:`ModelValidityError` before the step is committed: the step is rolled back; the FMU returns
fmi2Error) and ``ignore``.
"""
from __future__ import annotations

import math
import warnings
from typing import Callable, Optional

import numpy as np

from .kinematics import instantaneous_draught

VALIDITY_MODES = ("warn", "error", "ignore")

#: limiting steepness H/lambda of a deep-water wave (Michell 1893: 0.142 ~ 1/7)
BREAKING_STEEPNESS = 1.0 / 7.0
#: limiting significant steepness S_p = Hs/lambda_p = 2 pi Hs/(g Tp^2) of an irregular sea
#: (DNV-RP-C205 (2010) s. 3.5.5: 1/15 for Tp <= 8 s, 1/25 for Tp >= 15 s at full scale; the
#: larger, Tp-independent 1/15 is used since the steepness is scale-free and the scale unknown)
SEA_STATE_STEEPNESS = 1.0 / 15.0
#: small-angle limit of the pitch [rad]: 10 deg (tan differs from the angle by 1.0 %)
PITCH_LIMIT = math.radians(10.0)


class ModelValidityError(ValueError):
    """A step left the validity range of the model (validity = 'error'); it was not committed."""


class ModelValidityWarning(UserWarning):
    """A step left the validity range of the model (validity = 'warn', Python API)."""


def regular_steepness(amplitude, k):
    """None, or the function giving the steepness message of a regular wave of amplitude
    [m] and wavenumber k [1/m] steeper than breaking (H/lambda > 1/7; both radiation models'
    regular wave)."""
    H, lam = 2.0 * float(amplitude), 2.0 * math.pi / float(k)
    if H / lam > BREAKING_STEEPNESS:
        return lambda: breaking_steepness_problem(H, lam)
    return None


def breaking_steepness_problem(heights, wavelengths, what="the wave",
                               limit=BREAKING_STEEPNESS, limit_text="1/7",
                               symbols=("H", "lambda"),
                               consequence="a wave this steep cannot exist") -> Optional[str]:
    """Message for the steepest of the waves (heights H [m], wavelengths lambda [m]) whose H/lambda
    exceeds the breaking limit, else None.  Pass the components of a sea (H_j = 2 a_j) or the sea
    state as a whole (e.g. Hs and the peak wavelength, with ``limit`` =
    :data:`SEA_STATE_STEEPNESS`, ``symbols`` = ("Hs", "lambda_p")) with ``what`` naming them."""
    H = np.atleast_1d(np.asarray(heights, dtype=float))
    lam = np.atleast_1d(np.asarray(wavelengths, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        steep = np.where(lam > 0.0, H / lam, np.inf)
    steep = np.where(H > 0.0, steep, 0.0)
    if not np.any(steep > limit):
        return None
    j = int(np.argmax(steep))
    which = f" (component index {j})" if H.size > 1 else ""
    h, lm = symbols
    return (f"{what}{which} is steeper than breaking: {h}/{lm} = {steep[j]:.3g} > {limit_text} "
            f"({h} = {H[j]:.4g} m, {lm} = {lam[j]:.4g} m); {consequence} and "
            f"the model is not valid")


def _above_top(top, linear):
    """What the model does above the top database level: quasi-non-linear mode clamps the
    coefficients there; linear mode evaluates every coefficient at the at-rest draught, so it
    clamps nothing (the motion is outside the range the database describes all the same)."""
    if linear:
        return (f"above the top database level {top:.4g} m (linear mode: every coefficient at the "
                f"at-rest draught, nothing clamped)")
    return f"above the top database level {top:.4g} m the coefficients are clamped"


class ValidityMonitor:
    """Episodes of the validity conditions of one Simulator (module docstring)."""

    def __init__(self, mode: str = "warn", on_warning: Optional[Callable[[str], None]] = None):
        if mode not in VALIDITY_MODES:
            raise ValueError(f"validity = {mode!r} is not one of {VALIDITY_MODES}")
        self.mode = mode
        self.on_warning = on_warning or (
            lambda message: warnings.warn(message, ModelValidityWarning, stacklevel=4))
        self.active: dict = {}          # condition -> last time it held [s]
        self._draught = instantaneous_draught
        self._hull = None

    def conditions(self, sim, y, t, phase, quiet=()) -> dict:
        """{condition: message} of the conditions that hold at state y = (heave, pitch, ...),
        time t and wave phase of ``sim`` (a fmu_src.model.Simulator); conditions in ``quiet``
        (ongoing episodes) map to None instead of a message."""
        hull, db = sim.hull, sim.db
        linear = getattr(sim, "mode", None) == "linear"
        heave, pitch = y[0], y[1]
        x = hull.x
        zr, elevation, steep = self._wave_terms(sim, t, phase)
        top = hull.levels[-1]
        if hull is not self._hull:                  # bounds of eq. 3 over the sections
            self._hull, self._d_rest_max = hull, float(hull.d_rest.max())
            self._x_max = float(np.abs(x).max())
        d_max = self._d_rest_max - heave + self._x_max * abs(pitch) + zr  # >= every draught
        if d_max >= min(top, self._deck, self._wetdeck):                  # then exactly:
            d = self._draught(hull.d_rest, x, heave, pitch, elevation())
            d_max = max(d.max(), (hull.d_rest - (heave - x * pitch)).max())  # and calm water
        found = {}
        if d_max >= self._wetdeck:
            found["wetdeck"] = ("the cross-deck underside", "wetdeck_height", self._wetdeck)
        elif d_max >= self._deck:
            found["deck"] = ("the deck edge", "deck_height", self._deck)
        elif d_max > top:
            found["database"] = None
        if steep is not None:
            found["steepness"] = None
        if abs(pitch) > PITCH_LIMIT:
            found["pitch"] = None
        for key in found:
            if key in quiet:
                found[key] = None
            elif key in ("deck", "wetdeck"):
                what, name, z = found[key]
                found[key] = (f"the waterline reaches {what} ({name} = {z:.4g} m) at "
                              f"t = {t:.6g} s (largest draught {d_max:.4g} m): deck wetness is "
                              f"not modelled" + ("; " + _above_top(top, linear)
                                                 if d_max > top else ""))
            elif key == "database":
                found[key] = (f"largest sectional draught {d_max:.4g} m at t = {t:.6g} s; "
                              + _above_top(top, linear))
            elif key == "steepness":
                found[key] = f"at t = {t:.6g} s " + steep()
            else:
                found[key] = (f"|pitch| = {math.degrees(abs(pitch)):.4g} deg at t = {t:.6g} s "
                              f"exceeds the small-angle limit "
                              f"{math.degrees(PITCH_LIMIT):.4g} deg")
        return found

    @staticmethod
    def _wave_terms(sim, t, phase):
        """(zr, elevation, steep): an upper bound of |zeta| at every station at time t, a function
        giving zeta at the stations and None or a function giving the steepness message: the
        radiation strategy's ``validity_wave(t, phase)`` (its sea; ``phase`` the regular wave's
        phase at the end of the step of the frequency model, None for the memory model)."""
        return sim.radiation.validity_wave(t, phase)

    def bind(self, db):
        """Deck and wet-deck heights of the database (inf where absent)."""
        deck = float(db.attrs.get("deck_height", -1.0))
        wet = float(db.attrs.get("wetdeck_height", -1.0))
        self._deck = deck if deck > 0.0 else math.inf
        self._wetdeck = wet if wet > 0.0 and db.n_hulls > 1 else math.inf
        return self

    def check_step(self, sim, y, t, phase):
        """Report the conditions that start at the end of a step (before it is committed).  An
        episode ends when its condition has not held for one encounter period."""
        if self.mode == "ignore":
            return
        found = self.conditions(sim, y, t, phase, quiet=self.active)
        new = [found[k] for k in sorted(found) if k not in self.active]
        if new and self.mode == "error":
            raise ModelValidityError("outside the validity range of the model (validity = "
                                     "'error'; step not taken): " + "; ".join(new))
        memory = sim.radiation.encounter_period
        active = {k: last for k, last in self.active.items() if t - last < memory}
        active.update((k, t) for k in found)
        self.active = active
        for message in new:
            self.on_warning("outside the validity range of the model: " + message)

    def get_state(self) -> dict:
        return dict(self.active)

    def set_state(self, active):
        self.active = dict(active or {})
