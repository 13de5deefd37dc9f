"""The hydrostatic force of eqs. (21)-(23) at a state, written once for both radiation models
(issue 19):

* :func:`hydrostatic_force`  the force relative to rest from the terms h3, h5, hl, hq3, hq5 of
  the exact small-angle buoyancy integral (fmu_src.hydrostatics.hydrostatic_force_terms): every
  stage of both models (the frequency model's and the memory model's reference ``_rhs``, the
  memory model's fused stage) calls it;
* :class:`HydrostaticRows`   those terms at the calm-water draughts of (heave, pitch): the
  hydrostatic rows of :func:`fmu_src.hull_tables.lookup` (its static rows, the columns
  :data:`HYDROSTATIC_COLUMNS`) gathered alone on a uniform fine grid (else ``lookup`` itself):
  the memory model's stages, which need nothing else of the lookup.  The frequency model's
  stage reads the same rows inside its one fused ``lookup`` of every column (the equal result
  is tested, tests/test_simulator_factory.py): a second gather would cost its hot path.
"""
from __future__ import annotations

import numpy as np

from .hull_tables import Y_NAMES, PreparedTables, lookup

__all__ = ["HYDROSTATIC_COLUMNS", "HYDROSTATIC_SLICE", "HydrostaticRows", "hydrostatic_force"]

HYDROSTATIC_COLUMNS = ("h3", "h5", "hl", "hq3", "hq5")
#: their place in lookup's Y_NAMES
HYDROSTATIC_SLICE = slice(Y_NAMES.index("h3"), Y_NAMES.index("hq5") + 1)
assert Y_NAMES[HYDROSTATIC_SLICE] == HYDROSTATIC_COLUMNS


def hydrostatic_force(H3, H5, HL, HQ3, HQ5, y5, h3_rest, h5_rest, f3=0.0, f5=0.0):  # eqs. (21)-(23)
    """(F3, F5) = (h3 - h3(rest) + hq3 xi5^2, h5 - h5(rest) + (hl + hq5 xi5) xi5) added to
    (f3, f5) (a stage's other forces, summed in this order: f3 + h3 - h3(rest) + ...)."""
    return f3 + H3 - h3_rest + HQ3 * y5 * y5, f5 + H5 - h5_rest + (HL + HQ5 * y5) * y5


class HydrostaticRows:
    """The hydrostatic terms (h3, h5, hl, hq3, hq5) of :func:`lookup` at the calm-water draughts
    d_rest - (xi3 - x xi5) of the prepared tables ``prep`` (their static rows: the same rows,
    clip and linear interpolation), ``terms(heave, pitch)`` a list; ``rest``: (h3, h5) at rest
    by the same arithmetic (so that the force is exactly 0 there)."""

    def __init__(self, prep: PreparedTables, n_x):
        self._prep = prep
        cols = [Y_NAMES.index(c) for c in HYDROSTATIC_COLUMNS]
        ny = len(Y_NAMES)
        rows = np.empty((n_x, 2 * len(cols)))                       # the gathered rows
        self._fast = (np.ascontiguousarray(prep.P[n_x:, :3]), prep.lo[n_x:].copy(),
                      prep.hi[n_x:].copy(),
                      np.ascontiguousarray(prep.table[:, cols + [ny + c for c in cols]]),
                      np.ones(2 * n_x), np.ones(3), rows,
                      rows.reshape(2 * n_x, len(cols))) if prep.uniform else None
        self.rest = tuple(self.terms(0.0, 0.0)[:2])

    def terms(self, y3, y5):  # eqs. (21)-(23): the terms of hydrostatics.hydrostatic_force_terms
        if self._fast is None:
            return lookup(self._prep, y3, y5, 0.0, 0.0)[HYDROSTATIC_SLICE]
        P, lo, hi, tab, w2, yv, rows, rows2 = self._fast
        yv[1], yv[2] = y3, y5           # (1, heave, pitch)
        us = P.dot(yv)
        np.fmax(us, lo, out=us)         # NaN -> the bottom row, as in C (hull_tables.lookup)
        np.fmin(us, hi, out=us)
        js = us.astype(np.intp)
        np.subtract(us, js, out=w2[1::2])
        tab.take(js, axis=0, out=rows)
        return w2.dot(rows2).tolist()
