"""friction.direction: the FMU through fmpy and the command line's
`gearpair simulate` give the same trajectory bit for bit, in every friction
direction, and the directions give different trajectories."""
from __future__ import annotations

import csv
import os
import subprocess

import numpy as np
import pytest

from fmpy_tests.helpers import REPO, simulate

CLI = REPO / "target" / "release" / "gearpair"
STOP, DT, SEED = 0.02, 1e-4, 7
# every Real output the two compare (Integer outputs are counts and flags)
REAL_OUTPUTS = ["pinion.x", "pinion.y", "pinion.omega", "pinion.ay", "pinion.alpha", "gear.x", "gear.ay",
                "gear.omega", "gear.alpha", "mesh.dte", "mesh.force", "mesh.friction", "mesh.te", "mesh.mu",
                "mesh.s", "pinion.Fbx", "gear.Fby", "shaft.torque"]


def cli_run(tmp_path, direction, t_in, t_load):
    out = tmp_path / f"cli_{direction}.csv"
    cmd = [os.fspath(CLI), "simulate", "--duration", str(STOP), "--interval", str(DT), "--seed", str(SEED),
           "--t-in", repr(t_in), "--t-load", repr(t_load), "--set", f"friction.direction={direction}",
           "--out", os.fspath(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def fmu_run(fmu, direction):
    return simulate(fmu, stop_time=STOP, output_interval=DT, output=REAL_OUTPUTS,
                    start_values={"friction.direction": direction, "seed": SEED})


@pytest.mark.parametrize("direction", [1, 2, 3])
def test_fmu_and_cli_agree_bitwise(gearpair_fmu, tmp_path, start, direction):
    assert CLI.exists(), f"{CLI} is built by tests/run_all.sh (cargo build --release --workspace)"
    c = cli_run(tmp_path, direction, start["T_in"], start["T_load"])
    f = fmu_run(gearpair_fmu, direction)
    assert len(c["time"]) == len(f["time"])
    # fmpy makes its own time axis (n * dt); the outputs are the ones compared bitwise
    assert np.allclose(c["time"], f["time"], rtol=0, atol=1e-12)
    for name in REAL_OUTPUTS:
        assert np.array_equal(c[name], f[name]), f"{name} differs between the CLI and the FMU (direction {direction})"


def test_directions_differ_where_friction_acts(gearpair_fmu):
    runs = {d: fmu_run(gearpair_fmu, d) for d in (1, 2, 3)}
    # Friction across the line of action drives x; along it (2), it adds to the
    # normal force's y; the paper's printed (sin, -cos) (3) opposes it in y.
    for a, b in [(1, 2), (1, 3), (2, 3)]:
        assert not np.array_equal(runs[a]["pinion.ay"], runs[b]["pinion.ay"]), (a, b)
    # The friction magnitude law is the same: mu N lambda(v_s) with the same mu.
    assert np.array_equal(runs[1]["mesh.mu"], runs[2]["mesh.mu"])
