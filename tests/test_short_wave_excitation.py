"""Where strip theory departs from capytaine 3D at short waves, Fn 0 (issue 18 item 1;
docs/validation/gap_damping.md "Where the remaining error comes from"): the Froude-Krylov
excitation agrees with 3D, and the 2D diffraction is the whole of the short-wave RAO error.

Reference: capytaine's results cached in tests/references/capytaine_<hull>_fn0.json (radiation,
Froude-Krylov and diffraction parts, RAOs; independent of the project's solver).  Our side:
fmu_src.frequency_domain.linear_raos on the database ``python build.py`` ships (default gap
damping lid)."""
from __future__ import annotations

import numpy as np
import pytest

from fmu_src.frequency_domain import linear_raos
from references.capytaine_fn0_cache import load


@pytest.fixture(scope="module")
def both(shipped_db):
    ref = load("wigley_catamaran")
    if "F3_FK" not in ref:
        pytest.skip("capytaine cache without the exciting-force parts: regenerate it "
                    "(python -m tests.references.capytaine_fn0_cache wigley_catamaran)")
    w0 = ref["omega0"]
    return ref, linear_raos(shipped_db, w0, 0.0), w0


def test_froude_krylov_excitation_equals_capytaine(both):
    """The incident-wave pressure integrated over the hull: strip theory's F3 and M5
    Froude-Krylov parts (the sectional integrals, eq. 16 with the horizontal moment) equal
    capytaine's 3D integral within 1 % of its largest value at every frequency (measured 0.2 %
    and 0.9 %: the 21-station longitudinal integration), including the near-cancellation of
    the heave force at 5.5 rad/s (1.2 % of its long-wave value)."""
    ref, r, _ = both
    for j, key in ((0, "F3_FK"), (1, "M5_FK")):
        ours = np.array([s.F_FK[j] for s in r.systems])
        cpt = ref[key]
        assert np.abs(ours - cpt).max() < 0.01 * np.abs(cpt).max(), key


def test_short_wave_rao_error_is_the_2d_diffraction(both):
    """The 2-DOF equations of strip theory with ONLY the diffraction part of F3 and M5 taken
    from capytaine remove at least 80 % of strip theory's RAO error at the short-wave points
    where it is worst (heave 5.5 rad/s, pitch 6.625 rad/s; pitch per unit wave slope), so the
    2D head-sea diffraction is the cause there and everything else strip theory computes
    (added mass, damping, Froude-Krylov force, mass, restoring) is near 3D.  Measured on the
    shipped (graded-axis) database: strip theory 7.6 % / 6.4 % of the peak, with capytaine's
    diffraction 1.0 % / 0.6 % (86 % / 91 % removed).  The rest is strip theory's radiation:
    with the solver's exact 2D a33, b33 at these two frequencies (not interpolated) it is
    1.09 % / 0.57 %; the 0.6 % heave of the uniform-axis database was in part its own
    interpolation error at 5.5 rad/s (midship a33 -7.5 there against -1.3 exact,
    docs/validation/gap_damping.md)."""
    ref, r, w0 = both
    k = w0 ** 2 / 9.81
    hybrid = np.empty((w0.size, 2), complex)
    for i, (s, w) in enumerate(zip(r.systems, w0)):
        F = s.F_FK + np.array([ref["F3_D"][i], ref["M5_D"][i]])
        Z = -w * w * (s.M + s.A) - 1j * w * s.B + s.C
        hybrid[i] = np.linalg.solve(Z, F)
    peaks = (np.abs(ref["heave"]).max(), np.abs(ref["pitch"] / k).max())
    for j, q, at in ((0, "heave", 5.5), (1, "pitch", 6.625)):
        i = int(np.argmin(np.abs(w0 - at)))
        scale = 1.0 if j == 0 else k[i]
        cpt = abs(ref[q][i]) / scale
        ours = abs((r.heave, r.pitch)[j][i]) / scale
        mixed = abs(hybrid[i, j]) / scale
        print(f"{q} at {at} rad/s: strip theory {100 * abs(ours - cpt) / peaks[j]:.1f} %, "
              f"with capytaine's diffraction {100 * abs(mixed - cpt) / peaks[j]:.1f} % of the peak")
        assert abs(mixed - cpt) < 0.2 * abs(ours - cpt), q
