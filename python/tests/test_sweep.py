"""gearpair.sweep gives the command line's sweep.csv bitwise; on a Dask
LocalCluster (two worker processes) it gives bitwise the local result for an
independent and a directed sweep, also when a worker is killed mid-run; bad
settings raise ValueError with the command line's message."""
from __future__ import annotations

import csv
import re
import subprocess

import numpy as np
import pytest

import gearpair

from conftest import assert_same, bits, run_killing_a_worker

# A small sweep through both front ends: 3 speeds, 20 mesh cycles each, 2 realisations.
SMALL = dict(from_rpm=1000.0, to_rpm=2000.0, points=3, cycles=20, realisations=2)
CLI_SMALL = ["--from", "1000", "--to", "2000", "--points", "3", "--cycles", "20", "--realisations", "2", "--threads", "2"]
# The flag of each setting, by its keyword (the study crate's table).
KEYWORD = dict(gearpair._native.SETTING_NAMES)


def cli_sweep(cli, out, *args):
    subprocess.run([str(cli), "sweep", *CLI_SMALL, *args, "--out", str(out)], check=True, capture_output=True)
    with open(out / "sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        with Client(cluster) as c:
            yield c


@pytest.mark.parametrize("direction,legs", [("both", ["up", "down"]), ("independent", ["independent"])])
def test_the_sweep_is_bitwise_the_clis_sweep_csv(cli, tmp_path, direction, legs):
    rows = cli_sweep(cli, tmp_path / "cli", "--direction", direction)
    res = gearpair.sweep(progress=False, direction=direction, out=tmp_path / "py", **SMALL)
    assert list(res["curves"]) == legs
    for leg, cols in res["curves"].items():
        mine = [r for r in rows if r["direction"] == leg]
        assert len(mine) == SMALL["points"] and list(cols) == list(rows[0])[1:], "the CSV's columns, in its order"
        for name, values in cols.items():
            if name == "iso_range":
                assert values == [r[name] for r in mine]
            else:
                assert bits(values) == bits(np.array([float(r[name]) for r in mine])), (leg, name)
    ci = res["curves"][legs[0]]["dte_rms_um_ci95"]
    assert np.all(ci > 0.0), "two realisations give confidence intervals"
    assert res["seeds"].tolist() == [1, 2] and res["settings"]["direction"] == direction
    # out= writes the command line's sweep.csv, byte for byte.
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    # The figures' columns and scales: the CSV's numbers are the SI means times the scale.
    m = {x["column"]: x for x in res["metrics"]}
    assert m["dte_rms_um"]["scale"] == 1e6 and m["kv_peak"]["unit"] == ""


def test_isos_resonance_speed_and_the_modes_are_those_the_cli_prints(cli):
    text = subprocess.run([str(cli), "sweep", "--linear-only"], check=True, capture_output=True, text=True).stdout
    lin = gearpair.sweep(linear_only=True)
    iso, held, free = lin["iso"], lin["modes"]["held"], lin["modes"]["free"]
    assert f"**{iso['n_e1']:.1f} rpm of our pinion**" in text
    assert f"N_S = {iso['n_s']:.3f}" in text
    assert f"main resonance {iso['ranges'][1]['from_rpm']:.0f} rpm..{iso['ranges'][1]['to_rpm']:.0f} rpm" in text
    assert "Held pair" in text and ", ".join(f"{f:.1f}" for f in held["frequency_hz"]) in text
    assert ", ".join(f"{f:.1f}" for f in free["frequency_hz"]) in text
    assert "curves" not in lin
    # A sweep reports the same figures beside its curves.
    res = gearpair.sweep(progress=False, **SMALL)
    assert_same(res["iso"], iso)
    assert_same(res["modes"], lin["modes"])


# Dask tasks: a directed leg, or an independent speed, its realisations (up
# to four) batched in one.
@pytest.mark.parametrize("direction,tasks", [("independent", 4), ("both", 2)])
def test_the_sweep_on_a_local_cluster_is_bitwise_the_local_run(client, direction, tasks):
    from distributed import get_task_stream

    settings = dict(SMALL, direction=direction, points=4, realisations=2 if direction == "independent" else 3)
    local = gearpair.sweep(progress=False, **settings)
    workers = set(client.scheduler_info()["workers"])
    assert len(workers) == 2
    with get_task_stream(client) as ts:
        got = gearpair.sweep(client=client, progress=False, **settings)
    assert_same(got, local)
    ran = [t for t in ts.data if t["key"].startswith("run_task")]
    assert len(ran) == tasks, "one task per chain or speed, its realisations batched, none twice"
    assert {t["worker"] for t in ran} == workers, "both workers ran tasks"


def test_a_larger_cluster_gets_a_dask_task_per_realisation(client, monkeypatch):
    from distributed import get_task_stream
    from gearpair._dask import Submitter

    # Six tasks (two legs of three realisations) on 16 threads: one to a Dask task, not three.
    monkeypatch.setattr(Submitter, "threads", lambda self: 16)
    settings = dict(SMALL, direction="both", points=4, realisations=3)
    with get_task_stream(client) as ts:
        got = gearpair.sweep(client=client, progress=False, **settings)
    assert_same(got, gearpair.sweep(progress=False, **settings))
    assert len([t for t in ts.data if t["key"].startswith("run_task")]) == 6


def test_a_worker_killed_mid_sweep_leaves_the_result_unchanged():
    settings = dict(from_rpm=1000.0, to_rpm=2000.0, points=8, cycles=6000, realisations=2, direction="independent")
    ref = gearpair.sweep(progress=False, **settings)
    got, (done, total), gone = run_killing_a_worker(lambda c, progress: gearpair.sweep(client=c, progress=progress, **settings))
    assert done < total == 16, "with tasks left to run"
    assert gone, "the killed process is gone (the nanny started another)"
    assert_same(got, ref)


# One realisation: a Dask task per speed; two: a Dask task carries both.
@pytest.mark.parametrize("realisations", [1, 2])
def test_sweep_progress_is_reported_for_every_task(client, realisations):
    seen = []
    settings = dict(SMALL, realisations=realisations, direction="independent")
    gearpair.sweep(client=client, progress=lambda *a: seen.append(a), **settings)
    tasks = 3 * realisations
    assert seen == [("sweep", n, tasks) for n in range(1, tasks + 1)]
    local = []
    gearpair.sweep(progress=lambda *a: local.append(a), **settings)
    assert sorted(local) == seen


def cli_sweep_stderr(cli, *args):
    r = subprocess.run([str(cli), "sweep", *args, "--out", "/nonexistent-never-written"], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    return r.stderr


def cli_sweep_error(cli, *args):
    return cli_sweep_stderr(cli, *args).strip().splitlines()[-1][len("gearpair: error: ") :]


def as_keywords(message):
    """The command line's message with each flag named by its keyword."""
    return re.sub(r"--[a-z][a-z-]*", lambda m: KEYWORD.get(m.group(0), m.group(0)), message)


@pytest.mark.parametrize(
    "kw,args",
    [
        (dict(from_rpm=9000.0, to_rpm=500.0, direction="up"), ["--from", "9000", "--to", "500", "--direction", "up"]),
        (dict(points=1), ["--points", "1"]),
        (dict(cycles=0), ["--cycles", "0"]),
        (dict(realisations=0), ["--realisations", "0"]),
        (dict(settle=-1.0), ["--settle=-1"]),
        (dict(settle=float("nan")), ["--settle", "nan"]),
        (dict(t_in=0.0), ["--t-in", "0"]),
        (dict(to_rpm=float("inf")), ["--to", "inf"]),
        (dict(seed=2**31 - 1), ["--seed", str(2**31 - 1)]),
        (dict(to_rpm=30000.0), ["--to", "30000"]),
        (dict(params={"drive.mode": 1}), ["--set", "drive.mode=1"]),
        (dict(params={"load.c": 3.0}), ["--set", "load.c=3"]),
        (dict(params={"solver.h": 2e-4}), ["--set", "solver.h=2e-4"]),
        (dict(points=10**9), ["--points", str(10**9)]),
        (dict(cycles=10**15), ["--cycles", str(10**15)]),
        (dict(settle=1e300), ["--settle", "1e300"]),
    ],
)  # fmt: skip
def test_bad_sweep_settings_raise_value_error_with_the_clis_message(cli, kw, args):
    with pytest.raises(ValueError) as e:
        gearpair.sweep(progress=False, **kw)
    assert str(e.value) == as_keywords(cli_sweep_error(cli, *args))


def test_bad_sweep_names_and_types_raise_value_and_type_errors(cli):
    with pytest.raises(ValueError) as e:
        gearpair.sweep(direction="sideways")
    assert str(e.value) == "unknown direction 'sideways' (allowed: up, down, both, independent)"
    assert f"'--direction <DIRECTION>': {e.value}" in cli_sweep_stderr(cli, "--direction", "sideways")
    with pytest.raises(ValueError, match=r"unknown spacing 'cubic' \(allowed: lin, log\)"):
        gearpair.sweep(spacing="cubic")
    with pytest.raises(ValueError) as e:
        gearpair.sweep(params={"pinion.z": 5})
    assert str(e.value).split(": ", 1)[1] == cli_sweep_error(cli, "--set", "pinion.z=5").split(": ", 1)[1]
    with pytest.raises(TypeError, match="progress"):
        gearpair.sweep(progress="yes")
    with pytest.raises(TypeError, match="client takes a dask.distributed.Client, not int"):
        gearpair.sweep(client=42)
