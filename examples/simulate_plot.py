"""One run of the gear pair: the dynamic transmission error and the pinion's
vertical acceleration over 50 ms, from static equilibrium, into simulate.png.

    python examples/simulate_plot.py [OUT_DIR]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import gearpair

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
run = gearpair.simulate(0.05, 1e-5, params={"seed": 3}, outputs=["mesh.dte", "pinion.ay"], progress=True)
units = {o["name"]: o["unit"] for o in gearpair.outputs()}

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
top.plot(run["time"] * 1e3, run["mesh.dte"] * 1e6)
top.set_ylabel("DTE [um]")
bottom.plot(run["time"] * 1e3, run["pinion.ay"], lw=0.5)
bottom.set_ylabel(f"pinion a_y [{units['pinion.ay']}]")
bottom.set_xlabel("time [ms]")
fig.suptitle("gearpair.simulate: 50 ms from static equilibrium (seed 3)")
fig.tight_layout()
fig.savefig(out / "simulate.png", dpi=100)
print(f"wrote {out / 'simulate.png'}")
