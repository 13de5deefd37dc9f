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
def _exp_factors(K, fy, fz, node_y, node_z):
    """The factors of e^{Kw} = e^{K(z+iy)} e^{K(η−iξ)} (conjugated where y < ξ): a (F, M, 1) of
    the field points and b (F, 1, Nn) of the nodes. The phase is rounded as K·y and K·ξ
    separately (ε·K·(|y| + |ξ|) instead of ε·K·|y − ξ|), a round-off-level change
    (docs/database.md, "Conditioning"). K: (F, 1, 1); fy, fz: (M, 1)."""
    a = np.exp(K * (fz + 1j * fy))                                  # (F, M, 1)
    b = np.exp(K * (node_z[None, :] - 1j * node_y[None, :]))        # (F, 1, Nn)
    return a, b


def _exp_separable(K, fy, fz, node_y, node_z):
    """e^{Kw} (F, M, Nn), w = (z + η) + i|y − ξ|, from `_exp_factors`: one complex product per
    element instead of a complex exp. K: (F, 1, 1); fy, fz: (M, 1)."""
    a, b = _exp_factors(K, fy, fz, node_y, node_z)
    e = a * b
    e.imag *= np.where(fy >= node_y[None, :], 1.0, -1.0)            # e^{iK|y−ξ|}
    return e


class _SetGeometry:
    """One set of panels seen from the field points: the panel directions, the sign of y − ξ per
    field point and panel, ds/dw on each, and the entries (i_f, j_p) whose panel is split at
    y = ξ (w(s) is linear on each piece only). K: (F, 1, 1); fy, fz: (M, 1)."""

    def __init__(self, fy, fz, node_y, node_z, ia, ib):
        ay, az, by, bz = node_y[ia], node_z[ia], node_y[ib], node_z[ib]
        L = np.hypot(by - ay, bz - az)
        self.ty, self.tz = (by - ay) / L, (bz - az) / L
        self.az, self.bz = az, bz
        self.ia, self.ib = ia, ib
        self.ya, self.yb = fy - ay[None, :], fy - by[None, :]   # y − ξ at both ends, (M, N)
        split = self.ya * self.yb < 0
        # sign of y − ξ on the panel (split panels are redone; 1 there avoids a 0/0)
        self.sgn = np.where(split, 1.0, np.sign(fy - 0.5 * (ay + by)[None, :]))
        self.inv = 1.0 / (self.tz[None, :] - 1j * self.sgn * self.ty[None, :])   # ds/dw
        self.i_f, self.j_p = np.nonzero(split)

    def split_pieces(self, K, fz, P_nodes, E_nodes):
        """K·∫Q ds and K·∫e^{Kw} ds (F, S) over the pieces a→m and m→b of the split entries,
        m on y = ξ (w real there), and the sign s_a of y − ξ on the first piece. E_nodes: e^{Kw}
        (F, M, Nn), or a function (i_f, nodes) -> e^{Kw} (F, S) at those entries."""
        i_f, j_p = self.i_f, self.j_p
        ia, ib, ty, tz = self.ia, self.ib, self.ty[j_p], self.tz[j_p]
        tau = self.ya[i_f, j_p] / (self.ya[i_f, j_p] - self.yb[i_f, j_p])
        mz = self.az[j_p] + tau * (self.bz[j_p] - self.az[j_p])
        w_m = (fz[i_f, 0] + mz).astype(complex)
        Km = K[:, :, 0]
        Pm, Em = exp_e1_plus_log(Km * w_m[None, :]), np.exp(Km * w_m[None, :])
        Pa, Pb = P_nodes[:, i_f, ia[j_p]], P_nodes[:, i_f, ib[j_p]]
        if callable(E_nodes):
            Ea, Eb = E_nodes(i_f, ia[j_p]), E_nodes(i_f, ib[j_p])
        else:
            Ea, Eb = E_nodes[:, i_f, ia[j_p]], E_nodes[:, i_f, ib[j_p]]
        s_a = np.sign(self.ya[i_f, j_p])

        def pieces(P0, P1, E0, E1_, sgn):
            """K·∫Q ds and K·∫e^{Kw} ds over a piece where y − ξ has the sign sgn."""
            inv = 1.0 / (tz - 1j * sgn * ty)        # ds/dw; never 0 for a panel of finite length
            return (P1 - P0) * inv, (E1_ - E0) * inv

        q1, e1 = pieces(Pa, Pm, Ea, Em, s_a)
        q2, e2 = pieces(Pm, Pb, Em, Eb, -s_a)
        # the pieces' sums, and ∂/∂y with the sign per piece (eq. G3)
        return q1 + q2, e1 + e2, s_a * (q1.imag + np.pi * e1) - s_a * (q2.imag + np.pi * e2)


