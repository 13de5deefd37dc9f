r"""Ursell's multipole reference for heaving half-immersed circular cylinders (2D, deep water).

Independent of the project's BEM: nothing here imports ``database_builder``/``fmu_src`` and the
wave-source potential is **not** evaluated with the exponential-integral closed form.  Its
integral representation is integrated numerically with QUADPACK (``scipy.integrate.quad``:
``weight='cauchy'`` for the principal value around the pole k = K, ``weight='cos'``/``'sin'``
with an infinite upper limit -- QAWF -- for the oscillatory tail).

Conventions (project conventions, DESIGN.md section 3)
------------------------------------------------------
* deep water, z up, free surface z = 0, time factor e^{-i omega t}, K = omega^2/g;
* the body moves in heave with complex amplitude xi3; the potential is
  phi = (-i omega xi3) phi3 with d(phi3)/dn = n_z on the body, n the normal pointing *out of
  the body into the fluid*;
* pressure p = i omega rho phi, heave force F3 = -int p n_z dl = (omega^2 a33 + i omega b33) xi3,
  hence a33 = -rho Re I, b33 = -rho omega Im I with I = int_body phi3 n_z dl;
* a33 [kg/m] and b33 [kg/(m s)] per unit length; b33 >= 0.

Internally the module works with the depth y = -z (positive downwards) and the polar angle
theta measured from the downward vertical through a cylinder centre, x = r sin(theta),
y = r cos(theta), so that the free surface is theta = +-pi/2 and the free-surface condition
reads K phi + d(phi)/dy = 0 on y = 0.

Building blocks
---------------
* wave source at a point (x0, 0) of the free surface (Ursell 1949; Thorne 1953)::

      phi_s = P + i pi e^{-K y} cos(K X),   X = x - x0,
      P(X, y) = PV int_0^inf e^{-k y} cos(k X) / (k - K) dk,
      Q(X, y) = PV int_0^inf e^{-k y} sin(k X) / (k - K) dk

  (phi_s ~ -ln r near the source, satisfies the free-surface condition except at the source,
  and phi_s -> i pi e^{-K y} e^{i K |X|} far away: outgoing waves for e^{-i omega t}).
  Its derivatives follow from P and Q exactly (e.g. dP/dy = -y/r^2 - K P), so only P and Q are
  integrated.
* horizontal wave dipole d(phi_s)/dX (needed only for two cylinders);
* wave-free multipoles (Ursell 1949), n = 2, 4, 6, ... (symmetric about the centre)::

      psi_n^c = (a/r)^n cos(n theta) + K a/(n-1) (a/r)^(n-1) cos((n-1) theta)

  and, n = 3, 5, 7, ... (antisymmetric, only for two cylinders)::

      psi_n^s = (a/r)^n sin(n theta) + K a/(n-1) (a/r)^(n-1) sin((n-1) theta)

  each harmonic, decaying, and satisfying K psi + d(psi)/dy = 0 on y = 0 exactly.

The coefficients are fitted to the body condition on r = a by weighted least squares at
Gauss-Legendre points of the wetted arc (the overdetermined-collocation variant of Ursell's
procedure).  The force follows from the body pressure integrated with the same Gauss rule, the
far-field wave amplitude from the source (and dipole) strengths only.

Non-dimensional coefficients
----------------------------
With the sectional area S = n_hulls * pi a^2 / 2 (n_hulls = 1 for the semicircle, 2 for twins):

* added-mass coefficient       Ca  = a33 / (rho S)                    (Ursell 1949, Vugts 1968)
* damping coefficient          Cb  = b33 / (rho omega S)              (used in this project)
* Vugts' damping coefficient   Cbv = b33 / (rho S) * sqrt(B/(2g)) = Cb * sqrt(K a)
  (B = 2a the waterline beam of one hull; Vugts plots against omega sqrt(B/(2g)) = sqrt(K a))
* wave-amplitude ratio         Abar = |A| / |xi3|                     (Ursell 1949, Vugts 1968)

Energy balance (2D, deep water, body symmetric about x = 0): b33 = rho g^2 |A|^2/(omega^3
|xi3|^2), i.e. Cb = 2 Abar^2 / (n_hulls pi (K a)^2).

Semicircle reference values (this module, N = 32 multipoles; N = 16, the default, differs by
less than 2e-5 relative)::

     K a      Ca        Cb      Cb*sqrt(Ka)   Abar
    0.10   1.409505  1.735076   0.548679   0.165089
    0.25   0.877991  1.244740   0.622370   0.349574
    0.50   0.644631  0.811491   0.573811   0.564510
    0.75   0.596787  0.559088   0.484185   0.702848
    1.00   0.604977  0.396343   0.396343   0.789033
    1.25   0.632348  0.286982   0.320856   0.839261
    1.50   0.664925  0.211624   0.259185   0.864834
    2.00   0.726582  0.120759   0.170779   0.871062

(``REFERENCE_TABLE`` below; ``python tests/references/ursell.py`` reprints it.)

Checks (tests/test_references.py)
---------------------------------
* P, Q against the closed form -e^{-K zeta} Ei(K zeta), zeta = y - iX, evaluated with mpmath
  (test only; agreement ~1e-13);
* free-surface condition, Laplace equation and the analytic gradients of the source, the
  dipole and every multipole, by finite differences; radiation condition far away;
* convergence in the number of multipoles (semicircle: N = 8 vs 16 within 1e-4 relative);
* energy balance b33 = rho g^2 |A|^2/(omega^3 |xi3|^2) (1e-5) and |A| from the potential
  evaluated far away on the free surface;
* Kramers-Kronig: a33(omega) - a33(inf) = (2/pi) PV int_0^inf b33(w)/(w^2 - omega^2) dw
  reproduces the directly computed a33 (0.1 %), a check of the added mass that is
  independent of the far-field relation;
* limits: Ca -> 1 as K a -> inf (phi = 0 on z = 0: half of the added mass rho pi a^2 of a
  circle in unbounded fluid), b33 -> 0; as K a -> 0, Ca ~ (8/pi^2) ln(1/(K a)) + const
  (logarithmic divergence, the body acting as a line source of strength B*velocity, B = 2a),
  Abar/(2 K a) -> 1 and Cb -> 8/pi;
* twin semicircles: energy balance, convergence, and negative added mass at the gap
  resonance.

Published values
----------------
The classical tables (Ursell 1949 Table 1 / Fig. 2, Porter 1960, Vugts 1968 Figs., Frank 1967
Table) could not be retrieved verbatim with the search tools available when this module was
written (only the plots' existence and Vugts' non-dimensionalisation, reproduced above, were
found), so no digit of them is asserted.  The exact limits above, the Kramers-Kronig relation,
the energy balance and the independent 3D capytaine computation reduced to 2D
(:mod:`references.capytaine_twin`: a33 within 2.1 %, b33 within 1.5 % for 0.25 <= K a <= 2)
play that role.

Validity: semicircle 1e-5 <= K a <= ~100 (beyond, b33 is below the quadrature noise);
twins: separation > 2a, K a <= ~20; convergence is algebraic in N (the potential is not
analytic at the waterline corner), use N >= 24 for the twin near the gap resonance (~0.1 %).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy import integrate

__all__ = [
    "source_pv_integrals",
    "source_field",
    "dipole_field",
    "multipole_field",
    "semicircle_heave",
    "semicircle_heave_full",
    "semicircle_wave_amplitude_ratio",
    "potential",
    "twin_semicircle_heave",
    "twin_semicircle_heave_full",
    "added_mass_coefficient",
    "damping_coefficient",
    "vugts_damping_coefficient",
    "MultipoleSolution",
]


# ---------------------------------------------------------------------------------------------
# Wave source: principal-value integrals by adaptive quadrature
# ---------------------------------------------------------------------------------------------

_TOLERANCES = (1e-12, 1e-10, 1e-9)


def _quad(f, a, b, **kw):
    """scipy.integrate.quad with every QUADPACK warning turned into an error; retried with
    looser tolerances (1e-12, then 1e-10, then 1e-9, absolute and relative) on failure."""
    for tol in _TOLERANCES:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", integrate.IntegrationWarning)
                if b == np.inf and kw.get("weight") in ("cos", "sin"):
                    # QAWF (Fourier integral) takes an absolute tolerance only
                    return integrate.quad(f, a, b, epsabs=tol, limlst=400, limit=400, **kw)[0]
                return integrate.quad(f, a, b, epsabs=tol, epsrel=tol, limit=400, **kw)[0]
        except integrate.IntegrationWarning as exc:
            err = exc
    raise err


def source_pv_integrals(X: float, y: float, K: float) -> tuple[float, float]:
    r"""P and Q of the free-surface wave source, by numerical quadrature.

    P(X, y) = PV int_0^inf e^{-k y} cos(k X)/(k - K) dk,
    Q(X, y) = PV int_0^inf e^{-k y} sin(k X)/(k - K) dk,   y >= 0, (X, y) != (0, 0).

    Intervals (QUADPACK through ``scipy.integrate.quad``):

    * [K - d, K + d], d = min(K, pi/|X|): Cauchy-weight rule QAWC (principal value at k = K)
      applied to e^{-ky} cos(kX) (resp. sin), at most one oscillation;
    * [0, K - d] (if not empty): Fourier-weight rule QAWO on e^{-ky}/(k - K) (regular there);
    * [K + d, inf): QAWO on a finite interval when e^{-ky} decays strongly within one period,
      otherwise ten periods with QAWO followed by the Fourier-integral rule QAWF (which also
      copes with the non-decaying case y = 0); for X = 0 an ordinary rule.

    Every QUADPACK warning is turned into an error, so a returned value met its tolerance.
    """
    X = float(X)
    y = float(y)
    K = float(K)
    if y < 0.0:
        raise ValueError("the source integrals are defined in the fluid, y = -z >= 0")
    if X == 0.0 and y == 0.0:
        raise ValueError("the source point itself is singular")
    ax = abs(X)
    sgn = math.copysign(1.0, X) if X != 0.0 else 0.0
    d = K if ax == 0.0 else min(K, math.pi / ax)
    k0, k1 = K - d, K + d
    f = lambda k: math.exp(-k * y) / (k - K)  # noqa: E731
    fc = lambda k: math.exp(-k * y) * math.cos(k * X)  # noqa: E731
    fs = lambda k: math.exp(-k * y) * math.sin(k * X)  # noqa: E731
    p = _quad(fc, k0, k1, weight="cauchy", wvar=K)
    q = _quad(fs, k0, k1, weight="cauchy", wvar=K)
    if ax == 0.0:
        return p + _quad(f, k1, np.inf), 0.0
    if k0 > 0.0:
        p += _quad(f, 0.0, k0, weight="cos", wvar=ax)
        q += sgn * _quad(f, 0.0, k0, weight="sin", wvar=ax)
    if y * 2.0 * math.pi / ax > 1.0:
        # strong decay within one oscillation: finite interval, QAWO
        kmax = k1 + 45.0 / y
        p += _quad(f, k1, kmax, weight="cos", wvar=ax)
        q += sgn * _quad(f, k1, kmax, weight="sin", wvar=ax)
    else:
        # slow (or no) decay: ten periods with QAWO, then QAWF on [kb, inf)
        kb = k1 + 20.0 * math.pi / ax
        p += _quad(f, k1, kb, weight="cos", wvar=ax)
        q += sgn * _quad(f, k1, kb, weight="sin", wvar=ax)
        p += _quad(f, kb, np.inf, weight="cos", wvar=ax)
        q += sgn * _quad(f, kb, np.inf, weight="sin", wvar=ax)
    return p, q


@dataclass
class Field:
    """Complex potential and gradient (d/dx, d/dy with y = -z) of a basis function."""

    phi: np.ndarray
    dx: np.ndarray
    dy: np.ndarray

    def __add__(self, other: "Field") -> "Field":
        return Field(self.phi + other.phi, self.dx + other.dx, self.dy + other.dy)

    def mirrored(self) -> "Field":
        """Field of f(-x, y) evaluated where self was f(x, y) evaluated at -x."""
        return Field(self.phi, -self.dx, self.dy)


def _pq_arrays(X, y, K):
    X = np.atleast_1d(np.asarray(X, float))
    y = np.broadcast_to(np.asarray(y, float), X.shape)
    P = np.empty(X.shape)
    Q = np.empty(X.shape)
    for i, (xi, yi) in enumerate(zip(X.ravel(), y.ravel())):
        P.flat[i], Q.flat[i] = source_pv_integrals(xi, yi, K)
    return X, y, P, Q


def source_field(X, y, K, _pq=None) -> Field:
    """Wave source at (0, 0): phi_s = P + i pi e^{-Ky} cos(KX) and its gradient."""
    X, y, P, Q = _pq if _pq is not None else _pq_arrays(X, y, K)
    r2 = X * X + y * y
    ey = np.exp(-K * y)
    phi = P + 1j * np.pi * ey * np.cos(K * X)
    dx = -X / r2 - K * Q - 1j * np.pi * K * ey * np.sin(K * X)
    dy = -y / r2 - K * P - 1j * np.pi * K * ey * np.cos(K * X)
    return Field(phi, dx, dy)


def dipole_field(X, y, K, _pq=None) -> Field:
    """Horizontal wave dipole d(phi_s)/dX at (0, 0) and its gradient (from P and Q only)."""
    X, y, P, Q = _pq if _pq is not None else _pq_arrays(X, y, K)
    r2 = X * X + y * y
    ey = np.exp(-K * y)
    # dP/dX = -X/r^2 - K Q ; dQ/dX = y/r^2 + K P ; dQ/dy = -X/r^2 - K Q
    phi = -X / r2 - K * Q - 1j * np.pi * K * ey * np.sin(K * X)
    dxx = -(y * y - X * X) / r2**2 - K * (y / r2 + K * P) - 1j * np.pi * K**2 * ey * np.cos(K * X)
    dxy = 2 * X * y / r2**2 + K * (X / r2 + K * Q) + 1j * np.pi * K**2 * ey * np.sin(K * X)
    return Field(phi, dxx, dxy)


def multipole_field(X, y, K, a, n, kind="cos") -> Field:
    r"""Ursell's wave-free multipole of order n about (0, 0), normalised with the radius a.

    kind='cos' (n even >= 2): (a/r)^n cos(n t) + Ka/(n-1) (a/r)^(n-1) cos((n-1) t)
    kind='sin' (n odd  >= 3): (a/r)^n sin(n t) + Ka/(n-1) (a/r)^(n-1) sin((n-1) t)
    with t measured from the downward vertical.  Uses w = y + i X = r e^{i t}:
    cos(n t)/r^n = Re w^{-n}, sin(n t)/r^n = -Im w^{-n}; for an analytic f(w),
    d/dy Re f = Re f', d/dX Re f = -Im f'.
    """
    X = np.asarray(X, float)
    y = np.asarray(y, float)
    w = (y + 1j * X) / a
    c = K * a / (n - 1)
    f = w ** (-n) + c * w ** (-(n - 1))
    fp = (-n * w ** (-n - 1) - c * (n - 1) * w ** (-n)) / a
    if kind == "cos":
        return Field(f.real + 0j, (-fp.imag) + 0j, fp.real + 0j)
    if kind == "sin":
        # -Im f ; d/dy(-Im f) = -Im f' ; d/dX(-Im f) = -Im(i f') = -Re f'
        return Field(-f.imag + 0j, -fp.real + 0j, -fp.imag + 0j)
    raise ValueError(kind)


# ---------------------------------------------------------------------------------------------
# Solutions
# ---------------------------------------------------------------------------------------------

@dataclass
class MultipoleSolution:
    K_a: float
    omega: float
    rho: float
    a: float
    g: float
    a33: float
    b33: float
    amplitude_ratio: float          # |A| / |xi3| far away (either side)
    coefficients: np.ndarray         # complex fitted coefficients (first = source strength)
    labels: list
    residual: float                  # weighted rms of the body-condition residual
    info: dict = field(default_factory=dict)

    @property
    def added_mass_coefficient(self):
        return added_mass_coefficient(self.a33, self.rho, self.a, self.info.get("n_hulls", 1))

    @property
    def damping_coefficient(self):
        return damping_coefficient(self.b33, self.omega, self.rho, self.a,
                                   self.info.get("n_hulls", 1))

    @property
    def energy_b33(self):
        """b33 from the far-field wave amplitude: rho g^2 |A|^2/(omega^3 |xi3|^2)."""
        return self.rho * self.g**2 * self.amplitude_ratio**2 / self.omega**3


def added_mass_coefficient(a33, rho, a, n_hulls=1):
    """a33 / (rho * n_hulls * pi a^2 / 2)."""
    return np.asarray(a33) / (rho * n_hulls * np.pi * a**2 / 2)


def damping_coefficient(b33, omega, rho, a, n_hulls=1):
    """b33 / (rho * omega * n_hulls * pi a^2 / 2)."""
    return np.asarray(b33) / (rho * np.asarray(omega) * n_hulls * np.pi * a**2 / 2)


def vugts_damping_coefficient(b33, rho, a, g=9.81, n_hulls=1):
    """Vugts (1968): b33 / (rho S) * sqrt(B/(2g)), S = n_hulls pi a^2/2, B/2 = a."""
    return np.asarray(b33) / (rho * n_hulls * np.pi * a**2 / 2) * np.sqrt(a / g)


def _gauss(n, lo, hi):
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (hi - lo) * t + 0.5 * (hi + lo), 0.5 * (hi - lo) * w


def _fit_body_condition(fields, er_x, er_y, n_z, wq, a, rho, omega):
    """Weighted least-squares fit of the basis to dphi/dn = n_z on the wetted arc (Gauss
    weights wq), and a33, b33 of the whole section (the arc is half of it by symmetry)."""
    A = np.column_stack([f.dx * er_x + f.dy * er_y for f in fields])
    Phi = np.column_stack([f.phi for f in fields])
    rhs = n_z.astype(complex)
    sw = np.sqrt(wq)
    coef, *_ = np.linalg.lstsq(A * sw[:, None], rhs * sw, rcond=None)
    res = np.sqrt(np.sum(wq * np.abs(A @ coef - rhs) ** 2) / np.sum(wq))
    I = 2.0 * np.sum(wq * (Phi @ coef) * n_z) * a     # both halves / both hulls
    return coef, res, -rho * I.real, -rho * omega * I.imag


def semicircle_heave_full(K_a, rho=1.0, a=1.0, g=9.81, n_multipoles=16, n_points=None):
    """Heaving semicircle of radius a (centre on z = 0): full :class:`MultipoleSolution`."""
    K_a = float(K_a)
    if K_a <= 0:
        raise ValueError("K a must be > 0")
    K = K_a / a
    omega = math.sqrt(K * g)
    N = int(n_multipoles)
    M = n_points or max(3 * N + 12, 40)
    th, wq = _gauss(M, 0.0, np.pi / 2)          # quarter: symmetric about x = 0
    X = a * np.sin(th)
    Y = a * np.cos(th)
    er_x, er_y = np.sin(th), np.cos(th)          # outward (from body) normal, (x, y=-z)
    n_z = -er_y                                   # z-component of that normal

    pq = _pq_arrays(X, Y, K)
    fields = [source_field(X, Y, K, _pq=pq)]
    labels = ["source"]
    for m in range(1, N + 1):
        fields.append(multipole_field(X, Y, K, a, 2 * m, "cos"))
        labels.append(f"cos{2 * m}")
    coef, res, a33, b33 = _fit_body_condition(fields, er_x, er_y, n_z, wq, a, rho, omega)
    amp = K * np.pi * abs(coef[0])
    return MultipoleSolution(K_a, omega, rho, a, g, a33, b33, amp, coef, labels, res,
                             info=dict(n_points=M, n_multipoles=N, n_hulls=1))


def semicircle_heave(K_a, rho=1.0, a=1.0, g=9.81, n_multipoles=16):
    """(a33 [kg/m], b33 [kg/(m s)]) of a heaving semicircle, Ursell's multipole method."""
    s = semicircle_heave_full(K_a, rho=rho, a=a, g=g, n_multipoles=n_multipoles)
    return s.a33, s.b33


