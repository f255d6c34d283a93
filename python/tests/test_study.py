"""gearpair.study gives the command line's figures bitwise; on a Dask
LocalCluster (two worker processes) it gives bitwise the local result, its
tasks carrying batches of lanes of realisations, also when a worker is
killed mid-run; the progress counts realisations, batch by batch; bad
settings raise ValueError with the command line's message."""
from __future__ import annotations

import json
import os
import subprocess

import numpy as np
import pytest

import gearpair

from conftest import assert_same, bits, run_killing_a_worker

# Realisations run together in vector lanes (gearpair::core::batch::LANES).
LANES = 4

# The golden study of tests/golden/README.md, through both front ends.
SETTINGS = dict(realisations=3, min_realisations=2, duration=0.2, nperseg=2048, step_study=False, te_sigma_scan=[2.0])
CLI_ARGS = ["study", "--realisations", "3", "--min-realisations", "2", "--duration", "0.2", "--nperseg", "2048",
            "--no-step-study", "--te-sigma-scan", "2", "--threads", "2"]  # fmt: skip
# Realisations of SETTINGS: A 3 (2, then 1), B 1, C 3, D = A, the scan 2;
# then A and C (3 each) at the calibrated te.sigma and with each of the two
# other friction directions.
REALISATIONS = 3 + 1 + 3 + 2 + 3 * (3 + 3)


@pytest.fixture(scope="module")
def local():
    return gearpair.study(progress=False, **SETTINGS)


@pytest.fixture
def submitted(monkeypatch):
    """The (label, tasks, realisations of each task) of every call of the Dask submitter."""
    from gearpair import _native
    from gearpair._dask import Submitter

    calls = []
    call = Submitter.__call__

    def recorded(self, label, tasks, cancelled=lambda: False):
        calls.append((label, len(tasks), [_native.tasks_in(t) for t in tasks]))
        return call(self, label, tasks, cancelled)

    monkeypatch.setattr(Submitter, "__call__", recorded)
    return calls


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        with Client(cluster) as c:
            yield c


def test_the_local_study_is_bitwise_the_clis_results(cli, local, tmp_path):
    out = tmp_path / "report"
    subprocess.run([str(cli), *CLI_ARGS, "--out", str(out)], check=True, capture_output=True)
    ref = json.loads((out / "results.json").read_text())
    assert list(local["cases"]) == list(ref["cases"]) == ["A", "B", "C", "D"]
    for name, case in local["cases"].items():
        r = ref["cases"][name]
        assert case["seeds"].tolist() == r["seeds"]
        for k, ch in enumerate(local["channels"]):
            assert bits(case["sigma"][k]) == bits(r["sigma"][ch]["mean"]), (name, ch)
            assert bits(case["sigma_ci95_half_width"][k]) == bits(r["sigma"][ch]["ci95_half_width"]), (name, ch)
        for key in ("f_mesh_mean", "f_mesh_std", "omega_drift", "contact_loss"):
            assert bits(case[key]) == bits(r[key]), (name, key)
        assert bits(case["non_periodic_fraction_dte"][0]) == bits(r["non_periodic_fraction_dte"])
        assert (case["same_as"], case["converged"]) == (r["same_as"], r["converged"])
    for key in ("t_load", "f_mesh_nominal"):
        assert bits(local[key]) == bits(ref[key])
    # The calibrated run and the friction-direction ablation (results.json's sigma_A, sigma_C).
    variants = [local["calibrated"], *local["friction_ablation"]]
    refs = [ref["calibrated"], *ref["friction_ablation"]]
    assert [v["set"] for v in variants] == [r["set"] for r in refs]
    assert [v["set"].split("=")[0] for v in variants] == ["te.sigma", "friction.direction", "friction.direction"]
    for v, r in zip(variants, refs):
        assert v["params"][v["set"].split("=")[0]] == pytest.approx(float(v["set"].split("=")[1]), rel=1e-4), v["set"]
        for name in ("A", "C"):
            for k, ch in enumerate(local["channels"]):
                assert bits(v["cases"][name]["sigma"][k]) == bits(r[f"sigma_{name}"][ch]["mean"]), (v["set"], name, ch)
    assert bits(local["natural_frequencies"]) == bits(ref["natural_frequencies_hz"])
    assert local["settings"]["discard"] == ref["t_discard"]
    # psd.csv: f_hz, then each distinct case's six channels.
    lines = (out / "psd.csv").read_text().splitlines()
    header = lines[0].split(",")
    cols = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    assert bits(local["cases"]["A"]["psd_frequency"]) == bits(cols[:, 0])
    for j, h in enumerate(header[1:], start=1):
        name, ch = h.split(".", 1)
        k = local["channels"].index(ch)
        assert bits(local["cases"][name]["psd"][k]) == bits(cols[:, j]), h


