"""The regression matrix of issue 19: the Python simulators and the pythonfmu FMU reproduce the
runs recorded before the one-simulator refactoring (tests/regression/record_simulators.py,
tests/references/simulators_regression.npz): regular and irregular seas, both modes, both
radiation models, every option, speed change, external force, save/restore/serialize and
validity episodes - bit-identical where they are, else within 1e-13 relative (per output, to
the output's largest magnitude in the run)."""
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "regression"))
import record_simulators as rec  # noqa: E402
import shared_builds  # noqa: E402  (FMUs built once per session)


def _reference():
    with np.load(rec.REFERENCE) as f:
        return rec._unflatten(f)


def _report(same, close, bad):
    print(f"\nbit-identical: {len(same)} cases; within 1e-13: {close}")
    assert not bad, f"cases different from the recorded matrix: {bad}"


def test_python_simulators_reproduce_the_recorded_matrix(shipped_db):
    ref = {k: v for k, v in _reference().items() if not k.startswith("fmu_")}
    got = rec.python_matrix(shipped_db)
    assert set(got) == set(ref)
    _report(*rec.compare(ref, got))


def test_fmu_reproduces_the_recorded_matrix(shipped_db, tmp_path):
    from build_script import load_build_script
    fmu = shared_builds.fmu(load_build_script().build_catamaran_fmu, tmp_path / "dist",
                            Path(shipped_db.source))
    ref = {k: v for k, v in _reference().items() if k.startswith("fmu_")}
    got = rec.fmu_in_subprocess(fmu, tmp_path / "fmu.npz")
    assert set(got) == set(ref)
    _report(*rec.compare(ref, got))
