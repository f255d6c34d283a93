"""Cost of doStep through fmpy: GearPair.fmu at its start values
(the paper's operating point), fmpy's FMU2Slave, a Python loop of doStep at
each communication step, with and without reading the six accelerations
after each step. Run by bench/run.sh with the fmpy_tests venv.

usage: fmpy_dostep.py GearPair.fmu T H1 [H2 ...]
Prints `fmpy_dostep_ns H value` and `fmpy_dostep_getreal_ns H value`
(best of 3; T s simulated per communication step).
"""
import shutil
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def main():
    fmu, t_sim = sys.argv[1], float(sys.argv[2])
    steps = [float(h) for h in sys.argv[3:]]
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    acc = [vr[n] for n in ("pinion.ax", "pinion.ay", "pinion.alpha", "gear.ax", "gear.ay", "gear.alpha")]
    where = extract(fmu)
    try:
        for get in (False, True):
            for H in steps:
                best = float("inf")
                n = int(round(t_sim / H))
                for _ in range(3):
                    s = FMU2Slave(guid=md.guid, unzipDirectory=where, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
                    s.instantiate()
                    s.setupExperiment(startTime=0.0)
                    s.enterInitializationMode()
                    s.exitInitializationMode()
                    t0 = time.perf_counter()
                    for i in range(n):
                        s.doStep(currentCommunicationPoint=i * H, communicationStepSize=H)
                        if get:
                            s.getReal(acc)
                    best = min(best, (time.perf_counter() - t0) / n)
                    s.terminate()
                    s.freeInstance()
                key = "fmpy_dostep_getreal_ns" if get else "fmpy_dostep_ns"
                print(key, sys.argv[3 + steps.index(H)], f"{1e9 * best:.1f}")
    finally:
        shutil.rmtree(where, ignore_errors=True)


if __name__ == "__main__":
    main()