def _node_values(K, fy, fz, node_y, node_z):
    """P(Kw) and e^{Kw} (F, M, Nn) for every field point and node, w = (z + η) + i|y − ξ|."""
    w_nodes = (fz + node_z[None, :]) + 1j * np.abs(fy - node_y[None, :])     # (M, Nn)
    return exp_e1_plus_log(K * w_nodes), _exp_separable(K, fy, fz, node_y, node_z)


def _chain(node_y, node_z, ia, ib):
    """The panels as one chain of nodes when each panel starts where the one before it ends
    (the body, lid and gap chains of panel_section meet at the waterline nodes, which are
    stored twice with the same coordinates): (node_y, node_z, ia, ib) with N + 1 nodes and panel
    j from node j to node j + 1; otherwise the arguments unchanged. The special functions then
    come once per field point and distinct node, in the layout of `_node_differences`."""
    if ia.size == 0 or np.array_equal(ib, np.arange(1, ia.size + 1)) and ia[0] == 0:
        return node_y, node_z, ia, ib
    if not (np.array_equal(node_y[ia[1:]], node_y[ib[:-1]])
            and np.array_equal(node_z[ia[1:]], node_z[ib[:-1]])):
        return node_y, node_z, ia, ib
    nodes = np.concatenate([ia[:1], ib])
    a = np.arange(ia.size)
    return node_y[nodes], node_z[nodes], a, a + 1


def _node_differences(X, ia, ib):
    """(D, cols) with D[..., cols[j]] = X[..., ib[j]] − X[..., ia[j]] for every panel j, D
    C-contiguous. Panels joining consecutive nodes (ib = ia + 1, as `_chain` makes them): one
    contiguous pass over the flattened X, D in X's layout, column ia[j] (the columns at chain
    ends hold differences across chains or rows, unused); otherwise gathered, cols = 0 … N−1."""
    if ib.size and np.array_equal(ib, ia + 1):
        D = np.empty_like(X)
        flat, dflat = X.reshape(-1), D.reshape(-1)
        np.subtract(flat[1:], flat[:-1], out=dflat[:-1])
        dflat[-1] = 0.0
        return D, ia
    return np.take(X, ib, axis=-1) - np.take(X, ia, axis=-1), np.arange(ia.size)


def _columns(X, cols):
    """X[..., cols] (a view when cols is a range)."""
    if cols.size and np.array_equal(cols, np.arange(cols[0], cols[0] + cols.size)):
        return X[..., cols[0]:cols[0] + cols.size]
    return np.take(X, cols, axis=-1)


def _wave_set(K, fy, fz, node_y, node_z, ia, ib):
    """K·∫Q ds and K·∫e^{Kw} ds (dQ, dE, shape (F, M, N)) of one set of panels (eqs. G1-G3), the
    sign of y − ξ per field point and panel (0 where a panel is split at y = ξ) and, for the
    split entries (i_f, j_p), the y-parts of their two pieces (∂/∂y needs the sign per piece).
    K: (F, 1, 1); fy, fz: (M, 1)."""
    node_y, node_z, ia, ib = _chain(node_y, node_z, ia, ib)
    geo = _SetGeometry(fy, fz, node_y, node_z, ia, ib)
    P_nodes, E_nodes = _node_values(K, fy, fz, node_y, node_z)
    dQ, cols = _node_differences(P_nodes, ia, ib)
    dE, _ = _node_differences(E_nodes, ia, ib)
    dQ = _columns(dQ, cols) * geo.inv
    dE = _columns(dE, cols) * geo.inv
    i_f, j_p = geo.i_f, geo.j_p
    sgn = geo.sgn
    y_part = None
    if i_f.size:
        q, e, y_part = geo.split_pieces(K, fz, P_nodes, E_nodes)
        dQ[:, i_f, j_p] = q
        dE[:, i_f, j_p] = e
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


