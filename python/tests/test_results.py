"""What the calls return: simulate's structured array honours the duration
exactly; StudyResult and SweepResult give documented attributes in SI units
(units as metadata, not in names) and to_pandas(); the study's settings say
what ran; progress reaches a callable, tqdm, or stderr lines without tqdm."""
from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import gearpair

SMALL_STUDY = dict(duration=0.05, nperseg=256, step_study=False, te_sigma_scan=[], progress=False)
SMALL_SWEEP = dict(from_rpm=1000, to_rpm=2000, points=3, cycles=20, realisations=1, progress=False)


def test_the_duration_is_honoured_exactly():
    r = gearpair.simulate(0.0105, 1e-3, outputs="mesh.dte")
    assert len(r) == 12 and math.isclose(r["time"][-1], 0.0105, rel_tol=0, abs_tol=1e-12)
    assert math.isclose(r["time"][-2], 0.010, abs_tol=1e-12)
    r = gearpair.simulate(0.01, 1e-3, outputs="mesh.dte")
    assert len(r) == 11 and math.isclose(r["time"][-1], 0.01, abs_tol=1e-12)


def test_simulate_is_a_structured_array_with_the_outputs_kinds():
    r = gearpair.simulate(0.001, 1e-4, outputs=["mesh.dte", "mesh.contact"])
    assert r.dtype.names == ("time", "mesh.dte", "mesh.contact")
    assert r.dtype["time"] == np.float64 and r.dtype["mesh.contact"] == np.int32


def test_the_study_settings_say_what_ran():
    only_b = gearpair.study(cases="B", **SMALL_STUDY)
    assert only_b.settings["calibration"] is False and only_b.settings["ablation"] is False, "neither can run on B alone"
    assert only_b.calibrated is None and only_b.friction_ablation == []
    ac = gearpair.study(cases=["A", "C"], realisations=2, min_realisations=2, calibration=False, **SMALL_STUDY)
    assert ac.settings["calibration"] is False and ac.settings["ablation"] is True and len(ac.friction_ablation) == 2


def test_the_study_result_has_si_units_as_metadata_and_a_table():
    pd = pytest.importorskip("pandas")
    res = gearpair.study(cases=["A", "B"], realisations=2, min_realisations=2, **SMALL_STUDY)
    assert isinstance(res, gearpair.StudyResult)
    assert res.channels == [c for c in res["channels"]] and set(res.units) == set(res.channels)
    assert res.units["pinion.ay"] == "m/s^2" and res.units["pinion.alpha"] == "rad/s^2"
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 2 * 6 and df.attrs["units"] == res.units
    row = df[(df.case == "A") & (df.channel == "pinion.ay")].iloc[0]
    k = res.channels.index("pinion.ay")
    assert row.sigma == res.cases["A"]["sigma"][k] and row.unit == "m/s^2" and row.realisations == 2


def test_the_sweep_result_is_si_named_without_units():
    pd = pytest.importorskip("pandas")
    res = gearpair.sweep(direction="both", **SMALL_SWEEP)
    assert isinstance(res, gearpair.SweepResult) and res.directions == ["up", "down"]
    up = res.curve("up")
    assert not [n for n in up if n.endswith(("_um", "_rpm", "_hz", "_Nm", "_m_s2", "_rad_s2"))], list(up)
    csv = res["curves"]["up"]
    assert np.array_equal(up["dte_rms"], np.asarray(csv["dte_rms_um"]) / 1e6)
    assert np.allclose(up["speed_set"], np.asarray(csv["speed_set_rpm"]) * math.pi / 30)
    assert res.units["dte_rms"] == "m" and res.units["speed_set"] == "rad/s" and res.units["pinion_ay_rms"] == "m/s2"
    df = res.to_pandas()
    assert len(df) == 6 and set(df.direction) == {"up", "down"} and df.attrs["units"] == res.units
    with pytest.raises(ValueError, match="direction: 'independent' was not run"):
        res.curve("independent")


