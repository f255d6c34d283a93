"""The main job's wheel (dist/gearpair-*-cp39-abi3-*.whl, written by
`cargo run --release`, or alone by `cargo run -p gearpair-build --bin
package-fmu -- --wheel`) installs with pip into a fresh virtual
environment as a binary (nothing is built: --only-binary) and imports there."""
from __future__ import annotations

import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

from conftest import REPO


def the_wheel() -> Path:
    wheels = sorted((REPO / "dist").glob("gearpair-*-cp39-abi3-linux_*.whl"))
    if not wheels:
        pytest.fail(
            f"no abi3 wheel in {REPO / 'dist'} (build it: cargo run -p gearpair-build --bin package-fmu -- --wheel)", pytrace=False
        )
    return wheels[-1]


def test_the_wheel_is_abi3_with_a_record_of_every_file():
    with zipfile.ZipFile(the_wheel()) as z:
        names = z.namelist()
        dist = next(n.split("/")[0] for n in names if n.endswith(".dist-info/WHEEL"))
        assert "Tag: cp39-abi3-linux_" in z.read(f"{dist}/WHEEL").decode()
        record = z.read(f"{dist}/RECORD").decode().splitlines()
        assert sorted(line.split(",")[0] for line in record) == sorted(names)
    assert "gearpair/_native.abi3.so" in names and "gearpair/py.typed" in names and "gearpair/__init__.pyi" in names


def test_pip_installs_the_wheel_into_a_fresh_venv_and_it_imports(tmp_path):
    env = tmp_path / "venv"
    venv.EnvBuilder(with_pip=False).create(env)
    py = env / "bin" / "python"
    # pip and numpy from the test's own environment, seen after the fresh venv's site-packages
    here = sysconfig.get_paths()["purelib"]
    there = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], capture_output=True, text=True, check=True)
    Path(there.stdout.strip(), "outer.pth").write_text(here + "\n")
    pip = [str(py), "-m", "pip", "install", "--no-index", "--no-deps", "--only-binary", ":all:", "--ignore-installed", "--disable-pip-version-check"]
    r = subprocess.run([*pip, "--quiet", str(the_wheel())], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    code = (
        "import gearpair, sys; assert gearpair.__file__.startswith(sys.prefix), gearpair.__file__; "
        "r = gearpair.simulate(0.001, 1e-4, outputs='mesh.dte'); print(gearpair.__version__, len(r))"
    )
    r = subprocess.run([str(py), "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[1] == "11"
