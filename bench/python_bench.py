"""Benchmarks of the Python package (bash bench/python.sh runs this).

1. gearpair.simulate against the same run written on the core in Rust
   (bench/simulate_native.rs), 0.1 s at the default output interval,
   interleaved rounds, the fastest run of each: the binding's overhead.
2. The study's realisations per second: locally (rayon, every core; with
   progress=False and with a progress callable, the path of the default
   progress bar) and on
   a dask.distributed LocalCluster with 1 and with 2 worker processes (one
   thread each): the scaling from 1 to 2 workers. Likewise an independent
   speed sweep (tasks per second, one task per speed and realisation; a
   Dask task carries a speed's realisations), checked bitwise against the
   local sweep.
3. The same realisation by stepping GearPair.fmu through fmpy (doStep at
   the output interval, the six accelerations read after each step, their
   standard deviations with numpy): what a Python user had before.

Prints `key value` lines (also to OUT if given) and a table of ratios.

    python bench/python_bench.py NATIVE_BIN FMU OUT PERF_BIN [--quick]

PERF_BIN's `ensemble` (the core alone on 1 and 2 rayon threads, same
record length) is the baseline of the scaling: what 2 cores of this shared
machine give at that moment.
"""
from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np

import gearpair

QUICK = "--quick" in sys.argv
args = [a for a in sys.argv[1:] if a != "--quick"]
NATIVE, FMU = args[0], args[1]
OUT, PERF = args[2], args[3]
lines = []


def rec(key, value):
    line = f"{key} {value}"
    lines.append(line)
    print(line, flush=True)


