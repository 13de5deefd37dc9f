"""Issue 18 item 3: one memory fit (fmu_src/memory_radiation.py) on the database ``python build.py``
ships, held to the frequency-domain RAO of the same formulation (fmu_src.memory_speed.memory_raos
with the database's coefficients, linear between samples: the model the FMUs run with
radiation_model = frequency, in the form of the memory model) and to its kernel-memory limit.
The full figures (every sample, three points between each pair, seeds 1-10) are in
benchmarks/bench_memory_speed.py --checks-only; docs/time_domain.md 13.3 has them."""
import math

import numpy as np
import pytest

from fmu_src.memory_radiation import fit_rows, memory_fit_problem
from fmu_src.memory_speed import memory_raos
from fmu_src.model import wave_frequency_range
from fmu_src.sea_simulator import SeaSimulator


def w0_of(we, U, g):
    """Wave frequency whose encounter frequency w0 + w0^2 U/g is ``we``."""
    we = np.asarray(we, float)
    return (np.sqrt(1 + 4 * U * we / g) - 1) * g / (2 * U) if U > 0 else we


def rao_error(sim, we):
    """max |RAO_fit - RAO_fd| / max |RAO_fd| (heave, pitch) over the encounter frequencies
    ``we`` inside the wave-frequency range (memory_raos of the fit and of the database)."""
    U, g = sim.forward_speed, sim.db.g
    lo, hi = wave_frequency_range(sim.db, U)
    w0 = w0_of(we, U, g)
    w0 = w0[(w0 >= lo) & (w0 <= hi)]
    fit, fd = memory_raos(sim, w0, coefficients="fit"), memory_raos(sim, w0, coefficients="database")
    return [float(np.abs(a - b).max() / np.abs(b).max()) for a, b in zip(fit, fd)]


def sim_at(db, fn):
    return SeaSimulator(db, wave_amplitude=0.0, mode="linear", memory_speed_terms="convected",
                        forward_speed=fn * math.sqrt(db.g * db.length))


def test_no_sample_is_left_out_and_the_memory_is_short(shipped_db):
    """Every sample of every wet section is in the fit (RadiationFit.used), and the slowest
    kernel forgets within 60 s (1/sigma_min; measured 10 s)."""
    sim = sim_at(shipped_db, 0.0)
    f = sim.radiation.fit
    wet = np.abs(sim.hull._pad(np.asarray(shipped_db.radiation_damping, float))).max(-1) > 0
    assert f.used[wet].all()
    assert 1.0 / (-f.poles.real).min() <= 60.0


def test_fit_rows_are_the_samples_and_three_points_between():
    w = np.array([1.0, 2.0, 4.0])
    np.testing.assert_allclose(np.sort(fit_rows(w)), [1, 1.25, 1.5, 1.75, 2, 2.5, 3, 3.5, 4])


@pytest.mark.parametrize("fn", [0.0, 0.226, 0.677])
def test_memory_rao_within_1_percent_of_the_frequency_domain_at_every_sample(shipped_db, fn):
    """At every database sample w_e inside the wave-frequency range at that speed (none left
    out), the memory model's RAO (its regular-wave steady state: memory_raos of the fit,
    tests/test_memory_speed.py) is within 1 % of the peak of the frequency-domain RAO of the same
    form.  Measured: 0.34 / 0.50 %, 0.43 / 0.35 %, 0.36 / 0.34 % (heave / pitch) at Fn 0,
    0.226, 0.677 (graded axis, the fit's weak a(0) cap); uniform axis with the full cap: 0.36 / 0.64,
    0.58 / 0.23, 0.80 / 0.64 %; before that (issue-9 fit, samples left out): 3.4 / 10.9,
    27.4 / 22.9, 5.1 / 10.6 %."""
    err = rao_error(sim_at(shipped_db, fn), shipped_db.omega)
    assert max(err) < 0.01, err


