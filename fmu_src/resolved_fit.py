"""The "resolved" memory fit: kernels that follow the database's sharp 2D gap-resonance features
(docs/time_domain.md 13.3, "Two fits").

:mod:`fmu_src.memory_radiation` fits each section on a fixed basis of broad elementary kernels
(the "smooth" fit, the FMUs' and SeaSimulator's default): the memory decays within ~10 s, but a
passive sum of broad kernels cannot follow the steep edge of b33 above the 2D gap (piston)
resonance, so the memory RAO is up to 7.4 % (Fn 0) off the database's there.  This fit, per
station and draught:

1. weighted non-negative least squares (:func:`weighted_fit`): residuals in a robust scale (the
   SCALE_PERCENTILE percentile of |b33| and |a33 - a_inf|: the maximum is often one unresolved
   spike), rows weighted by 1/(|value| + WEIGHT_FLOOR x scale), on a two-resolution basis
   (:func:`resolved_basis`);
2. refinement (:func:`refined_poles`): narrow kernels (:func:`local_poles`, damping down to
   LOCAL_SIGMA_MIN) added around the worst residuals;
3. unresolved samples (:func:`fit_on_poles`): local maxima of the residual still above
   UNRESOLVED_TOL are left out (one sample on a near-trapped gap mode much narrower than the
   omega spacing, or a dip of b33 no passive sum follows), marked in RadiationFit.used;
4. the kernels of all draughts of a station pooled and pruned to MAX_POLES (:func:`fit_station`).

Every weight stays >= 0 on kernels with b_k >= 0, b_k(0) = 0: passive and Kramers-Kronig
consistent by construction, a_fit(0) held below the same cap.  The price: kernels with
sigma = LOCAL_SIGMA_MIN ring for 1/sigma = 330 s (a start from rest takes that long to be
forgotten), the sharper RAO makes a 150-component realisation's variance scatter more around
int |RAO|^2 S, up to MAX_POLES = 160 states per station, and the fit takes ~10 s per database
(at first use, cached per database object).
"""
from __future__ import annotations

import time

import numpy as np

from .memory_radiation import (RadiationFit, basis_poles, elementary_transforms, fit_system,
                               split_solution)

__all__ = ["resolved_basis", "local_poles", "weighted_fit", "fit_on_poles", "refined_poles",
           "fit_station", "fit_database_resolved", "MAX_POLES"]

#: robust scale of a section's data (percentile of |b33| and of |a33 - a_inf|)
SCALE_PERCENTILE = 90.0
#: rows weighted by 1/(|value| + WEIGHT_FLOOR x scale): nearly relative where b33 is small (a
#: lightly damped rigid-body resonance is sensitive to it), absolute near the peaks
WEIGHT_FLOOR = 0.1
#: the basis: these spacings [rad/s] (each a grid as memory_radiation.basis_poles)
SPACINGS = (0.4, 0.2)
#: refinement: while a residual exceeds REFINE_TOL, up to REFINE_PER of the worst local maxima
#: per round (REFINE_ROUNDS rounds) get LOCAL_OMEGA x LOCAL_SIGMA narrow candidate kernels
REFINE_TOL, REFINE_PER, REFINE_ROUNDS = 0.005, 8, 4
LOCAL_OMEGA, LOCAL_SIGMA, LOCAL_SIGMA_MIN = 8, 4, 3e-3
#: samples left out as unresolved: local maxima of the residual above UNRESOLVED_TOL, in
#: UNRESOLVED_ROUNDS rounds (one outlier also pulls its neighbours off: only the peak goes)
UNRESOLVED_TOL, UNRESOLVED_ROUNDS = 0.05, 4
#: kernels per station at most; the native step costs ~63 us + 0.48 us x kernels per station
MAX_POLES = 160


def resolved_basis(omega_max):
    """Broad candidate kernels: memory_radiation.basis_poles on each spacing of SPACINGS."""
    return np.unique(np.concatenate([basis_poles(omega_max, h) for h in SPACINGS]))


