"""Two-dimensional deep-water free-surface Green function and its integrals over straight panels.

Coordinates (y, z), z up, mean free surface z = 0, time dependence e^{-iωt}, K = ω²/g.
For a source at (ξ, η) below the free surface (η ≤ 0) and a field point (y, z) (z ≤ 0)

    G = ln r − ln r₁ − 2 PV∫₀^∞ e^{k(z+η)} cos k(y−ξ) / (k − K) dk − 2πi e^{K(z+η)} cos K(y−ξ)

with r the distance to the source and r₁ the distance to its image above the free surface
(Wehausen & Laitone 1960, §13). G satisfies ∂G/∂z = K G on z = 0 and behaves as
−2πi e^{Kz} e^{iK|y|} far away: outgoing waves for e^{-iωt}. With w = (z+η) + i|y−ξ| the
principal-value integral is Re[e^{Kw}(E1(Kw) + iπ)], so that

    G = ln r − ln r₁ − 2 Re Q(Kw) − 2πi e^{Kw},        Q(z) = e^{z} E1(z).        (G1)

Because dQ/dw = K Q − 1/w, the field-point gradient of the wave part needs Q alone:

    ∂G/∂z = ∂(ln r + ln r₁)/∂z − 2K Re Q − 2πiK e^{Kw}                               (G2)
    ∂G/∂y = ∂(ln r + ln r₁)/∂y + 2K sgn(y−ξ) [Im Q + π e^{Kw}]                       (G3)

and the integrals of Q and e^{Kw} along a straight panel are closed-form, w being linear in the
arc length s wherever y − ξ keeps its sign: ∫Q ds = [P(Kw)] / (K dw/ds) with
P(z) = Q(z) + ln z, and ∫e^{Kw} ds = [e^{Kw}] / (K dw/ds). The Rankine parts ln r and ln r₁ are
integrated analytically too, so every panel integral is exact for constant source strength.
"""
from __future__ import annotations

import numpy as np
from .expint import exp_e1, exp_e1_plus_log   # Q(z) = e^z E1(z) and P(z) = Q(z) + ln z

# ---------------------------------------------------------------------------------------------
# point values (tests, far field)
# ---------------------------------------------------------------------------------------------
def green_function(y, z, xi, eta, K):
    """G(y, z; ξ, η) of eq. (G1), broadcast over all arguments."""
    y, z, xi, eta = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (y, z, xi, eta)))
    Y = y - xi
    r = np.hypot(Y, z - eta)
    r1 = np.hypot(Y, z + eta)
    w = (z + eta) + 1j * np.abs(Y)
    return np.log(r) - np.log(r1) - 2 * exp_e1(K * w).real - 2j * np.pi * np.exp(K * w)


# ---------------------------------------------------------------------------------------------
# Rankine panel integrals (frequency independent)
# ---------------------------------------------------------------------------------------------
def log_panel_integrals(fy, fz, ay, az, by, bz):
    """∫ ln|x − ξ(s)| ds over the straight panel a→b, and its gradient with respect to x.

    Field points (fy, fz) and panel ends broadcast together. Returns (I, dI/dy, dI/dz). For a field
    point on the panel itself, the normal part of the gradient is its principal value, 0.
    """
    dy, dz = by - ay, bz - az
    L = np.hypot(dy, dz)
    ty, tz = dy / L, dz / L
    ry, rz = fy - ay, fz - az
    u = ry * ty + rz * tz          # along the panel from a
    v = ry * tz - rz * ty          # across the panel (normal n̂ = (tz, −ty))
    ra = np.hypot(u, v)
    rb = np.hypot(u - L, v)
    on_panel = (np.abs(v) <= 1e-12 * (L + np.abs(fy) + np.abs(fz))) & (u > 0) & (u < L)
    theta = np.where(on_panel, 0.0, np.arctan2(v * L, u * (u - L) + v * v))
    with np.errstate(divide="ignore", invalid="ignore"):
        la = np.where(ra > 0, np.log(np.where(ra > 0, ra, 1.0)), 0.0)
        lb = np.where(rb > 0, np.log(np.where(rb > 0, rb, 1.0)), 0.0)
    integral = u * la - (u - L) * lb - L + v * theta
    dlog = la - lb                  # d/du
    grad_y = dlog * ty + theta * tz
    grad_z = dlog * tz - theta * ty
    return integral, grad_y, grad_z


