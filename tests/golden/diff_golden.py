#!/usr/bin/env python3
"""The size of an intended change of results: for two copies of
tests/golden/fmu_outputs.txt (before and after), the largest relative change
of each output's final value over the golden variants, and which variants'
trajectory hashes changed; for two copies of tests/golden/study_short.json,
how many of the recorded numbers changed and the largest relative changes.

    python3 tests/golden/diff_golden.py <(git show REV:tests/golden/fmu_outputs.txt) tests/golden/fmu_outputs.txt
    python3 tests/golden/diff_golden.py --json <(git show REV:tests/golden/study_short.json) tests/golden/study_short.json
"""
import json
import struct
import sys

# results.json keys that change from run to run (study/tests' golden test skips them too).
VOLATILE = {"wall_time_s", "version", "command"}


def read(path):
    lines = [l.split() for l in open(path) if not l.startswith("#")]
    names = lines[0][1:] + lines[1][1:]
    n_real = len(lines[0]) - 1
    runs = {}
    for f in lines[2:]:
        bits = [int(b, 16) for b in f[2:]]
        vals = [struct.unpack("<d", struct.pack("<Q", b))[0] for b in bits[:n_real]]
        vals += [b - (1 << 32) if b >= 1 << 31 else b for b in bits[n_real:]]
        runs[f[0]] = (f[1], vals)
    return names, runs


def main(before, after):
    names, old = read(before)
    names_new, new = read(after)
    assert names == names_new, "the outputs differ"
    for v in old:
        print(f"{v}: trajectory hash {'unchanged' if old[v][0] == new[v][0] else 'changed'}")
    print(f"{'output':18} largest |relative change| of the final value")
    for k, name in enumerate(names):
        worst = 0.0
        for v in old:
            a, b = old[v][1][k], new[v][1][k]
            if a != b:
                worst = max(worst, abs(b - a) / max(abs(a), abs(b)))
        print(f"{name:18} {worst:.1e}")


def numbers(path, value, out):
    """Every number of `value` below `path` (the golden's keys), into out[path]."""
    if isinstance(value, dict):
        for k, v in value.items():
            if k not in VOLATILE:
                numbers(f"{path}.{k}", v, out)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            numbers(f"{path}[{i}]", v, out)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        out[path] = value


def main_json(before, after):
    old, new = {}, {}
    numbers("", json.load(open(before)), old)
    numbers("", json.load(open(after)), new)
    changed = sorted(
        ((abs(new[k] - v) / max(abs(v), abs(new[k])), k) for k, v in old.items() if k in new and new[k] != v), reverse=True
    )
    print(f"{len(changed)} of {len(old)} recorded numbers changed; {sum(k not in new for k in old)} missing")
    for r, k in changed[:5]:
        print(f"  {r:.1e}  {k}")


if __name__ == "__main__":
    if sys.argv[1] == "--json":
        main_json(*sys.argv[2:4])
    else:
        main(*sys.argv[1:3])