def local_poles(omega, k):
    """Narrow candidates around sample k: LOCAL_OMEGA frequencies strictly between its
    neighbours x LOCAL_SIGMA dampings, geometric from LOCAL_SIGMA_MIN to 1/8 of that span."""
    w = np.asarray(omega, float)
    lo, hi = w[max(k - 1, 0)], w[min(k + 1, w.size - 1)]
    om = np.linspace(lo, hi, LOCAL_OMEGA + 2)[1:-1]
    sig = np.geomspace(LOCAL_SIGMA_MIN, 0.125 * (hi - lo), LOCAL_SIGMA)
    return (-sig[None, :] + 1j * om[:, None]).ravel()


def data_scales(a, b, a_ref):
    """Robust scales (SCALE_PERCENTILE) of |b| and |a - a_ref| of one section."""
    sb = max(float(np.percentile(np.abs(b), SCALE_PERCENTILE)), 1e-300)
    sa = max(float(np.percentile(np.abs(a - a_ref), SCALE_PERCENTILE)), 1e-12 * sb)
    return sb, sa


def weighted_fit(omega, a, b, poles, a_inf=None, used=None):
    """memory_radiation.passive_fit with the rows weighted 1/(|value| + WEIGHT_FLOOR x scale)
    (:func:`data_scales`) and the samples ``used`` (default all).  Returns (weights, a_inf,
    residual): max(|b_fit - b|/s_b, |a_fit - a|/s_a) per sample, 0 where not used."""
    from scipy.optimize import nnls
    w = np.asarray(omega, float)
    a, b = np.asarray(a, float), np.asarray(b, float)
    ref = a[-1] if a_inf is None else a_inf
    sb, sa = data_scales(a, b, ref)
    A, y, bk, Sk = fit_system(w, a, b, poles, a_inf, np.abs(b) + WEIGHT_FLOOR * sb,
                              np.abs(a - ref) + WEIGHT_FLOOR * sa, sa)
    u = np.ones(w.size, bool) if used is None else np.asarray(used, bool)
    m = np.append(np.concatenate((u, u)), True)
    sol, _ = nnls(A[m], y[m], maxiter=50 * A.shape[1])
    wts, ainf = split_solution(sol, a_inf)
    res = np.maximum(np.abs(bk @ wts - b) / sb, np.abs(ainf - (Sk @ wts) / w - a) / sa)
    return wts, ainf, np.where(u, res, 0.0)


def _peaks(res, tol):
    return (res > tol) & (res >= np.roll(res, 1)) & (res >= np.roll(res, -1))


def fit_on_poles(omega, a, b, poles, a_inf=None):
    """:func:`weighted_fit`, then up to UNRESOLVED_ROUNDS times the residual's local maxima
    above UNRESOLVED_TOL left out and the fit repeated.  Returns (weights, a_inf, residual,
    used)."""
    used = np.ones(np.size(omega), bool)
    wts, ainf, res = weighted_fit(omega, a, b, poles, a_inf)
    for _ in range(UNRESOLVED_ROUNDS):
        peak = _peaks(res, UNRESOLVED_TOL)
        if not peak.any():
            break
        used &= ~peak
        wts, ainf, res = weighted_fit(omega, a, b, poles, a_inf, used)
    return wts, ainf, res, used


def refined_poles(omega, a, b, base, a_inf=None):
    """The kernels one section needs: :func:`weighted_fit` on ``base``, REFINE_ROUNDS rounds
    adding :func:`local_poles` around the worst residuals above REFINE_TOL, then
    :func:`fit_on_poles`.  Returns (the poles with a positive weight, used)."""
    poles = base
    for it in range(REFINE_ROUNDS + 1):
        wts, _, res = weighted_fit(omega, a, b, poles, a_inf)
        if res.max() < REFINE_TOL or it == REFINE_ROUNDS:
            break
        bad = np.flatnonzero(_peaks(res, REFINE_TOL))
        bad = bad[np.argsort(res[bad])[::-1][:REFINE_PER]]
        poles = np.unique(np.concatenate([base, poles[wts > 0]]
                                         + [local_poles(omega, k) for k in bad]))
    wts, _, _, used = fit_on_poles(omega, a, b, poles, a_inf)
    return poles[wts > 0], used


