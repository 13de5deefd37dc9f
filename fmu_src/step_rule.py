"""The memory model's internal RK4 step from its accuracy (docs/time_domain.md 13.5, issue 21).

h = max_step_fraction * 2 pi / max(omega_F, the heave and pitch natural frequencies):

* omega_F, the highest encounter frequency among the components whose exciting force matters:
  the highest-frequency components are left out of omega_F as long as the response they would
  cause, estimated per component as r_j = |F_j| / max(C, (M + A_inf) omega_e_j^2) (heave and
  pitch separately: the static response below the natural frequency, the inertial one above,
  no resonance gain, so the total is under- and the left-out part over-estimated), stays within
  FORCE_TOLERANCE of the total in the root-sum-square sense for both; |F_j| the component's
  force amplitude at the rest draught.  The left-out components are still integrated, with a
  step that resolves them less;
* the natural frequencies sqrt(|C| / (M + A_inf)) at rest, so that the free response is
  resolved too;
* the memory fit's poles do not enter: the memory states x' = p x + N are integrated by the
  exponential RK4 of Cox & Matthews (2002), exact for the pole part and stable for any |p| h
  (classical RK4 needed |p| h <= 2.6156, the smallest radius of its stability boundary in the
  left half plane), with the coefficients of :func:`etd_coefficients`.

The error this costs against a 4x finer step: benchmarks/bench_memory_step.py and
docs/time_domain.md 13.5 (max_step_fraction 0.04, the FMU's start value: <= 0.02 % of sigma;
0.08: <= 0.5 %, 1 % at the quasi-non-linear heave resonance at speed).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["FORCE_TOLERANCE", "force_frequency", "internal_step", "etd_coefficients"]

#: root-sum-square share of the estimated response the left-out components may carry
FORCE_TOLERANCE = 0.005


def force_frequency(we, amp, Y, q, stiffness, inertia, forced):
    """omega_F [rad/s]: the highest encounter frequency among the forced components whose force
    matters (0 without any).  we, amp (n,): encounter frequencies, amplitudes; Y (4, 4n or 6n):
    the rest-draught station quadratures of the exciting-force rows (MemoryRadiation._Y_rest);
    q (n,): U/omega_e of the diffraction speed terms (0 without them); stiffness, inertia (2,):
    C33, C55 and M + A33_inf, I55 + A55_inf; forced (n,) bool."""
    n = we.size
    n2 = 2 * n

    def amplitude(u, w):      # |u . cs + w . cq| of one component, per unit amplitude
        c = u[:n] + q * w[n:]
        s = u[n:] - q * w[:n]
        return np.hypot(c, s)

    f3 = amplitude(Y[0, :n2] + Y[0, n2:2 * n2], Y[2, n2:2 * n2])
    u5 = -Y[1, :n2] - Y[1, n2:2 * n2]
    if Y.shape[1] > 2 * n2:                                   # horizontal FK pitch moment
        u5 = u5 + Y[0, 2 * n2:]
    f5 = amplitude(u5, Y[0, n2:2 * n2] - Y[3, n2:2 * n2])
    keep = np.asarray(forced, bool)
    if not keep.any():
        return 0.0
    order = np.argsort(-we[keep], kind="stable")
    w = we[keep][order]
    out = []
    for f, c, m in ((f3, stiffness[0], inertia[0]), (f5, stiffness[1], inertia[1])):
        r = (np.abs(amp) * f)[keep][order] / np.fmax(abs(c), m * w * w)
        e = np.cumsum(r * r)                 # the left-out part of the highest components
        out.append(e <= FORCE_TOLERANCE ** 2 * e[-1])
    drop = out[0] & out[1]
    i = int(np.argmin(drop)) if not drop.all() else w.size - 1
    return float(w[i])


def internal_step(max_step_fraction, omega_force, stiffness, inertia):
    """h_max [s] = max_step_fraction 2 pi / max(omega_F, the heave and pitch natural frequencies
    sqrt(|C| / (M + A_inf)) at rest: the free response is resolved too)."""
    w = max([omega_force] + [math.sqrt(abs(c) / m) for c, m in zip(stiffness, inertia)])
    return max_step_fraction * 2.0 * math.pi / w


def _phi123(z):
    """phi_1, phi_2, phi_3 of z (complex array): phi_k(z) = sum_m z^m / (m + k)!; the Taylor sum
    for |z| < 1 (20 terms: remainder < 1e-18), the recurrence phi_{k+1} = (phi_k - 1/k!)/z
    from e^z = e^Re z (cos Im z + i sin Im z) above (at most ~10 ulp lost at |z| = 1)."""
    z = np.asarray(z, complex)
    small = np.abs(z) < 1.0
    zs = np.where(small, z, 0.0)
    zb = np.where(small, 1.0, z)
    out = []
    for k in (1, 2, 3):
        s = np.zeros_like(z)
        for m in range(19, -1, -1):          # Horner: sum z^m / (m + k)!
            s = s * zs + 1.0 / math.factorial(m + k)
        out.append(s)
    ez = np.exp(zb.real) * (np.cos(zb.imag) + 1j * np.sin(zb.imag))
    p1 = (ez - 1.0) / zb
    p2 = (p1 - 1.0) / zb
    p3 = (p2 - 0.5) / zb
    return [np.where(small, s, b) for s, b in zip(out, (p1, p2, p3))]


def etd_coefficients(poles, h):
    """(E2, E, Q, f1, f2, f3) of the exponential RK4 of Cox & Matthews (2002, J. Comput. Phys.
    176, eq. 26) for the memory states x' = p x + N(t) over a step h, per pole: e^{z/2}, e^z,
    (h/2) phi_1(z/2), h (phi_1 - 3 phi_2 + 4 phi_3), 2 h (phi_2 - 2 phi_3), h (4 phi_3 - phi_2),
    z = p h.  With p = 0 they are classical RK4's 1, 1, h/2, h/6, h/3, h/6."""
    z = np.asarray(poles, complex) * h
    e2 = np.exp(0.5 * z.real) * (np.cos(0.5 * z.imag) + 1j * np.sin(0.5 * z.imag))
    e1 = np.exp(z.real) * (np.cos(z.imag) + 1j * np.sin(z.imag))
    q = 0.5 * h * _phi123(0.5 * z)[0]
    p1, p2, p3 = _phi123(z)
    return (e2, e1, q, h * (p1 - 3.0 * p2 + 4.0 * p3), 2.0 * h * (p2 - 2.0 * p3),
            h * (4.0 * p3 - p2))
