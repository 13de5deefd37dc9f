"""The whole sea (issue 18, section 4): the waves carry every component of the spectrum, only the
exciting forces need the database, and the example database covers the seas at the heave
resonance.  References: the spectrum's own Hs and its integral over the database range, a sea
of only the components inside the range (the forces must not see the others), and the
frequency-domain RAOs of the example hull (where the resonance is)."""
import math
from pathlib import Path

import numpy as np
import pytest

from fmu_src.database import load_database
from fmu_src.frequency_domain import linear_raos
from fmu_src.model import wave_frequency_range
from fmu_src.sea_simulator import SeaSimulator
from fmu_src.sea_state import jonswap_spectrum

ROOT = Path(__file__).resolve().parents[1]
HS, TP, N = 0.06, 1.4, 150


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The small Wigley database (wave frequencies 1.5-7.5 rad/s): about 10 % of the energy of
    the Tp 1.4 s sea lies above its range."""
    from synthetic_database import write_small_wigley_database
    return load_database(write_small_wigley_database(tmp_path_factory.mktemp("sea") / "s.nc"))


def sea(db, **kw):
    p = dict(sea_state="jonswap", significant_wave_height=HS, peak_period=TP, wave_seed=3,
             wave_components=N, mode="linear", ramp_periods=0.0, max_step_fraction=0.15)
    p.update(kw)
    return SeaSimulator(db, **p)


def energy_outside(db, U, hs=HS, tp=TP):
    """1 - int_lo^hi S dw / m0: the spectrum's energy outside the database range at speed U."""
    lo, hi = wave_frequency_range(db, U)
    w = np.linspace(lo, hi, 200001)
    return 1.0 - np.trapezoid(jonswap_spectrum(w, hs, tp), w) / (hs / 4.0) ** 2


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_wave_elevation_is_the_whole_sea(small, seed):
    """4 sigma of the wave_elevation_cg record = Hs within 2 % although 10 % of the energy lies
    outside the database (leaving it out would give 4 sigma = 0.95 Hs)."""
    sim = sea(small, wave_seed=seed)
    assert energy_outside(small, 0.0) > 0.08
    t = np.arange(0.0, 3000.0, 0.1)
    z = np.array([sim.wave_elevation(0.0, ti) for ti in t])
    assert 4.0 * z.std() == pytest.approx(HS, rel=0.02)
    assert sim.outputs()["wave_elevation_cg"] == pytest.approx(z[0], abs=1e-15)
    assert 4.0 * math.sqrt(sim.radiation.sea.variance) == pytest.approx(HS, rel=1e-5)


@pytest.mark.parametrize("froude", [0.0, 0.4])
def test_dropped_fraction_is_the_energy_outside_the_database(small, froude):
    """dropped_wave_energy_fraction = the spectrum's energy outside the database range at this
    speed (the N components inside hold the rest; after a speed change that moves the range the
    masked components' share is within 1/N of it; here the range stays)."""
    U = froude * math.sqrt(small.g * small.length)
    sim = sea(small, forward_speed=U)
    ref = energy_outside(small, U)
    assert ref > 0.08
    assert sim.radiation.sea.frequency.size > N
    assert sim.outputs()["dropped_wave_energy_fraction"] == pytest.approx(ref, abs=1e-5)
    sim.set_forward_speed(0.5 * U + 0.3)
    assert sim.outputs()["dropped_wave_energy_fraction"] == pytest.approx(
        energy_outside(small, 0.5 * U + 0.3), abs=1e-5)


@pytest.mark.parametrize("mode", ["linear", "quasi_nonlinear"])
def test_forces_use_only_the_components_inside_the_database(small, tmp_path, mode):
    """The motions and exciting forces of the whole sea equal those of a table sea of only its
    components inside the database range (same frequencies, amplitudes, phases) in linear
    mode; the elevations differ by the components outside.  In quasi-non-linear mode the
    outside components also move the instantaneous draughts, so the forces differ."""
    whole = sea(small, mode=mode)
    lo, hi = wave_frequency_range(small, 0.0)
    c = whole.radiation.sea
    inside = (c.frequency >= lo) & (c.frequency <= hi)
    assert 0 < np.count_nonzero(~inside) < N
    table = tmp_path / "inside.txt"
    np.savetxt(table, np.column_stack((c.frequency, c.amplitude, c.phase))[inside])
    part = sea(small, mode=mode, sea_state="table", wave_table=str(table))
    assert part.outputs()["dropped_wave_energy_fraction"] == 0.0
    assert part.radiation._hmax == whole.radiation._hmax    # the step follows the forced components
    names = ("heave", "pitch", "heave_force_froude_krylov", "heave_force_diffraction",
             "pitch_moment_froude_krylov", "pitch_moment_diffraction")
    diff = {n: 0.0 for n in names}
    dz = 0.0
    for _ in range(40):
        whole.step(0.05)
        part.step(0.05)
        a, b = whole.outputs(), part.outputs()
        for n in names:
            diff[n] = max(diff[n], abs(a[n] - b[n]) / (abs(b[n]) + 1e-300))
        dz = max(dz, abs(a["wave_elevation_cg"] - b["wave_elevation_cg"]))
    assert dz > 0.05 * HS
    if mode == "linear":
        assert max(diff.values()) < 1e-9, diff
    else:
        assert diff["heave_force_froude_krylov"] > 1e-6


