"""GEARPAIR_SIMD chooses the batch path of a run at run time (read where
the run starts, so a test can set it between calls): the study and the
diagnosis give bitwise the same results on each path, and a value that
names no path is a ValueError naming the allowed ones, raised before any
work."""
from __future__ import annotations

import pytest

import gearpair

from conftest import assert_same

# Five realisations per random case: on two threads a batch of three lanes and one of two.
STUDY = dict(realisations=5, min_realisations=5, duration=0.2, nperseg=2048, step_study=False, te_sigma_scan=[2.0], cases=["A", "C"])
DIAGNOSE = dict(realisations=6, far=0.2, revolutions=1, per_revolution=256)
PATHS = ["vector", "portable", "scalar"]


def each_path(monkeypatch, run):
    out = {}
    for path in PATHS:
        monkeypatch.setenv("GEARPAIR_SIMD", path)
        out[path] = run()
    return out


@pytest.mark.parametrize("progress", [False, lambda *a: None], ids=["local", "reporting"])
def test_a_study_is_bitwise_the_same_on_every_path(monkeypatch, progress):
    got = each_path(monkeypatch, lambda: gearpair.study(progress=progress, **STUDY))
    for path in PATHS[1:]:
        assert_same(got["vector"], got[path], f"study[{path}]")


def test_a_diagnosis_is_bitwise_the_same_on_every_path(monkeypatch):
    got = each_path(monkeypatch, lambda: gearpair.diagnose("te.pitch_sigma", [0.0, 2e-5], progress=False, **DIAGNOSE))
    for path in PATHS[1:]:
        assert_same(got["vector"], got[path], f"diagnose[{path}]")


@pytest.mark.parametrize("run", [
    lambda out: gearpair.study(progress=False, out=out, **STUDY),
    lambda out: gearpair.diagnose("te.pitch_sigma", [2e-5], progress=False, out=out, **DIAGNOSE),
], ids=["study", "diagnose"])  # fmt: skip
def test_a_value_that_names_no_path_is_a_value_error_before_any_work(monkeypatch, tmp_path, run):
    monkeypatch.setenv("GEARPAIR_SIMD", "avx512")
    with pytest.raises(ValueError, match=r'GEARPAIR_SIMD="avx512" names no batch path: set it to one of vector, portable, scalar'):
        run(tmp_path / "out")
    assert not (tmp_path / "out").exists()
