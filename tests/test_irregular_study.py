"""Irregular-sea study tools (catamaran_study/irregular.py).

References: analytic records (a sum of sinusoids with known variance, crest and trough), Rice's
up-crossing formula for a Gaussian process, a fresh run of the same grid (resume), and the
linear spectral variance int |RAO|^2 S dw0 of the frequency-domain strip theory."""
import math

import numpy as np
import pytest

from catamaran_study.irregular import (IrregularSettings, IrregularSweep, crossing_rate,
                                       record_statistics, rice_rate)
from catamaran_study.sweep import STATUS


def test_statistics_of_sinusoids():
    t = np.arange(0.0, 2000.0, 0.01)
    a = 0.3
    one = record_statistics(1.5 + a * np.cos(2.1 * t + 0.4))
    assert one["mean"] == pytest.approx(1.5, abs=1e-4)
    assert one["std"] == pytest.approx(a / math.sqrt(2), rel=1e-4)
    assert one["significant_amplitude"] == pytest.approx(2 * a / math.sqrt(2), rel=1e-4)
    # sampling (w dt = 0.021) and the mean over a non-whole number of periods: ~a / (w T)
    assert one["crest_mean"] == pytest.approx(a, rel=1e-3)
    assert one["trough_mean"] == pytest.approx(a, rel=1e-3)
    assert one["maximum"] == pytest.approx(1.5 + a, rel=1e-5)
    # incommensurate sum: sigma^2 = sum a_i^2 / 2 (beats average out over 2000 s)
    amps, w = np.array([0.2, 0.1, 0.05]), np.array([1.0, math.sqrt(2.0), math.pi])
    y = (amps[:, None] * np.cos(w[:, None] * t + np.array([0.0, 1.0, 2.0])[:, None])).sum(0)
    s = record_statistics(y)
    assert s["std"] == pytest.approx(math.sqrt(np.sum(amps ** 2) / 2), rel=2e-3)
    assert s["maximum"] <= amps.sum() and s["minimum"] >= -amps.sum()
    # crest and trough of a wave with a second harmonic: asymmetric as constructed
    z = np.cos(t) + 0.2 * np.cos(2 * t)
    c = record_statistics(z)
    assert c["crest_mean"] == pytest.approx(1.2, rel=1e-3)        # at t = 0
    assert c["trough_mean"] == pytest.approx(0.8, rel=1e-3)       # at t = pi


def test_up_crossing_rate_is_rices_formula_for_a_gaussian_record():
    """A Gaussian record: 800 random-phase components of a JONSWAP-like band spectrum."""
    rng = np.random.default_rng(5)
    n = 800
    w = np.sort(rng.uniform(3.0, 8.0, n))
    S = np.exp(-0.5 * ((w - 5.0) / 0.8) ** 2)
    dw = 5.0 / n
    amp = np.sqrt(2 * S * dw)
    m0 = float(np.sum(amp ** 2) / 2)
    m2 = float(np.sum(amp ** 2 * w ** 2) / 2)
    t = np.arange(0.0, 3000.0, 0.1)
    ph = rng.uniform(0, 2 * math.pi, n)
    y = np.zeros_like(t)
    for i in range(0, n, 200):            # blocks: memory
        y += (amp[i:i + 200, None] * np.cos(np.outer(w[i:i + 200], t) + ph[i:i + 200, None])
              ).sum(0)
    sig = math.sqrt(m0)
    for level in (0.0, 1.0 * sig, 2.0 * sig):
        nu = rice_rate(m0, m2, level)
        count = nu * (t[-1] - t[0])
        tol = 3.0 / math.sqrt(count)        # 3 Poisson standard deviations (conservative)
        assert crossing_rate(t, y, level, "up") == pytest.approx(nu, rel=tol)
        # the emergence convention: down-crossings of -level have the same rate (symmetry)
        assert crossing_rate(t, y, -level, "down") == pytest.approx(nu, rel=tol)


def _sweep(db, results_dir, **kw):
    settings = IrregularSettings(record_periods=8, ramp_periods=2, settle_periods=2,
                                 wave_components=40)
    return IrregularSweep(db, froude_number=[0.0], significant_wave_height=[0.01, 0.03],
                          peak_period=[2 * math.pi / 4.5], mode=["linear"], wave_seed=[3],
                          settings=settings, results_dir=results_dir, **kw)