def between(omega, fractions):
    """The points omega_k + f (omega_k+1 - omega_k) for every pair of samples and f in
    ``fractions`` (sorted)."""
    w = np.asarray(omega, float)
    return np.sort((w[:-1, None] + np.asarray(fractions)[None, :] * np.diff(w)[:, None]).ravel())


@pytest.mark.parametrize("fn", [0.0, 0.226, 0.677])
def test_memory_rao_within_2_percent_of_the_frequency_domain_between_samples(shipped_db, fn):
    """Issue 18 item 3, between the samples: at the points 1/4, 1/2, 3/4 between EVERY pair of
    database samples inside the wave-frequency range at that speed, the memory model's RAO is
    within 2 % of the peak of the frequency-domain RAO (the database's coefficients linear
    between the samples).  Met since the graded omega axis (dense below 0.8 w0_max) and the fit's
    weak a(0) cap (docs/validation/between_samples.md; measured 0.40 / 0.77, 1.34 / 0.79,
    1.26 / 0.98 % at Fn 0, 0.226, 0.677; before, uniform 0.71 rad/s axis and the full cap: 1.6 /
    3.1, 4.6 / 3.0, 3.2 / 3.6 %).  These points are rows of the fit (memory_radiation.fit_rows), so
    the fit is also held off its rows against the true coefficients (the next test)."""
    err = rao_error(sim_at(shipped_db, fn), between(shipped_db.omega, [0.25, 0.5, 0.75]))
    print(f"Fn {fn}: between the samples, heave / pitch {100 * err[0]:.2f} / {100 * err[1]:.2f} %")
    assert max(err) < 0.02, err


class TrueCoefficients:
    """a33, b33 of the section solver (the truth) at the at-rest draught on every level, in the
    shape of RadiationFit.coefficients (n_x, n_lev, n_w), at the points it was solved at."""
    def __init__(self, omega, a, b, n_lev):
        self.omega, self.a, self.b, self.n_lev = omega, a, b, n_lev

    def coefficients(self, we):
        k = np.abs(self.omega[:, None] - np.asarray(we)[None, :]).argmin(0)
        assert np.allclose(self.omega[k], we, rtol=1e-9, atol=0), "a point without a solution"
        return tuple(np.repeat(v[:, None, k], self.n_lev, axis=1) for v in (self.a, self.b))


@pytest.fixture(scope="module")
def true_off_rows(shipped_db):
    """The database's own section solver (database_builder.section.solve_section: the same
    stations, panels, gap_damping) at the design draught (linear mode's at-rest draught) at
    the points 1/8, 3/8, 5/8, 7/8 between the samples up to the top of the wave-frequency range
    at Fn 0.677 (none of them a row of the fit), and at three samples; cached next to the
    database (.cache/databases/<database>-true-off-rows.npz: ~20-40 s once)."""
    from pathlib import Path
    from build_script import load_build_script
    from database_builder.hull import load_hull
    from database_builder.section import solve_section
    build = load_build_script()
    db = shipped_db
    top = wave_frequency_range(db, 0.677 * math.sqrt(db.g * db.length))[1]
    w = np.asarray(db.omega, float)
    we_top = top + top * top / db.g * 0.677 * math.sqrt(db.g * db.length)
    inside = w[: int(np.searchsorted(w, we_top)) + 1]
    probe = np.concatenate((w[[1, 10, 20]], between(inside, [0.125, 0.375, 0.625, 0.875])))
    assert not np.isin(np.round(probe[3:], 9), np.round(fit_rows(w), 9)).any()
    cache = build.CACHE_DIR / f"{Path(db.source).stem}-true-off-rows.npz"
    if cache.is_file() and np.array_equal(np.load(cache)["omega"], probe):
        z = np.load(cache)
        return probe, z["a"], z["b"]
    hull = load_hull(build.DEFAULT_HULL)
    assert np.allclose([st.x for st in hull.stations], db.x)
    res = [solve_section(st.y, st.z, hull.design_draught, hull.separation, probe, (),
                         rho=hull.rho, g=hull.g, n_panels=int(db.attrs["n_panels"]),
                         gap_damping=float(db.attrs["gap_damping"])) for st in hull.stations]
    a = np.array([r.added_mass for r in res])
    b = np.array([r.radiation_damping for r in res])
    tmp = cache.with_name(cache.name + ".tmp.npz")
    np.savez(tmp, omega=probe, a=a, b=b)
    tmp.replace(cache)
    return probe, a, b


