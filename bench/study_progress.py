"""A small gearpair.study with a progress callable (the path of the default
progress bar: python/src/runner.rs LocalReporting) against progress=False
(the study crate's Local runner), interleaved rounds in one process, the
order alternated each round: wall and CPU time (every thread of the
process) of each call, and the ratios of their medians. Both are checked
bitwise the same.

    fmpy_tests/.venv/bin/python bench/study_progress.py [REALISATIONS [ROUNDS [DURATION_S]]]

Defaults: 16 realisations of case C, 4 rounds, 1.0 s records.
"""
from __future__ import annotations

import statistics
import sys
import time

import gearpair

R = int(sys.argv[1]) if len(sys.argv) > 1 else 16
ROUNDS = int(sys.argv[2]) if len(sys.argv) > 2 else 4
DURATION = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
STUDY = dict(cases=["C"], realisations=R, min_realisations=R, duration=DURATION, step_study=False, te_sigma_scan=[],
             calibration=False, ablation=False)  # fmt: skip


def main() -> None:
    gearpair.study(**{**STUDY, "realisations": 2, "min_realisations": 2}, progress=False)  # warm up
    wall: dict[str, list[float]] = {"off": [], "callable": []}
    cpu: dict[str, list[float]] = {"off": [], "callable": []}
    sigma = {}
    reports: list[tuple[str, int, int]] = []
    for i in range(ROUNDS):
        for k in list(wall) if i % 2 == 0 else list(wall)[::-1]:
            progress = False if k == "off" else (lambda *a: reports.append(a))
            t0, c0 = time.perf_counter(), time.process_time()
            res = gearpair.study(**STUDY, progress=progress)
            wall[k].append(time.perf_counter() - t0)
            cpu[k].append(time.process_time() - c0)
            sigma.setdefault(k, res["cases"]["C"]["sigma"].tobytes())
    assert sigma["off"] == sigma["callable"], "bitwise the same study"
    print(f"case C, {R} realisations of {DURATION} s, {ROUNDS} rounds; load {open('/proc/loadavg').read().split()[0]}")
    for name, t in (("wall", wall), ("cpu", cpu)):
        for k, v in t.items():
            print(f"{name} {k:8} " + " ".join(f"{x:.2f}" for x in v) + f"  median {statistics.median(v):.2f} s")
        print(f"{name} callable / off (medians): x{statistics.median(t['callable']) / statistics.median(t['off']):.2f}")
    print(f"progress reports per call: {len(reports) // ROUNDS} for {R} realisations")


if __name__ == "__main__":
    main()