def semicircle_wave_amplitude_ratio(K_a, n_multipoles=16):
    """|A|/|xi3|: far-field radiated wave amplitude per heave amplitude (either side)."""
    return semicircle_heave_full(K_a, n_multipoles=n_multipoles).amplitude_ratio


def twin_semicircle_heave_full(K_a, separation_over_a, rho=1.0, a=1.0, g=9.81,
                               n_multipoles=24, n_points=None):
    """Two half-immersed circular cylinders of radius a, centres at x = +-separation/2 on z = 0,
    heaving together (the whole twin section).  a33, b33 are for both hulls together.

    Basis on each hull: source, horizontal wave dipole, cos-multipoles n = 2..2N and
    sin-multipoles n = 3..2N+1 about its centre; the left hull carries the mirror image of the
    right hull's distribution (symmetry about x = 0).  Body condition fitted on the right hull's
    wetted semicircle.  Wang & Wahab (1971) used the same expansion.
    """
    K_a = float(K_a)
    K = K_a / a
    omega = math.sqrt(K * g)
    d = 0.5 * separation_over_a * a
    if d <= a:
        raise ValueError("the hulls overlap: separation must exceed 2a")
    N = int(n_multipoles)
    M = n_points or max(5 * N + 20, 60)
    th, wq = _gauss(M, -np.pi / 2, np.pi / 2)
    x = d + a * np.sin(th)
    Y = a * np.cos(th)
    er_x, er_y = np.sin(th), np.cos(th)
    n_z = -er_y

    pq_r = _pq_arrays(x - d, Y, K)          # about the right centre
    pq_l = _pq_arrays(-x - d, Y, K)         # mirrored argument for the left hull
    def both(fr, fl):
        return fr + fl.mirrored()
    fields = [both(source_field(x - d, Y, K, _pq=pq_r), source_field(-x - d, Y, K, _pq=pq_l)),
              both(dipole_field(x - d, Y, K, _pq=pq_r), dipole_field(-x - d, Y, K, _pq=pq_l))]
    labels = ["source", "dipole"]
    for m in range(1, N + 1):
        fields.append(both(multipole_field(x - d, Y, K, a, 2 * m, "cos"),
                           multipole_field(-x - d, Y, K, a, 2 * m, "cos")))
        labels.append(f"cos{2 * m}")
        fields.append(both(multipole_field(x - d, Y, K, a, 2 * m + 1, "sin"),
                           multipole_field(-x - d, Y, K, a, 2 * m + 1, "sin")))
        labels.append(f"sin{2 * m + 1}")
    coef, res, a33, b33 = _fit_body_condition(fields, er_x, er_y, n_z, wq, a, rho, omega)
    c0, d0 = coef[0], coef[1]
    C = 2 * c0 * math.cos(K * d) + 2 * K * d0 * math.sin(K * d)
    amp = K * np.pi * abs(C)
    return MultipoleSolution(K_a, omega, rho, a, g, a33, b33, amp, coef, labels, res,
                             info=dict(n_points=M, n_multipoles=N, n_hulls=2,
                                       separation=2 * d))


