"""gearpair.simulate is bitwise the command line's `gearpair simulate` CSV
and the FMU's outputs (through fmpy) for the same parameters and seed, with
constant and with tabled inputs; it releases the GIL while it integrates;
bad input raises ValueError with the command line's message."""
from __future__ import annotations

import re
import subprocess
import threading
import time

import numpy as np
import pytest

import gearpair

from conftest import bits

DURATION, INTERVAL = 0.05, 1e-4
N = round(DURATION / INTERVAL)
# Two seeds: one with every default (the balanced load torque as the command
# line computes it), one with a parameter and an explicit load torque.
CASES = [
    (1, {}, None),
    (7, {"friction.sigma": 0.03, "te.pitch_sigma": 2e-6}, 1900.0),
]


def read_csv(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f]
    return {n: [r[i] for r in rows] for i, n in enumerate(names)}


def cli_run(cli, tmp_path, seed, params, t_load):
    out = tmp_path / f"cli_{seed}.csv"
    args = [str(cli), "simulate", "--duration", repr(DURATION), "--interval", repr(INTERVAL), "--seed", str(seed), "--out", str(out)]
    for k, v in params.items():
        args += ["--set", f"{k}={v!r}"]
    if t_load is not None:
        args += ["--t-load", repr(t_load)]
    subprocess.run(args, check=True, capture_output=True)
    return read_csv(out)


@pytest.mark.parametrize("seed,params,t_load", CASES)
def test_simulate_is_bitwise_the_cli_csv(cli, tmp_path, seed, params, t_load):
    py = gearpair.simulate(
        DURATION, INTERVAL, params={"seed": seed, **params}, inputs=None if t_load is None else {"T_load": t_load}
    )
    csv = cli_run(cli, tmp_path, seed, params, t_load)
    assert list(py.dtype.names) == list(csv) == ["time"] + [o["name"] for o in gearpair.outputs()]
    assert len(py["time"]) == N + 1
    for name, cells in csv.items():
        col = py[name]
        if col.dtype.kind == "f":
            assert bits(col) == bits(np.array([float(c) for c in cells])), name
        else:
            assert col.dtype == np.int32 and col.tolist() == [int(c) for c in cells], name
    assert np.ptp(py["pinion.ay"]) > 0, "a run that moves"


@pytest.mark.parametrize("seed,params,t_load", CASES)
def test_simulate_is_bitwise_the_fmu_through_fmpy(fmu, seed, params, t_load):
    from fmpy import simulate_fmu

    names = [o["name"] for o in gearpair.outputs()]
    start = {i["name"]: i["start"] for i in gearpair.inputs()}
    if t_load is not None:
        start["T_load"] = t_load
    res = simulate_fmu(
        str(fmu), stop_time=DURATION, output_interval=INTERVAL, start_values={"seed": seed, **params, **start}, output=names
    )
    py = gearpair.simulate(DURATION, INTERVAL, params={"seed": seed, **params}, inputs=start)
    assert len(res) == len(py["time"]) == N + 1
    # fmpy's structured array: time, then the outputs (fmpy orders them by type)
    assert py.dtype.names[0] == res.dtype.names[0] == "time" and set(py.dtype.names) == set(res.dtype.names)
    for name in names:
        assert bits(py[name].astype(res[name].dtype)) == bits(res[name]), name
    # fmpy counts its own time (start + i interval); the FMU's grid time is within its tolerance.
    assert np.max(np.abs(res["time"] - py["time"])) < 1e-12