def test_the_study_on_a_local_cluster_is_bitwise_the_local_run(client, local, submitted):
    from distributed import get_task_stream

    workers = set(client.scheduler_info()["workers"])
    assert len(workers) == 2
    with get_task_stream(client) as ts:
        got = gearpair.study(client=client, progress=False, **SETTINGS)
    assert_same(got, local)
    ran = [t for t in ts.data if t["key"].startswith("run_task")]
    assert len(ran) == sum(n for _, n, _ in submitted), "every task once"
    assert sum(sum(sizes) for _, _, sizes in submitted) == REALISATIONS, "every realisation once"
    assert {t["worker"] for t in ran} == workers, "both workers ran realisations"


# Enough realisations in one batch that tasks of LANES leave no rayon thread
# of up to 8 idle (gearpair_study::study::lanes_per_batch).
MANY = dict(cases=["C"], realisations=32, min_realisations=32, duration=0.02, discard=0.01, nperseg=256,
            step_study=False, te_sigma_scan=[], calibration=False, ablation=False)  # fmt: skip


def test_dask_tasks_carry_batches_of_lanes_bitwise_the_local_run(client, submitted):
    local = gearpair.study(progress=False, **MANY)
    seen = []
    got = gearpair.study(client=client, progress=lambda *a: seen.append(a), **MANY)
    assert_same(got, local)
    [(label, tasks, sizes)] = submitted
    assert (label, sum(sizes), len(sizes)) == ("case C", 32, tasks)
    if (os.cpu_count() or 1) <= 8:
        assert sizes == [LANES] * 8, sizes
    # The progress counts every realisation, as each task finishes.
    assert seen == [("case C", n, 32) for n in range(1, 33)], seen


def test_a_larger_cluster_gets_smaller_tasks_to_keep_its_threads_busy(client, submitted, monkeypatch):
    from gearpair._dask import Submitter

    assert Submitter(client).threads() == 2
    monkeypatch.setattr(Submitter, "threads", lambda self: 16)
    got = gearpair.study(client=client, progress=False, **MANY)
    assert_same(got, gearpair.study(progress=False, **MANY))
    # 32 realisations on 16 threads: 16 tasks of 2, not 8 of 4.
    assert submitted == [("case C", 16, [2] * 16)], submitted


def test_the_local_progress_counts_realisations_batch_by_batch():
    local = gearpair.study(progress=False, **MANY)
    seen = []
    got = gearpair.study(progress=lambda *a: seen.append(a), **MANY)
    assert_same(got, local)
    done = [d for _, d, _ in seen]
    steps = [b - a for a, b in zip([0, *done], done)]
    assert all(0 < s <= LANES for s in steps) and done[-1] == 32, seen
    assert {(label, total) for label, _, total in seen} == {("case C", 32)}
    if (os.cpu_count() or 1) <= 8:
        assert steps == [LANES] * 8, seen