def twin_semicircle_heave(K_a, separation_over_a, rho=1.0, a=1.0, g=9.81, n_multipoles=24):
    """(a33, b33) of two heaving semicircles (whole twin section)."""
    s = twin_semicircle_heave_full(K_a, separation_over_a, rho=rho, a=a, g=g,
                                   n_multipoles=n_multipoles)
    return s.a33, s.b33


def potential(solution: MultipoleSolution, x, z):
    """phi3 of a solution at field points (x, z <= 0), for checks (far field, free surface)."""
    K = solution.K_a / solution.a
    a = solution.a
    x = np.atleast_1d(np.asarray(x, float))
    Y = np.broadcast_to(-np.asarray(z, float), x.shape).copy()
    c = solution.coefficients
    if solution.info["n_hulls"] == 1:
        phi = source_field(x, Y, K).phi * c[0]
        for j, lab in enumerate(solution.labels[1:], start=1):
            phi = phi + c[j] * multipole_field(x, Y, K, a, int(lab[3:]), lab[:3]).phi
        return phi
    d = solution.info["separation"] / 2
    phi = np.zeros(x.shape, complex)
    for X in (x - d, -x - d):
        phi = phi + c[0] * source_field(X, Y, K).phi + c[1] * dipole_field(X, Y, K).phi
        for j, lab in enumerate(solution.labels[2:], start=2):
            phi = phi + c[j] * multipole_field(X, Y, K, a, int(lab[3:]), lab[:3]).phi
    return phi


