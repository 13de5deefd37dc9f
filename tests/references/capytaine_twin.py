r"""2D heave coefficients of one or two half-immersed circular cylinders from 3D capytaine runs.

Independent of the project's solver (no import of ``database_builder``/``fmu_src``): the
Green function, discretisation and linear algebra are capytaine's (Delhommeau's 3D deep-water
Green function, constant panels).

Method
------
A horizontal circular cylinder of radius a with its axis in the free surface (half immersed),
axis along x, is meshed for two lengths L1 < L2 (closed with flat semicircular end caps).  The
heave force of a long cylinder is F(L) = L f_2D + E + o(1), E the (length-independent) end
effect, so::

    f_2D ~ (F(L2) - F(L1)) / (L2 - L1)

for the added mass and the damping.  For the twin configuration two such cylinders have their
axes at y = +-separation/2 and heave together: the 2D values are for the *whole twin section*.

Symmetries: the meshes are built as nested ``ReflectionSymmetricMesh`` (planes x = 0 and
y = 0), so capytaine solves 4 blocks of a quarter of the size.  A lid (``lid_mesh``) on the
interior free surface of every cylinder removes the irregular frequencies (extended boundary
integral equation of capytaine).

Conventions
-----------
Deep water, z up, free surface z = 0.  capytaine uses e^{-i omega t} and returns added mass
[kg] and radiation damping [kg/s] for the heave dof of the whole body; divided by the length
difference these are a33 [kg/m] and b33 [kg/(m s)] per unit length, directly comparable with
the 2D solver and with :mod:`references.ursell`.

Solver settings
---------------
``cpt.BEMSolver()`` with the default Delhommeau Green function, ``method="direct"`` (Green's
identity for the potential): the default indirect (source) method is ~3 % high in a33 on these
meshes whereas the direct one agrees with Ursell within ~1 %.

Resolution and lengths (convergence study, single cylinder vs Ursell, 0.25 <= K a <= 2)
----------------------------------------------------------------------------------------
``resolution=(n_theta, dx_over_a)``: n_theta flat panels on each wetted semicircle, panels of
length dx_over_a * a along the axis; the end caps get 3 rings, the lid the same dx and about
n_theta/3 panels across each hull.

* n_theta drives b33 at high frequency (K a = 2: +10 % with 12, +2.9 % with 20, +1.5 % with 24,
  -0.4 % with 32 panels); dx barely matters (0.5 ... 0.8 a);
* length drives the low frequencies: K a = 0.25 is -23 % with (12a, 24a), -9 % with (16a, 32a),
  +2 % with (24a, 48a); for K a >= 0.5 all of them are within ~1.5 %.
* defaults: single cylinder (24, 0.7) with (24a, 48a): a33 within 2.2 %, b33 within 1.5 % of
  Ursell; (36a, 72a) and (32, 0.5) change the 2D values by < 2 % (tested).
* twin cylinders (20, 0.8) with (16a, 32a): 1040 + 360 (lid) and 1840 + 720 panels, solved as
  4 symmetric blocks; 12 frequencies x 2 separations take ~50-60 s on this 2-core machine
  (capytaine runs single-threaded here; with joblib installed ``solve_all(n_jobs=2)`` would
  halve that).

Limitation (twin): near the gap resonance (s/a = 3: 0.55 < K a < 1.1, s/a = 5:
0.35 < K a < 0.85, and s/a = 5, K a > 1.8 approaching the second gap mode) the gap of a finite
3D body is a wave guide whose longitudinal modes make F(L) non-linear in L; (12a, 24a) and
(16a, 32a) then give very different and even negative "2D" damping.  Only the location of the
resonance (damping peak, negative added mass) is reproduced there; use the 2D multipole
solution :func:`references.ursell.twin_semicircle_heave` (energy balance and Kramers-Kronig
verified through the resonance) as the reference inside the band.
"""
from __future__ import annotations

import contextlib
import logging
import time

import numpy as np

import capytaine as cpt

__all__ = [
    "half_cylinder_quarter_meshes",
    "cylinders_body",
    "heave_coefficients_3d",
    "twin_cylinder_2d_from_3d",
    "single_cylinder_2d_from_3d",
]

LOG = logging.getLogger(__name__)


def _quad_grid(p, nu, nv):
    """Quadrilateral faces of a (nu+1) x (nv+1) node grid p[i, j] flattened row-major."""
    faces = []
    for i in range(nu):
        for j in range(nv):
            a = i * (nv + 1) + j
            faces.append([a, a + nv + 1, a + nv + 2, a + 1])
    return np.asarray(faces)


