"""Memory-effect (Cummins) radiation from the sectional database (DESIGN.md section 8).

Runs inside the FMU: numpy and scipy (nnls) only.  Per station x and draught d the Cummins
retardation kernel K(t) = (2/pi) int_0^inf b33 cos(w t) dw and the infinite-frequency added mass
a_inf satisfy (Ogilvie 1964)

    b33(w) = int_0^inf K cos(w t) dt,      a33(w) = a_inf - (1/w) int_0^inf K sin(w t) dt.

K is fitted, per station and draught level, as a NON-NEGATIVE sum of elementary kernels
K_k(t) = e^{-sigma_k t} cos(Omega_k t) (:func:`passive_fit`): each has b_k(w) >= 0 (two
Lorentzians), so the fitted radiation is passive at every frequency and (a, b) are
Kramers-Kronig consistent by construction; a_inf is the fit's constant.  The kernels kept are
common to all draughts of a station.  State space: x_k' = p_k x_k + V (p_k = -sigma_k +
i Omega_k, V the section's vertical velocity), memory force density r = Re sum w_k x_k = int K V,
memory momentum mu = Re sum (w_k/p_k) x_k.  The states depend only on the history of V, not on
the draught: in the quasi-non-linear model the memory carries over exactly when the draught
changes and only the read-out weights (a_inf, w_k) follow the instantaneous draught.

* :func:`basis_poles`, :func:`elementary_transforms`  the candidate kernels and their transforms
* :func:`passive_fit`         NNLS of one section: weights >= 0, a_inf, the samples used
* :func:`fit_database`        every station and level (at FMU load, 0.1-0.2 s for 21 x 13)
* :class:`RadiationFit`       fitted a, b, K, b(0) and the state read-out
* :func:`retardation_kernel`  K(t) of the database's piecewise-linear b33 (exact per segment)
* :func:`kernel_transforms`   b(w) = int K cos, a(w) - a_inf = -(1/w) int K sin
* :func:`memory_momentum_rates` X', mu and r per stage

docs/time_domain.md section 13 derives the forward-speed form f = -(d/dt - U d/dx) P,
P = a_inf V + mu, and documents the gap-resonance spikes and the b(0) treatment.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["basis_poles", "elementary_transforms", "passive_fit", "RadiationFit", "fit_database",
           "retardation_kernel", "kernel_transforms", "memory_momentum_rates"]

#: a sample whose fit residual exceeds this multiple of the median residual is an unresolved
#: 2D gap-resonance spike: it is left out of the fit (it cannot be followed by a smooth kernel)
SPIKE_FACTOR = 8.0
#: elementary-kernel grid: spacing [rad/s] up to BASIS_FINE_TO, then growing by BASIS_RATIO
BASIS_SPACING, BASIS_FINE_TO, BASIS_RATIO, BASIS_DAMPING = 0.4, 12.0, 1.06, 0.75


def basis_poles(omega_max):
    """Poles p_k = -sigma_k + i Omega_k of the candidate elementary kernels e^{-sigma t}
    cos(Omega t): Omega_k every BASIS_SPACING rad/s from 0 to BASIS_FINE_TO, then growing by
    BASIS_RATIO to 1.05 omega_max; sigma_k = BASIS_DAMPING x the local spacing (overlapping
    Lorentzians in b33)."""
    om = list(np.arange(0.0, min(BASIS_FINE_TO, 1.05 * omega_max), BASIS_SPACING))
    while om[-1] < 1.05 * omega_max:
        om.append(om[-1] * BASIS_RATIO)
    om = np.array(om)
    return -BASIS_DAMPING * np.gradient(om) + 1j * om


def elementary_transforms(omega, poles):  # Ogilvie: b = int K cos, a - a_inf = -(1/w) int K sin
    """For K_k(t) = Re e^{p_k t} = e^{-sigma t} cos(Omega t): b_k(w) = int K_k cos(wt) dt >= 0
    (two Lorentzians) and S_k(w) = int K_k sin(wt) dt, (n_w, P) each."""
    w = np.asarray(omega, float)[:, None]
    sig, Om = -poles.real[None, :], poles.imag[None, :]
    dm, dp = w - Om, w + Om
    b = 0.5 * sig * (1.0 / (sig ** 2 + dm ** 2) + 1.0 / (sig ** 2 + dp ** 2))
    S = 0.5 * (dm / (sig ** 2 + dm ** 2) + dp / (sig ** 2 + dp ** 2))
    return b, S


def passive_fit(omega, a, b, poles):
    """Non-negative weights w_k of the elementary kernels and a_inf >= 0 such that
    b(w) ~ sum w_k b_k(w) and w a(w) ~ w a_inf - sum w_k S_k(w) (the Cummins kernel's transform
    K^(w) = b + i w (a_inf - a)), by non-negative least squares: the kernel sum w_k K_k has a
    non-negative cosine transform for every w, so the fitted radiation is passive (it never
    gives energy to the hull) and a, b are Kramers-Kronig consistent by construction.  Spikes
    (SPIKE_FACTOR) are left out.  Returns (weights (P,), a_inf, used (n_w,) bool)."""
    from scipy.optimize import nnls
    w = np.asarray(omega, float)
    bk, Sk = elementary_transforms(w, poles)
    A = np.concatenate((np.concatenate((bk, np.zeros((w.size, 1))), axis=1),
                        np.concatenate((-Sk, w[:, None]), axis=1)))
    y = np.concatenate((b, w * a))
    scale = max(float(np.abs(y).max()), 1e-300)
    used = np.ones(w.size, bool)
    for _ in range(2):
        m = np.concatenate((used, used))
        sol, _ = nnls(A[m] / scale, y[m] / scale, maxiter=50 * A.shape[1])
        res = np.abs(A @ sol - y)
        res = np.maximum(res[:w.size], res[w.size:])
        new = res <= SPIKE_FACTOR * max(np.median(res), 1e-12 * scale)
        if np.array_equal(new, used):
            break
        used = new
    return sol[:-1], float(sol[-1]), used


@dataclass(frozen=True)
class RadiationFit:
    """Passive memory fit of every station and draught level of a database.

    poles (n_x, P) per station, common to its draughts (the kernels that any of its draughts
    uses, padded with p = -1 and weight 0); weights (n_x, n_lev, P) >= 0; a_inf
    (n_x, n_lev); levels (n_lev,) the draught levels (d = 0 added where the database starts
    above it: all zero there); used (n_x, n_lev, n_omega) the samples in the fit (False: a
    gap-resonance spike); seconds the fit time."""
    poles: np.ndarray
    weights: np.ndarray
    a_inf: np.ndarray
    levels: np.ndarray
    omega: np.ndarray
    used: np.ndarray
    seconds: float
    #: True: mu = int r exactly (the speed terms see the fitted b33 down to w = 0); False
    #: (default): the speed terms see b33(w) - b33_fit(0), the 2D value b33(0) = 0 (see
    #: docs/time_domain.md: with b33_fit(0) > 0 a constant V drives mu without bound and the
    #: U int P dx moment diverges slowly at every speed > 0)
    integrate_zero_frequency: bool = False

    def coefficients(self, omega=None):
        """Fitted a33(w), b33(w), (n_x, n_lev, n_omega) each."""
        w = self.omega if omega is None else np.asarray(omega, dtype=float)
        a = np.empty(self.a_inf.shape + (w.size,))
        b = np.empty_like(a)
        for i, p in enumerate(self.poles):
            bk, Sk = elementary_transforms(w, p)
            b[i] = self.weights[i] @ bk.T
            a[i] = self.a_inf[i][:, None] - (self.weights[i] @ Sk.T) / w
        return a, b

    @property
    def b_zero(self):
        """b33_fit(w -> 0) = sum w_k sigma_k/|p_k|^2 (n_x, n_lev): the Lorentzians' zero-frequency
        damping (the 2D value is 0)."""
        return (self.weights * (-self.poles.real / np.abs(self.poles) ** 2)[:, None, :]).sum(-1)

    def kernel(self, t):
        """Fitted Cummins kernel K(t) = sum w_k e^{-sigma_k t} cos(Omega_k t), (n_x, n_lev, n_t)."""
        e = np.exp(np.asarray(t, float)[None, :, None] * self.poles[:, None, :]).real
        return np.einsum("ijp,itp->ijt", self.weights, e)

    def readout(self):
        """Per level the read-out coefficients of the memory states X (P kernels + the
        integrator of V): r = Re sum rho_k X_k, mu = Re sum m_k X_k (n_x, n_lev, P + 1)."""
        W = self.weights
        rho = np.concatenate((W, np.zeros(W.shape[:-1] + (1,))), axis=-1).astype(complex)
        inv = 1.0 / self.poles[:, None, :]
        m = np.concatenate((W * inv, np.zeros(W.shape[:-1] + (1,))), axis=-1)
        if self.integrate_zero_frequency:
            m[..., -1] = -(W * inv.real).sum(axis=-1)
        return rho, m

    @property
    def state_poles(self):
        """Poles of the memory states (n_x, P + 1): the kernels and 0 (the integral of V)."""
        return np.concatenate((self.poles, np.zeros((self.poles.shape[0], 1))), axis=1)


def fit_database(db, levels, pad, added_mass=None, radiation_damping=None) -> RadiationFit:
    """Fit every station and draught of ``db`` (a SectionDatabase) on the draught ``levels``;
    ``pad`` maps a (n_x, n_draught, ...) array to the levels (HullModel._pad).  ``added_mass``,
    ``radiation_damping`` (n_x, n_draught, n_omega): the coefficients to fit (default the
    database's twin-section a33, b33).  The non-negative least squares leave most candidate
    kernels at weight 0; each station keeps the ones any of its draughts uses."""
    import time
    t0 = time.perf_counter()
    w = np.asarray(db.omega, dtype=float)
    a = pad(db.added_mass if added_mass is None else added_mass)
    b = pad(db.radiation_damping if radiation_damping is None else radiation_damping)
    n_x, n_lev, n_w = a.shape
    cand = basis_poles(float(w[-1]))
    Wf = np.zeros((n_x, n_lev, cand.size))
    ainf = np.zeros((n_x, n_lev))
    used = np.zeros((n_x, n_lev, n_w), bool)
    for i in range(n_x):
        for j in range(n_lev):
            if np.any(a[i, j]) or np.any(b[i, j]):
                Wf[i, j], ainf[i, j], used[i, j] = passive_fit(w, a[i, j], b[i, j], cand)
    active = [np.flatnonzero(Wf[i].max(axis=0) > 0) for i in range(n_x)]
    P = max(1, max(k.size for k in active))
    poles = np.full((n_x, P), -1.0 + 0j)
    W = np.zeros((n_x, n_lev, P))
    for i, k in enumerate(active):
        poles[i, :k.size] = cand[k]
        W[i, :, :k.size] = Wf[i][:, k]
    return RadiationFit(poles, W, ainf, np.asarray(levels, float), w, used,
                        time.perf_counter() - t0)


def retardation_kernel(omega, b, t):
    """K(t) = (2/pi) int_0^inf b(w) cos(w t) dw for b piecewise linear through (omega, b),
    linear from b(0) = 0 to the first sample (2D heave: b ~ w as w -> 0) and zero above the last
    sample (the truncated tail: b(w_max)/max b is reported by the caller), integrated exactly
    per segment.  ``b`` (..., n_w), ``t`` (n_t,) -> (..., n_t)."""
    w = np.concatenate(([0.0], np.asarray(omega, float)))
    b = np.asarray(b, float)
    b = np.concatenate((np.zeros(b.shape[:-1] + (1,)), b), axis=-1)
    t = np.asarray(t, float)[:, None]
    w0, w1 = w[:-1], w[1:]
    slope = (b[..., 1:] - b[..., :-1]) / (w1 - w0)
    tt = np.where(t == 0, 1.0, t)
    # int_{w0}^{w1} (b0 + m (w - w0)) cos(w t) dw, exact
    s1, s0 = np.sin(w1 * tt), np.sin(w0 * tt)
    c1, c0 = np.cos(w1 * tt), np.cos(w0 * tt)
    seg = (b[..., None, 1:] * s1 - b[..., None, :-1] * s0) / tt \
        + slope[..., None, :] * (c1 - c0) / (tt * tt)
    seg0 = 0.5 * (b[..., None, 1:] + b[..., None, :-1]) * (w1 - w0)
    seg = np.where(t == 0, seg0, seg)
    return (2.0 / math.pi) * seg.sum(axis=-1)


def kernel_transforms(t, K, omega):
    """b(w) = int_0^T K cos(w t) dt and -(1/w) int_0^T K sin(w t) dt (= a(w) - a_inf), trapezoid
    on the (fine, uniform) t grid; ``K`` (..., n_t) -> two arrays (..., n_omega)."""
    t = np.asarray(t, float)
    wt = np.full(t.size, t[1] - t[0])
    wt[0] = wt[-1] = 0.5 * (t[1] - t[0])
    arg = np.asarray(omega, float)[:, None] * t[None, :]
    b = (K * wt) @ np.cos(arg).T
    a = -((K * wt) @ np.sin(arg).T) / np.asarray(omega, float)
    return b, a


def memory_momentum_rates(poles, rho, m, X, V):  # Cummins: x' = p x + V; r = K*V, mu = int r
    """States X (n_x, P+1) (the last one the integral of V, pole 0), velocities V (n_x,),
    read-out rho, m (n_x, P+1): returns X', the memory momentum mu = Re sum m X and the memory
    force density r = d mu/dt = Re sum rho X = int K(t - tau) V(tau) dtau (n_x,) each."""
    Xd = poles * X + V[:, None]
    mu = (m * X).real.sum(axis=1)
    r = (rho * X).real.sum(axis=1)
    return Xd, mu, r