def fit_station(omega, a, b, base, a_inf=None, poles=None, used=None, max_poles=MAX_POLES):
    """All draughts of one station on one set of kernels (``a``, ``b`` (n_lev, n_w), ``a_inf``
    (n_lev,) or None).  Without ``poles``: the union of every draught's :func:`refined_poles`,
    pruned to ``max_poles`` (30 % of the excess at a time, least max-over-draughts weight x norm
    first), each draught fitted on the samples its refinement resolved; with ``poles`` (and
    ``used`` (n_lev, n_w), default all): a refit on those.  Returns (poles (P,), weights
    (n_lev, P), a_inf (n_lev,), used (n_lev, n_w))."""
    n_lev, n_w = a.shape
    wet = [j for j in range(n_lev) if np.any(a[j]) or np.any(b[j])]
    fixed = [None if a_inf is None else float(a_inf[j]) for j in range(n_lev)]
    if poles is None:
        found = {j: refined_poles(omega, a[j], b[j], base, fixed[j]) for j in wet}
        poles = (np.unique(np.concatenate([found[j][0] for j in wet])) if wet
                 else np.array([-1.0 + 1j]))
        used = np.zeros((n_lev, n_w), bool)
        for j in wet:
            used[j] = found[j][1]
    else:
        poles = np.asarray(poles)
        used = np.ones((n_lev, n_w), bool) if used is None else np.array(used, bool)
    dry = np.array([j not in wet for j in range(n_lev)])
    used[dry] = False

    def refit(P):
        W, ai = np.zeros((n_lev, P.size)), np.zeros(n_lev)
        for j in wet:
            W[j], ai[j], _ = weighted_fit(omega, a[j], b[j], P, fixed[j], used[j])
        return W, ai

    W, ai = refit(poles)
    while poles.size > max_poles:
        bk, Sk = elementary_transforms(omega, poles)
        norm = np.sqrt((bk ** 2).sum(0) + ((Sk / omega[:, None]) ** 2).sum(0))
        imp = np.zeros(poles.size)
        for j in wet:
            imp = np.maximum(imp, W[j] * norm / data_scales(a[j], b[j], ai[j])[0])
        n = max(1, min(poles.size - max_poles, int(0.3 * poles.size)))
        poles = poles[np.sort(np.argsort(imp, kind="stable")[n:])]
        W, ai = refit(poles)
    return poles, W, ai, used


def fit_database_resolved(db, levels, a, b, ainf=None, poles=None, used=None) -> RadiationFit:
    """Every station of the level-padded ``a``, ``b`` (n_x, n_lev, n_w), ``ainf`` (n_x, n_lev)
    or None (fitted), by :func:`fit_station`; ``poles`` (n_x, P) and ``used`` (n_x, n_lev, n_w):
    a refit on the kernels and samples of another resolved fit (the memory states carry over)."""
    t0 = time.perf_counter()
    w = np.asarray(db.omega, dtype=float)
    n_x, n_lev, _ = a.shape
    base = resolved_basis(float(w[-1]))
    found = [fit_station(w, a[i], b[i], base, None if ainf is None else ainf[i],
                         None if poles is None else poles[i], None if used is None else used[i])
             for i in range(n_x)]
    P = max(f[0].size for f in found)
    out = np.full((n_x, P), -1.0 + 1j)              # padding: weight 0
    W = np.zeros((n_x, n_lev, P))
    for i, (p, wi, _, _) in enumerate(found):
        out[i, :p.size] = p
        W[i, :, :p.size] = wi
    return RadiationFit(out, W, np.array([f[2] for f in found]), np.asarray(levels, float), w,
                        np.array([f[3] for f in found]), time.perf_counter() - t0,
                        "fit" if ainf is None else "database")