def test_resume_after_interruption_gives_the_same_dataset(wigley_db, tmp_path):
    sw = _sweep(wigley_db, tmp_path / "a")
    part = sw.run(workers=0, progress=False, max_cases=1)
    assert int(part.attrs["n_missing"]) == 1
    assert (part["status"].values == STATUS["missing"]).sum() == 1
    resumed = _sweep(wigley_db, tmp_path / "a").run(workers=0, progress=False)
    assert resumed.attrs["cases_reused"] == 1 and resumed.attrs["cases_computed"] == 1
    fresh = _sweep(wigley_db, tmp_path / "b").run(workers=0, progress=False)
    assert (fresh["status"].values == STATUS["ok"]).all()
    for k in fresh.data_vars:
        if k == "wall_time":
            continue
        np.testing.assert_array_equal(resumed[k].values, fresh[k].values, err_msg=k)
    # the NetCDF round trip keeps the labels
    resumed.to_netcdf(tmp_path / "irregular.nc", engine="scipy")
    import xarray as xr
    back = xr.open_dataset(tmp_path / "irregular.nc", engine="scipy")
    assert float(back["heave_std"].sel(significant_wave_height=0.03).squeeze()) == \
        float(fresh["heave_std"].sel(significant_wave_height=0.03).squeeze())
    back.close()


def test_linear_sigma_matches_the_spectral_integral(wigley_db, tmp_path):
    """Linear mode, Fn 0, 100 peak periods.  Two references from the frequency-domain strip
    theory of the database (eqs. 6-20, `linear_raos`):

    1. the superposition of the same components, y(t) = sum a_j |H_j| cos(theta_j - arg H_j),
       on the same samples: removes the finite-record scatter (a 200-Tp record's sigma moves
       by -7 % .. +2 % between seeds against the integral, measured with seeds 1-4 and 11);
       left is the memory fit's RAO error (median 0.5 % heave / 1.0 % pitch of the RAO peak,
       docs/time_domain.md 13.6): sigma within 2 %, correlation > 0.99;
    2. sqrt(int |RAO|^2 S dw0) (``<q>_std_spectral``) within 3 standard deviations of the
       sigma estimator of a Gaussian record of that length, 0.5 sqrt(2 pi / T int S_y^2) / m0
       (the equal-energy components scatter less than that)."""
    from fmu_src.frequency_domain import linear_raos
    from fmu_src.model import wave_frequency_range
    from fmu_src.sea_simulator import SeaSimulator
    from fmu_src.sea_state import jonswap_spectrum
    tp, hs, seed = 2 * math.pi / 4.5, 0.05, 11
    settings = IrregularSettings(record_periods=100)
    sw = IrregularSweep(wigley_db, froude_number=[0.0], significant_wave_height=[hs],
                        peak_period=[tp], mode=["linear"], wave_seed=[seed],
                        settings=settings, results_dir=tmp_path)
    ds = sw.run(workers=0, progress=False).squeeze()
    assert int(ds["status"]) == STATUS["ok"]
    r = sw.time_series(sw.cases[0])
    r = r.where(r.time >= r.attrs["record_start"], drop=True)
    sea = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=hs,
                       peak_period=tp, wave_seed=seed, wave_components=150).radiation.sea
    th = np.outer(r.time.values, sea.frequency) + sea.phase      # Fn 0: we = w0
    np.testing.assert_allclose((sea.amplitude * np.cos(th)).sum(1),
                               r.wave_elevation_cg.values, atol=1e-12)
    lo, hi = wave_frequency_range(wigley_db, 0.0)
    inside = (sea.frequency >= lo) & (sea.frequency <= hi)    # the others exert no force
    raos = linear_raos(wigley_db, sea.frequency[inside], 0.0)
    w = np.linspace(lo, hi, 400)
    S = jonswap_spectrum(w, hs, tp, 3.3)
    rw = linear_raos(wigley_db, w, 0.0)
    T = float(ds["record_duration"])
    for q, H, Hw in (("heave", raos.heave, rw.heave), ("pitch", raos.pitch, rw.pitch)):
        y = (sea.amplitude[inside] * np.abs(H)
             * np.cos(th[:, inside] - np.angle(H))).sum(1)
        assert float(ds[f"{q}_std"]) == pytest.approx(float(np.std(y)), rel=0.02)
        assert np.corrcoef(y, r[q].values)[0, 1] > 0.99
        Sy = np.abs(Hw) ** 2 * S
        m0 = np.trapezoid(Sy, w)
        assert float(ds[f"{q}_std_spectral"]) == pytest.approx(math.sqrt(m0), rel=1e-3)
        rel = 0.5 * math.sqrt(2 * math.pi / T * np.trapezoid(Sy ** 2, w)) / m0
        assert float(ds[f"{q}_std"]) == pytest.approx(math.sqrt(m0), rel=3 * rel)
    # the wave itself is the whole sea (issue 18): sigma = Hs / 4, though the forces leave out
    # the energy outside the database range
    assert float(ds["dropped_wave_energy_fraction"]) > 0.0
    assert float(ds["wave_elevation_cg_std"]) == pytest.approx(hs / 4, rel=0.05)