# ---------------------------------------------------------------------------------------------
# wave-part panel integrals (frequency dependent)
# ---------------------------------------------------------------------------------------------
def _exp_separable(K, fy, fz, node_y, node_z):
    """e^{Kw} (F, M, Nn), w = (z + η) + i|y − ξ|, as e^{K(z+iy)} e^{K(η−iξ)}, conjugated where
    y < ξ: one complex product per element instead of a complex exp (2 exps of (F, M) and
    (F, Nn)). The phase is rounded as K·y and K·ξ separately (ε·K·(|y| + |ξ|) instead of
    ε·K·|y − ξ|), a round-off-level change (docs/database.md, "Conditioning").
    K: (F, 1, 1); fy, fz: (M, 1)."""
    a = np.exp(K * (fz + 1j * fy))                                  # (F, M, 1)
    b = np.exp(K * (node_z[None, :] - 1j * node_y[None, :]))        # (F, 1, Nn)
    e = a * b
    e.imag *= np.where(fy >= node_y[None, :], 1.0, -1.0)            # e^{iK|y−ξ|}
    return e


def _wave_set(K, fy, fz, node_y, node_z, ia, ib):
    """K·∫Q ds and K·∫e^{Kw} ds (dQ, dE, shape (F, M, N)) of one set of panels (eqs. G1-G3), the
    sign of y − ξ per field point and panel (0 where a panel is split at y = ξ) and, for the
    split entries (i_f, j_p), the y-parts of their two pieces (∂/∂y needs the sign per piece).
    K: (F, 1, 1); fy, fz: (M, 1)."""
    ay, az, by, bz = node_y[ia], node_z[ia], node_y[ib], node_z[ib]
    L = np.hypot(by - ay, bz - az)
    ty, tz = (by - ay) / L, (bz - az) / L

    w_nodes = (fz + node_z[None, :]) + 1j * np.abs(fy - node_y[None, :])     # (M, Nn)
    Kw = K * w_nodes
    P_nodes = exp_e1_plus_log(Kw)
    E_nodes = _exp_separable(K, fy, fz, node_y, node_z)
    # panels joining consecutive nodes (as panel_section makes them): differences chain by chain
    chain = ib.size > 0 and np.array_equal(ib, ia + 1)

    def pieces(P0, P1, E0, E1_, sgn, tyy, tzz):
        """K·∫Q ds and K·∫e^{Kw} ds over a piece where y − ξ has the sign sgn."""
        inv = 1.0 / (tzz - 1j * sgn * tyy)        # ds/dw; never 0 for a panel of finite length
        return (P1 - P0) * inv, (E1_ - E0) * inv

    ya, yb = fy - ay[None, :], fy - by[None, :]          # y − ξ at both ends, (M, N)
    split = ya * yb < 0
    # sign of y − ξ on the panel (split panels are redone below; 1 there avoids a 0/0)
    sgn = np.where(split, 1.0, np.sign(fy - 0.5 * (ay + by)[None, :]))
    inv = 1.0 / (tz[None, :] - 1j * sgn * ty[None, :])
    if chain:
        dQ = np.empty(K.shape[:1] + ya.shape, dtype=complex)
        dE = np.empty_like(dQ)
        starts = np.flatnonzero(np.diff(ia, prepend=ia[0] - 2) != 1)
        for j0, j1 in zip(starts, np.append(starts[1:], ia.size)):
            a, b = ia[j0], ia[j1 - 1] + 1
            np.subtract(P_nodes[:, :, a + 1:b + 1], P_nodes[:, :, a:b], out=dQ[:, :, j0:j1])
            np.subtract(E_nodes[:, :, a + 1:b + 1], E_nodes[:, :, a:b], out=dE[:, :, j0:j1])
    else:
        dQ = P_nodes[:, :, ib] - P_nodes[:, :, ia]
        dE = E_nodes[:, :, ib] - E_nodes[:, :, ia]
    dQ *= inv
    dE *= inv
    i_f, j_p = np.nonzero(split)
    y_part = None
    if i_f.size:
        # where y − ξ changes sign on the panel: a→m and m→b with m on y = ξ (w real there)
        tau = ya[i_f, j_p] / (ya[i_f, j_p] - yb[i_f, j_p])
        mz = az[j_p] + tau * (bz[j_p] - az[j_p])
        w_m = (fz[i_f, 0] + mz).astype(complex)
        Km = K[:, :, 0]
        Pm, Em = exp_e1_plus_log(Km * w_m[None, :]), np.exp(Km * w_m[None, :])
        Pa, Pb = P_nodes[:, i_f, ia[j_p]], P_nodes[:, i_f, ib[j_p]]
        Ea, Eb = E_nodes[:, i_f, ia[j_p]], E_nodes[:, i_f, ib[j_p]]
        s_a = np.sign(ya[i_f, j_p])
        q1, e1 = pieces(Pa, Pm, Ea, Em, s_a, ty[j_p], tz[j_p])
        q2, e2 = pieces(Pm, Pb, Em, Eb, -s_a, ty[j_p], tz[j_p])
        dQ[:, i_f, j_p] = q1 + q2
        dE[:, i_f, j_p] = e1 + e2
        y_part = (s_a * (q1.imag + np.pi * e1) - s_a * (q2.imag + np.pi * e2))
        sgn[i_f, j_p] = 0.0
    return dQ, dE, sgn, (i_f, j_p, y_part)