def wave_influence(K, fy, fz, ny, nz, nb, sources):
    """The wave parts of `wave_panel_integrals` summed over several sets of panels (a section
    and its mirror image): (Σ I_w (F, M, N), Σ (ny J_y + nz J_z) (F, nb, N) on the first nb
    field points, the body rows with normals (ny, nz)) (eqs. G1-G3), possibly strided views.

    The same sums as `wave_panel_integrals` gives, regrouped (round-off level): with
    ΔP = P(Kw_b) − P(Kw_a), ΔE = e^{Kw_b} − e^{Kw_a} = a (b_b − b_a) (`_exp_factors`; conjugated
    where y < ξ on the panel) and ds/dw = 1/(t_z − i s t_y) per field point and panel
    (s = sgn(y − ξ)), J_z = Re(ΔP γ) + ΔE δ and ny J_y + nz J_z = Re(ΔP α) + ΔE β with the
    frequency-independent factors γ = −2 ds/dw, δ = −2πi ds/dw, α = −2 (nz + i s ny) ds/dw,
    β = 2π (s ny − i nz) ds/dw; the panels split at y = ξ are overwritten with their two pieces;
    I_w = J_z/K once for the sum over the sets. sources: a sequence of (node_y, node_z, ia, ib)."""
    K = np.asarray(K, dtype=float)[:, None, None]
    fy = np.asarray(fy, dtype=float)[:, None]
    fz = np.asarray(fz, dtype=float)[:, None]
    nyb = np.asarray(ny, dtype=float)[:nb, None]
    nzb = np.asarray(nz, dtype=float)[:nb, None]
    acc = []                        # [cols, Σ J_z, Σ (ny J_y + nz J_z)] per column layout
    for node_y, node_z, ia, ib in sources:
        node_y, node_z, ia, ib = _chain(node_y, node_z, ia, ib)
        geo = _SetGeometry(fy, fz, node_y, node_z, ia, ib)
        w_nodes = (fz + node_z[None, :]) + 1j * np.abs(fy - node_y[None, :])     # (M, Nn)
        P_nodes = exp_e1_plus_log(K * w_nodes)
        a, b = _exp_factors(K, fy, fz, node_y, node_z)
        split = geo.i_f.size > 0
        if split:
            def e_at(i_f, nodes):
                e = a[:, i_f, 0] * b[:, 0, nodes]
                e.imag *= np.where(fy[i_f, 0] >= node_y[nodes], 1.0, -1.0)
                return e
            q, e, y_part = geo.split_pieces(K, fz, P_nodes, e_at)
        dP, cols = _node_differences(P_nodes, ia, ib)
        del P_nodes
        width = dP.shape[-1]
        db, _ = _node_differences(b, ia, ib)                                   # (F, 1, width)
        dE = a * db                         # e^{Kw_b} − e^{Kw_a} where y > ξ on the panel

        def padded(x, fill=0.0):
            """(R, N) factors in the columns of dP (`fill` in the unused columns)."""
            out = np.full((x.shape[0], width), fill, dtype=x.dtype)
            out[:, cols] = x
            return out

        inv, s = geo.inv, geo.sgn
        dE.imag *= padded(np.where(s < 0, -1.0, 1.0), 1.0)                  # y < ξ: conjugate
        alpha = padded(-2.0 * inv[:nb] * (nzb + 1j * (s[:nb] * nyb)))     # eqs. (G2), (G3)
        beta = padded(2.0 * np.pi * inv[:nb] * (s[:nb] * nyb - 1j * nzb))
        gamma = padded(-2.0 * inv)                                         # eq. (G2)
        delta = padded(-2j * np.pi * inv)
        t_dn = dE[:, :nb] * beta
        t = dP[:, :nb] * alpha
        t_dn.real += t.real
        del t
        dE *= delta
        dP *= gamma
        dE.real += dP.real                                                  # J_z
        del dP
        if split:                   # the split panels: their two pieces (eqs. G2, G3)
            i_f, c = geo.i_f, cols[geo.j_p]
            j_z = -2.0 * q.real - 2j * np.pi * e
            dE[:, i_f, c] = j_z
            body = i_f < nb
            t_dn[:, i_f[body], c[body]] = ((2.0 * y_part[:, body]) * nyb[i_f[body], 0]
                                           + nzb[i_f[body], 0] * j_z[:, body])
        if acc and acc[-1][0].shape == cols.shape and np.array_equal(acc[-1][0], cols) \
                and acc[-1][1].shape == dE.shape:
            acc[-1][1] += dE
            acc[-1][2] += t_dn
        else:
            acc.append([cols, dE, t_dn])
    # 1/K as a real factor on the (real, imaginary) pairs: what numpy's complex division by the
    # real K (as K + 0i) computes, (a + 0·b)/K ... = a·(1/K), without its complex-division loop
    inv_K = (1.0 / K)[..., None]
    for _, j_z, _ in acc:
        j_z.view(float).reshape(j_z.shape + (2,))[...] *= inv_K                # I_w = J_z / K
    pot, dn = (_columns(acc[0][1], acc[0][0]), _columns(acc[0][2], acc[0][0]))
    for cols, j_z, j_n in acc[1:]:
        pot = pot + _columns(j_z, cols)
        dn = dn + _columns(j_n, cols)
    return pot, dn