def test_tabled_inputs_are_bitwise_the_fmu_stepped_with_input_derivatives(md, fmu_dir):
    """A table (ramps and a step, its times on the output grid) against the
    FMU stepped through FMI's C API by fmpy, with fmi2SetReal and
    fmi2SetRealInputDerivatives at the table's times: the value
    v_j + s_j (t - t_j) and the slope s_j of the segment from t on."""
    from fmpy.fmi2 import FMU2Slave

    t_tab = [0.0, 0.01, 0.02, 0.02, 0.04]
    v_tab = [1814.88, 1900.0, 1900.0, 1700.0, 1800.0]
    seed, t_in = 3, 2340.7
    py = gearpair.simulate(DURATION, INTERVAL, params={"seed": seed}, inputs={"T_in": t_in, "T_load": (t_tab, v_tab)})

    def at(t):  # value and slope of the table from t on (after a step, its second value)
        j = max(i for i, tj in enumerate(t_tab) if tj <= t)
        if j + 1 == len(t_tab):
            return v_tab[j], 0.0
        s = (v_tab[j + 1] - v_tab[j]) / (t_tab[j + 1] - t_tab[j])
        return v_tab[j] + s * (t - t_tab[j]), s

    var = {v.name: v for v in md.modelVariables}
    vr = lambda n: var[n].valueReference  # noqa: E731
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(fmu_dir), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
    s.instantiate()
    try:
        s.setupExperiment(startTime=0.0)
        s.setInteger([vr("seed")], [seed])
        s.enterInitializationMode()
        u, du = at(0.0)
        s.setReal([vr("T_in"), vr("T_load")], [t_in, u])
        s.setRealInputDerivatives([vr("T_load")], [1], [du])
        s.exitInitializationMode()
        names = [o["name"] for o in gearpair.outputs() if o["kind"] == "Real"]
        rows = [s.getReal([vr(n) for n in names])]
        breaks = sorted(set(t for t in t_tab if 0.0 < t < DURATION))
        for i in range(1, N + 1):
            s.doStep(currentCommunicationPoint=(i - 1) * INTERVAL, communicationStepSize=INTERVAL)
            b = [t for t in breaks if abs(t - i * INTERVAL) < 1e-12]
            if b:
                u, du = at(b[0])
                s.setReal([vr("T_load")], [u])
                s.setRealInputDerivatives([vr("T_load")], [1], [du])
            rows.append(s.getReal([vr(n) for n in names]))
        s.terminate()
    finally:
        s.freeInstance()
    fmu_rows = np.array(rows)
    for k, name in enumerate(names):
        assert bits(py[name]) == bits(fmu_rows[:, k]), name
    # The load steps at 0.02 s: the gear decelerates less after it.
    assert py["gear.omega"][N] != py["gear.omega"][0]


def test_tables_take_effect_as_documented():
    """A constant given as a one-row table is the constant; a table of two
    equal values is that constant too."""
    a = gearpair.simulate(0.01, 1e-4, inputs={"T_load": 1800.0})
    b = gearpair.simulate(0.01, 1e-4, inputs={"T_load": ([0.0], [1800.0])})
    c = gearpair.simulate(0.01, 1e-4, inputs={"T_load": (np.array([0.0, 0.005]), np.array([1800.0, 1800.0]))})
    for name in a.dtype.names:
        assert bits(a[name]) == bits(b[name]) == bits(c[name]), name


def test_simulate_releases_the_gil():
    """While one thread is inside simulate, another runs Python code."""
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.05)
        t0 = time.perf_counter()
        r = gearpair.simulate(2.0, 1e-5, outputs=["mesh.dte"])
        t1 = time.perf_counter()
    finally:
        stop.set()
        t.join()
    assert len(r["mesh.dte"]) == 200001
    assert t1 - t0 > 0.05, "a call long enough to tell"
    inside = [x for x in ticks if t0 + 0.01 < x < t1 - 0.01]
    # Holding the GIL for the call would leave the counter still throughout.
    assert len(inside) > 1000, f"{len(inside)} ticks in {t1 - t0:.3f} s"


