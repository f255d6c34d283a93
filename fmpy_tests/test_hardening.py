"""The FMU under careless hosts, through fmpy: a start time far
from 0 gives the same run; a huge step is refused at once; a host that sums
its communication points gets the outputs of exact ones; FMU states the host
never freed go with the instance."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from fmpy_tests.helpers import LowLevel, simulate

OUTPUTS = ["pinion.omega", "pinion.ay", "gear.x", "mesh.force", "mesh.dte", "mesh.contact"]


def test_start_time_far_from_zero_gives_the_same_run(gearpair_fmu):
    a = simulate(gearpair_fmu, start_time=0.0, stop_time=0.02, output_interval=1e-4, output=OUTPUTS)
    b = simulate(gearpair_fmu, start_time=1e6, stop_time=1e6 + 0.02, output_interval=1e-4, output=OUTPUTS)
    # fmpy's own loop ends a few points early at 1e6 s (its stop test in
    # absolute time); the points it does take are the same run, bitwise.
    n = len(b)
    assert n > 150
    assert np.allclose(b["time"] - 1e6, a["time"][:n], atol=1e-9)
    for name in OUTPUTS:
        assert np.array_equal(a[name][:n], b[name]), name


def test_a_start_time_the_step_cannot_resolve_is_refused(gearpair_fmu):
    with pytest.raises(Exception, match="fmi2EnterInitializationMode|fmi2SetupExperiment"):
        simulate(gearpair_fmu, start_time=1e12, stop_time=1e12 + 0.01, output_interval=1e-3)


def _slave(md, gearpair_dir, name):
    s = LowLevel(md, gearpair_dir, name)
    s.init()
    return s


def test_a_huge_step_is_refused_and_the_run_goes_on_after_a_reset(md, gearpair_dir):
    s = _slave(md, gearpair_dir, "huge")
    try:
        with pytest.raises(FMICallException):
            s.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e300)
        s.s.reset()
        s.init()
        s.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
        assert s.get(["pinion.omega"])[0] > 200.0
    finally:
        s.close()


def test_summed_communication_points_give_the_outputs_of_exact_ones(md, gearpair_dir):
    exact = _slave(md, gearpair_dir, "exact")
    summed = _slave(md, gearpair_dir, "summed")
    try:
        t = 0.0
        for k in range(3000):
            exact.s.doStep(currentCommunicationPoint=k * 1e-4, communicationStepSize=1e-4)
            summed.s.doStep(currentCommunicationPoint=t, communicationStepSize=1e-4)
            t += 1e-4
        assert t != 3000 * 1e-4, "the sum should have drifted"
        assert exact.get(OUTPUTS) == summed.get(OUTPUTS)
    finally:
        exact.close()
        summed.close()


def test_fmu_states_the_host_never_frees_go_with_the_instance(md, gearpair_dir):
    for i in range(20):
        s = _slave(md, gearpair_dir, f"unfreed{i}")
        s.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4)
        for _ in range(3):
            s.s.getFMUstate()  # never freed: fmi2FreeInstance frees them
        s.close()