def main():
    rec("machine_ncpu", os.cpu_count())
    rec("machine_load", open("/proc/loadavg").read().split()[0])

    # 1. simulate against the native loop --------------------------------------
    DURATION, INTERVAL, SEED = 0.1, 1e-5, 1
    T_LOAD = next(i["start"] for i in gearpair.inputs() if i["name"] == "T_load")
    REPS, ROUNDS = (5, 2) if QUICK else (20, 3)
    native, py = [], []
    for _ in range(ROUNDS):
        out = subprocess.run([NATIVE, str(DURATION), str(INTERVAL), str(REPS), str(SEED), repr(T_LOAD)], check=True,
                             capture_output=True, text=True).stdout  # fmt: skip
        native.append(float(dict(line.split() for line in out.splitlines())["native_simulate_s_best"]))
        for _ in range(REPS):
            t0 = time.perf_counter()
            r = gearpair.simulate(DURATION, INTERVAL, params={"seed": SEED}, inputs={"T_load": T_LOAD})
            py.append(time.perf_counter() - t0)
    assert len(r["time"]) == round(DURATION / INTERVAL) + 1 and len(r.dtype.names) == len(gearpair.outputs()) + 1
    rec("simulate_rows", len(r["time"]))
    rec("simulate_columns", len(r.dtype.names))
    rec("simulate_native_s_best", min(native))
    rec("simulate_python_s_best", min(py))
    rec("simulate_overhead_pct", 100.0 * (min(py) / min(native) - 1.0))

    # 2. study throughput ------------------------------------------------------
    R = 8 if QUICK else 16
    STUDY = dict(cases=["C"], realisations=R, min_realisations=R, duration=0.5 if QUICK else 2.0, step_study=False,
                 te_sigma_scan=[], progress=False)  # fmt: skip


    def throughput(label, **kw):
        t0 = time.perf_counter()
        res = gearpair.study(**{**STUDY, **kw})
        wall = time.perf_counter() - t0
        case = res["cases"]["C"]
        assert case["realisations"] == R
        rec(f"study_{label}_case_wall_s", case["wall_time_s"])
        rec(f"study_{label}_realisations_per_s", R / case["wall_time_s"])
        rec(f"study_{label}_call_wall_s", wall)
        return res


    out = subprocess.run([PERF, "ensemble", str(R), str(STUDY["duration"] + 0.11)], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        k, x = line.split()
        if k.startswith("ensemble_"):
            rec(f"core_{k}", x)
    local = throughput("local")
    reported = throughput("local_progress", progress=lambda label, done, total: None)
    assert reported["cases"]["C"]["sigma"].tobytes() == local["cases"]["C"]["sigma"].tobytes(), "bitwise with progress"
    rec("study_discard_s", local["settings"]["discard"])
    rec("study_record_s", STUDY["duration"])
    rec("study_realisations", R)
    # The sweep: an independent sweep, one task per speed and realisation (a
    # Dask task carries a speed's realisations, batched in lanes), with the
    # default 100 mesh cycles per speed (small tasks) and with 2000.
    SWEEP = dict(from_rpm=1000.0, to_rpm=8000.0, points=8 if QUICK else 16, realisations=2, direction="independent",
                 progress=False)  # fmt: skip
    SWEEP_TASKS = SWEEP["points"] * SWEEP["realisations"]
    CYCLES = (100, 2000)

    def sweep_throughput(label, **kw):
        out = {}
        for cycles in CYCLES:
            t0 = time.perf_counter()
            out[cycles] = gearpair.sweep(**SWEEP, cycles=cycles, **kw)
            rec(f"sweep{cycles}_{label}_tasks_per_s", SWEEP_TASKS / (time.perf_counter() - t0))
        return out

    sweep_local = sweep_throughput("local")
    rec("sweep_tasks", SWEEP_TASKS)
    from distributed import Client, LocalCluster

    def cpu():  # CPU seconds of this worker process
        import psutil

        t = psutil.Process().cpu_times()
        return t.user + t.system

    for n in (1, 2):
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0") as cl, Client(cl) as c:
            gearpair.study(client=c, **{**STUDY, "realisations": 2, "min_realisations": 2})  # warm the workers
            w0, c0 = c.run(cpu), time.process_time()
            res = throughput(f"dask{n}", client=c)
            w1, c1 = c.run(cpu), time.process_time()
            rec(f"study_dask{n}_worker_cpu_s_per_realisation", sum(w1[w] - w0[w] for w in w1) / R)
            rec(f"study_dask{n}_client_cpu_s_per_realisation", (c1 - c0) / R)
            sw = sweep_throughput(f"dask{n}", client=c)
        assert res["cases"]["C"]["sigma"].tobytes() == local["cases"]["C"]["sigma"].tobytes(), "bitwise the local study"
        for cycles in CYCLES:
            got, want = sw[cycles]["curves"]["independent"], sweep_local[cycles]["curves"]["independent"]
            assert all(np.asarray(got[k]).tobytes() == np.asarray(want[k]).tobytes() for k in want), "bitwise the local sweep"

    # 3. the same realisation through fmpy ---------------------------------
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(FMU)
    var = {v.name: v for v in md.modelVariables}
    channels = [var[n].valueReference for n in local["channels"]]
    params = local["settings"]["params"]
    unzip = extract(FMU)
    steps_discard = round(local["settings"]["discard"] / INTERVAL)
    steps_record = round(STUDY["duration"] / INTERVAL)
    best = float("inf")
    for _ in range(1 if QUICK else 2):
        t0 = time.perf_counter()
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="b")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.setReal([var["load.c"].valueReference], [params["load.c"]])
        s.setInteger([var["seed"].valueReference], [1])
        s.enterInitializationMode()
        s.setReal([var["T_load"].valueReference], [local["t_load"]])
        s.exitInitializationMode()
        for k in range(steps_discard):
            s.doStep(currentCommunicationPoint=k * INTERVAL, communicationStepSize=INTERVAL)
        acc = np.empty((steps_record, 6))
        for k in range(steps_record):
            s.doStep(currentCommunicationPoint=(steps_discard + k) * INTERVAL, communicationStepSize=INTERVAL)
            acc[k] = s.getReal(channels)
        sigma = acc.std(axis=0)
        s.terminate()
        s.freeInstance()
        best = min(best, time.perf_counter() - t0)
    assert np.all(np.isfinite(sigma))
    rec("fmpy_realisation_s_best", best)
    rec("fmpy_realisations_per_s", 1.0 / best)

    # the table ---------------------------------------------------------------
    v = dict(line.split(" ", 1) for line in lines)
    f = {k: float(x) for k, x in v.items() if k.startswith(("simulate", "study", "sweep", "fmpy", "core"))}
    table = [
        ("gearpair.simulate, 0.1 s, every output every 10 us", f"{1e3 * f['simulate_python_s_best']:.2f} ms",
         f"native Rust loop {1e3 * f['simulate_native_s_best']:.2f} ms", f"overhead {f['simulate_overhead_pct']:+.1f} % (target within 5 %)"),
        ("study, local (rayon, all cores)", f"{f['study_local_realisations_per_s']:.2f} realisations/s", "", ""),
        ("study, local with a progress callable", f"{f['study_local_progress_realisations_per_s']:.2f} realisations/s",
         f"progress=False {f['study_local_realisations_per_s']:.2f}",
         f"x{f['study_local_progress_realisations_per_s'] / f['study_local_realisations_per_s']:.2f}"),
        ("study, LocalCluster 1 worker", f"{f['study_dask1_realisations_per_s']:.2f} realisations/s", "", ""),
        ("study, LocalCluster 2 workers", f"{f['study_dask2_realisations_per_s']:.2f} realisations/s",
         f"x{f['study_dask2_realisations_per_s'] / f['study_dask1_realisations_per_s']:.2f} vs 1 worker (target >= 1.7x)",
         f"the core alone, 1 -> 2 threads now: x{f['core_ensemble_scaling_1_to_2']:.2f} wall, x{f['core_ensemble_cpu_scaling_1_to_2']:.2f} CPU"),
        ("worker CPU per realisation, 1 / 2 workers", f"{f['study_dask1_worker_cpu_s_per_realisation']:.3f} / {f['study_dask2_worker_cpu_s_per_realisation']:.3f} s",
         f"client CPU per realisation {f['study_dask1_client_cpu_s_per_realisation']:.4f} / {f['study_dask2_client_cpu_s_per_realisation']:.4f} s",
         f"with 2 free cores: x{2 * f['study_dask1_worker_cpu_s_per_realisation'] / f['study_dask2_worker_cpu_s_per_realisation']:.2f}"),
        *((f"sweep, independent, {SWEEP_TASKS} tasks of {n} mesh cycles: local / 1 / 2 workers",
           f"{f[f'sweep{n}_local_tasks_per_s']:.1f} / {f[f'sweep{n}_dask1_tasks_per_s']:.1f} / {f[f'sweep{n}_dask2_tasks_per_s']:.1f} tasks/s",
           f"x{f[f'sweep{n}_dask2_tasks_per_s'] / f[f'sweep{n}_dask1_tasks_per_s']:.2f} 2 vs 1 worker",
           f"2 workers / local x{f[f'sweep{n}_dask2_tasks_per_s'] / f[f'sweep{n}_local_tasks_per_s']:.2f}") for n in CYCLES),
        ("fmpy stepping the FMU, same realisation", f"{f['fmpy_realisations_per_s']:.3f} realisations/s",
         f"2 Dask workers x{f['study_dask2_realisations_per_s'] / f['fmpy_realisations_per_s']:.0f}, 1 worker x{f['study_dask1_realisations_per_s'] / f['fmpy_realisations_per_s']:.0f}", ""),
    ]  # fmt: skip
    print(f"\nrealisation: case C, {R} realisations, {STUDY['duration']} s record after {f['study_discard_s']} s, outputs every 10 us")
    print("| what | figure | baseline in the same run | ratio |\n|---|---|---|---|")
    for row in table:
        print("| " + " | ".join(row) + " |")
    with open(OUT, "w") as fh:
        fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