def test_auto_memory_speed_terms_runs_convected_where_the_fmus_refuse_stf(shipped_db):
    """IrregularSettings(memory_speed_terms="auto") (the report page's): at Fn 0 the FMUs'
    default "stf"; at Fn 0.677, where the FMUs refuse "stf" (static pitch stiffness <= 0,
    SeaSimulator.static_stiffness_problem), "convected", with the refusal quoted in the case's
    message; the run there ends ok with a finite record (the "stf" run diverges, 13.3)."""
    from fmu_src.memory_speed import MEMORY_SPEED_TERMS
    from fmu_src.sea_simulator import SeaSimulator
    from catamaran_study.irregular import IrregularCase, simulate_irregular_case
    settings = IrregularSettings(record_periods=10, ramp_periods=2, settle_periods=2,
                                 wave_components=40, store_time_series=False)
    U = 0.677 * math.sqrt(shipped_db.g * shipped_db.length)
    refusal = SeaSimulator(shipped_db, forward_speed=U, wave_amplitude=0.0,
                           memory_speed_terms="stf").static_stiffness_problem()
    assert refusal                                          # the FMUs refuse "stf" there
    for u, form in ((0.0, "stf"), (U, "convected")):
        r = simulate_irregular_case(IrregularCase(u, 0.02, 1.4, "linear", 1), settings,
                                    shipped_db)
        assert r.status == "ok", r.message
        assert MEMORY_SPEED_TERMS[int(r.values["memory_speed_terms"])] == form
        assert (refusal in r.message) == (form == "convected"), r.message
        assert math.isfinite(r.values["heave_std"]) and r.values["heave_std"] > 0
    with pytest.raises(ValueError, match="memory_speed_terms"):
        IrregularSettings(memory_speed_terms="fast")


def test_cached_references_equal_fresh_ones_and_follow_the_case(tmp_path):
    """catamaran_study.reference_cache: a second case of the same speed and peak period (other
    height and seed) reuses the frequency-domain references and gets exactly what a fresh
    computation gives; another speed or memory_speed_terms gets its own entries."""
    from catamaran_study import reference_cache
    from catamaran_study.irregular import IrregularCase, spectral_std
    from fmu_src.database import load_database
    from fmu_src.sea_simulator import SeaSimulator
    from synthetic_database import write_small_wigley_database
    db = load_database(write_small_wigley_database(tmp_path / "small.nc"))
    settings = IrregularSettings()

    def refs(u, hs, seed, form="stf"):
        case = IrregularCase(u, hs, 1.0, "linear", seed)
        sim = SeaSimulator(db, sea_state="jonswap", significant_wave_height=hs, peak_period=1.0,
                           wave_seed=seed, forward_speed=u, mode="linear",
                           memory_speed_terms=form)
        return spectral_std(db, settings, case, sim.radiation.sea, sim)

    reference_cache.clear()
    first = refs(0.5, 0.02, 1)
    n = len(reference_cache._CACHE)
    second = refs(0.5, 0.04, 2)                 # same speed and Tp: every entry reused
    assert len(reference_cache._CACHE) == n
    reference_cache.clear()
    assert second == refs(0.5, 0.04, 2)         # bit for bit what a fresh computation gives
    assert second != first
    refs(0.8, 0.04, 2)
    refs(0.8, 0.04, 2, form="convected")
    # after the clear: this speed's n = 4 entries, the new speed's 4, the new form's 2 memory RAOs
    assert n == 4 and len(reference_cache._CACHE) == 2 * n + 2