def test_a_worker_killed_mid_run_leaves_the_result_unchanged():
    settings = dict(cases=["C"], realisations=10, min_realisations=10, duration=0.4, nperseg=2048, step_study=False,
                    te_sigma_scan=[])  # fmt: skip
    ref = gearpair.study(progress=False, **settings)
    got, (done, total), gone = run_killing_a_worker(lambda c, progress: gearpair.study(client=c, progress=progress, **settings))
    assert done < total, "with realisations left to run"
    assert gone, "the killed process is gone (the nanny started another)"
    assert_same(got, ref)
    assert got["cases"]["C"]["seeds"].tolist() == list(range(1, 11)), "each seed once"


def test_progress_is_reported_for_every_realisation(client):
    seen = []
    settings = dict(cases=["A"], realisations=2, min_realisations=2, duration=0.05, nperseg=256, step_study=False,
                    te_sigma_scan=[])  # fmt: skip
    gearpair.study(client=client, progress=lambda *a: seen.append(a), **settings)
    assert seen[-1] == ("case A", 2, 2) and len(seen) in (1, 2), seen
    local = []
    gearpair.study(progress=lambda *a: local.append(a), **settings)
    assert local == seen


def cli_study_error(cli, *args):
    r = subprocess.run([str(cli), "study", *args], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    return r.stderr.strip().splitlines()[-1][len("gearpair: error: ") :]


@pytest.mark.parametrize("kw,flag", [({"nperseg": 1000}, "--nperseg=1000"), ({"tol": -1.0}, "--tol=-1"),
                                     ({"duration": 0.0}, "--duration=0"), ({"discard": -1.0}, "--discard=-1"),
                                     ({"duration": 1e300}, "--duration=1e300"), ({"discard": 1e300}, "--discard=1e300"),
                                     ({"batch": 0}, "--batch=0")])  # fmt: skip
def test_bad_study_settings_raise_value_error_with_the_clis_message(cli, kw, flag):
    with pytest.raises(ValueError) as e:
        gearpair.study(progress=False, **kw)
    assert "--" + str(e.value) == cli_study_error(cli, flag)


def test_bad_study_parameters_and_cases_raise_value_error(cli):
    with pytest.raises(ValueError) as e:
        gearpair.study(params={"pinion.z": 5})
    assert str(e.value).split(": ", 1)[1] == cli_study_error(cli, "--set", "pinion.z=5").split(": ", 1)[1]
    with pytest.raises(ValueError, match=r"unknown case 'E' \(use A, B, C, D\)"):
        gearpair.study(cases=["E"])
    with pytest.raises(ValueError, match=r"give the first as study\(seed=\.\.\.\)"):
        gearpair.study(params={"seed": 3})
    with pytest.raises(TypeError, match="progress"):
        gearpair.study(progress="yes")
    with pytest.raises(TypeError, match="client takes a dask.distributed.Client, not object"):
        gearpair.study(client=object())


def test_a_task_that_cannot_be_read_is_an_error_outcome_not_a_crash():
    out = gearpair._native.run_task(b"junk")
    assert out.startswith(b"GPrs") and b"not a GearPair task" in out


def test_the_variants_are_left_out_as_the_clis_no_calibration_and_no_ablation():
    settings = dict(cases=["A", "B", "C"], realisations=2, min_realisations=2, duration=0.05, nperseg=256,
                    step_study=False, te_sigma_scan=[])  # fmt: skip
    seen = []
    got = gearpair.study(progress=lambda *a: seen.append(a), calibration=False, **settings)
    assert got["calibrated"] is None and not got["settings"]["calibration"]
    assert [v["set"] for v in got["friction_ablation"]] == ["friction.direction=2", "friction.direction=3"]
    none = gearpair.study(progress=False, calibration=False, ablation=False, **settings)
    assert none["calibrated"] is None and none["friction_ablation"] == []
    assert_same(none["cases"], got["cases"])
    # A 2, B 1, C 2, then A and C of each other friction direction.
    assert sum(total for _, done, total in seen if done == total) == 2 + 1 + 2 + 2 * (2 + 2), seen