@pytest.mark.parametrize("fn", [0.0, 0.226, 0.677])
def test_memory_rao_within_2_percent_of_the_true_coefficients_off_the_fit_rows(
        shipped_db, true_off_rows, fn):
    """Issue 18 item 3 off the fit's rows (a fit can meet the check at its rows and ring between
    them: a 0.05 rad/s basis met the 1/4, 1/2, 3/4 points within 0.11 % but was 28 % off at
    the points 1/8 between the samples, docs/validation/between_samples.md): at the points 1/8,
    3/8, 5/8, 7/8 between every pair of samples in the wave-frequency range, the memory
    model's RAO is within 2 % of the peak of the RAO of the TRUE 2D coefficients there (the
    section solver, fixture true_off_rows: the same eqs. 6-20, mass, restoring and exciting
    force; only a33, b33 differ).  The solver first reproduces the database at three samples
    (1e-12: the same solver and section).  Measured: 0.58 / 1.05, 1.83 / 1.00, 1.30 / 1.14 %
    at Fn 0, 0.226, 0.677 (heave / pitch; the uniform axis with the full cap: 2.2 / 3.8,
    6.5 / 3.0, 4.8 / 4.5 % against the linear reference there, 2.3 / 5.0, 6.0 / 2.7, 4.7 / 3.6 %
    against the truth at every point k/8)."""
    probe, a, b = true_off_rows
    db = shipped_db
    sim = sim_at(db, fn)
    j = int(np.argmin(np.abs(db.draught - db.attrs["design_draught"])))
    assert np.allclose(sim.hull.d_rest, db.draught[j])        # the at-rest draught: a level
    np.testing.assert_allclose(a[:, :3], db.added_mass[:, j, [1, 10, 20]], rtol=1e-12,
                               atol=1e-12 * np.abs(db.added_mass[:, j]).max())
    np.testing.assert_allclose(b[:, :3], db.radiation_damping[:, j, [1, 10, 20]], rtol=1e-12,
                               atol=1e-12 * np.abs(db.radiation_damping[:, j]).max())
    U = sim.forward_speed
    lo, hi = wave_frequency_range(db, U)
    w0 = w0_of(probe[3:], U, db.g)
    w0 = w0[(w0 >= lo) & (w0 <= hi)]
    assert w0.size >= 40
    fit = memory_raos(sim, w0, coefficients="fit")
    rad = sim.radiation
    keep, rad.fit = rad.fit, TrueCoefficients(probe, a, b, rad.fit.a_inf.shape[1])
    try:
        true = memory_raos(sim, w0, coefficients="fit")
    finally:
        rad.fit = keep
    err = [float(np.abs(f - t).max() / np.abs(t).max()) for f, t in zip(fit, true)]
    print(f"Fn {fn}: off the rows against the truth, heave / pitch {100 * err[0]:.2f} / "
          f"{100 * err[1]:.2f} %")
    assert min(err) > 1e-6, err     # the truth was used (not the fit twice)
    assert max(err) < 0.02, err


def test_removed_resolved_fit_is_refused_by_name(wigley_db):
    msg = memory_fit_problem("resolved")
    assert "resolved" in msg and "removed" in msg
    with pytest.raises(ValueError, match="memory_fit = 'resolved' was removed"):
        SeaSimulator(wigley_db, wave_amplitude=0.0, memory_fit="resolved")
    with pytest.raises(ValueError, match="is not one of"):
        SeaSimulator(wigley_db, wave_amplitude=0.0, memory_fit="sharp")