def _orient_outward(vertices, faces, inward_point_fn):
    """Flip faces whose normal points towards the interior (towards inward_point_fn(center))."""
    v = vertices[faces]
    c = v.mean(axis=1)
    n = np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1])
    out = c - inward_point_fn(c)
    flip = np.einsum("ij,ij->i", n, out) < 0
    faces = faces.copy()
    faces[flip] = faces[flip][:, ::-1]
    return faces


def half_cylinder_quarter_meshes(radius, length, y_center, theta_range, n_theta, dx,
                                 n_rings=3, lid_z=0.0):
    """Hull and lid meshes (capytaine ``Mesh``) of the part x >= 0 of a half-immersed cylinder.

    The wetted arc is theta in theta_range (theta from the downward vertical, y = yc + a sin t,
    z = -a cos t); (-pi/2, pi/2) is the whole wetted semicircle, (0, pi/2) its y >= yc half.
    """
    a = float(radius)
    half_L = 0.5 * float(length)
    nx = max(1, int(round(half_L / dx)))
    t0, t1 = theta_range
    xs = np.linspace(0.0, half_L, nx + 1)
    ts = np.linspace(t0, t1, n_theta + 1)
    X, T = np.meshgrid(xs, ts, indexing="ij")
    side = np.column_stack([X.ravel(), y_center + a * np.sin(T.ravel()), -a * np.cos(T.ravel())])
    side_faces = _quad_grid(side, nx, n_theta)
    side_faces = _orient_outward(side, side_faces,
                                 lambda c: np.column_stack([c[:, 0], np.full(len(c), y_center),
                                                            np.zeros(len(c))]))
    # end cap at x = L/2 (normal +x): polar grid, rings x sectors, centre collapsed
    rs = np.linspace(0.0, a, n_rings + 1)
    R, T2 = np.meshgrid(rs, ts, indexing="ij")
    cap = np.column_stack([np.full(R.size, half_L), y_center + R.ravel() * np.sin(T2.ravel()),
                           -R.ravel() * np.cos(T2.ravel())])
    cap_faces = _quad_grid(cap, n_rings, n_theta)
    cap_faces = _orient_outward(cap, cap_faces,
                                lambda c: c - np.array([1.0, 0.0, 0.0]))
    vertices = np.vstack([side, cap])
    faces = np.vstack([side_faces, cap_faces + len(side)])
    hull = cpt.Mesh(vertices, faces, name="hull_quarter")

    # lid: z = lid_z, x in [0, L/2], y across the (part of the) waterline
    y0 = y_center + a * np.sin(t0)
    y1 = y_center + a * np.sin(t1)
    ny = max(2, int(np.ceil(abs(y1 - y0) / (np.pi * a / n_theta * 1.5))))
    ys = np.linspace(y0, y1, ny + 1)
    XL, YL = np.meshgrid(xs, ys, indexing="ij")
    lidv = np.column_stack([XL.ravel(), YL.ravel(), np.full(XL.size, lid_z)])
    lid_faces = _quad_grid(lidv, nx, ny)
    v = lidv[lid_faces]
    nz = np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1])[:, 2]
    lid_faces[nz > 0] = lid_faces[nz > 0][:, ::-1]      # normals pointing down (capytaine)
    lid = cpt.Mesh(lidv, lid_faces, name="lid_quarter")
    return hull, lid