def wave_panel_integrals(K, fy, fz, node_y, node_z, ia, ib, with_gradient=True):
    """Frequency-dependent panel integrals of G for every field point and panel.

    Field points (fy, fz) have shape (M,); panels j run from node ia[j] to node ib[j] of the node
    arrays (node_y, node_z), so that the special functions are evaluated once per field point and
    node. Returns (I_w, J_y, J_z), each of shape (F, M, N) for K of shape (F,), with
    I_w = ∫(G − ln r + ln r₁) ds = ∫(−2 Re Q − 2πi e^{Kw}) ds and (J_y, J_z) =
    ∇∫(G − ln r − ln r₁) ds (eqs. G2, G3); the Rankine remainders come from
    `log_panel_integrals`. The gradient is None when with_gradient is False. A panel is split
    where y − ξ(s) changes sign, so that w(s) is linear on each part.
    """
    K = np.asarray(K, dtype=float)[:, None, None]
    fy = np.asarray(fy, dtype=float)[:, None]
    fz = np.asarray(fz, dtype=float)[:, None]
    dQ, dE, sgn, (i_f, j_p, y_part) = _wave_set(K, fy, fz, node_y, node_z, ia, ib)
    J_z = -2.0 * dQ.real - 2j * np.pi * dE
    I_w = J_z / K
    if not with_gradient:
        return I_w, None, None
    J_y = 2.0 * sgn * (dQ.imag + np.pi * dE)
    if i_f.size:
        J_y[:, i_f, j_p] = 2.0 * y_part
    return I_w, J_y, J_z


def add_wave_influence(pot, dn, K, fy, fz, ny, nz, sources):
    """Add the wave parts of `wave_panel_integrals` of several sets of panels (a section and its
    mirror image), set after set, to the potential matrix pot (F, M, N) and, for the first
    Nb = dn.shape[1] field points (the body rows, normals (ny, nz)), to the normal-derivative
    matrix dn (F, Nb, N), in place: pot += I_w, dn += ny J_y + nz J_z (eqs. G1-G3), the same
    operations in the same order as summing `wave_panel_integrals` set by set, so the sums are
    identical to the last bit.  sources: a sequence of (node_y, node_z, ia, ib)."""
    K = np.asarray(K, dtype=float)[:, None, None]
    fy = np.asarray(fy, dtype=float)[:, None]
    fz = np.asarray(fz, dtype=float)[:, None]
    nb = dn.shape[1]
    ny = np.asarray(ny, dtype=float)[None, :nb, None]
    nz = np.asarray(nz, dtype=float)[None, :nb, None]
    # 1/K as a real factor on the (real, imaginary) pairs: what numpy's complex division by the
    # real K (as K + 0i) computes, (a + 0·b)/K ... = a·(1/K), without its complex-division loop
    inv_K = (1.0 / K)[..., None]
    for node_y, node_z, ia, ib in sources:
        dQ, dE, sgn, (i_f, j_p, y_part) = _wave_set(K, fy, fz, node_y, node_z, ia, ib)
        j_y = dE[:, :nb] * np.pi                                             # eq. (G3)
        j_y += dQ.imag[:, :nb]
        # 2 sgn ny in one factor: the factor 2 sgn (±2 or 0) is exact, so (x·2sgn)·ny = x·(2sgn·ny)
        j_y *= (2.0 * sgn[:nb]) * ny[0]
        if i_f.size:
            body = i_f < nb
            j_y[:, i_f[body], j_p[body]] = (2.0 * y_part[:, body]) * ny[0, i_f[body], 0]
        dE *= -2j * np.pi                                                    # eq. (G2): J_z
        dE.real -= 2.0 * dQ.real        # = dE + (−2 Re dQ): the imaginary part gains + 0 there
        del dQ
        dn += j_y
        del j_y
        dn += nz * dE[:, :nb]
        dE.view(float).reshape(dE.shape + (2,))[...] *= inv_K                # I_w = J_z / K
        pot += dE
