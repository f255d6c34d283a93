"""Fixtures of the gearpair Python package's tests.

The package under test is the one installed in the interpreter running
pytest (tests/run_all.sh builds and installs it); the references it is
compared with are the command line $GEARPAIR_CLI (default
<repo>/target/release/gearpair) and the FMU $GEARPAIR_FMU (default
<repo>/GearPair.fmu). A missing reference FAILS the tests that need it.
"""
from __future__ import annotations

import os
import signal
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent


def _reference(env: str, default: Path, build: str) -> Path:
    path = Path(os.environ[env]).resolve() if os.environ.get(env) else default
    if not path.is_file():
        pytest.fail(f"{path} not found (set {env} or build it: {build})", pytrace=False)
    return path


@pytest.fixture(scope="session")
def cli() -> Path:
    return _reference("GEARPAIR_CLI", REPO / "target" / "release" / "gearpair", "cargo build --release -p gearpair-cli")


@pytest.fixture(scope="session")
def fmu() -> Path:
    return _reference("GEARPAIR_FMU", REPO / "GearPair.fmu", "cargo run --release -p gearpair-build --bin package-fmu")


@pytest.fixture(scope="session")
def md(fmu):
    from fmpy import read_model_description

    return read_model_description(str(fmu))


@pytest.fixture(scope="session")
def fmu_dir(fmu, tmp_path_factory) -> Path:
    from fmpy import extract

    return Path(extract(str(fmu), str(tmp_path_factory.mktemp("gearpair_fmu"))))


def bits(x) -> bytes:
    """The bytes of a number or an array of float64 (or of its own integer type)."""
    a = np.asarray(x)
    if a.dtype.kind == "f":
        a = a.astype(np.float64)
    return a.tobytes()


def assert_same(a, b, path="result", skip=("wall_time_s",)):
    """Two results (dicts, lists, tuples, arrays, numbers) are equal, every
    float to the bit; keys in `skip` are left aside."""
    if isinstance(a, Mapping):
        assert isinstance(b, Mapping) and list(a) == list(b), f"{path}: keys {list(a)} != {list(b)}"
        for k in a:
            if k not in skip:
                assert_same(a[k], b[k], f"{path}[{k!r}]", skip)
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), f"{path}: {a!r} != {b!r}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{i}]", skip)
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape, f"{path}: {a.dtype}{a.shape} != {b!r}"
        assert a.tobytes() == b.tobytes(), f"{path}: arrays differ"
    elif isinstance(a, float):
        assert isinstance(b, float) and bits(a) == bits(b), f"{path}: {a!r} != {b!r}"
    else:
        assert type(a) is type(b) and a == b, f"{path}: {a!r} != {b!r}"


def run_killing_a_worker(run):
    """Runs run(client, progress) on a LocalCluster of two worker processes,
    killing (SIGKILL) one that holds tasks still to run at the first
    progress report. Returns (result, (done, total) when it was killed,
    whether the killed process is gone from the cluster afterwards)."""
    from distributed import Client, LocalCluster

    killed = []
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        with Client(cluster) as c:
            pids = c.run(os.getpid)

            def progress(label, done, total):
                deadline = time.monotonic() + 10.0
                while not killed and time.monotonic() < deadline:
                    busy = [w for w, keys in c.processing().items() if keys and w in pids]
                    if busy:
                        os.kill(pids[busy[0]], signal.SIGKILL)
                        killed.append((done, total, pids[busy[0]]))
                        return
                    time.sleep(0.005)

            got = run(c, progress)
            after = c.run(os.getpid)
    assert killed, "a worker was killed"
    done, total, pid = killed[0]
    return got, (done, total), pid not in after.values()


def pytest_collection_finish(session):
    """Every test file contributes tests, and the package is the installed one."""
    import gearpair

    if "site-packages" not in Path(gearpair.__file__).parts:
        raise pytest.UsageError(f"gearpair is imported from {gearpair.__file__}, not from an installed package")
    cfg = session.config
    if cfg.option.keyword or cfg.option.markexpr or cfg.args and any(Path(a.split("::")[0]).resolve() != HERE for a in cfg.args):
        return
    files = sorted(p.name for p in HERE.glob("test_*.py"))
    seen = {Path(str(item.fspath)).name for item in session.items}
    missing = [f for f in files if f not in seen]
    if not session.items or missing:
        raise pytest.UsageError(f"python/tests: no tests collected from {missing or 'any file'}")
