"""The loads in the irregular-sea statistics (catamaran_study.irregular with irregular_loads,
issue 20).  Reference: the superposition of the sea's components through the linear
frequency-domain load RAOs (fmu_src.frequency_domain_loads) on the record's own samples, which
removes the finite record's scatter (as tests/test_irregular_study.py does for the motions)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from catamaran_study.irregular import IrregularSettings, IrregularSweep
from catamaran_study.load_statistics import load_statistics
from catamaran_study.sweep import STATUS


def test_linear_load_record_is_the_superposed_frequency_domain_response(wigley_db, tmp_path):
    from fmu_src.frequency_domain_loads import linear_load_raos
    from fmu_src.model import wave_frequency_range
    from fmu_src.sea_simulator import SeaSimulator
    tp, hs, seed = 2 * math.pi / 5.0, 0.04, 3
    sw = IrregularSweep(wigley_db, froude_number=[0.0], significant_wave_height=[hs],
                        peak_period=[tp], mode=["linear"], wave_seed=[seed],
                        settings=IrregularSettings(record_periods=40), results_dir=tmp_path)
    ds = sw.run(workers=0, progress=False).squeeze()
    assert int(ds["status"]) == STATUS["ok"], ds.attrs["messages"]
    r = sw.time_series(sw.cases[0])
    r = r.where(r.time >= r.attrs["record_start"], drop=True)
    sea = SeaSimulator(wigley_db, sea_state="jonswap", significant_wave_height=hs,
                       peak_period=tp, wave_seed=seed, wave_components=150).radiation.sea
    lo, hi = wave_frequency_range(wigley_db, 0.0)
    inside = (sea.frequency >= lo) & (sea.frequency <= hi)    # the others exert no force
    x0 = float(ds["load_x"])
    fd = linear_load_raos(wigley_db, sea.frequency[inside], x0, 0.0)
    th = np.outer(r.time.values, sea.frequency[inside]) + sea.phase[inside]   # Fn 0: we = w0
    a = sea.amplitude[inside]
    for q, H in (("bending_moment", fd.moment[:, 0]), ("shear_force", fd.shear[:, 0])):
        y = (a * np.abs(H) * np.cos(th - np.angle(H))).sum(1)
        rec = r[f"wave_induced_{q}"].values
        assert float(ds[f"{q}_sigma"]) == pytest.approx(float(np.std(y)), rel=0.03), q
        assert np.corrcoef(y, rec)[0, 1] > 0.99, q
        # the statistics are those of the record: the linear record's peaks are symmetric
        s = load_statistics(rec)
        assert float(ds[f"{q}_hogging_peak_mean"]) == pytest.approx(s["hogging_peak_mean"])
        assert float(ds[f"{q}_sagging_hogging_ratio"]) == pytest.approx(1.0, abs=0.1)
        assert float(ds[f"{q}_sigma_spectral"]) > 0
    # the Wigley catamaran has no wet-deck: no clearance, no impact statistics (NaN)
    assert np.isnan(r["wet_deck_clearance_bow"].values).all()
    for k in ("wet_deck_impacts", "wet_deck_impacts_per_hour", "wet_deck_impacts_per_hour_rice",
              "wet_deck_mean_clearance"):
        assert np.isnan(float(ds[k])), k
    assert float(ds["wet_deck_threshold_velocity"]) == pytest.approx(0.503, abs=1e-3)