#: (K a, Ca, Cb, Cb*sqrt(K a), Abar) of the heaving semicircle, N = 32 multipoles.
REFERENCE_TABLE = (
    (0.10, 1.409505, 1.735076, 0.548679, 0.165089),
    (0.25, 0.877991, 1.244740, 0.622370, 0.349574),
    (0.50, 0.644631, 0.811491, 0.573811, 0.564510),
    (0.75, 0.596787, 0.559088, 0.484185, 0.702848),
    (1.00, 0.604977, 0.396343, 0.396343, 0.789033),
    (1.25, 0.632348, 0.286982, 0.320856, 0.839261),
    (1.50, 0.664925, 0.211624, 0.259185, 0.864834),
    (2.00, 0.726582, 0.120759, 0.170779, 0.871062),
)


def _table(K_as=(0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0), n_multipoles=32):
    rows = []
    for ka in K_as:
        s = semicircle_heave_full(ka, n_multipoles=n_multipoles)
        rows.append((ka, float(s.added_mass_coefficient), float(s.damping_coefficient),
                     float(s.damping_coefficient) * math.sqrt(ka), s.amplitude_ratio))
    return rows


if __name__ == "__main__":  # pragma: no cover
    print("   K a        Ca            Cb          Cb*sqrt(Ka)      |A|/|xi3|")
    for r in _table():
        print("  %5.2f  %12.7f  %12.7f  %12.7f  %12.7f" % r)
