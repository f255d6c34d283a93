"""A speed sweep up and down through the mesh resonance: the RMS dynamic
transmission error of the run-up and the run-down, whose difference near
resonance is the nonlinear (contact-loss) hysteresis, with ISO 6336-1's
resonance speed, into sweep.png.

    python examples/sweep_hysteresis.py [OUT_DIR]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import gearpair

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
res = gearpair.sweep(from_rpm=3000, to_rpm=9000, points=31, cycles=40, realisations=1, direction="both")
rpm = 30.0 / np.pi  # rad/s -> rpm

fig, ax = plt.subplots(figsize=(8, 4))
for direction in res.directions:
    c = res.curve(direction)
    ax.plot(c["speed_set"] * rpm, c["dte_rms"] * 1e6, "o-", ms=3, label=f"run-{direction}")  # rad/s -> rpm, m -> um
ax.axvline(res.iso["n_e1"], color="grey", ls="--", label="ISO 6336-1 n_E1")
ax.set_xlabel("pinion speed [rpm]")
ax.set_ylabel("DTE rms [um]")
ax.legend()
ax.set_title("gearpair.sweep: hysteresis through the mesh resonance")
fig.tight_layout()
fig.savefig(out / "sweep.png", dpi=100)
print(f"wrote {out / 'sweep.png'}")