def cylinders_body(radius, length, separation=None, n_theta=12, dx_over_a=0.5, lid=True):
    """capytaine FloatingBody (heave dof) of one (separation=None) or two cylinders."""
    a = float(radius)
    dx = dx_over_a * a
    if separation is None:
        hull_q, lid_q = half_cylinder_quarter_meshes(a, length, 0.0, (0.0, np.pi / 2),
                                                     max(1, n_theta // 2), dx)
    else:
        if separation <= 2 * a:
            raise ValueError("cylinders overlap")
        hull_q, lid_q = half_cylinder_quarter_meshes(a, length, 0.5 * separation,
                                                     (-np.pi / 2, np.pi / 2), n_theta, dx)

    def sym(m):
        return cpt.ReflectionSymmetricMesh(cpt.ReflectionSymmetricMesh(m, plane="yOz"),
                                           plane="xOz")

    with _quiet_capytaine():
        body = cpt.FloatingBody(mesh=sym(hull_q), lid_mesh=sym(lid_q) if lid else None,
                                dofs=cpt.rigid_body_dofs(only=["Heave"]),
                                name="cylinders")
    return body


_SOLVER = None


@contextlib.contextmanager
def _quiet_capytaine(level=logging.ERROR):
    """Silence capytaine's warnings (mesh-resolution hints, ...) during our runs only."""
    lg = logging.getLogger("capytaine")
    old = lg.level
    lg.setLevel(level)
    try:
        yield
    finally:
        lg.setLevel(old)


def _solver():
    global _SOLVER
    if _SOLVER is None:
        _SOLVER = cpt.BEMSolver()
    return _SOLVER


def heave_coefficients_3d(body, omegas, rho=1000.0, g=9.81, method="direct"):
    """Heave added mass [kg] and damping [kg/s] of a capytaine body at the given omegas."""
    problems = [cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=float(w),
                                     rho=rho, g=g, water_depth=np.inf)
                for w in np.atleast_1d(omegas)]
    with _quiet_capytaine():
        results = _solver().solve_all(problems, method=method, progress_bar=False)
    # solve_all returns the results in the order of the problems
    A = np.array([r.added_mass["Heave"] for r in results], dtype=float)
    B = np.array([r.radiation_damping["Heave"] for r in results], dtype=float)
    return A, B


def _two_lengths(radius, separation, omegas, lengths, rho, g, resolution, lid):
    n_theta, dx_over_a = resolution
    L1, L2 = lengths
    if not L2 > L1:
        raise ValueError("lengths must be (L1, L2) with L1 < L2")
    t0 = time.perf_counter()
    out = {}
    F = []
    npan = []
    for L in (L1, L2):
        body = cylinders_body(radius, L, separation, n_theta=n_theta, dx_over_a=dx_over_a,
                              lid=lid)
        npan.append((body.mesh.nb_faces,
                     body.lid_mesh.nb_faces if body.lid_mesh is not None else 0))
        F.append(heave_coefficients_3d(body, omegas, rho=rho, g=g))
    (A1, B1), (A2, B2) = F
    out["omega"] = np.asarray(omegas, float)
    out["K"] = out["omega"] ** 2 / g
    out["a33_2d"] = (A2 - A1) / (L2 - L1)
    out["b33_2d"] = (B2 - B1) / (L2 - L1)
    out["a33_3d"] = (A1, A2)
    out["b33_3d"] = (B1, B2)
    out["lengths"] = (L1, L2)
    out["panels"] = npan
    out["runtime_s"] = time.perf_counter() - t0
    return out


def twin_cylinder_2d_from_3d(radius, separation, omegas, lengths=None, rho=1000.0, g=9.81,
                             resolution=(20, 0.8), lid=True):
    """2D heave a33, b33 (whole twin section, per unit length) of two half-immersed cylinders.

    radius a [m]; axes on z = 0 along x at y = +-separation/2 [m]; omegas [rad/s];
    lengths (L1, L2) [m], default (16 a, 32 a); resolution (n_theta, dx/a): n_theta panels on
    each wetted semicircle, panel length dx along the axis.

    Returns a dict: 'omega', 'K' (= omega^2/g), 'a33_2d' [kg/m], 'b33_2d' [kg/(m s)], the raw
    3D values 'a33_3d', 'b33_3d' (for L1 and L2, [kg], [kg/s]), 'lengths', 'panels' (hull, lid
    for L1 and L2, full body) and 'runtime_s'.

    Valid (2D values within ~2 % in a33, ~5 % in b33 of the 2D multipole solution
    :func:`references.ursell.twin_semicircle_heave`) away from the gap resonance only; inside
    the resonance band (s/a = 3: 0.55 < K a < 1.1; s/a = 5: 0.35 < K a < 0.85 and K a > 1.8)
    longitudinal gap modes of the finite 3D channel make F(L) non-linear in L and the
    differencing fails -- the location of the resonance (damping peak, negative added mass) is
    still reproduced.
    """
    a = float(radius)
    if lengths is None:
        lengths = (16.0 * a, 32.0 * a)
    return _two_lengths(a, float(separation), omegas, tuple(map(float, lengths)), rho, g,
                        resolution, lid)


def single_cylinder_2d_from_3d(radius, omegas, lengths=None, rho=1000.0, g=9.81,
                               resolution=(24, 0.7), lid=True):
    """2D heave a33, b33 per unit length of one half-immersed cylinder (radius a, axis on z = 0).

    lengths (L1, L2) [m], default (24 a, 48 a); see :func:`twin_cylinder_2d_from_3d` for the
    other arguments and the returned dict.  Agreement with Ursell's 2D solution: within 2.2 %
    (a33) and 1.5 % (b33) for 0.25 <= K a <= 2 (see tests/test_references.py); below
    K a ~ 0.2 the cylinders are too short compared with the wavelength.
    """
    a = float(radius)
    if lengths is None:
        lengths = (24.0 * a, 48.0 * a)
    return _two_lengths(a, None, omegas, tuple(map(float, lengths)), rho, g, resolution, lid)