# ------------------------------------------------------------------ the example database grid
from build_script import load_build_script as _build_module  # noqa: E402


def heave_resonance(db, U):
    """Wave frequency w0 of the heave resonance at speed U: the undamped natural frequency, the
    lowest encounter frequency where C33 - w_e^2 (M33 + A33(w_e)) of the frequency-domain
    system (eqs. 6-13, 21) changes sign, refined by linear interpolation on a 0.007 rad/s grid.
    (The peak of |xi3 C33 / F3| is not used: with the gap damping lid the Fn 0 response per unit
    force has no interior maximum in the test database's range.)"""
    lo, hi = wave_frequency_range(db, U)

    def detuning(w):
        r = linear_raos(db, w, U)
        return np.array([s.C[0, 0] - s.omega_e ** 2 * (s.M[0, 0] + s.A[0, 0]) for s in r.systems])

    w = np.linspace(lo, hi, 50)
    d = detuning(w)
    i = int(np.argmax(d <= 0))
    assert d[0] > 0 and d[i] <= 0                  # a resonance inside the range, not an end
    w = np.linspace(w[i - 1], w[i], 41)            # refined: 0.003 rad/s
    d = detuning(w)
    j = int(np.argmax(d <= 0))
    return float(w[j - 1] + (w[j] - w[j - 1]) * d[j - 1] / (d[j - 1] - d[j]))


@pytest.mark.parametrize("froude", [0.0, 0.677])
def test_example_database_covers_the_heave_resonance_sea(wigley_db, froude):
    """The axes that ``python build.py`` writes (database_grid: default_grid and the tails of
    extend_axis)
    hold >= 99 % of the energy of a JONSWAP sea whose Tp is at the example's heave resonance
    (found on the 60-frequency test database of the same hull): at Fn 0.677 the encounter
    frequency of the short waves (omega axis), at Fn 0 their wave number (wavenumber axis)."""
    build = _build_module()
    from database_builder.hull import load_hull
    opts = {dest: default for dest, _, _, default, _ in build.GRID_OPTIONS}
    hull = load_hull(ROOT / "examples" / "wigley_catamaran.toml")
    axes = build.database_grid(hull, opts)
    g = build.database_grid(hull, {**opts, "tail_encounter_frequency": 0.0,
                                   "tail_wavenumber": 0.0})
    U = froude * math.sqrt(wigley_db.g * wigley_db.length)
    tp = 2.0 * math.pi / heave_resonance(wigley_db, U)

    class Axes:       # what wave_frequency_range reads of a database
        omega, wavenumber, g = axes.omega, axes.wavenumber, wigley_db.g

    assert 1.0 - energy_outside(Axes, U, 1.0, tp) >= 0.99
    # without the tails the same sea loses far more than 1 %
    Axes.omega, Axes.wavenumber = g.omega, g.wavenumber
    assert energy_outside(Axes, U, 1.0, tp) > 0.03


def test_elevation_spectrum_at_speed_has_the_encounter_jacobian(small):
    """At speed the wave_elevation_cg record, a function of the encounter frequency, has the
    spectrum S_e(w_e) = S(w0) / (1 + 2 w0 U / g) (energy conserved: S_e dw_e = S dw0,
    dw_e/dw0 = 1 + 2 w0 U / g): a Welch estimate over 4000 s, averaged over bands of 0.17
    rad/s, matches it within 10 % of its peak where S_e > 20 % of the peak; there the Jacobian
    is about 2 (S(w0) alone would be twice too high)."""
    from scipy.signal import welch
    U = 0.226 * math.sqrt(small.g * small.length)
    sim = sea(small, forward_speed=U, wave_components=400)
    dt = 0.05
    t = np.arange(0.0, 4000.0, dt)
    c = sim.radiation.sea
    we = c.encounter_frequency(U, small.g)
    z = np.array([sim.wave_elevation(0.0, ti) for ti in t[:5]])
    zf = np.concatenate([np.cos(np.outer(tc, we) + c.phase).dot(c.amplitude)   # the same
                         for tc in np.array_split(t, 40)])                      # sum, in blocks
    np.testing.assert_allclose(z, zf[:5], rtol=0, atol=1e-14)
    f, P = welch(zf, fs=1.0 / dt, nperseg=4096)
    m = 11                                   # band averages over 11 bins (0.17 rad/s): the
    nb = f.size // m                         # record is a sum of lines
    w_e = 2.0 * math.pi * f[:nb * m].reshape(nb, m).mean(axis=1)
    Pw = P[:nb * m].reshape(nb, m).mean(axis=1) / (2.0 * math.pi)      # per rad/s
    w0 = (np.sqrt(1.0 + 4.0 * U * w_e / small.g) - 1.0) * small.g / (2.0 * U)
    jac = 1.0 + 2.0 * w0 * U / small.g
    Se = jonswap_spectrum(w0, HS, TP) / jac
    sel = Se > 0.2 * Se.max()
    err = np.abs(Pw[sel] - Se[sel]).max() / Se.max()
    assert err < 0.10, err
    assert jac[np.argmax(Se)] > 1.9
