"""The three scripts of examples/ run and write their figures (PNG)."""
from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO

EXAMPLES = {"simulate_plot.py": "simulate.png", "study_dask.py": "study.png", "sweep_hysteresis.py": "sweep.png"}


@pytest.mark.parametrize("script,png", list(EXAMPLES.items()))
def test_an_example_writes_its_figure(script, png, tmp_path):
    r = subprocess.run([sys.executable, str(REPO / "examples" / script), str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    data = (tmp_path / png).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, f"{png}: {len(data)} bytes"


def test_every_example_is_tested():
    assert sorted(p.name for p in (REPO / "examples").glob("*.py")) == sorted(EXAMPLES)
