#!/usr/bin/env bash
# Every test of GearPair from a fresh checkout: the README's test command.
# Checks formatting and lints, builds the workspace, runs the cargo tests of
# every crate, installs Debian's cross toolchains when missing, packages
# GearPair.fmu and GearPair-fmi3.fmu for linux64, win64 and aarch64-linux,
# runs the cross-platform host under wine and qemu-user, makes a Python
# virtual environment with the pinned fmpy_tests/requirements.txt and runs
# pytest over fmpy_tests/; then builds the Python package (python/, maturin)
# into the same venv and runs its pytest (python/tests). Fails when any step
# fails or pytest collects nothing.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() { printf '\n==> %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all --check

step "cargo clippy (every crate and target, warnings are errors)"
cargo clippy --locked --workspace --all-targets -- -D warnings

step "cargo doc (every library, private items too; a broken link is an error)"
# Links to private items resolve in these docs, which document them.
RUSTDOCFLAGS="-D warnings -A rustdoc::private_intra_doc_links" cargo doc --locked --workspace --no-deps --document-private-items --lib

step "cargo build (release) and cargo test"
cargo build --release --locked --workspace --all-targets
cargo test --locked --workspace

step "cross toolchains (Debian): win64 and aarch64-linux builds, wine and qemu-user to test them"
# Debian's Rust (rustc-web, cargo-web, rust-web-src) builds the standard
# library for the other targets (rustup cannot download them here); mingw-w64
# and the aarch64 gcc link them; wine and qemu-user run their test hosts.
CROSS_PKGS=(rustc-web cargo-web rust-web-src mingw-w64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross wine wine64 qemu-user)
missing=()
for p in "${CROSS_PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "installing ${missing[*]}"
  $SUDO apt-get update -qq && $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

step "package GearPair.fmu and GearPair-fmi3.fmu for every platform (linux64, win64, aarch64-linux)"
cargo run --release --locked -p gearpair-build --bin package-fmu -- --all-platforms

step "valgrind: FMU life cycles that leave FMU states to fmi2FreeInstance and fmi3FreeInstance; 200 loads and unloads"
if ! command -v valgrind >/dev/null 2>&1; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq && $SUDO apt-get install -y -qq valgrind >/dev/null
fi
gcc -O1 -g -o target/valgrind-lifecycle tests/valgrind/lifecycle.c -ldl
GUID=$(grep -o 'guid="[^"]*"' modelDescription/modelDescription.xml | head -1 | cut -d'"' -f2)
TOKEN=$(grep -o 'instantiationToken="[^"]*"' modelDescription/modelDescription-fmi3.xml | head -1 | cut -d'"' -f2)
valgrind --quiet --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=3 \
  target/valgrind-lifecycle target/release/libgearpair.so "$GUID" 50 "$TOKEN"
# 200 loads and unloads (dlopen/dlclose): no block lost, and natively RSS flat within 100 kB.
valgrind --quiet --leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=3 \
  target/valgrind-lifecycle target/release/libgearpair.so "$GUID" 200 "$TOKEN" reload
target/valgrind-lifecycle target/release/libgearpair.so "$GUID" 200 "$TOKEN" reload-rss

step "cross-platform hosts: win64 under wine, aarch64 under qemu, bitwise against linux64"
CROSS_REQUIRE_ALL=1 bash tests/cross/run.sh GearPair.fmu GearPair-fmi3.fmu

step "Python virtual environment (fmpy_tests/.venv)"
PY=${PYTHON:-python3}
if [ ! -x fmpy_tests/.venv/bin/python ]; then
  "$PY" -m venv fmpy_tests/.venv
fi
fmpy_tests/.venv/bin/python -m pip install --quiet --disable-pip-version-check -r fmpy_tests/requirements.txt

step "pytest fmpy_tests"
set +e
GEARPAIR_FMU="$PWD/GearPair.fmu" GEARPAIR_FMU3="$PWD/GearPair-fmi3.fmu" \
  fmpy_tests/.venv/bin/python -m pytest -c fmpy_tests/pytest.ini fmpy_tests
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests: that is a failure" >&2
  exit 1
fi
[ "$rc" -eq 0 ] || exit "$rc"

step "Python package gearpair (python/): pinned maturin and dask[distributed], build and install into the venv"
fmpy_tests/.venv/bin/python -m pip install --quiet --disable-pip-version-check -r python/requirements.txt
# --no-build-isolation: the build uses the venv's pinned maturin (through
# the in-tree backend python/_backend), not a fresh download. The backend
# builds in a per-user cache unless CARGO_TARGET_DIR is set: here it is the
# workspace's target/, so the release dependencies built above are reused.
CARGO_TARGET_DIR="$PWD/target" PATH="$PWD/fmpy_tests/.venv/bin:$PATH" fmpy_tests/.venv/bin/python -m pip install --quiet --disable-pip-version-check \
  --no-build-isolation --no-deps --force-reinstall ./python

step "the Python package's abi3 wheel into dist/, as the main job writes it (python/tests/test_wheel.py installs it into a fresh venv)"
cargo run --release --locked -p gearpair-build --bin package-fmu -- --wheel

step "pytest python/tests (against target/release/gearpair and GearPair.fmu)"
set +e
GEARPAIR_FMU="$PWD/GearPair.fmu" GEARPAIR_CLI="$PWD/target/release/gearpair" \
  fmpy_tests/.venv/bin/python -m pytest -c python/pytest.ini python/tests
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests in python/tests: that is a failure" >&2
  exit 1
fi
exit "$rc"
