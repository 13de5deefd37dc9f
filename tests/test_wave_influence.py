"""The builder's fast assembly of the wave parts of the influence matrices
(`green.wave_influence`: frequency-independent factors, the panels as one node chain, one
difference pass, both images summed before the division by K) against the per-set reference form
`green.wave_panel_integrals` (itself checked against Gauss quadrature of the point Green function
in test_section_solver.py), summed over the section and its mirror image: the same matrices to
round-off, on a twin section with interior and gap lids and on a monohull half, over the
builder's frequency range (K = 0.2 ... 370 rad/m: 1.5 ... 60 rad/s), and through the general path
for panels that do not form one chain."""
import numpy as np
import pytest

from database_builder.expint import exp_e1_plus_log
from database_builder.green import wave_influence, wave_panel_integrals
from database_builder.section import _influence, panel_section

K = np.geomspace(0.2, 370.0, 13)
EPS = np.finfo(float).eps


def wigley_contour(B=0.3, T=0.1875, top=0.15, n=60):
    zp = np.linspace(-T, top, n)
    yo = np.where(zp < 0, 0.5 * B * (1 - (zp / T) ** 2), 0.5 * B)
    return np.r_[-yo[::-1], yo[1:]], np.r_[zp[::-1], zp[1:]] + T


def rounding_scale(inf, sources):
    """Per frequency, the size of what is rounded: each entry is a sum of differences of
    P(Kw) and e^{Kw} at the panel ends (times factors of modulus <= 2 and 2π), so its round-off
    is a few ε of max(2|P| + 2π|e^{Kw}|) over the field points and nodes; I_w carries 1/K."""
    big = 0.0
    for node_y, node_z, _, _ in sources:
        w = (inf.fz[:, None] + node_z[None, :]) + 1j * np.abs(inf.fy[:, None] - node_y[None, :])
        Kw = K[:, None, None] * w
        big = np.maximum(big, (2 * np.abs(exp_e1_plus_log(Kw))
                               + 2 * np.pi * np.abs(np.exp(Kw))).max(axis=(1, 2)))
    return big / K, big


def reference(inf, sources):
    """Σ over the sets of I_w, and of ny J_y + nz J_z on the body rows."""
    nb = inf.panels.n_body
    pot = dn = 0.0
    for node_y, node_z, ia, ib in sources:
        i_w, j_y, j_z = wave_panel_integrals(K, inf.fy, inf.fz, node_y, node_z, ia, ib)
        pot = pot + i_w
        dn = dn + (inf.ny[None, :nb, None] * j_y[:, :nb] + inf.nz[None, :nb, None] * j_z[:, :nb])
    return pot, dn


@pytest.mark.parametrize("case", ["twin with gap lid", "monohull half"])
def test_fast_assembly_equals_the_per_set_panel_integrals(case):
    y, z = wigley_contour()
    if case == "twin with gap lid":
        panels = panel_section(y, z, 0.1875, 0.9, n_body=40, n_gap=16)
        assert panels.n_gap == 16 and panels.n_lid > 0
    else:
        panels = panel_section(y, z, 0.1875, 0.0, n_body=20, n_gap=0)
    inf = _influence(panels)
    sources = [(s.node_y, s.node_z, s.ia, s.ib) for s in inf.sources]
    ref_pot, ref_dn = reference(inf, sources)
    pot, dn = wave_influence(K, inf.fy, inf.fz, inf.ny, inf.nz, panels.n_body, sources)
    # both are the same sums grouped differently: round-off, 16 ε of what is rounded (a wrong
    # sign, factor or piece anywhere would be of the size of the entries, ~1e12 times more)
    for got, ref, scale in zip((pot, dn), (ref_pot, ref_dn), rounding_scale(inf, sources)):
        err = np.abs(got - ref).max(axis=(1, 2))
        assert np.all(err <= 16 * EPS * scale), (err / (EPS * scale)).round(2)
        assert np.all(16 * EPS * scale < 1e-10 * np.abs(ref).max(axis=(1, 2)))


def test_panels_that_are_no_chain_take_the_general_path():
    """The same section with its panels listed in reverse order (no node chain: each panel's
    nodes gathered, the sets summed in the compact layout): the same matrices."""
    y, z = wigley_contour()
    panels = panel_section(y, z, 0.15, 0.9, n_body=20, n_gap=8)
    inf = _influence(panels)
    chained = [(s.node_y, s.node_z, s.ia, s.ib) for s in inf.sources]
    shuffled = [(ny_, nz_, ia[::-1].copy(), ib[::-1].copy()) for ny_, nz_, ia, ib in chained]
    pot, dn = wave_influence(K, inf.fy, inf.fz, inf.ny, inf.nz, panels.n_body, chained)
    pot_s, dn_s = wave_influence(K, inf.fy, inf.fz, inf.ny, inf.nz, panels.n_body, shuffled)
    # the reversed panel order reverses the columns
    for got_s, got, scale in zip((pot_s, dn_s), (pot, dn), rounding_scale(inf, chained)):
        assert np.all(np.abs(got_s[..., ::-1] - got).max(axis=(1, 2)) <= 16 * EPS * scale)
