"""A short Monte Carlo study of cases A, B and C on a Dask LocalCluster (two
worker processes): the standard deviation of each acceleration with its 95 %
confidence interval, into study.png. The figures are bitwise those of the
same study run locally (gearpair.study without client=).

    python examples/study_dask.py [OUT_DIR]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from distributed import Client, LocalCluster

import gearpair

if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=":0") as cluster, Client(cluster) as client:
        res = gearpair.study(
            client=client,
            cases=["A", "B", "C"],
            realisations=4,
            min_realisations=4,
            duration=0.2,
            nperseg=2048,
            step_study=False,
            calibration=False,
            ablation=False,
            te_sigma_scan=[],
        )
    df = res.to_pandas()
    print(df.to_string(index=False))

    fig, ax = plt.subplots(figsize=(8, 4))
    x = np.arange(len(res.channels))
    for k, (case, c) in enumerate(res.cases.items()):
        ax.bar(x + 0.25 * (k - 1), c["sigma"], 0.25, yerr=c["sigma_ci95_half_width"], label=f"case {case}", capsize=2)
    ax.set_xticks(x, [f"{ch}\n[{res.units[ch]}]" for ch in res.channels])
    ax.set_yscale("log")
    ax.set_ylabel("sigma (95 % CI)")
    ax.legend()
    ax.set_title("gearpair.study on a Dask LocalCluster")
    fig.tight_layout()
    fig.savefig(out / "study.png", dpi=100)
    print(f"wrote {out / 'study.png'}")
