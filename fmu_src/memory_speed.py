"""Forward-speed formulation of the memory model (``memory_speed_terms``, docs/time_domain.md 13.2).

Per station, with w = xi3' - x xi5' the zero-speed vertical velocity of the section and
V = w + U xi5 the velocity the section sees at speed, the sectional force is written as

    f = -d/dt P_t + U d/dx P_c,      F3 = int f dx,   F5 = -int x f dx

with a time-derivative momentum P_t and a convected momentum P_c.  With mu[u] the memory
momentum of an input u (mu = int K(t - tau) ... : P^ = (a - a_inf + i b/w) u^ in the frequency
domain) the forms are:

* ``"convected"`` (stable at every speed; a choice of the user): P_t = P_c = a_inf V + mu[w].  The STF operator
  (Salvesen, Tuck & Faltinsen 1970) with the memory driven by the zero-speed velocity w only:
  the U xi5 part of the momentum (the pitch angle seen as a vertical velocity by the advancing
  section) carries the infinite-frequency added mass alone, as in (a); the convection of the
  wave-radiating momentum (the end terms and the U int mu dx of eqs. 8-9, 12-13 with a33(w),
  b33(w)) is kept.  Stable at every speed of the database (no U^2 a(0) term); closest of the
  stable forms to eqs. 6-13 (benchmarks/bench_memory_speed.py).
* ``"infinite_frequency"`` (a): the speed-dependent terms with the infinite-frequency added
  mass and the zero-speed memory, the form of the time-domain strip theories of Fonseca &
  Guedes Soares (1998, J. Ship Research 42(2)) and Fossen & Smogeli (2004, Modeling,
  Identification and Control 25(4)) as described there (their exact equations were not
  available here: the form is the w -> inf limit of the STF speed terms, derived and tested
  in tests/test_memory_speed.py): P_t = a_inf V + mu[w], P_c = a_inf V.
* ``"stf"`` (default of SeaSimulator and both FMUs: the model of issue 9, the paper's physics):
  P_t = P_c = a_inf V + mu[V], the whole STF operator with memory (eqs. 6-13 of the fitted
  coefficients at every w_e); its static pitch stiffness C55 - U^2 int a(0) dx is negative at
  Fn 0.677 (docs/time_domain.md 13.3): the FMUs refuse such a speed
  (:func:`static_stiffness_problem`).

The static pitch stiffness of "convected" and "infinite_frequency" is C55 - U^2 int a_inf dx
(0.72 C55 at Fn 0.677 on the build.py database; "stf": C55 - U^2 int a(0) dx < 0).
At U = 0 all forms are the same (w = V, no convection).  The frequency-domain counterpart of
each form (:func:`radiation_impedance`, :func:`memory_raos`) is what the memory model's steady
state equals, and what the tests hold it to.
"""
from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["MEMORY_SPEED_TERMS", "MEMORY_SPEED_TERMS_DEFAULT", "MemorySpeedForm",
           "memory_speed_form", "radiation_impedance", "formulation_system", "memory_raos",
           "zero_frequency_readout", "static_pitch_stiffness", "static_stiffness_problem"]

MEMORY_SPEED_TERMS = ("convected", "infinite_frequency", "stf")
#: the default of SeaSimulator and of both FMUs: the paper's physics (eqs. 6-13 with memory),
#: unchanged wherever it is stable (docs/time_domain.md 13.2)
MEMORY_SPEED_TERMS_DEFAULT = "stf"


@dataclasses.dataclass(frozen=True)
class MemorySpeedForm:
    """Switches of a form: the memory input is w + ``input_speed`` U xi5 and the memory
    momentum is convected (the U d/dx mu terms) when ``convect_memory``."""
    input_speed: float
    convect_memory: bool


_FORMS = {"infinite_frequency": MemorySpeedForm(0.0, False),
          "stf": MemorySpeedForm(1.0, True),
          "convected": MemorySpeedForm(0.0, True)}


