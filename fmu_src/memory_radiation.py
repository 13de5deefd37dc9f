"""Memory-effect (Cummins) radiation from the sectional database (DESIGN.md section 8).

Runs inside the FMU: numpy and scipy (nnls) only.  Per station x and draught d the Cummins
retardation kernel K(t) = (2/pi) int_0^inf b33 cos(w t) dw and the infinite-frequency added mass
a_inf satisfy (Ogilvie 1964)

    b33(w) = int_0^inf K cos(w t) dt,      a33(w) = a_inf - (1/w) int_0^inf K sin(w t) dt.

K is fitted, per station and draught level, as a NON-NEGATIVE sum of elementary kernels
K_k(t) = (1/Omega_k) d/dt(e^{-sigma_k t} sin Omega_k t) = Re(c_k e^{p_k t}) (:func:`passive_fit`):
each has b_k(w) >= 0 and b_k(0) = 0, so the fitted radiation is passive at every frequency, has
the 2D b33(0) = 0, and (a, b) are Kramers-Kronig consistent by construction; a_inf is the
database's ``added_mass_infinite`` when it has one, else the fit's constant; a_fit(0) is finite
(the kernels' sum, not the 2D log growth) and weakly pulled below a Kramers-Kronig bound
(:func:`zero_frequency_cap`, CAP_WEIGHT).
The kernels kept are common to all draughts of a station.  State space: x_k' = p_k x_k + V
(p_k = -sigma_k + i Omega_k, V the section's vertical velocity), memory force density
r = Re sum rho_k x_k = int K V (rho_k = w_k c_k), memory momentum mu = Re sum (rho_k/p_k) x_k
= int r exactly (b_fit(0) = 0: the integrator state's read-out is 0 to round-off).  The states
depend only on the history of V, not on the draught: in the quasi-non-linear model the memory
carries over exactly when the draught changes and only the read-out (a_inf, rho, m) follows
the instantaneous draught.  The simulators keep them per distinct pole and input signal (issue 21,
:func:`memory_pole_layout`): the stations share the candidate poles, and a station's input V_i =
(xi3' + s U xi5) - x_i xi5' is a combination of two signals, so two states per distinct pole
(Y_a of xi3' + s U xi5, Y_b of xi5') stand for every station's x_ip = Y_a,p - x_i Y_b,p.

* :func:`basis_poles`, :func:`kernel_residues`, :func:`elementary_transforms`  the candidate
  kernels and their transforms
* :func:`zero_frequency_cap`  the bound held on a_fit(0)
* :func:`passive_fit`         NNLS of one section: weights >= 0, a_inf, the samples used
* :func:`fit_rows`            the frequencies of the fit's rows: the samples and points between
* :func:`fit_database`        every station and level (at FMU load)
* :class:`RadiationFit`       fitted a, b, K, a(0) and the state read-out
* :func:`retardation_kernel`  K(t) of the database's piecewise-linear b33 (exact per segment)
* :func:`kernel_transforms`   b(w) = int K cos, a(w) - a_inf = -(1/w) int K sin
* :func:`memory_pole_layout`, :func:`per_distinct_pole`, :func:`station_states`  the states
  per distinct pole and input signal (issue 21) and the per-station states they stand for
* :func:`memory_pole_rates`, :func:`memory_readout`  Y', mu and r per stage

docs/time_domain.md section 13 derives the forward-speed form f = -(d/dt - U d/dx) P,
P = a_inf V + mu, and documents the gap-resonance spikes and the low-frequency treatment.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MEMORY_FITS", "memory_fit_problem", "fit_rows", "basis_poles", "kernel_residues",
           "elementary_transforms", "zero_frequency_cap", "passive_fit", "fit_system", "split_solution", "RadiationFit", "fit_database", "retardation_kernel",
           "kernel_transforms", "memory_pole_layout", "per_distinct_pole", "station_states",
           "memory_pole_rates", "memory_readout", "FIT_VERSION"]

#: elementary-kernel grid: spacing [rad/s] up to BASIS_FINE_TO, then growing by BASIS_RATIO;
#: damping sigma = BASIS_DAMPING x the local spacing (sigma = spacing: a sparse non-negative sum
#: of such kernels has no ripple between them; 0.5 x 0.4 rad/s rippled by ~10 % of b33)
#: (BASIS_RATIO 1.065 since issue 18 s. 3, was 1.06: no more memory states than before on the
#: shipped database, whose graded omega axis made the fit use 2 more at 1.06)
BASIS_SPACING, BASIS_FINE_TO, BASIS_RATIO, BASIS_DAMPING = 0.1, 9.0, 1.065, 1.0
#: rows of the fit: the database samples (weight 1) and BETWEEN_POINTS points between each pair
#: of samples on the piecewise-linear interpolant (what the frequency-domain model uses there),
#: weight BETWEEN_WEIGHT; each row scaled by |value| + WEIGHT_FLOOR x the section's range
#: (nearly relative where b33 is small: the lightly damped pitch resonance near 6.9 rad/s)
BETWEEN_POINTS, BETWEEN_WEIGHT, WEIGHT_FLOOR = 3, 0.5, 0.1
#: the memory fits: one ("smooth"); "resolved" (fmu_src/resolved_fit.py, issue 9) was removed in
#: issue 18, its option value refused by :func:`memory_fit_problem`
MEMORY_FITS = ("smooth",)
REMOVED_MEMORY_FITS = {"resolved": "removed in issue 18: the one fit is within 1 % of the "
                                   "frequency-domain RAO at every database sample with 10-s "
                                   "kernels (docs/time_domain.md 13.3)"}
#: weight of the row a_fit(0) + slack = zero_frequency_cap (in units of the a33 range); 0: no
#: such row.  0.1 since issue 18 s. 3 (was 1): at 1 the cap pulled the fit 1-2 % of the RAO peak
#: off the 2D data over the whole band; "convected" (the form that runs at speed) is stable
#: without it at every speed, "stf" diverges at Fn 0.677 with and without it, and 0.1 fits the
#: samples as well as no cap (docs/validation/between_samples.md; the static onset of "stf":
#: Fn 0.517 without the cap, 0.522 at 0.1, 0.550 at 1 on the shipped database)
CAP_WEIGHT = 0.1
#: version of the fit (part of the key of the fits shipped in the FMU, fmu_src/fit_resource.py):
#: raise it when the fit changes in a way its sources' hash would not show
FIT_VERSION = "18.2"


def basis_poles(omega_max, spacing=BASIS_SPACING):
    """Poles p_k = -sigma_k + i Omega_k of the candidate elementary kernels: Omega_k from
    spacing/2 every ``spacing`` rad/s to BASIS_FINE_TO, then growing by BASIS_RATIO to
    1.05 omega_max; sigma_k = BASIS_DAMPING x the local spacing (overlapping peaks in b33)."""
    om = list(np.arange(0.5 * spacing, min(BASIS_FINE_TO, 1.05 * omega_max), spacing))
    while om[-1] < 1.05 * omega_max:
        om.append(om[-1] * BASIS_RATIO)
    om = np.array(om)
    return -BASIS_DAMPING * np.gradient(om) + 1j * om


def kernel_residues(poles):
    """c_k = 1 + i sigma_k/Omega_k: the elementary kernel K_k(t) = Re(c_k e^{p_k t}) =
    e^{-sigma t}(cos Omega t - (sigma/Omega) sin Omega t)
    = (1/Omega) d/dt(e^{-sigma t} sin Omega t), whose integral over t (b_k(0)) is 0."""
    return 1.0 + 1j * (-poles.real / poles.imag)


def elementary_transforms(omega, poles):  # Ogilvie: b = int K cos, a - a_inf = -(1/w) int K sin
    """For K_k = (1/Omega) d/dt(e^{-sigma t} sin Omega t) (:func:`kernel_residues`), integrating by
    parts: b_k(w) = int K_k cos(wt) dt = (w/Omega) (sigma/2) [1/(sigma^2 + (w - Omega)^2) -
    1/(sigma^2 + (w + Omega)^2)] >= 0 for w, Omega >= 0 (|w - Omega| <= w + Omega), b_k(0) = 0,
    and S_k(w) = int K_k sin(wt) dt = -(w/Omega) int e^{-sigma t} sin(Omega t) cos(wt) dt;
    (n_w, P) each."""
    w = np.asarray(omega, float)[:, None]
    sig, Om = -poles.real[None, :], poles.imag[None, :]
    dm, dp = w - Om, w + Om
    b = (w / Om) * 0.5 * sig * (1.0 / (sig ** 2 + dm ** 2) - 1.0 / (sig ** 2 + dp ** 2))
    S = -(w / Om) * 0.5 * (dp / (sig ** 2 + dp ** 2) - dm / (sig ** 2 + dm ** 2))
    return b, S


def zero_frequency_cap(omega, a, b, a_inf=None):  # Kramers-Kronig: a(0) = a_inf + (2/pi) int b/w^2
    """Upper bound imposed on the fit's a(0): the Kramers-Kronig value a_inf + (2/pi) int_0^inf
    b(w)/w^2 dw of the database's b33 (piecewise linear) above its first frequency w_min,
    continued below it by b(w_min) (w/w_min)^3 (a damping that vanishes as w -> 0, as the 3D
    one does, rather than the 2D b ~ w whose a(0) is infinite); a_inf the given one or a33 at
    the last sample."""
    w, a, b = (np.asarray(v, float) for v in (omega, a, b))
    ref = a[-1] if a_inf is None else a_inf
    w0, w1, b0, b1 = w[:-1], w[1:], b[:-1], b[1:]
    m = (b1 - b0) / (w1 - w0)
    above = ((b0 - m * w0) * (1.0 / w0 - 1.0 / w1) + m * np.log(w1 / w0)).sum()
    return ref + (2.0 / math.pi) * (above + b[0] / (2.0 * w[0]))


def fit_rows(omega):
    """The frequencies of the fit's rows: the samples ``omega`` (n_w,), then BETWEEN_POINTS
    equally spaced points strictly inside each interval (n_w + BETWEEN_POINTS (n_w - 1),)."""
    w = np.asarray(omega, float)
    f = np.arange(1, BETWEEN_POINTS + 1) / (BETWEEN_POINTS + 1)
    return np.concatenate((w, (w[:-1, None] + f[None, :] * np.diff(w)[:, None]).ravel()))


def passive_fit(omega, a, b, poles, a_inf=None, transforms=None):
    """Non-negative weights w_k of the elementary kernels (and a_inf >= 0 unless given) such
    that b(w) ~ sum w_k b_k(w) and a(w) ~ a_inf - sum w_k S_k(w)/w (the Cummins kernel's
    transform K^(w) = b + i w (a_inf - a)), by non-negative least squares on the rows of
    :func:`fit_rows`: every database sample (none is left out) and, with weight BETWEEN_WEIGHT,
    the piecewise-linear interpolant between them (the frequency-domain model's coefficients),
    each row scaled by |value| + WEIGHT_FLOOR x the range of b and of a - a_inf.  Each b_k >= 0
    with b_k(0) = 0: the fit is passive at every w, has b(0) = 0 as the 2D b33, and (a, b) are
    Kramers-Kronig consistent by construction.  Below the first sample a_fit(0) = a_inf +
    sum w_k/|p_k|^2 is pulled (weakly: CAP_WEIGHT 0.1 since issue 18 s. 3) below
    :func:`zero_frequency_cap` (one row a_fit(0) + s = cap with a slack s >= 0; CAP_WEIGHT 0:
    no row, a_fit(0) is what the kernels that fit the samples give).  ``transforms``: elementary_transforms(fit_rows(omega),
    poles) when already computed.  Returns (weights (P,), a_inf, used (n_w,) bool, all True)."""
    from scipy.optimize import nnls
    w = np.asarray(omega, float)
    a, b = np.asarray(a, float), np.asarray(b, float)
    rows = fit_rows(w)
    ar, br = np.interp(rows, w, a), np.interp(rows, w, b)
    ref = a[-1] if a_inf is None else a_inf
    sb = max(float(np.abs(b).max()), 1e-300)
    sa = max(float(np.abs(a - ref).max()), 1e-12 * sb)
    weight = np.where(np.arange(rows.size) < w.size, 1.0, BETWEEN_WEIGHT)
    A, y, _, _ = fit_system(rows, ar, br, poles, a_inf, (np.abs(br) + WEIGHT_FLOOR * sb) / weight,
                            (np.abs(ar - ref) + WEIGHT_FLOOR * sa) / weight, sa, transforms,
                            zero_frequency_cap(w, a, b, a_inf) if CAP_WEIGHT > 0 else None)
    sol, _ = nnls(A, y, maxiter=50 * A.shape[1])
    return (*split_solution(sol, a_inf), np.ones(w.size, bool))


def fit_system(w, a, b, poles, a_inf, b_scale, a_scale, cap_scale, transforms=None, cap=None):
    """The non-negative least-squares system of :func:`passive_fit`: rows b(w) / b_scale and
    (a(w) - a_inf) / a_scale (scales: numbers or one per sample) and, when CAP_WEIGHT > 0, the
    row CAP_WEIGHT (a_fit(0) + slack - ``cap``) = 0 (default :func:`zero_frequency_cap` of these
    w, a, b) in units of ``cap_scale``; columns the elementary kernels, a_inf (unless given) and
    the slack (always there: 0 without the cap row).  ``transforms``:
    elementary_transforms(w, poles) when already computed.  Returns (A, y, b_k, S_k)."""
    bs = np.broadcast_to(np.asarray(b_scale, float), w.shape)
    as_ = np.broadcast_to(np.asarray(a_scale, float), w.shape)
    bk, Sk = elementary_transforms(w, poles) if transforms is None else transforms
    a0 = 0.0 if a_inf is None else a_inf
    cap_row = 1.0 / np.abs(poles) ** 2
    A = np.concatenate((bk / bs[:, None], -Sk / (w[:, None] * as_[:, None])))
    if a_inf is None:                               # the a_inf column
        col = np.concatenate((np.zeros(w.size), 1 / as_))
        A = np.concatenate((A, col[:, None]), axis=1)
        cap_row = np.append(cap_row, 1.0)
    A = np.concatenate((A, np.zeros((A.shape[0], 1))), axis=1)                     # slack
    y = np.concatenate((b / bs, (a - a0) / as_))
    if CAP_WEIGHT > 0:
        A = np.concatenate((A, CAP_WEIGHT * np.append(cap_row, 1.0)[None, :] / cap_scale))
        y = np.append(y, CAP_WEIGHT * ((zero_frequency_cap(w, a, b, a_inf) if cap is None
                                        else cap) - a0) / cap_scale)
    return A, y, bk, Sk


def split_solution(sol, a_inf):
    """(kernel weights, a_inf) of a :func:`fit_system` solution (the slack dropped)."""
    sol = sol[:-1]
    if a_inf is not None:
        return sol, float(a_inf)
    return sol[:-1], float(sol[-1])


@dataclass(frozen=True)
class RadiationFit:
    """Passive memory fit of every station and draught level of a database.

    poles (n_x, P) per station, common to its draughts (the kernels that any of its draughts
    uses, padded with p = -1 + 1j and weight 0); weights (n_x, n_lev, P) >= 0 of the
    elementary kernels Re(c_k e^{p_k t}) (:func:`kernel_residues`); a_inf (n_x, n_lev); levels
    (n_lev,) the draught levels (d = 0 added where the database starts above it: all zero
    there); used (n_x, n_lev, n_omega) the samples in the fit (every sample of a wet section);
    a_inf_source "database" (added_mass_infinite) or "fit"; seconds the fit time."""
    poles: np.ndarray
    weights: np.ndarray
    a_inf: np.ndarray
    levels: np.ndarray
    omega: np.ndarray
    used: np.ndarray
    seconds: float
    a_inf_source: str = "fit"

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
    def zero_frequency_added_mass(self):
        """a33_fit(w -> 0) = a_inf + sum w_k/|p_k|^2 (n_x, n_lev): finite (the 2D value grows
        like log w); it sets the static Munk-type pitch moment U^2 int a(0) dx at speed."""
        return self.a_inf + (self.weights / (np.abs(self.poles) ** 2)[:, None, :]).sum(-1)

    def kernel(self, t):
        """Fitted Cummins kernel K(t) = sum w_k Re(c_k e^{p_k t}), (n_x, n_lev, n_t)."""
        e = (kernel_residues(self.poles)[:, None, :]
             * np.exp(np.asarray(t, float)[None, :, None] * self.poles[:, None, :])).real
        return np.einsum("ijp,itp->ijt", self.weights, e)

    def readout(self):
        """Per level the read-out coefficients of the memory states X (P kernels + the
        integrator of V): r = Re sum rho_k X_k = int K V, mu = Re sum m_k X_k = int r exactly
        (d/dt Re(rho X/p) = Re rho X + Re(rho/p) V; the integrator's m cancels the last term,
        -sum Re(rho_k/p_k) = b_fit(0) = 0 to round-off), (n_x, n_lev, P + 1) each."""
        W = self.weights
        z = np.zeros(W.shape[:-1] + (1,))
        rho_k = W * kernel_residues(self.poles)[:, None, :]
        rho = np.concatenate((rho_k, z), axis=-1)
        mk = rho_k / self.poles[:, None, :]
        m = np.concatenate((mk, -mk.real.sum(axis=-1, keepdims=True)), axis=-1)
        return rho, m

    @property
    def state_poles(self):
        """Poles of the memory states (n_x, P + 1): the kernels and 0 (the integral of V)."""
        return np.concatenate((self.poles, np.zeros((self.poles.shape[0], 1))), axis=1)


def memory_fit_problem(name):
    """None, or why ``memory_fit = name`` is refused (a removed fit is named with the reason)."""
    if name in MEMORY_FITS:
        return None
    if name in REMOVED_MEMORY_FITS:
        return f"memory_fit = {name!r} was {REMOVED_MEMORY_FITS[name]}; use 'smooth'"
    return f"memory_fit = {name!r} is not one of {MEMORY_FITS}"


def fit_database(db, levels, pad, added_mass=None, radiation_damping=None,
                 added_mass_infinite=None, method="smooth") -> RadiationFit:
    """Fit every station and draught of ``db`` (a SectionDatabase) on the draught ``levels``;
    ``pad`` maps a (n_x, n_draught, ...) array to the levels (HullModel._pad).  ``added_mass``,
    ``radiation_damping`` (n_x, n_draught, n_omega): the coefficients to fit (default the db's;
    e.g. the isolated demi-hulls').  a_inf is ``added_mass_infinite`` (n_x, n_draught) when
    given, else the database's ``added_mass_infinite`` when the database's own a33, b33 are
    fitted and it has one, else a fitted constant (custom coefficients without their a_inf: the
    twin sections' a_inf would not belong to them).  The non-negative least squares
    (:func:`passive_fit`) on the basis of :func:`basis_poles` leave most candidate kernels at
    weight 0; each station keeps the ones any of its draughts uses.  ``method``: "smooth" (the
    one fit; :func:`memory_fit_problem` for any other)."""
    import time
    problem = memory_fit_problem(method)
    if problem:
        raise ValueError(problem)
    t0 = time.perf_counter()
    w = np.asarray(db.omega, dtype=float)
    a = pad(np.asarray(db.added_mass if added_mass is None else added_mass, float))
    b = pad(np.asarray(db.radiation_damping if radiation_damping is None else radiation_damping,
                       float))
    ainf_db = added_mass_infinite
    if ainf_db is None and added_mass is None and radiation_damping is None:
        ainf_db = getattr(db, "added_mass_infinite", None)
    ainf_db = None if ainf_db is None else pad(np.asarray(ainf_db, float))
    n_x, n_lev, n_w = a.shape
    cand = basis_poles(float(w[-1]))
    tr = elementary_transforms(fit_rows(w), cand)
    Wf = np.zeros((n_x, n_lev, cand.size))
    ainf = np.zeros((n_x, n_lev))
    used = np.zeros((n_x, n_lev, n_w), bool)
    for i in range(n_x):
        for j in range(n_lev):
            if np.any(a[i, j]) or np.any(b[i, j]):
                fixed = None if ainf_db is None else float(ainf_db[i, j])
                Wf[i, j], ainf[i, j], used[i, j] = passive_fit(w, a[i, j], b[i, j], cand,
                                                               fixed, tr)
    active = [np.flatnonzero(Wf[i].max(axis=0) > 0) for i in range(n_x)]
    P = max(1, max(k.size for k in active))
    poles = np.full((n_x, P), -1.0 + 1j)
    W = np.zeros((n_x, n_lev, P))
    for i, k in enumerate(active):
        poles[i, :k.size] = cand[k]
        W[i, :, :k.size] = Wf[i][:, k]
    return RadiationFit(poles, W, ainf, np.asarray(levels, float), w, used,
                        time.perf_counter() - t0,
                        "fit" if ainf_db is None else "database")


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


def memory_pole_layout(state_poles):
    """The memory states per distinct pole (issue 21): every station's state of pole p obeys
    x' = p x + V_i with V_i = (xi3' + s U xi5) - x_i xi5', so x_ip = Y_a,p - x_i Y_b,p with
    Y_a' = p Y_a + (xi3' + s U xi5) and Y_b' = p Y_b + xi5' per distinct pole (exact for states
    that start at 0).  ``state_poles`` (n_x, P + 1) -> (the distinct poles (n_u,), the index of
    each station's pole among them (n_x, P + 1))."""
    up, inv = np.unique(np.asarray(state_poles, complex), return_inverse=True)
    return up, inv.reshape(np.shape(state_poles))


def per_distinct_pole(values, index, n_u):
    """Station read-out coefficients (n_x, ..., P + 1) on the distinct poles (n_x, ..., n_u):
    the coefficients of a station's states of one pole summed (``index`` from
    :func:`memory_pole_layout`)."""
    v = np.asarray(values)
    out = np.zeros(v.shape[:-1] + (n_u,), dtype=v.dtype)
    for i in range(v.shape[0]):
        np.add.at(out[i], (..., index[i]), v[i])
    return out


def station_states(Y, index, x):  # x_ip = Y_a,p - x_i Y_b,p
    """The per-station memory states x_ik (n_x, P + 1) of the per-pole states Y (2, n_u)."""
    return Y[0][index] - np.asarray(x, float)[:, None] * Y[1][index]


def memory_pole_rates(poles, Y, va, vb):  # Cummins per distinct pole: Y' = p Y + (va, vb)
    """Y' (2, n_u) of Y_a' = p Y_a + va, Y_b' = p Y_b + vb (va = xi3' + s U xi5, vb = xi5')."""
    Yd = poles * Y
    Yd[0] += va
    Yd[1] += vb
    return Yd


def memory_readout(rho, m, Y, x):  # r = K*V = Re sum rho x, mu = int r = Re sum m x
    """Memory momentum mu and force density r = d mu/dt = int K(t - tau) V(tau) dtau per
    station (n_x,) each from the per-pole states Y (2, n_u) and the read-out rho, m (n_x, n_u)
    on the distinct poles: r_i = Re sum_p rho_ip Y_a,p - x_i Re sum_p rho_ip Y_b,p."""
    R = rho.dot(Y.T).real
    M = m.dot(Y.T).real
    return M[:, 0] - x * M[:, 1], R[:, 0] - x * R[:, 1]
