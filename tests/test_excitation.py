"""excitation_form (fmu_src.excitation): the documented variants of the forward-speed
diffraction force against the decomposition of the pressure they come from, their zero-speed
limit, and the bad-input error."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fmu_src.excitation import EXCITATION_FORMS
from fmu_src.frequency_domain import linear_raos
from fmu_src.model import HullModel, Simulator


def speed(db, fn):
    return fn * math.sqrt(db.g * db.length)


def test_all_forms_agree_at_zero_speed(wigley_mono_db):
    """At U = 0, w0 = w_e and every speed term vanishes: the four STF-based forms are one
    ("relative_motion" approximates the 2D diffraction itself: tests/test_forward_speed_forms.py)."""
    w0 = np.linspace(1.0, 7.0, 13)
    ref = linear_raos(wigley_mono_db, w0, 0.0)
    for form in EXCITATION_FORMS[1:]:
        if form == "relative_motion":
            continue
        r = linear_raos(wigley_mono_db, w0, 0.0, excitation_form=form)
        np.testing.assert_allclose(r.heave, ref.heave, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(r.pitch, ref.pitch, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("fn", [0.2, 0.4])
def test_paper_form_is_wave_frequency_form_plus_the_potential_gradient_term(wigley_mono_db,
                                                                            fn):
    """-rho (d/dt - U d/dx)[Phi e^{-ikx}] = i rho w0 Phi e^{-ikx} + rho U Phi' e^{-ikx}: the
    paper's force minus the "wave_frequency" force must be rho U int Phi'(x) e^{-ikx} dx
    (heave) and -rho U int x Phi' e^{-ikx} dx (pitch), evaluated here by numerical
    differentiation of the sectional potential on a refined station grid."""
    db = wigley_mono_db
    U = speed(db, fn)
    w0 = 4.5
    hulls = {f: HullModel(db, excitation_form=f) for f in ("paper", "wave_frequency")}
    s = {f: h.linear_system(w0, U) for f, h in hulls.items()}
    prep = hulls["paper"].prepare(w0, U)
    v = hulls["paper"].section_values(prep)
    w, k, rho, x = prep.omega_e, prep.k, db.rho, hulls["paper"].x
    phi = (v["fdre"] + 1j * v["fdim"]) / (1j * w * rho)            # Phi at the stations
    xf = np.linspace(x[0], x[-1], 40 * (x.size - 1) + 1)
    pf = np.interp(xf, x, phi.real) + 1j * np.interp(xf, x, phi.imag)
    dphi = np.diff(pf) / np.diff(xf)                                 # Phi piecewise linear
    xm = 0.5 * (xf[1:] + xf[:-1])
    e = np.exp(-1j * k * xm) * np.diff(xf)
    d3 = rho * U * np.sum(dphi * e)
    d5 = -rho * U * np.sum(xm * dphi * e)
    diff = s["paper"].F_D - s["wave_frequency"].F_D
    scale = np.abs(s["paper"].F_D)
    # the model integrates h e^{-ikx} with the trapezoidal rule over the stations, whose
    # relative error for the oscillating factor is ~ (k dx)^2 / 12 (0.8 % at Fn 0.4)
    tol = (k * np.diff(x).max()) ** 2 / 12 + 1e-3
    assert abs(diff[0] - d3) < tol * scale[0] and abs(diff[1] - d5) < tol * scale[1], \
        (diff, d3, d5, tol)
    assert abs(d3) > 0.05 * scale[0]                   # the term is not negligible here


def test_no_speed_terms_and_zero_speed_forms(wigley_mono_db):
    """"no_speed_terms": the paper's F_D without the U/(i w) terms; "zero_speed": the same
    with the 2D diffraction at the wave frequency (so at U = 0 it is the paper's)."""
    db = wigley_mono_db
    U = speed(db, 0.4)
    hp = HullModel(db)
    prep = hp.prepare(4.0, U)
    I = hp.section_integrals(prep)
    h0 = (I["fdre:wc"] + I["fdim:ws"]) + 1j * (I["fdim:wc"] - I["fdre:ws"])
    h1 = (I["fdre:wxc"] + I["fdim:wxs"]) + 1j * (I["fdim:wxc"] - I["fdre:wxs"])
    s = HullModel(db, excitation_form="no_speed_terms").linear_system(4.0, U)
    assert s.F_D[0] == pytest.approx(h0, rel=1e-12) and s.F_D[1] == pytest.approx(-h1, rel=1e-12)
    z = HullModel(db, excitation_form="zero_speed").linear_system(4.0, U)
    assert abs(z.F_D[0] - s.F_D[0]) > 1e-3 * abs(s.F_D[0])          # f_D(w0) != f_D(w_e)


def test_excitation_form_bad_input_and_state(syn_db):
    with pytest.raises(ValueError, match="excitation_form = 'stf' is not one of"):
        Simulator(syn_db, excitation_form="stf")
    a = Simulator(syn_db, forward_speed=1.0, excitation_form="wave_frequency")
    b = Simulator(syn_db, forward_speed=1.0)
    b.set_state(a.serialize_state())
    assert b.radiation.excitation_form == "wave_frequency"
    assert np.allclose(b.radiation.linear_system.F_D, a.radiation.linear_system.F_D, rtol=1e-14)