def memory_speed_form(name) -> MemorySpeedForm:
    if name not in _FORMS:
        raise ValueError(f"memory_speed_terms = {name!r} is not one of {MEMORY_SPEED_TERMS}")
    return _FORMS[name]


def radiation_impedance(name, wb, x, a, b, a_inf, U, omega, highpass=0.0):  # f = -dP_t/dt + U dP_c/dx
    """2x2 complex Z with F_rad = Z xi^ (exp(-i w t); F = w^2 A xi + i w B xi, so A = Re Z / w^2,
    B = Im Z / w) of the form ``name`` for sectional a, b (n_x,) at ``omega`` and a_inf (n_x,),
    station weights wb = (w, wx, e, ex) of fmu_src.irregular_excitation.station_weight_rows.
    ``highpass`` > 0 (measured in benchmarks/bench_memory_speed.py, not a model option): the
    U xi5 memory input through s/(s + highpass)."""
    form = memory_speed_form(name)
    w, wx, e, ex = wb
    om = float(omega)
    c = a + 1j * b / om                       # the whole momentum per velocity: a_inf + memory
    cm = c - a_inf                            # the memory part
    # momentum per unit xi3 and per unit xi5: P = g_w w^ + g_u U xi5, w^ = -i w (xi3 - x xi5)
    s = form.input_speed
    if highpass > 0:
        s = s * (-1j * om) / (-1j * om + highpass)
    cu_t = a_inf + s * cm                     # U xi5 part of P_t
    cw_c = a_inf + (cm if form.convect_memory else 0.0)
    cu_c = a_inf + (s * cm if form.convect_memory else 0.0)
    Z = np.empty((2, 2), complex)
    for k, (gw_t, gu_t, gw_c, gu_c) in enumerate((
            (c * (-1j * om), 0.0, cw_c * (-1j * om), 0.0),                       # xi3
            (c * (1j * om * x), cu_t * U, cw_c * (1j * om * x), cu_c * U))):      # xi5
        Pt = gw_t + gu_t
        Pc = gw_c + gu_c
        Z[0, k] = 1j * om * (w @ Pt) + U * (e @ Pc)
        Z[1, k] = -1j * om * (wx @ Pt) - U * (ex @ Pc) + U * (w @ Pc)
    return Z


def formulation_system(system, name, wb, x, a, b, a_inf, highpass=0.0):
    """``system`` (fmu_src.model.LinearSystem, eqs. 6-20 at w_e: its mass, restoring and
    exciting force) with the radiation A, B of the form ``name`` for the sectional a, b, a_inf
    (:func:`radiation_impedance`)."""
    om, U = system.omega_e, system.forward_speed
    Z = radiation_impedance(name, wb, x, a, b, a_inf, U, om, highpass)
    return dataclasses.replace(system, A=Z.real / om ** 2, B=Z.imag / om)


def memory_raos(sim, wave_frequencies, name=None, coefficients="fit", highpass=0.0):
    """Frequency-domain RAOs (heave, pitch; complex arrays) of the memory model ``sim``
    (fmu_src.sea_simulator.SeaSimulator at its forward speed): eqs. 6-20 at w_e with the
    radiation of the form ``name`` (default: sim's ``memory_speed_terms``), the sectional
    a33(w_e), b33(w_e) and a_inf at the at-rest draught (linear between the draught levels, as
    the memory model), and the model's mass, restoring and exciting force.
    ``coefficients="fit"``: the memory fit's a33, b33 - what the linear regular-wave steady
    state equals; ``"database"``: the database's, linear in w_e between its samples (the
    frequency-domain RAO of the same formulation)."""
    name = sim.params["memory_speed_terms"] if name is None else name
    U = sim.forward_speed
    w0 = np.atleast_1d(np.asarray(wave_frequencies, float))
    we = w0 + w0 * w0 / sim.db.g * U
    rad = sim.radiation                                        # its fit, stations, tables
    j, t = rad._level_index(sim.hull.d_rest)
    rows = np.arange(rad.x.size)
    if coefficients == "fit":
        a_l, b_l = rad.fit.coefficients(we)                    # (n_x, n_lev, n_w)
    elif coefficients == "database":
        pad = sim.hull._pad
        om = sim.db.omega
        a_l, b_l = (np.stack([np.interp(we, om, r) for r in pad(np.asarray(v, float))
                              .reshape(-1, om.size)]).reshape(rows.size, -1, we.size)
                    for v in (sim.db.added_mass, sim.db.radiation_damping))
    else:
        raise ValueError(f"coefficients = {coefficients!r} is not one of ('fit', 'database')")
    a_r = (1 - t)[:, None] * a_l[rows, j] + t[:, None] * a_l[rows, j + 1]
    b_r = (1 - t)[:, None] * b_l[rows, j] + t[:, None] * b_l[rows, j + 1]
    ainf = rad._rad_rest[0]
    H = np.empty((w0.size, 2), complex)
    for i, w in enumerate(w0):
        s = sim.hull.linear_system(float(w), U)
        H[i] = formulation_system(s, name, rad._wb, rad.x, a_r[:, i], b_r[:, i], ainf,
                                  highpass).response()
    return H[:, 0], H[:, 1]


