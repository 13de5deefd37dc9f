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
    form.  Measured (bench_memory_speed.py): 0.36 / 0.64 %, 0.58 / 0.23 %, 0.80 / 0.64 %
    (heave / pitch) at Fn 0, 0.226, 0.677; before (issue-9 fit, samples left out): 3.4 / 10.9,
    27.4 / 22.9, 5.1 / 10.6 %."""
    err = rao_error(sim_at(shipped_db, fn), shipped_db.omega)
    assert max(err) < 0.01, err


@pytest.mark.xfail(strict=True, reason="issue 18 item 3 between samples NOT met on the "
                   "shipped 54-w database: its 0.71 rad/s spacing under-samples a33, b33 (the "
                   "linear reference is itself 1.8-4.5 % of the peak off the RAO of the true 2D "
                   "coefficients there) and the fit's a(0) cap and 0.1 rad/s basis cost 1-2 % "
                   "more; measured 3.0-4.6 % (docs/validation/between_samples.md)")
def test_memory_rao_within_2_percent_of_the_frequency_domain_between_samples(shipped_db):
    """The goal between samples: at the points 1/4, 1/2, 3/4 between the samples around the
    heave-pitch and gap resonances (w_e 4.35-7.91 rad/s, where the worst points are), within
    2 % of the peak at Fn 0.226 (measured 4.6 % heave at w_e 6.84).  Kept as a strict xfail:
    it fails loudly (XPASS) once a fit meets it.  These points are also rows of the fit
    (memory_radiation.fit_rows): a fit that meets them must be checked off its rows too (a
    0.05 rad/s basis meets them, 0.11 %, but is 28 % off at the points 1/8 between the samples:
    benchmarks/bench_between_truth.py --emulate)."""
    w = shipped_db.omega
    k = np.flatnonzero((w >= 4.3) & (w <= 8.0))
    mid = np.concatenate([w[k[:-1]] + f * (w[k[1:]] - w[k[:-1]]) for f in (0.25, 0.5, 0.75)])
    err = rao_error(sim_at(shipped_db, 0.226), np.sort(mid))
    assert max(err) < 0.02, err


def test_removed_resolved_fit_is_refused_by_name(wigley_db):
    msg = memory_fit_problem("resolved")
    assert "resolved" in msg and "removed" in msg
    with pytest.raises(ValueError, match="memory_fit = 'resolved' was removed"):
        SeaSimulator(wigley_db, wave_amplitude=0.0, memory_fit="resolved")
    with pytest.raises(ValueError, match="is not one of"):
        SeaSimulator(wigley_db, wave_amplitude=0.0, memory_fit="sharp")


def test_between_samples_the_shipped_axis_under_samples_the_coefficients(shipped_db):
    """Why the check between samples fails (benchmarks/bench_between_truth.py,
    docs/validation/between_samples.md): the true 2D coefficients between the samples, from the
    database's own section solver (same station, panels, gap_damping), are one causal set, and
    the shipped axis (0.71 rad/s) under-samples them.  Midship at the design draught: the
    solver reproduces the database at its samples (same solver, 1e-12), and Kramers-Kronig
    (Ogilvie: a - a_inf = (2/pi) PV int b/(w'^2 - w^2)) misses the database's a33 by > 2.5 % of
    its range with the piecewise-linear b33 of the 54 samples (measured 3.4 % at 4.35 rad/s,
    the sharp drop of b33), but holds within 1 % between 2.5 and 10 rad/s with b33 solved also
    at the points 1/4, 1/2, 3/4 between the samples up to 12.2 rad/s (measured 0.6 %).  So the
    linear interpolant (the frequency-domain reference) is not what the 2D sections give
    between the samples, and a causal model of the 54 samples cannot be both: the remedy is
    more samples, not another interpolant or fit."""
    from build_script import load_build_script
    from database_builder.hull import load_hull
    from database_builder.section import solve_section
    from test_infinite_frequency import kramers_kronig_added_mass
    db = shipped_db
    hull = load_hull(load_build_script().DEFAULT_HULL)
    i = int(np.argmin(np.abs(db.x)))
    j = int(np.argmin(np.abs(db.draught - hull.design_draught)))
    st = hull.stations[i]
    w = np.asarray(db.omega, float)
    a, b = db.added_mass[i, j], db.radiation_damping[i, j]
    a_inf, span = db.added_mass_infinite[i, j], np.ptp(db.added_mass[i, j])
    low = w[w <= 12.2]
    mid = (low[:-1, None] + np.array([0.25, 0.5, 0.75])[None, :] * np.diff(low)[:, None]).ravel()
    probe = np.concatenate((w[[2, 4, 8]], mid))
    r = solve_section(st.y, st.z, hull.design_draught, hull.separation, probe, (), rho=hull.rho,
                      g=hull.g, n_panels=int(db.attrs["n_panels"]),
                      gap_damping=float(db.attrs["gap_damping"]))
    np.testing.assert_allclose(r.radiation_damping[:3], b[[2, 4, 8]], rtol=1e-12)
    np.testing.assert_allclose(r.added_mass[:3], a[[2, 4, 8]], rtol=1e-12)
    wf = np.concatenate((w, mid))
    order = np.argsort(wf)
    wf, af, bf = (np.concatenate(v)[order] for v in ((w, mid), (a, r.added_mass[3:]),
                                                        (b, r.radiation_damping[3:])))
    k = (w > 2.5) & (w <= 10.0)
    coarse = np.abs(a[k] - a_inf - kramers_kronig_added_mass(w, b, w[k])) / span
    kf = (wf > 2.5) & (wf <= 10.0)
    fine = np.abs(af[kf] - a_inf - kramers_kronig_added_mass(wf, bf, wf[kf])) / span
    assert coarse.max() > 0.025, coarse.max()
    assert fine.max() < 0.01, fine.max()
