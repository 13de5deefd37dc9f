"""Boundary-element solution of the 2D heave radiation and head-sea diffraction problems of one
(twin or single) ship section in deep water — Frank's close-fit source method (1967) with the
free-surface Green function of `green.py`, symmetry about y = 0 and an interior free-surface lid
against irregular frequencies.

Sources of constant strength σ_j on straight panels of one demi-hull's wetted contour (the other
demi-hull, or the other half of a monohull, is its mirror image y → −y) and, for the removal of
irregular frequencies, on "lid" panels closing the demi-hull on the interior free surface z = 0
(the extended boundary-integral idea of Kleinman 1982 and Lee, Newman & Zhu 1996, in a
form suited to the source formulation):

    π σ_i + Σ_j σ_j ∂/∂n_i ∫_j G_s ds = v_i                on the body (n into the fluid)   (S1)
    2π σ_l − K Σ_j σ_j ∫_j G_s ds = 0  i.e. ∂φ/∂z = 0      on the lid, from below           (S2)

and, optionally (`gap_damping` ε > 0), on "gap" panels on the free surface z = 0 between the
demi-hulls (from the inner waterline of a demi-hull to the symmetry plane y = 0), the damping lid
of Chen (2004, 2007) and Pauw, Huijsmans & Voogt (OMAE 2007) (OrcaWave's "damping lid", AQWA's
VLID card), whose free-surface condition ∂φ/∂z − K(1 + iε)φ = 0 (e^{−iωt}; a Rayleigh damping
term μ ∂Φ/∂t with ε = μ/ω) becomes, with ∂φ/∂z = Kφ − 2πσ below a surface source layer,

    2π σ_g + iεK Σ_j σ_j ∫_j G_s ds = 0                   on the gap lid                    (S2g)

(G already satisfies the undamped condition, so the gap sources only carry the damping part:
ε = 0 gives σ_g = 0, and then the gap panels are left out altogether). The lid dissipates the
mean power ½ρωKε ∫_gap |φ|² dy, so b33 = ρω|φ(∞)|² + ρωKε ∫_gap |φ3|² dy (energy balance with
the lid; `gap_dissipation_damping`).

with G_s(x; ξ, η) = G(x; ξ, η) + G(x; −ξ, η). Below a lid source the source layer gives
∂φ/∂z = Kφ − 2πσ (G satisfies ∂G/∂z = KG on z = 0 elsewhere), so (S2) makes the interior problem
a mixed Dirichlet (body) – Neumann (lid) problem, which has no eigenvalues: the solution is
unique at every frequency, the exterior potential is unchanged, and, unlike an interior
condition φ = 0 on the lid, the interior field stays regular at the waterline corners.

Radiation (unit heave velocity): v = n_z. Diffraction of the head-sea incident wave
φ0 = (−ig/ω0) e^{kz} per unit amplitude (x-derivative dropped, as strip theory does):
v = −∂φ0/∂n = iω0 e^{kz} n_z. Sectional quantities (pressure −ρ∂Φ/∂t, the normal pointing into
the hull for forces, e^{−iωe t}):

    a33 + i b33/ωe = −ρ ∫ φ3 n_z dl,    f_D = −iρωe ∫ φ7 n_z dl,    f_FK = −ρg ∫ e^{kz} n_z dl

Infinite frequency (K → ∞): the free-surface condition becomes φ = 0 on z = 0, G → ln r − ln r₁
(negative image, no wave part), and (S1) on the body panels alone (no lid: the interior problem
is then a Dirichlet problem, without eigenvalues) gives a33∞ = −ρ ∫ φ3∞ n_z dl (S3) from the
same Rankine panel integrals (`_influence`), one extra real N_body × N_body solve.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from scipy.linalg.lapack import zgetrf as _zgetrf, zgetrs as _zgetrs

from .green import log_panel_integrals, wave_influence, wave_panel_integrals
from .hull import Station, contour_problem, gap_damping_problem, wetted_contour


class SectionGeometryError(ValueError):
    """A section contour that the solver cannot panel."""


# ---------------------------------------------------------------------------------------------
# geometry
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Panels:
    """Straight panels: node arrays a (start) and b (end), shape (N,), in section coordinates
    (y from the ship's centre plane, z from the local free surface, negative below)."""

    node_y: np.ndarray              # nodes of the body chain, the lid chain, the gap chain
    node_z: np.ndarray
    ia: np.ndarray                  # panel j runs from node ia[j] to node ib[j]
    ib: np.ndarray
    n_body: int
    n_gap: int = 0                  # the last n_gap panels: damping lid on the gap (S2g)

    @property
    def n_lid(self) -> int:
        return self.n - self.n_body - self.n_gap

    @property
    def ay(self):
        return self.node_y[self.ia]

    @property
    def az(self):
        return self.node_z[self.ia]

    @property
    def by(self):
        return self.node_y[self.ib]

    @property
    def bz(self):
        return self.node_z[self.ib]

    @property
    def n(self) -> int:
        return self.ay.size

    @property
    def length(self):
        return np.hypot(self.by - self.ay, self.bz - self.az)

    @property
    def mid(self):
        return 0.5 * (self.ay + self.by), 0.5 * (self.az + self.bz)

    @property
    def normal(self):
        """Unit normal into the fluid: (t_z, −t_y) for contours ordered with y increasing."""
        L = self.length
        return (self.bz - self.az) / L, -(self.by - self.ay) / L

    def mirrored(self) -> "Panels":
        """The image y → −y (the other demi-hull, or the other half of a monohull)."""
        return Panels(-self.node_y, self.node_z, self.ia, self.ib, self.n_body, self.n_gap)


def _resample(py, pz, fractions, corner_angle=np.radians(15.0)):
    """Points at the given fractions of the arc length of the polyline (py, pz).

    Corners of the polyline (turning by more than `corner_angle`: a chine, a keel corner) are
    kept exactly: the node nearest to each corner is moved onto it.
    """
    seg = np.hypot(np.diff(py), np.diff(pz))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    target = fractions * s[-1]
    if py.size > 2:
        heading = np.arctan2(np.diff(pz), np.diff(py))
        turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
        for c in s[1:-1][turn > corner_angle]:
            k = 1 + int(np.argmin(np.abs(target[1:-1] - c)))
            target[k] = c
        target = np.maximum.accumulate(target)
    return np.interp(target, s, py), np.interp(target, s, pz)


def panel_section(y, z, draught, separation, n_body=40, n_lid=None, n_gap=0):
    """Panels of the wetted section at `draught` (heights above the baseline, like z).

    y, z: one demi-hull contour in the hull-file convention (lateral offset from the demi-hull
    centre plane, positive outboard; height above the baseline), ordered from the inboard deck
    edge round the keel to the outboard deck edge. separation = 0 means a monohull: y, z must then
    be symmetric and only the half y ≥ 0 is panelled. Nodes cluster towards the waterline.
    n_gap > 0 (catamaran only): that many damping-lid panels on z = 0 from the inner waterline
    to y = 0, clustered at the waterline; None: 2/5 of n_body.
    Returns None for a dry section.
    """
    mono = separation <= 0.0
    wy, wz = wetted_contour(Station(0.0, y, z), draught)
    if wy.size < 2 or np.all(wy == 0.0):
        return None                         # dry, or a zero-beam end station
    if mono:                                # keep the half y >= 0, from the keel point on y = 0
        first = int(np.argmax(wy >= 0.0))
        if wy[first] > 0.0:
            t = -wy[first - 1] / (wy[first] - wy[first - 1])
            wy = np.concatenate([[0.0], wy[first:]])
            wz = np.concatenate([[wz[first - 1] + t * (wz[first] - wz[first - 1])], wz[first:]])
        else:
            wy, wz = wy[first:], wz[first:]
    if wy.size < 2:
        return None
    width = wy[-1] - wy[0] if not mono else wy[-1]
    girth = np.hypot(np.diff(wy), np.diff(wz)).sum()
    if girth <= 1e-9 * max(1.0, abs(draught)) or (width <= 0 and girth <= 1e-6):
        return None
    k = np.arange(n_body + 1) / n_body
    # nodes cluster at the waterline (monohull half) or at both waterlines (demi-hull)
    frac = np.sin(0.5 * np.pi * k) if mono else 0.5 * (1.0 - np.cos(np.pi * k))
    ny, nz = _resample(wy, wz, frac)
    offset = 0.0 if mono else 0.5 * separation
    ny = ny + offset
    nz = nz - draught
    if n_lid is None:
        n_lid = max(4, int(round(n_body * max(width, 0.0) / max(girth, 1e-12))))
    if width > 1e-9 * girth and n_lid > 0:
        y_in = 0.0 if mono else ny[0]
        y_out = ny[-1]
        # lid nodes from the outboard to the inboard waterline (only potentials are used there)
        ly = y_out + (y_in - y_out) * 0.5 * (1.0 - np.cos(np.pi * np.arange(n_lid + 1) / n_lid))
        lz = np.zeros_like(ly)
    else:
        ly = lz = np.empty(0)
        n_lid = 0
    gy = np.empty(0)
    gap = 0.0 if mono else ny[0]
    if n_gap is None:       # 16 per half gap at the default 20 panels per side: b33, a33 and
        n_gap = max(4, (2 * n_body) // 5)   # f_D within 0.2 % of 48 panels (Wigley, eps 0.1)
    if not mono and n_gap > 0 and gap > 1e-9 * girth:
        # gap nodes from the inner waterline to the symmetry plane (the mirror continues them)
        gy = gap * np.cos(0.5 * np.pi * np.arange(n_gap + 1) / n_gap)
        gy[-1] = 0.0
    node_y = np.concatenate([ny, ly, gy])
    node_z = np.concatenate([nz, lz, np.zeros_like(gy)])
    nbn, nln = ny.size, ly.size
    ia = np.concatenate([np.arange(nbn - 1), nbn + np.arange(nln - 1),
                         nbn + nln + np.arange(gy.size - 1)])
    ib = ia + 1
    seg = np.hypot(node_y[ib] - node_y[ia], node_z[ib] - node_z[ia])
    keep = seg > 1e-12 * girth
    n_body_kept = int(keep[:nbn - 1].sum())
    n_gap_kept = int(keep[ia >= nbn + nln].sum())
    return Panels(node_y, node_z, ia[keep], ib[keep], n_body_kept, n_gap_kept)


# ---------------------------------------------------------------------------------------------
# influence matrices
# ---------------------------------------------------------------------------------------------
@dataclass
class _Influence:
    """Frequency-independent (Rankine) parts of the influence matrices of one panelled section."""

    panels: Panels
    fy: np.ndarray                  # collocation points (panel midpoints)
    fz: np.ndarray
    ny: np.ndarray                  # normals at the collocation points (body rows)
    nz: np.ndarray
    pot_rankine: np.ndarray         # Σ_mirror ∫(ln r − ln r₁)          (N, N)
    dn_rankine: np.ndarray          # Σ_mirror ∂n ∫(ln r + ln r₁), body rows only (Nb, N)
    dn_dirichlet: np.ndarray        # Σ_mirror ∂n ∫(ln r − ln r₁), body rows only (K → ∞)
    sources: tuple = field(default_factory=tuple)   # (panels, mirrored panels)


def _influence(panels: Panels) -> _Influence:
    fy, fz = panels.mid
    ny, nz = panels.normal
    nb = panels.n_body
    F = (fy[:, None], fz[:, None])
    sources = (panels, panels.mirrored())
    pot = np.zeros((panels.n, panels.n))
    dn = np.zeros((nb, panels.n))
    dn_dirichlet = np.zeros((nb, panels.n))
    for src in sources:
        ay, az, by, bz = (a[None, :] for a in (src.ay, src.az, src.by, src.bz))
        i_r, gy_r, gz_r = log_panel_integrals(*F, ay, az, by, bz)
        if src is panels:
            # a panel's own midpoint: the gradient is exactly the principal value, 0 (the
            # jump π σ is added in the system); no tolerance test on tiny panels
            gy_r[np.diag_indices(panels.n)] = 0.0
            gz_r[np.diag_indices(panels.n)] = 0.0
        i_i, gy_i, gz_i = log_panel_integrals(*F, ay, -az, by, -bz)     # image above z = 0
        pot += i_r - i_i
        dn += ny[:nb, None] * (gy_r + gy_i)[:nb] + nz[:nb, None] * (gz_r + gz_i)[:nb]
        dn_dirichlet += ny[:nb, None] * (gy_r - gy_i)[:nb] + nz[:nb, None] * (gz_r - gz_i)[:nb]
    return _Influence(panels, fy, fz, ny, nz, pot, dn, dn_dirichlet, sources)


def _system(inf: _Influence, K, gap_damping=0.0):
    """Potential matrix Φ (F, N, N) and system matrix A (F, N, N) of eqs. (S1), (S2), (S2g)."""
    nb = inf.panels.n_body
    n = inf.panels.n
    Kc = K[:, None, None]
    wave_pot, wave_dn = wave_influence(K, inf.fy, inf.fz, inf.ny, inf.nz, nb,
                                       [(src.node_y, src.node_z, src.ia, src.ib)
                                        for src in inf.sources])
    pot = np.add(inf.pot_rankine, wave_pot)     # Σ_mirror ∫G ds: the Rankine parts + the waves
    A = np.empty_like(pot)
    np.add(inf.dn_rankine, wave_dn, out=A[:, :nb])  # ∂n Σ_mirror ∫G ds on the body rows
    ng = inf.panels.n_gap
    np.multiply(-Kc, pot[:, nb:], out=A[:, nb:])                                    # (S2)
    if ng:
        A[:, n - ng:] = 1j * gap_damping * Kc * pot[:, -ng:]                        # (S2g)
    # the jumps: π on the body diagonal (S1), 2π on the lid and gap diagonal (S2), (S2g)
    diagonal = A.reshape(K.size, n * n)[:, ::n + 1]
    diagonal[:, :nb] += np.pi
    diagonal[:, nb:] += 2.0 * np.pi
    return pot, A


def infinite_frequency_added_mass(inf: _Influence, rho):  # eq. (S3): K → ∞, φ = 0 on z = 0
    """a33∞ of the whole section [kg/m]: (S1) with G = ln r − ln r₁ on the body panels only."""
    nb = inf.panels.n_body
    sigma = np.linalg.solve(inf.dn_dirichlet[:, :nb] + np.pi * np.eye(nb), inf.nz[:nb])
    phi = inf.pot_rankine[:nb, :nb] @ sigma
    return float(-rho * phi @ (2.0 * inf.panels.length[:nb] * inf.nz[:nb]))


def _mean_exp(panels: Panels, k):
    """Panel means of e^{kz}, exact for straight panels: shape (len(k), n_body)."""
    nb = panels.n_body
    za, zb = panels.az[:nb], panels.bz[:nb]
    kk = np.asarray(k, dtype=float)[:, None]
    x = kk * (zb - za)
    ratio = np.where(np.abs(x) < 1e-8, 1.0 + 0.5 * x, np.expm1(x) / np.where(x == 0, 1.0, x))
    return np.exp(kk * za) * ratio


# ---------------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SectionResult:
    """Coefficients of one whole (twin or single) section at one draught."""

    omega: np.ndarray               # rad/s, encounter frequencies (F,)
    wavenumber: np.ndarray          # rad/m (Nk,)
    added_mass: np.ndarray          # kg/m (F,)
    radiation_damping: np.ndarray   # kg/(m s) (F,)
    froude_krylov: np.ndarray       # N/m per m (Nk,)
    diffraction: np.ndarray         # N/m per m, complex (F, Nk)
    diffraction_haskind: np.ndarray  # the same through the heave potential (reciprocity)
    far_field_damping: np.ndarray   # kg/(m s) from the radiated wave amplitude (energy balance)
    added_mass_infinite: float = 0.0    # kg/m, a33∞ (eq. S3: K → ∞, φ = 0 on z = 0)
    panels: Panels | None = None
    gap_dissipation_damping: np.ndarray | None = None   # kg/(m s), ρωKε∫_gap|φ3|²dy (F,)


def _dry(omega, wavenumber):
    F, Nk = len(omega), len(wavenumber)
    z = np.zeros(F)
    return SectionResult(omega, wavenumber, z, z.copy(), np.zeros(Nk), np.zeros((F, Nk), complex),
                         np.zeros((F, Nk), complex), z.copy(), 0.0, None)


def solve_section(y, z, draught, separation, omega, wavenumber=(), rho=1025.0, g=9.81,
                  n_panels=20, n_lid=None, remove_irregular_frequencies=True, far_field=False,
                  extrapolate=True, gap_damping=0.0, n_gap=None):
    """Heave added mass and damping (and a33∞), Froude–Krylov and diffraction force of one
    section.

    y, z: one demi-hull contour (see `panel_section`); draught: waterline height above the
    baseline; separation: demi-hull centre-plane distance (0: monohull); omega: encounter
    frequencies [rad/s]; wavenumber: incident wave numbers [rad/m] for the excitation;
    n_panels: panels on each side of a demi-hull (keel to waterline). Each quantity is for the
    whole section (both demi-hulls). gap_damping: ε of the damping lid on the free surface
    between the demi-hulls (eq. S2g; 0: no gap panels, the undamped 2D problem); n_gap: its
    panels per half gap (None: 2/5 of the body panels; ignored for a monohull).

    Flat constant-source panels converge at first order in the panel size (the curvature of
    the contour within a panel is lost), so by default the radiation and diffraction results
    are Richardson-extrapolated from n_panels and n_panels/2: 2·f(h) − f(2h), second order.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    wavenumber = np.atleast_1d(np.asarray(wavenumber, dtype=float))
    if omega.size == 0 or np.any(omega <= 0) or not np.all(np.isfinite(omega)):
        raise ValueError(f"omega must be positive and finite, got {omega}")
    if np.any(wavenumber < 0) or not np.all(np.isfinite(wavenumber)):
        raise ValueError(f"wavenumber must be non-negative and finite, got {wavenumber}")
    if n_panels < 4:
        raise ValueError(f"n_panels must be at least 4, got {n_panels}")
    problem = contour_problem(y, z)
    if problem:
        raise SectionGeometryError(f"section contour: {problem}")
    if not np.isfinite(draught) or draught < 0:
        raise ValueError(f"draught must be finite and >= 0 (height above the baseline), "
                         f"got {draught}")
    check_gap_damping(gap_damping)
    sides = 1 if separation <= 0.0 else 2
    lid = None if remove_irregular_frequencies else 0
    gap = (n_gap, gap_damping) if gap_damping > 0 or n_gap else (0, 0.0)
    fine = _solve_once(y, z, draught, separation, omega, wavenumber, rho, g, sides * n_panels,
                       lid if lid is not None else n_lid, far_field, *gap)
    if fine is None:
        return _dry(omega, wavenumber)
    if not extrapolate:
        return fine
    coarse_lid = lid if lid is not None else (None if n_lid is None else max(2, n_lid // 2))
    coarse_gap = (gap[0] if not gap[0] else max(2, gap[0] // 2), gap[1])
    coarse = _solve_once(y, z, draught, separation, omega, wavenumber, rho, g,
                         sides * (n_panels // 2), coarse_lid, far_field, *coarse_gap)
    if coarse is None:
        return fine

    # Extrapolate only where both densities are in the asymptotic range: near a sharp gap
    # resonance the two resonance peaks sit at slightly different frequencies, and 2f − f_c
    # would be meaningless there; keep the fine result at those frequencies.
    scale_a = np.abs(fine.added_mass).max() + 1e-300
    scale_b = np.abs(fine.radiation_damping).max() + 1e-300
    asymptotic = ((np.abs(fine.added_mass - coarse.added_mass) <= 0.05 * scale_a)
                  & (np.abs(fine.radiation_damping - coarse.radiation_damping)
                     <= 0.05 * np.abs(fine.radiation_damping) + 0.01 * scale_b))

    def rich(a, b):
        w = asymptotic.reshape((-1,) + (1,) * (np.ndim(a) - 1))
        return np.where(w, 2.0 * a - b, a)

    a_inf = fine.added_mass_infinite, coarse.added_mass_infinite
    a_inf = 2.0 * a_inf[0] - a_inf[1] if abs(a_inf[0] - a_inf[1]) <= 0.05 * a_inf[0] else a_inf[0]

    return SectionResult(omega, wavenumber, rich(fine.added_mass, coarse.added_mass),
                         rich(fine.radiation_damping, coarse.radiation_damping),
                         fine.froude_krylov, rich(fine.diffraction, coarse.diffraction),
                         rich(fine.diffraction_haskind, coarse.diffraction_haskind),
                         rich(fine.far_field_damping, coarse.far_field_damping), a_inf,
                         fine.panels, rich(fine.gap_dissipation_damping,
                                           coarse.gap_dissipation_damping))


def system_condition(y, z, draught, separation, omega, g=9.81, n_panels=20, gap_damping=0.0,
                     n_gap=None):
    """2-norm condition number κ of the system matrix A of eqs. (S1), (S2), (S2g) per encounter
    frequency (F,), the larger of the fine and the coarse (Richardson) systems that
    `solve_section` solves with the same arguments (zeros for a dry section). A rounding change
    of A or of the solver's path moves the solution by up to ~κ·ε relative (backward stability),
    which is what tests/test_database_reference.py allows a round-off-level change of the builder
    beyond its 1e-12 (docs/database.md, "Conditioning")."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    sides = 1 if separation <= 0.0 else 2
    gap = (n_gap, gap_damping) if gap_damping > 0 or n_gap else (0, 0.0)
    coarse_gap = (gap[0] if not gap[0] else max(2, gap[0] // 2), gap[1])
    kappa = np.zeros(omega.size)
    for n_body, (ng, eps) in ((sides * n_panels, gap), (sides * (n_panels // 2), coarse_gap)):
        panels = panel_section(y, z, draught, separation, n_body=n_body, n_lid=None, n_gap=ng)
        if panels is None:
            continue
        _, A = _system(_influence(panels), omega**2 / g, eps)
        kappa = np.maximum(kappa, np.linalg.cond(A))
    return kappa


def check_gap_damping(gap_damping):
    """ValueError for a damping-lid ε that is not a finite number >= 0 (hull.gap_damping_problem)."""
    problem = gap_damping_problem(gap_damping)
    if problem:
        raise ValueError(problem)


def _solve_once(y, z, draught, separation, omega, wavenumber, rho, g, n_body, n_lid, far_field,
                n_gap=0, gap_damping=0.0):
    panels = panel_section(y, z, draught, separation, n_body=n_body, n_lid=n_lid, n_gap=n_gap)
    if panels is None:
        return None
    inf = _influence(panels)
    K = omega**2 / g
    pot, A = _system(inf, K, gap_damping)
    nb = panels.n_body
    L = panels.length[:nb]
    nz = inf.nz[:nb]
    Nk = wavenumber.size
    e_k = _mean_exp(panels, wavenumber)                      # (Nk, nb)
    omega0 = np.sqrt(g * wavenumber)
    rhs_d = (1j * omega0[:, None] * e_k * nz[None, :]).T       # (nb, Nk), body rows only
    weight = 2.0 * L * nz                                     # both halves of the section
    # The heave problem A σ3 = n_z and the adjoint problem Aᵀλ = Φ_bᵀ w from one LU
    # factorization per frequency: f_D = −iρω w·(Φ_b σ7) = −iρω λ·v7 for every wave number (the
    # same forces as one solve with 1 + Nk right-hand sides, rounded differently:
    # docs/database.md, "Conditioning")
    sigma, lam = _solve_with_adjoint(A, nz, weight @ pot[:, :nb])
    sigma = sigma[:, :, None]                                 # (F, N, 1): the heave sources
    phi3 = (pot[:, :nb] @ sigma)[:, :, 0]                    # heave potential on the body
    c3 = -rho * phi3 @ weight
    f_d = -1j * rho * omega[:, None] * (lam[:, :nb] @ rhs_d)
    # Haskind/STF through the heave potential: ∫φ7 n_z = −∫φ3 ∂φ0/∂n = iω0 ∫φ3 e^{kz} n_z
    f_d_h = rho * omega[:, None] * omega0[None, :] * np.einsum("fi,ki->fk", phi3,
                                                              e_k * weight[None, :])
    f_fk = -rho * g * (e_k * weight[None, :]).sum(axis=1)
    ff = (far_field_damping(inf, sigma[:, :, 0], K, omega, rho) if far_field
          else np.full(omega.size, np.nan))
    ng = panels.n_gap
    if ng:      # power absorbed by the lid, both half gaps: ρωKε ∫|φ3|² dy (midpoint rule)
        phi_gap = np.einsum("fgn,fn->fg", pot[:, -ng:], sigma[:, :, 0])
        dissipated = rho * omega * K * gap_damping * (
            np.abs(phi_gap) ** 2 @ (2.0 * panels.length[-ng:]))
    else:
        dissipated = np.zeros(omega.size)
    return SectionResult(omega, wavenumber, c3.real, omega * c3.imag, f_fk, f_d, f_d_h, ff,
                         infinite_frequency_added_mass(inf, rho), panels, dissipated)


def _solve_with_adjoint(A, b, c):
    """x (F, N) with A x = b (b on the first rows, zero below) and λ (F, N) with Aᵀλ = c, for
    each of the F matrices A (F, N, N), from one LU factorization per matrix (LAPACK getrf, then
    getrs untransposed and transposed). A is overwritten. numpy.linalg.LinAlgError for a
    singular matrix, as numpy.linalg.solve."""
    F, n = A.shape[:2]
    x = np.zeros((F, n), dtype=A.dtype)
    x[:, :np.shape(b)[-1]] = b
    lam = np.array(c, dtype=A.dtype)
    for f in range(F):
        # A[f] is C-ordered, i.e. Aᵀ in Fortran order: factor Aᵀ = P L U in place, no copy
        lu, piv, info = _zgetrf(A[f].T, overwrite_a=1)
        if info > 0:
            raise np.linalg.LinAlgError("Singular matrix")
        x[f] = _zgetrs(lu, piv, x[f], trans=1, overwrite_b=1)[0]    # (Aᵀ)ᵀ x = b
        lam[f] = _zgetrs(lu, piv, lam[f], trans=0, overwrite_b=1)[0]  # Aᵀ λ = c
    return x, lam


def far_field_damping(inf: _Influence, sigma, K, omega, rho):
    """b33 from the amplitude of the radiated waves far away: b33 = ρ ω |φ3(y→∞, 0)|².

    (2D deep-water energy balance b33 = ρg²|A|²/(ω³|ξ3|²) for a section symmetric about y = 0,
    with the wave amplitude A = (ω²/g) |ξ3| |φ3| at the free surface.) The potential is evaluated
    with the full Green function at a point 40 wavelengths away, where the local field has
    decayed below 1e-5 of the wave.
    """
    out = np.empty(omega.size)
    for f, k in enumerate(K):
        y_far = np.array([40.0 * 2.0 * np.pi / k + inf.fy.max()])
        z_far = np.array([-1e-12])
        total = 0.0
        for src in inf.sources:
            ay, az, by, bz = (a[None, :] for a in (src.ay, src.az, src.by, src.bz))
            i_r, _, _ = log_panel_integrals(y_far[:, None], z_far[:, None], ay, az, by, bz)
            i_i, _, _ = log_panel_integrals(y_far[:, None], z_far[:, None], ay, -az, by, -bz)
            i_w, _, _ = wave_panel_integrals(np.array([k]), y_far, z_far, src.node_y,
                                             src.node_z, src.ia, src.ib, with_gradient=False)
            total = total + ((i_r - i_i)[None] + i_w)[0, 0] @ sigma[f]
        out[f] = rho * omega[f] * abs(total) ** 2
    return out
