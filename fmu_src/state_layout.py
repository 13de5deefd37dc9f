"""The one state layout of the heave-pitch simulator (issue 19): what
:meth:`fmu_src.simulator_base.StripSimulator.get_state` returns and ``set_state`` takes.

    {"layout": STATE_LAYOUT, "radiation_model": "frequency" | "memory",
     "time", "state", "external_force", "clamp_events", "ramp_duration", "validity",  (motion)
     "radiation": {...}}                                     (the strategy's extras, its own)

The motion part is written and read once (the simulator's); the radiation strategy's
parameters, phases and extra states are its ``_state_extras()`` under ``"radiation"``.  The
states main wrote before this layout still load (:func:`upgraded`): a frequency-model state of
version 1 (``Simulator``) and a memory-model state of version 2 (``SeaSimulator``); a memory
state of version 1 (per station, before issue 21) is refused naming both layouts.
"""
from __future__ import annotations

import json

__all__ = ["STATE_LAYOUT", "MOTION_KEYS", "upgraded"]

#: the layout of get_state (the frequency model's states were version 1, the memory model's 2)
STATE_LAYOUT = 3
#: the simulator's part of every state
MOTION_KEYS = ("time", "state", "external_force", "clamp_events", "ramp_duration", "validity")
#: the layouts before STATE_LAYOUT: (version, kind) -> radiation_model
_LEGACY = {(1, None): "frequency", (2, "SeaSimulator"): "memory"}


def upgraded(s, radiation_model) -> dict:
    """The state ``s`` (a dict, or its JSON bytes / str) in the layout STATE_LAYOUT for a
    simulator of ``radiation_model``; ValueError naming the problem (another model's state,
    an unknown or refused version)."""
    if isinstance(s, (bytes, bytearray, str)):
        try:
            s = json.loads(s)
        except ValueError as exc:
            raise ValueError(f"the state is not JSON ({exc})") from None
    if not isinstance(s, dict):
        raise ValueError(f"not a simulator state (a {type(s).__name__}, not a dict)")
    if s.get("layout") == STATE_LAYOUT:
        model = s.get("radiation_model")
        if model != radiation_model:
            raise ValueError(f"a state of radiation_model = {model!r} cannot be restored into a "
                             f"simulator of radiation_model = {radiation_model!r}")
        if not isinstance(s.get("radiation"), dict):
            raise ValueError("state dict is missing 'radiation' (the radiation model's part)")
        return s
    version, kind = s.get("version"), s.get("kind")
    if (version, kind) == (1, "SeaSimulator"):
        raise ValueError("a SeaSimulator state of version 1 (memory states per station, "
                         "before issue 21) cannot be restored: this version keeps them per "
                         f"distinct pole (state layout {STATE_LAYOUT}, after the SeaSimulator "
                         "state version 2); run the case again from its start")
    old = _LEGACY.get((version, kind))
    if old is None:
        raise ValueError(f"not a simulator state of layout {STATE_LAYOUT} (nor a Simulator state "
                         f"of version 1 or a SeaSimulator state of version 2, which still load): "
                         f"layout {s.get('layout')!r}, version {version!r}")
    if old != radiation_model:
        raise ValueError(f"a {'SeaSimulator' if kind else 'Simulator'} state (radiation_model = "
                         f"{old!r}) cannot be restored into a simulator of radiation_model = "
                         f"{radiation_model!r}")
    extras = {k: v for k, v in s.items() if k not in MOTION_KEYS + ("version", "kind")}
    new = {k: s[k] for k in MOTION_KEYS if k in s}
    new.update(layout=STATE_LAYOUT, radiation_model=old, radiation=extras)
    return new
