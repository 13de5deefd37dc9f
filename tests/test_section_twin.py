"""Twin sections: hydrodynamic interaction between the demi-hulls and the gap resonance, against
the 2D multipole solution of two semicircles (Wang & Wahab's expansion, tests/references) and,
as a fully independent 3D method, capytaine on two long cylinders with end effects removed by
differencing two lengths."""
import numpy as np
import pytest

from database_builder.section import solve_section
from references.ursell import twin_semicircle_heave

G = 9.81
KA = np.array([0.3, 0.4, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0, 1.5, 2.0])
# frequencies outside the gap-resonance bands of each separation (from the 2D reference)
AWAY = {3.0: (0.3, 0.4, 0.5, 0.9, 1.0, 1.5, 2.0), 5.0: (0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0, 1.5, 2.0)}
# where the 3D differencing of capytaine is valid: outside the bands in which longitudinal modes
# of the finite 3D gap make the force non-linear in the length (tests/references/capytaine_twin)
AWAY_3D = {3.0: (0.3, 0.4, 0.5, 1.5, 2.0), 5.0: (0.9, 1.0, 1.5)}


def semicircle(a=1.0):
    th = np.linspace(-np.pi / 2, np.pi / 2, 801)
    return a * np.sin(th), a - a * np.cos(th)


@pytest.fixture(scope="module")
def ours():
    y, z = semicircle()
    return {sep: solve_section(y, z, 1.0, sep, np.sqrt(KA * G), [], rho=1.0)
            for sep in (3.0, 5.0)}


@pytest.mark.parametrize("sep", [3.0, 5.0])
def test_twin_semicircles_match_2d_multipoles(ours, sep):
    r = ours[sep]
    ref = np.array([twin_semicircle_heave(k, sep) for k in KA])
    scale = np.pi                     # ρ × (area of both half-circles), ρ = a = 1
    away = np.isin(KA, AWAY[sep])
    for v, v_ref in ((r.added_mass, ref[:, 0]), (r.radiation_damping, ref[:, 1])):
        # within 3 % of the value, or of ρ·area where the value is small
        assert np.all((np.abs(v - v_ref) < 0.03 * np.maximum(np.abs(v_ref), scale))[away])
    # the gap resonance (negative added mass, damping peak) is resolved at the same frequency
    assert KA[np.argmax(r.radiation_damping)] == KA[np.argmax(ref[:, 1])]
    np.testing.assert_array_equal(r.added_mass < 0, ref[:, 0] < 0)
    # even inside the resonance band the values agree within 15 % of the peak
    assert np.max(np.abs(r.radiation_damping - ref[:, 1])) < 0.15 * ref[:, 1].max()


@pytest.mark.slow
def test_twin_semicircles_match_capytaine_3d(ours):
    pytest.importorskip("capytaine")
    from references.capytaine_twin import twin_cylinder_2d_from_3d
    for sep in (3.0, 5.0):
        cpt = twin_cylinder_2d_from_3d(1.0, sep, np.sqrt(KA * G), rho=1.0)
        r = ours[sep]
        away = np.isin(KA, AWAY_3D[sep])
        for ours_v, ref_v in ((r.added_mass, cpt["a33_2d"]), (r.radiation_damping, cpt["b33_2d"])):
            # within 5 % (of the value, or of the section's ρ·area where the value is small)
            tol = 0.05 * np.maximum(np.abs(ref_v), np.pi)
            assert np.all(np.abs(ours_v - ref_v)[away] < tol[away]), (sep, ours_v, ref_v)
        assert KA[np.argmax(r.radiation_damping)] == KA[np.argmax(cpt["b33_2d"])]
