"""Viscous cross-flow damping of the sections (beyond the paper's part II; default off).

The paper's part I (Fang, Chan & Incecik 1996, cited in part II's introduction) adds viscous
effects with a cross-flow approach; part II has none.  Here, per section, a quadratic drag on
the relative vertical velocity between the strip and the water:

    f_v(x, t) = -1/2 rho C_D(x) n Bw(x) |v_r| v_r                         (cross-flow drag)
    v_r(x, t) = xi3' - x xi5' + U xi5 - w(x, t)                             (relative velocity)
    w(x, t)   = -w0 zeta0 e^{-k z_e(x)} sin(w_e t + k x)                    (incident wave)

v_r is the rate of change of the relative vertical displacement (xi3 - x xi5) - zeta_w seen by
the water passing the strip: the strip-theory operator (d/dt - U d/dx) in the frame moving with
the ship (as for the radiation terms, docs/time_domain.md s. 4) gives xi3' - x xi5' + U xi5 for
the hull (U xi5: the pitch angle met by the oncoming flow) and, for the wave
zeta0 cos(w_e t + k x) e^{-k z_e}, the earth-frame particle velocity -(w_e - U k) = -w0 times
the sine.  z_e = d - z_c, the depth of the centroid of the submerged area (the orbital velocity
decays as e^{kz}).  F3 = int f_v dx, F5 = -int x f_v dx (bow down +).

Drag coefficient (:func:`section_drag_coefficient`): steady 2D flow past a rectangle with rounded
corners, C_D(L/D, R/D) as tabulated in DNV-RP-C205 (2010), Appendix E, Table E-1 (after Hoerner,
Fluid-Dynamic Drag, 1965, and Delany & Sorensen, NACA TN 3038, 1953), applied to the ship section
in vertical flow: D = Bw (the width across the flow), L = T (the length along it), R = the
equivalent bilge radius of the section from its area coefficient sigma = S/(Bw d) (Ikeda's
formula, Himeno 1981: R = sqrt(2 Bw d (1 - sigma)/(4 - pi)), clipped to min(Bw/2, d)), all at the
at-rest draught.  Bilinear interpolation of the table, clamped at its edges.  A user factor
``viscous_damping_factor`` scales C_D.

Linear mode / frequency domain: Lorentz's equivalent linearisation in regular waves -- per
section the linear coefficient b_eq = 8/(3 pi) * 1/2 rho C_D n Bw |V_r| (|V_r| the amplitude of
the harmonic relative velocity) dissipates the same energy per cycle as the quadratic drag;
|V_r| depends on the response, so the linear system is solved by fixed-point iteration.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["VISCOUS_DAMPING", "section_drag_coefficient", "equivalent_bilge_radius",
           "ViscousDamping", "lorentz_coefficient", "wave_velocity_rows"]

VISCOUS_DAMPING = ("off", "on")

# DNV-RP-C205 (2010) Table E-1, rectangle with rounded corners in steady flow: rows L/D
# (length along the flow / width across it), each with (R/D, C_D) pairs (Hoerner 1965)
_CD_TABLE = (
    (0.5, ((0.0, 2.5), (0.021, 2.2), (0.083, 1.9), (0.250, 1.6))),
    (1.0, ((0.0, 2.2), (0.021, 2.0), (0.167, 1.2), (0.333, 1.0))),
    (2.0, ((0.0, 1.5), (0.042, 1.2), (0.167, 0.7))),
    (6.0, ((0.0, 0.9), (0.5, 0.4))),
)


def equivalent_bilge_radius(beam, draught, area):  # Ikeda / Himeno (1981): from sigma = S/(B d)
    """R = sqrt(2 B d (1 - sigma) / (4 - pi)), clipped to [0, min(B/2, d)] (arrays)."""
    beam = np.asarray(beam, float)
    draught = np.asarray(draught, float)
    area = np.asarray(area, float)
    r2 = 2.0 * np.clip(beam * draught - area, 0.0, None) / (4.0 - math.pi)
    return np.minimum(np.sqrt(r2), np.minimum(0.5 * beam, draught))


def section_drag_coefficient(beam, draught, area):  # DNV-RP-C205 Table E-1 (Hoerner 1965)
    """Cross-flow drag coefficient of sections in vertical flow, C_D(L/D = d/Bw, R/D = R/Bw)
    (arrays; 0 where the beam or the draught is 0)."""
    beam = np.atleast_1d(np.asarray(beam, float))
    draught = np.atleast_1d(np.asarray(draught, float))
    area = np.atleast_1d(np.asarray(area, float))
    wet = (beam > 0) & (draught > 0)
    safe_b = np.where(wet, beam, 1.0)
    ld = np.where(wet, draught / safe_b, 1.0)
    rd = np.where(wet, equivalent_bilge_radius(beam, draught, area) / safe_b, 0.0)
    rows = np.array([row[0] for row in _CD_TABLE])
    per_row = np.array([np.interp(rd, [p[0] for p in row[1]], [p[1] for p in row[1]])
                        for row in _CD_TABLE])                      # (rows, n), clamped in R/D
    ldc = np.clip(ld, rows[0], rows[-1])
    j = np.clip(np.searchsorted(rows, ldc, side="right") - 1, 0, rows.size - 2)
    t = (ldc - rows[j]) / (rows[j + 1] - rows[j])
    n = np.arange(beam.size)
    cd = (1.0 - t) * per_row[j, n] + t * per_row[j + 1, n]
    return np.where(wet, cd, 0.0)


def wave_velocity_rows(x, depth, wave_frequency, k):  # w = -w0 zeta0 e^{-k z_e} sin(w_e t + k x)
    """(cw, sw) with the incident vertical water velocity w(x) = a cw + b sw for the wave
    zeta = a cos(kx) - b sin(kx) (a = zeta0 cos theta, b = zeta0 sin theta) at the centroid
    depth ``depth`` of every station; ``x``, ``depth`` (n_x,) and a scalar (w0, k), or arrays
    (n_x, 1) and (n,) for n components (then (n_x, n) each)."""
    decay = wave_frequency * np.exp(-k * depth)
    return -decay * np.sin(k * x), -decay * np.cos(k * x)


def lorentz_coefficient(amplitude):  # Lorentz: |v| v -> 8/(3 pi) |V| v (equal energy per cycle)
    return 8.0 / (3.0 * math.pi) * np.asarray(amplitude, float)


class ViscousDamping:
    """Per-section cross-flow drag of a hull at one (wave frequency, speed): the quadratic
    force of the time domain and its Lorentz-linearised form (frequency domain, linear mode).

    ``c`` [kg/m^2 * m = kg/m, times the quadrature weight]: 1/2 rho C_D n Bw w_i per station,
    so that the drag force of station i is -c_i |v_r| v_r."""

    def __init__(self, hull, wave_frequency, forward_speed, omega_e, k, factor=1.0):
        if not (math.isfinite(factor) and factor >= 0.0):
            raise ValueError(f"viscous_damping_factor = {factor} is outside the allowed range "
                             f"[0, inf)")
        db = hull.db
        d = hull.d_rest
        Bw = hull._interp_rows(hull.Bw_levels, d)
        S = hull._interp_rows(hull.S_fine, d)
        M1 = hull._interp_rows(hull.M1_fine, d)
        zc = np.where(S > 0, M1 / np.where(S > 0, S, 1.0), 0.0)
        # keel height: the highest fine draught level at which the section is still dry
        dry = hull.S_fine <= 0.0
        keel = np.where(dry.any(axis=1),
                        hull.fine[np.maximum(dry.cumprod(axis=1).sum(axis=1) - 1, 0)], 0.0)
        depth = np.clip(d - keel, 0.0, None)                       # draught above the keel
        self.drag_coefficient = factor * section_drag_coefficient(Bw, depth, S)
        self.x = hull.x
        self.c = 0.5 * db.rho * hull.n_hulls * self.drag_coefficient * Bw * hull.weights
        self.U = float(forward_speed)
        self.omega_e = float(omega_e)
        ze = np.clip(d - zc, 0.0, None)                             # centroid depth
        self.centroid_depth = ze
        # w(x) = a cw + b sw (a, b as in lookup)
        self.cw, self.sw = wave_velocity_rows(hull.x, ze, wave_frequency, k)
        self.linear = None                        # Lorentz b_eq * weight per station, or None
        # fast path: v_r = P @ (v3 + U xi5, v5, a, b); (F3, F5) = G @ g(v_r)
        self._P = np.column_stack((np.ones_like(self.x), -self.x, -self.cw, -self.sw))
        self._G = np.vstack((-self.c, self.x * self.c))

    # -- time domain ------------------------------------------------------------------------
    def relative_velocity(self, y5, v3, v5, a, b):  # v_r = xi3' - x xi5' + U xi5 - w
        return self._P.dot(np.array((v3 + self.U * y5, v5, a, b)))

    def force(self, y5, v3, v5, a, b):  # F3 = int f_v dx, F5 = -int x f_v dx
        """(heave force, bow-down pitch moment) of the drag: quadratic, or linearised when
        :meth:`set_linear` has been called (then ``linear`` holds b_eq per station)."""
        vr = self.relative_velocity(y5, v3, v5, a, b)
        if self.linear is not None:
            f3, f5 = self._G_lin.dot(vr)
        else:
            g = np.abs(vr)
            g *= vr
            f3, f5 = self._G.dot(g)
        return float(f3), float(f5)

    def set_linear(self, beq):
        """Use the Lorentz-linearised drag f = -beq v_r (beq per station incl. the weight)."""
        self.linear = beq
        self._G_lin = np.vstack((-beq, self.x * beq))

    # -- frequency domain -------------------------------------------------------------------
    def relative_velocity_amplitude(self, H, amplitude):
        """Complex V_r(x) (exp(-i w_e t)) for the complex response H (heave, pitch per unit
        amplitude) and the wave amplitude."""
        w = self.omega_e
        # w(x) = a cw + b sw = Re[(cw + i sw) zeta0 e^{-i th}] (a = zeta0 cos th, b = .. sin th)
        wave = amplitude * (self.cw + 1j * self.sw)
        return (-1j * w * H[0] + (1j * w * self.x + self.U) * H[1]) * amplitude - wave

    def linear_terms(self, beq):
        """B_V, C_V (2x2) and F_V (complex, per unit amplitude) of the linear drag
        f = -beq (xi3' - x xi5' + U xi5 - w) (beq per station incl. the quadrature weight)."""
        x, U = self.x, self.U
        s0, s1, s2 = beq.sum(), np.dot(beq, x), np.dot(beq, x * x)
        B = np.array([[s0, -s1], [-s1, s2]])
        C = np.array([[0.0, U * s0], [0.0, -U * s1]])
        wave = self.cw + 1j * self.sw
        F = np.array([np.dot(beq, wave), -np.dot(beq * x, wave)])
        return B, C, F

    def lorentz(self, system, amplitude, tol=1e-10, max_iter=200):
        """Lorentz-linearised drag for the linear system ``system`` (LinearSystem) at wave
        amplitude ``amplitude``: returns (beq per station, B_V, C_V, F_V, iterations).
        Fixed-point iteration on |V_r| with under-relaxation (monotone in practice)."""
        beq = np.zeros_like(self.c)
        if amplitude <= 0.0 or not np.any(self.c > 0):
            B, C, F = self.linear_terms(beq)
            return beq, B, C, F, 0
        w = system.omega_e
        Z0 = -w * w * (system.M + system.A) - 1j * w * system.B + system.C
        F0 = system.F_FK + system.F_D
        for it in range(1, max_iter + 1):
            B, C, F = self.linear_terms(beq)
            H = np.linalg.solve(Z0 - 1j * w * B + C, F0 + F)
            new = self.c * lorentz_coefficient(np.abs(self.relative_velocity_amplitude(H,
                                                                                    amplitude)))
            change = np.abs(new - beq).max() / max(np.abs(new).max(), 1e-300)
            beq = 0.5 * (beq + new) if it < max_iter else new
            if change < tol:
                beq = new
                break
        B, C, F = self.linear_terms(beq)
        return beq, B, C, F, it