def test_the_graded_axis_samples_the_coefficients_the_uniform_one_did_not(shipped_db):
    """Why the check between samples failed on the uniform axis and holds on the graded one
    (benchmarks/bench_between_truth.py, docs/validation/between_samples.md): the true 2D
    coefficients, from the database's own section solver (same station, panels, gap_damping),
    are one causal set, so Kramers-Kronig (Ogilvie: a - a_inf = (2/pi) PV int b/(w'^2 - w^2))
    with the piecewise-linear b33 of an axis reproduces a33 only as well as the axis samples
    b33.  Midship at the design draught, between 2.5 and 10 rad/s, in % of the a33 range: the
    solver reproduces the shipped database at three samples (1e-12); with b33 on the uniform
    axis of earlier builds (40 w_e, 0.71 rad/s, + the tail: build.py --omega-axis uniform) KK
    misses by > 2.5 % (measured 3.2 %, next to the sharp drop of b33 at 4.35 rad/s); on the shipped
    graded axis (0.33 rad/s below 6 rad/s) within 2 % (measured 1.49 %); with b33 also at the
    points 1/4, 1/2, 3/4 between the uniform samples up to 12.2 rad/s within 1 % (0.52 %)."""
    from build_script import load_build_script
    from database_builder.database import omega_axis
    from database_builder.hull import load_hull
    from database_builder.section import solve_section
    from test_infinite_frequency import kramers_kronig_added_mass
    db = shipped_db
    build = load_build_script()
    hull = load_hull(build.DEFAULT_HULL)
    i = int(np.argmin(np.abs(db.x)))
    j = int(np.argmin(np.abs(db.draught - hull.design_draught)))
    st = hull.stations[i]
    w = np.asarray(db.omega, float)
    a, b = db.added_mass[i, j], db.radiation_damping[i, j]
    a_inf, span = db.added_mass_infinite[i, j], np.ptp(db.added_mass[i, j])
    assert db.attrs["omega_axis"] == "graded"
    regular = w[w <= 30.0][-1]                        # the top of the regular-wave range
    wu = build.extend_axis(omega_axis(w[0], regular, 40, "uniform"), float(w[-1]))
    low = wu[wu <= 12.2]
    mid = (low[:-1, None] + np.array([0.25, 0.5, 0.75])[None, :] * np.diff(low)[:, None]).ravel()
    probe = np.concatenate((w[[2, 4, 8]], wu, mid))
    r = solve_section(st.y, st.z, hull.design_draught, hull.separation, probe, (), rho=hull.rho,
                      g=hull.g, n_panels=int(db.attrs["n_panels"]),
                      gap_damping=float(db.attrs["gap_damping"]))
    np.testing.assert_allclose(r.radiation_damping[:3], b[[2, 4, 8]], rtol=1e-12)
    np.testing.assert_allclose(r.added_mass[:3], a[[2, 4, 8]], rtol=1e-12)
    n = wu.size
    au, bu = r.added_mass[3:3 + n], r.radiation_damping[3:3 + n]
    wf = np.concatenate((wu, mid))
    order = np.argsort(wf)
    wf, af, bf = (np.concatenate(v)[order] for v in ((wu, mid), (au, r.added_mass[3 + n:]),
                                                        (bu, r.radiation_damping[3 + n:])))

    def kk_miss(wa, aa, ba):
        k = (wa > 2.5) & (wa <= 10.0)
        return (np.abs(aa[k] - a_inf - kramers_kronig_added_mass(wa, ba, wa[k])) / span).max()
    uniform, graded, fine = kk_miss(wu, au, bu), kk_miss(w, a, b), kk_miss(wf, af, bf)
    print(f"KK miss, % of the a33 range: uniform {100 * uniform:.2f}, graded {100 * graded:.2f}, "
          f"uniform + 3 points between {100 * fine:.2f}")
    assert uniform > 0.025, uniform
    assert graded < 0.02, graded
    assert fine < 0.01, fine