def zero_frequency_readout(a_inf, m, poles):  # a(0) = a_inf + mu/V for a constant V
    """a(0) of the memory fit from its state read-out (n_x,): a constant input V drives the state
    of pole p != 0 to X = -V/p, so mu/V = -Re sum m/p; the integrator state (p = 0) has m = 0
    to round-off (fmu_src.memory_radiation.RadiationFit.readout) and is left out.  ``m``, ``poles``
    (n_x, P + 1), a_inf (n_x,) at one draught (native/sea_model.c computes the same)."""
    p = np.broadcast_to(poles, m.shape)
    live = p != 0
    q = np.divide(m, p, out=np.zeros_like(m), where=live)
    return np.asarray(a_inf, float) - q.real.sum(axis=1)


def static_pitch_stiffness(name, C55, U, wb, a_inf, a_zero):  # C55 - Re Z55(w -> 0), eqs. 12-13
    """Static pitch stiffness C55 - U^2 int c dx of the form ``name`` (its frozen linear
    system's stiffness at w -> 0: :func:`radiation_impedance` gives Z55(0) = U^2 (w - e x) @ c
    with c = a(0) when the U xi5 memory is convected ("stf"), else a_inf; the end term -[x c] is
    the e x row).  ``wb`` = (w, wx, e, ex) station weights; a_inf, a_zero (n_x,)."""
    form = memory_speed_form(name)
    w, _, _, ex = wb
    zero = form.input_speed != 0.0 and form.convect_memory
    c = a_zero if zero else a_inf
    return float(C55 - U * U * ((w - ex) @ c)), "a(0)" if zero else "a_inf"


def static_stiffness_problem(name, U, froude, C55, wb, a_inf, a_zero):
    """None, or the refusal of a forward speed at which the form ``name`` has a static pitch
    stiffness <= 0 (the frozen system diverges in pitch, docs/time_domain.md 13.3); the FMUs'
    message at initialisation and at a forward-speed change (native/sea_model.c
    cat_sea_static_problem has the same text)."""
    if not U > 0.0:
        return None
    k, what = static_pitch_stiffness(name, C55, U, wb, a_inf, a_zero)
    if k > 0.0:
        return None
    k_conv, _ = static_pitch_stiffness("convected", C55, U, wb, a_inf, a_zero)
    hint = (f"memory_speed_terms = 'convected' is stable here (C55 - U^2 int a_inf dx = "
            f"{k_conv:.3g} N m/rad)" if what == "a(0)" and k_conv > 0.0
            else "lower forward_speed")
    return (f"forward_speed = {U:.4g} m/s (Froude number {froude:.3g}) is beyond the stable "
            f"range of memory_speed_terms = {name!r}: static pitch stiffness C55 - U^2 int "
            f"{what} dx = {k:.3g} N m/rad <= 0 (docs/time_domain.md 13.3); {hint}")