def cli_error(cli, *args):
    r = subprocess.run([str(cli), "simulate", "--duration", "0.001", *args], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("gearpair: error: ")
    return line[len("gearpair: error: ") :]


@pytest.mark.parametrize(
    "name,value",
    [("pinion.z", 5), ("pinion.z", 31.5), ("solver.h", 1.0), ("friction.sigma", float("inf"))],
)
def test_a_bad_parameter_raises_value_error_with_the_clis_message(cli, name, value):
    with pytest.raises(ValueError) as e:
        gearpair.simulate(0.001, 1e-4, params={name: value})
    ours = str(e.value)
    origin = f"params['{name}']: "
    assert ours.startswith(origin), ours
    theirs = cli_error(cli, "--set", f"{name}={value!r}")
    cli_origin = f"--set {name}={value!r}: "
    assert theirs.startswith(cli_origin), theirs
    assert ours[len(origin) :] == theirs[len(cli_origin) :]


def test_parameters_that_make_no_gear_pair_raise_value_error_with_the_clis_message(cli):
    with pytest.raises(ValueError) as e:
        gearpair.simulate(0.001, 1e-4, params={"geometry.ha": 0.5})
    assert str(e.value) == cli_error(cli, "--set", "geometry.ha=0.5")
    assert "contact ratio" in str(e.value)


# Besides bad numbers: the work limits (a run of 1e300 s, 1e8 rows, an
# interval of 200 s in one advance) are refused at once, not run or allocated.
@pytest.mark.parametrize(
    "kw",
    [dict(duration=-1.0), dict(interval=0.0), dict(duration=float("nan")), dict(duration=1e300),
     dict(duration=0.1, interval=1e-9), dict(duration=1000.0, interval=200.0)],
)  # fmt: skip
def test_bad_settings_raise_value_error_with_the_clis_message(cli, kw):
    kw = {"duration": 0.001, "interval": 1e-4, **kw}
    with pytest.raises(ValueError) as e:
        gearpair.simulate(kw["duration"], kw["interval"])
    args = [f"--{k}={v!r}" for k, v in kw.items()]
    r = subprocess.run([str(cli), "simulate", *args, "--out", "/nonexistent-never-written"], capture_output=True, text=True)
    assert r.returncode == 2
    cli_message = r.stderr.strip().splitlines()[-1][len("gearpair: error: ") :]
    assert re.sub(r"--([a-z]+)", r"\1", cli_message) == str(e.value), "the CLI's message with keywords for flags"


@pytest.mark.parametrize(
    "kw,exc,text",
    [
        ({"outputs": ["mesh.nope"]}, ValueError, "unknown output 'mesh.nope'"),
        ({"outputs": 3}, TypeError, "outputs takes an output name or a list of them"),
        ({"inputs": {"T_out": 1.0}}, ValueError, "unknown input 'T_out' (the inputs are T_in, T_load, omega_in)"),
        ({"inputs": {"T_load": ([0.0, 1.0], [1.0])}}, ValueError, "2 times and 1 values"),
        ({"inputs": {"T_load": ([0.2, 0.1], [1.0, 2.0])}}, ValueError, "times must not decrease"),
        ({"inputs": {"T_load": float("nan")}}, ValueError, "not finite"),
        ({"inputs": {"T_load": "much"}}, TypeError, "a number or a pair"),
        ({"params": {"te.random": "yes"}}, TypeError, "params['te.random']"),
        ({"params": {1: 2.0}}, TypeError, "params takes parameter names as strings"),
    ],
)
def test_bad_input_raises_and_never_panics(kw, exc, text):
    with pytest.raises(exc) as e:
        gearpair.simulate(0.001, 1e-4, **kw)
    assert text in str(e.value)


def test_a_result_too_large_is_refused_before_anything_is_allocated():
    # 8e7 rows of 35 outputs (22 GB): over the limit of samples kept in one run.
    with pytest.raises(ValueError, match=r"is 8e7 samples; at most 8388608 \(8.388608 s at this interval\) are kept in one run"):
        gearpair.simulate(80.0, 1e-6)


def test_a_run_that_diverges_is_a_runtime_error():
    with pytest.raises(RuntimeError, match="diverged"):
        # The paper's step on its undamped model diverges within 2.4 ms (docs/model.md, section 9).
        gearpair.simulate(0.05, 1.5e-4, params={"solver.h": 1.5e-4, "mesh.zeta": 0.0, "bearing.zeta": 0.0})


def test_a_start_without_equilibrium_warns_and_runs_on(cli, tmp_path):
    """A reverse drive torque opens the mesh into its backlash: Newton finds
    no static equilibrium, and simulate (like the FMU and the command line)
    runs on from its last iterate with a RuntimeWarning, bitwise the CLI's.
    The load torque is given: no load torque balances a reverse drive."""
    with pytest.raises(ValueError, match="no load torque balances T_in = -100 N m"):
        gearpair.simulate(0.001, 1e-4, inputs={"T_in": -100.0}, outputs="mesh.dte")
    with pytest.warns(RuntimeWarning, match="no static equilibrium at the start.*Newton's last iterate"):
        py = gearpair.simulate(0.001, 1e-4, inputs={"T_in": -100.0, "T_load": 0.0}, outputs="mesh.dte")
    out = tmp_path / "rev.csv"
    subprocess.run([str(cli), "simulate", "--duration", "0.001", "--interval", "1e-4", "--t-in=-100", "--t-load", "0",
                    "--outputs", "mesh.dte", "--out", str(out)], check=True, capture_output=True)
    ref = read_csv(out)
    assert bits(py["mesh.dte"]) == bits(np.array([float(c) for c in ref["mesh.dte"]]))
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gearpair.simulate(0.001, 1e-4, outputs="mesh.dte")  # the paper's torque: no warning
