"""Fast vectorised Q(z) = e^z E1(z) and P(z) = Q(z) + ln z for the free-surface Green function.

Both are needed millions of times for complex z in the closed second quadrant (Re z ≤ 0,
Im z ≥ 0, |z| ≲ 150). ``scipy.special.exp1`` costs ~1.3 µs per complex element; here each
region is a fixed number of whole-array numpy operations (no per-element Python loop), about
15–30× faster on arrays of 1e5 elements (``benchmarks/bench_expint.py``) and accurate to ~5e-15
relative against mpmath (``tests/test_expint.py``). Only numpy is used.

Public functions: ``exp_e1(z)`` → Q, ``exp_e1_plus_log(z)`` → P, ``exp_e1_and_plus_log(z)`` →
(Q, P) sharing the table look-up. Any array_like in, complex128 of the same shape out.

Method
------
Let m = max(|Re z|, |Im z|).

* ``m < 2^-7`` (|z| < 0.011) — power series. H(z) = E1(z) + ln z = −γ − Σ_{n≥1} (−z)^n/(n·n!)
  and e^z − 1 (8 terms each), then Q = e^z (H − ln z) and P = H + (e^z − 1)(H − ln z): P has no
  cancellation near 0 and P(0) = −γ exactly; Q(0) = inf + 0j (as ``scipy.special.exp1(0)``).

* ``2^-7 ≤ m < 256`` — Taylor tables. The plane is cut into levels 2^(e−1) ≤ m < 2^e,
  e = −6 … 8; level e carries a Cartesian grid of spacing 2^e/ND over [−2^e, 2^e] × [0, 2^e].
  The level is the binary exponent of m (``np.frexp``), the nearest node z₀ follows by rounding,
  and Q(z₀ + h) = Σ_{k<K} c_k h^k is summed by Horner with coefficients gathered from the table.
  Because the spacing scales with the level, |h|/|z₀| ≤ √2/(ND − 1) ≈ 0.036 everywhere, and the
  Taylor series of Q about z₀ converges for |h| < |z₀| (the only singularity is the logarithmic
  branch point z = 0), so K = 10 terms give ~1e-15. P has its own table (P' = Q, so its
  coefficients are d₀ = Q(z₀) + ln z₀, d_k = c_{k−1}/k): neither function needs a complex ``log``
  or ``exp`` here. Nodes on or near the negative real axis carry the Taylor series of the
  continuation from Im z > 0, which is exactly the required branch for Im z ≥ 0, so the cut
  needs no special treatment. Tables: 2 × 8 MB.

* ``m ≥ 256`` — asymptotic series Q ~ Σ_{n<11} (−1)^n n!/z^{n+1} (error < 1e-18 there; the
  exponentially small Stokes term is below e^{−256}); P = Q + ln z.

* Im z < 0 (outside the BEM domain) is served by Q(z̄) = conj Q(z): the principal branch, as
  scipy. **An imaginary part of −0.0 counts as +0.0**: on the negative real axis the value is
  always the limit from Im z → +0 (E1(−x + i0) = −Ei(x) − iπ, ln(−x + i0) = ln x + iπ), whatever
  the sign of the zero (scipy and numpy would take the lower branch for −0.0). Re z > 0 is covered
  by the same tables (accurate, but not part of the BEM domain).

Arrays are processed in chunks of 8192 elements so that the temporaries stay in cache. The fixed
cost per call is ~50–100 µs (≈ 40 numpy calls), so for arrays of fewer than ~100 elements scipy
is as fast; batch the calls.

Table construction (once, at the first call, ~0.2 s): the node values Q(z₀) are computed in
extended precision (``np.clongdouble``) by the continued fraction
Q = 1/(z+1− 1/(z+3− 4/(z+5− 9/(z+7− …)))) evaluated backward at doubling depths until two
successive depths agree, or — near the negative real axis, where the fraction converges slowly —
by the power series above, which has no cancellation when |z| + Re z is small. The Taylor
coefficients follow from Q' = Q − 1/z: c_k = (c_{k−1} + (−1/z₀)^k)/k. This forward recurrence only
excites the e^{z−z₀} mode, so an error δ in Q(z₀) appears as δ·e^{Re h} in the result; extended
precision keeps that far below double rounding even for the largest steps (|h| ≤ 4.5 on level 8).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["exp_e1", "exp_e1_plus_log", "exp_e1_and_plus_log", "EULER_GAMMA"]

EULER_GAMMA = 0.57721566490153286060651209008240243
_EG_LD = np.longdouble("0.57721566490153286060651209008240243104215933593992")

# --- table layout --------------------------------------------------------------------------
_ND = 40                      # nodes per unit length of the scaled level box
_K = 10                       # Taylor terms per node
_E_MIN, _E_MAX = -6, 8        # levels e: 2^(e-1) <= m < 2^e
_NLEV = _E_MAX - _E_MIN + 1
_NX = 2 * _ND + 1             # nodes along Re, scaled box [-1, 1]
_NY = _ND + 1                 # nodes along Im, scaled box [0, 1]
_NXY = _NX * _NY
_M_SMALL = 2.0 ** (_E_MIN - 1)  # m below: power series (|z| < 0.011)
_M_BIG = 2.0 ** _E_MAX          # m at or above (and NaN): asymptotic series (|z| >= 256)


def _n_terms(r, weight):
    """Smallest N with r^N·weight(N) < 1e-18 (series tail bound for |z| <= r)."""
    n = 1
    while r ** n * weight(n) >= 1e-18:
        n += 1
    return n


# --- power series near 0 -------------------------------------------------------------------
_R_SER = math.sqrt(2.0) * _M_SMALL
_N_SER = max(_n_terms(_R_SER, lambda n: 1.0 / (n * math.factorial(n))),
             _n_terms(_R_SER, lambda n: 1.0 / math.factorial(n)))
_A_SER = [1.0 / (n * math.factorial(n)) for n in range(1, _N_SER + 1)]   # H series
_B_SER = [1.0 / math.factorial(n) for n in range(1, _N_SER + 1)]         # e^z - 1 series

# --- asymptotic series ---------------------------------------------------------------------
_N_ASY = _n_terms(1.0 / _M_BIG, lambda n: float(math.factorial(n)))     # 10 for |z| >= 256
_F_ASY = [float(math.factorial(n)) for n in range(_N_ASY)]

_TABLES = None                # (Z0, CQ, CP), built on first use


# ===========================================================================================
# table construction (one-off, extended precision)
# ===========================================================================================
def _cf_backward(z, depth):
    """Even continued fraction of Q(z) = e^z E1(z), evaluated backward from ``depth``."""
    f = z + (2 * depth + 1)
    for k in range(depth - 1, -1, -1):
        f = z + (2 * k + 1) - (k + 1) ** 2 / f
    return 1 / f


def _series_q_reference(z):
    """Q(z) by the power series of E1 + ln z with enough terms for |z| (used where |z| + Re z is small)."""
    r = float(np.max(np.abs(z)))
    n_terms = int(math.ceil(r + 12.0 * math.sqrt(r) + 30))
    u = -z
    term = np.ones_like(z)                    # u^n / n!
    s = np.zeros_like(z)                      # Σ u^n / (n n!)
    for n in range(1, n_terms + 1):
        term = term * u / n
        s = s + term / n
    h = -_EG_LD - s
    return np.exp(z) * (h - np.log(z))


def _node_values(z0):
    """Q at the table nodes (complex long double), to a few units of long-double rounding.

    Power series where |z| + Re z <= 4 (cancellation at most e^4 ~ 55 long-double ulps, i.e. ~1e-17),
    elsewhere the continued fraction at doubling depths until two successive depths agree to 1e-15
    (the truncation error then is many orders smaller still).
    """
    q = np.empty_like(z0)
    by_series = (np.abs(z0) + z0.real) <= 4.0
    if by_series.any():
        q[by_series] = _series_q_reference(z0[by_series])
    todo = np.flatnonzero(~by_series)
    depth = 16
    prev = _cf_backward(z0[todo], depth)
    while todo.size:
        depth *= 2
        if depth > 8192:  # pragma: no cover - cannot happen for this grid
            raise RuntimeError("expint: continued fraction did not converge at %d nodes" % todo.size)
        cur = _cf_backward(z0[todo], depth)
        ok = np.abs(cur - prev) <= 1e-15 * np.abs(cur)
        q[todo[ok]] = cur[ok]
        todo = todo[~ok]
        prev = cur[~ok]
    return q


def _build_tables():
    xs = -1.0 + np.arange(_NX) / _ND
    ys = np.arange(_NY) / _ND
    xx, yy = np.meshgrid(xs, ys, indexing="ij")
    # nodes that a point with m >= 1/2 (scaled) can round to
    used = (np.maximum(np.abs(xx), yy) >= 0.5 - 1.01 / _ND).ravel()
    z0 = np.zeros((_NLEV, _NXY), dtype=complex)
    cq = np.zeros((_K, _NLEV, _NXY), dtype=complex)
    cp = np.zeros((_K, _NLEV, _NXY), dtype=complex)
    xr = xx.ravel()[used]
    yr = yy.ravel()[used]
    for lev in range(_NLEV):
        e = _E_MIN + lev
        zl = np.ldexp(xr, e) + 1j * np.ldexp(yr, e)     # exact; Im = +0.0 on the real axis
        z0[lev, used] = zl
        zld = zl.astype(np.clongdouble)
        c = _node_values(zld)
        t = -1 / zld
        tk = np.ones_like(t)
        coef = [c]
        for k in range(1, _K):
            tk = tk * t
            c = (c + tk) / k
            coef.append(c)
        for k in range(_K):
            cq[k, lev, used] = coef[k]
        cp[0, lev, used] = coef[0] + np.log(zld)         # ln(-x + i0) = ln x + iπ
        for k in range(1, _K):
            cp[k, lev, used] = coef[k - 1] / k
    # Horner order: highest coefficient first; one contiguous 1-d array per order
    cq = [np.ascontiguousarray(r) for r in cq.reshape(_K, -1)[::-1]]
    cp = [np.ascontiguousarray(r) for r in cp.reshape(_K, -1)[::-1]]
    return z0.ravel(), cq, cp


def _tables():
    global _TABLES
    if _TABLES is None:
        _TABLES = _build_tables()
    return _TABLES


# ===========================================================================================
# evaluation kernels (w in the closed upper half-plane, 1-d contiguous complex128)
# ===========================================================================================
def _table_nodes(w, m=None):
    """Node index and offset h = w − z₀ for _M_SMALL ≤ max(|Re w|, Im w) < _M_BIG (m: that
    maximum when the caller has it)."""
    z0 = _tables()[0]
    x = w.real
    y = w.imag
    if m is None:
        m = np.abs(x)
        np.maximum(m, y, out=m)
    ex = np.frexp(m)[1]                       # m = f·2^ex, 1/2 <= f < 1  ->  level ex
    s = np.ldexp(float(_ND), -ex)             # ND / 2^ex
    i = x * s
    i += _ND + 0.5                            # (X + 1)·ND + 1/2 >= 0, so truncation rounds
    j = y * s
    j += 0.5 - _E_MIN * _NXY                  # level offset folded in: exact integer shift
    node = ex.astype(np.intp)
    node *= _NXY
    ii = i.astype(np.intp)
    ii *= _NY
    node += ii
    node += j.astype(np.intp)
    h = z0.take(node, mode="clip")
    np.subtract(w, h, out=h)
    return node, h


def _horner_table(rows, node, h, out=None):
    """Σ_k c_k h^k with c_k gathered from the table rows (highest order first)."""
    acc = rows[0].take(node, out=out, mode="clip")   # mode="clip": unbuffered, no bounds errors
    tmp = np.empty_like(acc)
    for row in rows[1:]:
        acc *= h
        row.take(node, out=tmp, mode="clip")
        acc += tmp
    return acc


def _log(w):
    """Principal ln w (Im w >= 0) from real SIMD ufuncs: ~8 ns/element against ~50 for np.log."""
    out = np.empty_like(w)
    out.real = np.log(np.abs(w))
    out.imag = np.arctan2(w.imag, w.real)    # = π on the negative real axis with Im = +0.0
    return out


def _series(w, want_q, want_p):
    """Power series for |w| < √2·_M_SMALL."""
    u = -w
    acc = np.full_like(w, _A_SER[-1])
    for a in _A_SER[-2::-1]:
        acc *= u
        acc += a
    acc *= u
    hh = -EULER_GAMMA - acc                   # H = E1 + ln w
    em1 = np.full_like(w, _B_SER[-1])
    for b in _B_SER[-2::-1]:
        em1 *= w
        em1 += b
    em1 *= w                                  # e^w − 1
    zero = w == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        e1 = hh - _log(w)                     # E1(w)
        corr = em1 * e1                       # (e^w − 1) E1
    q = p = None
    if want_q:
        q = e1 + corr
        q[zero] = complex(np.inf, 0.0)
    if want_p:
        p = hh + corr
        p[zero] = -EULER_GAMMA
    return q, p


def _asymptotic(w, want_q, want_p):
    """Asymptotic series for |w| >= _M_BIG (and NaN/inf passthrough)."""
    with np.errstate(all="ignore"):
        t = -1 / w
        acc = np.full_like(w, _F_ASY[-1])
        for f in _F_ASY[-2::-1]:
            acc *= t
            acc += f
        acc *= t
        q = np.negative(acc, out=acc)         # Q = (1/w) Σ n! (−1/w)^n
        p = q + _log(w) if want_p else None
    return (q if want_q else None), p


_CHUNK = 8192                 # elements per pass: keeps the temporaries in cache (~2× faster)


def _scatter(outs, sel, vals):
    for o, v in zip(outs, (v for v in vals if v is not None)):
        o[sel] = v


def _evaluate_chunk(w, outs, coefs, want_q, want_p):
    """Fill ``outs`` (views, one per wanted function) for the 1-d chunk ``w``."""
    n = w.size
    flip = None
    if np.signbit(w.imag).any():              # Im < 0 or Im = −0.0: map to the upper half-plane
        flip = w.imag < 0
        wu = np.empty_like(w)
        wu.real = w.real
        wu.imag = np.abs(w.imag)
        w = wu
    m = np.abs(w.real)
    np.maximum(m, w.imag, out=m)              # m = max(|Re w|, Im w)
    if n and m.min() >= _M_SMALL and m.max() < _M_BIG:     # NaN -> False
        n_mid = n
    else:
        mid = m >= _M_SMALL
        mid &= m < _M_BIG                     # NaN -> False
        n_mid = int(np.count_nonzero(mid))
    small = None
    if n_mid == n:                            # usual case: everything from the tables
        node, h = _table_nodes(w, m)
        for o, c in zip(outs, coefs):
            _horner_table(c, node, h, out=o)
    elif n_mid == 0 and (small := m < _M_SMALL).all():   # everything tiny (very low frequency)
        for o, v in zip(outs, (v for v in _series(w, want_q, want_p) if v is not None)):
            o[...] = v
    else:
        if 2 * n_mid >= n:                    # mostly table: evaluate all, overwrite the rest
            with np.errstate(all="ignore"):   # garbage (clipped nodes, inf/NaN) is overwritten
                node, h = _table_nodes(w, m)
                for o, c in zip(outs, coefs):
                    _horner_table(c, node, h, out=o)
        else:
            idx = np.flatnonzero(mid)
            if idx.size:
                node, h = _table_nodes(w[idx])
                for o, c in zip(outs, coefs):
                    o[idx] = _horner_table(c, node, h)
        rest = np.flatnonzero(~mid)
        small = m[rest] < _M_SMALL
        for sel, kernel in ((rest[small], _series), (rest[~small], _asymptotic)):
            if sel.size:
                _scatter(outs, sel, kernel(w[sel], want_q, want_p))
    if flip is not None and flip.any():
        for o in outs:
            o[flip] = np.conj(o[flip])


def _evaluate(z, want_q, want_p):
    z = np.asarray(z, dtype=np.complex128)
    shape = z.shape
    w = z.ravel()                             # a view when z is contiguous (never written to)
    n = w.size
    cq, cp = _tables()[1:]
    coefs = ([cq] if want_q else []) + ([cp] if want_p else [])
    outs = [np.empty(n, dtype=np.complex128) for _ in coefs]
    if n >= 2 * _CHUNK and not np.signbit(w.imag).any():
        _evaluate_large(w, outs, coefs, want_q, want_p)
    else:
        for a in range(0, n, _CHUNK):
            b = min(a + _CHUNK, n)
            _evaluate_chunk(w[a:b], [o[a:b] for o in outs], coefs, want_q, want_p)
    return [o.reshape(shape) if shape else o[0] for o in outs]


def _evaluate_large(w, outs, coefs, want_q, want_p):
    """`_evaluate_chunk` for a long array in the closed upper half-plane (no −0.0), the same
    values element by element: the range of max(|Re w|, Im w) decided once for the whole array,
    the tables applied chunk by chunk to every element, then the few elements outside the
    tables' range (power series near 0, asymptotic series, NaN) overwritten in one call each,
    instead of a mixed-chunk dispatch per chunk. Arrays mostly outside the tables' range go
    chunk by chunk as before."""
    n = w.size
    m = np.abs(w.real)
    np.maximum(m, w.imag, out=m)              # m = max(|Re w|, Im w)
    inside = bool(m.min() >= _M_SMALL) and bool(m.max() < _M_BIG)   # NaN -> False
    rest = None
    if not inside:
        mid = m >= _M_SMALL
        mid &= m < _M_BIG                     # NaN -> False
        rest = np.flatnonzero(~mid)
        if 2 * rest.size > n:                 # mostly outside the tables: chunk by chunk
            for a in range(0, n, _CHUNK):
                b = min(a + _CHUNK, n)
                _evaluate_chunk(w[a:b], [o[a:b] for o in outs], coefs, want_q, want_p)
            return
    with np.errstate(all="ignore"):           # outside the range: garbage, overwritten below
        for a in range(0, n, _CHUNK):
            b = min(a + _CHUNK, n)
            node, h = _table_nodes(w[a:b], m[a:b])
            for o, c in zip(outs, coefs):
                _horner_table(c, node, h, out=o[a:b])
    if rest is not None and rest.size:
        small = m[rest] < _M_SMALL
        for sel, kernel in ((rest[small], _series), (rest[~small], _asymptotic)):
            if sel.size:
                _scatter(outs, sel, kernel(w[sel], want_q, want_p))


# ===========================================================================================
# public API
# ===========================================================================================
def exp_e1(z):
    """Q(z) = e^z E1(z), vectorised.

    Domain of use: the closed second quadrant Re z ≤ 0, Im z ≥ 0 (any |z|). On the negative real
    axis (Im z = +0.0 or −0.0) the value is the limit from Im z → +0,
    Q(−x) = −e^{−x} Ei(x) − iπ e^{−x}, as ``np.exp(z) * scipy.special.exp1(z)`` gives for Im z = +0.0.
    Elsewhere in the plane the principal branch is returned (Im z < 0 through Q(z̄) = conj Q(z)).
    Q(0) = inf + 0j; NaN in, NaN out. Relative error against mpmath ≲ 5e-15.

    Parameters
    ----------
    z : array_like, complex or real

    Returns
    -------
    complex128 ndarray of the shape of ``z`` (a numpy complex128 scalar for scalar input).
    """
    return _evaluate(z, True, False)[0]


def exp_e1_plus_log(z):
    """P(z) = e^z E1(z) + ln z, vectorised; finite at z = 0, where P(0) = −γ exactly.

    Same domain and branch conventions as :func:`exp_e1`, with ln(−x + i0) = ln x + iπ. Near
    z = 0, P = −γ + z(1 − γ − ln z) + O(z² ln z) is computed without cancellation. Error against
    mpmath ≲ 5e-15 relative (or 3e-16 absolute where |P| < 1).
    """
    return _evaluate(z, False, True)[0]


def exp_e1_and_plus_log(z):
    """(Q(z), P(z)) in one call, sharing the table look-up: :func:`exp_e1`, :func:`exp_e1_plus_log`."""
    q, p = _evaluate(z, True, True)
    return q, p