def test_sweep_progress_counts_speed_runs():
    seen = []
    gearpair.sweep(**{**SMALL_SWEEP, "realisations": 2, "progress": lambda *a: seen.append(a)})
    # te.random is on in the sweep's base case: 3 speeds x 2 directions x 2 realisations
    assert seen[-1] == ("sweep", 12, 12) and [d for _, d, _ in seen] == list(range(1, 13))


def test_simulate_reports_progress_to_a_callable():
    seen = []
    gearpair.simulate(4.0, 1e-3, outputs="mesh.dte", progress=lambda *a: seen.append(a))
    assert seen[-1] == ("simulate", 4001, 4001)
    assert all(label == "simulate" and total == 4001 for label, _, total in seen)


def test_progress_true_without_tqdm_writes_lines_on_stderr(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)  # import fails as if not installed
    gearpair.sweep(**{**SMALL_SWEEP, "progress": True})
    err = capsys.readouterr().err
    assert "gearpair sweep: 6/6 speed runs" in err


def test_progress_true_with_tqdm_draws_a_bar(capsys):
    pytest.importorskip("tqdm")
    gearpair.study(cases="B", **{**SMALL_STUDY, "progress": True})
    err = capsys.readouterr().err
    assert "gearpair case B" in err and "1/1" in err


def test_an_exception_in_progress_stops_the_run_and_is_raised():
    def boom(label, done, total):
        raise ZeroDivisionError("from progress")

    with pytest.raises(ZeroDivisionError, match="from progress"):
        gearpair.sweep(**{**SMALL_SWEEP, "progress": boom})
    with pytest.raises(ZeroDivisionError, match="from progress"):
        gearpair.simulate(4.0, 1e-3, outputs="mesh.dte", progress=boom)


class _FakeBar:
    made: list["_FakeBar"] = []

    def __init__(self, total, desc, unit, leave):
        self.total, self.desc, self.n, self.closed = total, desc, 0, False
        _FakeBar.made.append(self)

    def update(self, k):
        assert k >= 0, "a bar never counts backwards"
        self.n += k

    def close(self):
        self.closed = True


def test_the_bar_restarts_for_each_batch_of_realisations():
    from gearpair._run import _Display

    _FakeBar.made = []
    show = _Display("realisations")
    show.tqdm = _FakeBar
    # Case C: a first batch of 4 that ends, a second batch of 3 cut short at
    # 2 by a third batch (the count goes back), which ends; case D's bar is its own.
    seq = [("case C", 2, 4), ("case D", 1, 1), ("case C", 4, 4), ("case C", 1, 3), ("case C", 2, 3), ("case C", 1, 3), ("case C", 3, 3)]
    for label, done, total in seq:
        show(label, done, total)
    bars = [(b.desc, b.n, b.total, b.closed) for b in _FakeBar.made]
    assert bars == [
        ("gearpair case C", 4, 4, True),
        ("gearpair case D", 1, 1, True),
        ("gearpair case C", 2, 3, True),
        ("gearpair case C", 3, 3, True),
    ]
    assert show.bars == {}


def test_a_study_reports_batches_that_each_count_from_one():
    seen = []
    gearpair.study(cases="C", **{**SMALL_STUDY, "progress": lambda *a: seen.append(a)})
    assert seen and all(label == "case C" for label, _, _ in seen)
    # A new batch starts after a report at its total; each counts up from 0
    # by batches of lanes (up to 4 realisations at a time) to its total.
    starts = [i for i in range(len(seen)) if i == 0 or seen[i - 1][1] == seen[i - 1][2]]
    assert len(starts) > 1, seen
    for a, b in zip(starts, starts[1:] + [len(seen)]):
        done = [d for _, d, _ in seen[a:b]]
        steps = [y - x for x, y in zip([0, *done], done)]
        assert all(0 < s <= 4 for s in steps) and done[-1] == seen[b - 1][2], seen[a:b]
        assert {t for _, _, t in seen[a:b]} == {seen[b - 1][2]}, seen[a:b]
