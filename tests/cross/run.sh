#!/usr/bin/env bash
# The FMUs' binaries on every platform they carry, bitwise against linux64
# (run by tests/run_all.sh):
#
#   bash tests/cross/run.sh GearPair.fmu GearPair-fmi3.fmu
#
# Each argument is an FMU (unzipped under target/cross-test/) or an already
# unzipped FMU directory (for a packaging step that tests before zipping).
# The test host tests/cross/host.c is compiled for each platform whose
# binary the FMUs carry: linux64 (gcc, run natively; required, it is the
# reference), win64 (x86_64-w64-mingw32-gcc, run under wine) and
# aarch64-linux (aarch64-linux-gnu-gcc, run under qemu-aarch64). On each the
# host runs
#   run      the FMI 2.0 and FMI 3.0 life cycles, the bad inputs of
#            docs/fmi.md and the replay of tests/cross/sequences.txt;
#   save     FMU states serialized into files after a few steps, and the
#            run's continuation;
#   restore  linux64's serialized states restored, and the continuation;
# and must exit 0 (every expectation held). Then each platform's printouts
# (every output as %.17g and its bit pattern, every status and message) and
# its serialized states must equal linux64's byte for byte, and every
# platform's continuation from linux64's states (linux64's own included)
# must equal linux64's uninterrupted continuation. A difference prints the
# first differing lines; the script exits 1 when any platform failed.
#
# Missing Debian packages (mingw-w64 wine wine64 qemu-user
# gcc-aarch64-linux-gnu libc6-dev-arm64-cross) are installed, as
# tests/run_all.sh does for valgrind. Wine runs in its own prefix
# target/wineprefix, made once with wineboot, without a display or standard
# input. The Rust DLL imports bcryptprimitives.dll (ProcessPrng), which wine
# 8.0 lacks, and api-ms-win-core-synch-l1-2-0.dll: the test-only shims of
# tests/cross/shims/ (their sources say why each exists) are built next to
# the host's .exe. They are never shipped.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
ROOT=$PWD

if [ $# -ne 2 ]; then
  echo "usage: bash tests/cross/run.sh GearPair.fmu GearPair-fmi3.fmu (FMUs or unzipped FMU directories)" >&2
  exit 2
fi
OUT=target/cross-test
rm -rf "$OUT"
mkdir -p "$OUT"

# ---- the FMUs ----

# unpack FMU DIR: DIR holds the FMU's files (unzipped, or copied from a directory).
unpack() {
  if [ -d "$1" ]; then
    cp -r "$1" "$2"
  elif [ -f "$1" ]; then
    mkdir -p "$2" && unzip -q "$1" -d "$2"
  else
    echo "cross: no FMU at $1" >&2
    exit 2
  fi
}
unpack "$1" "$OUT/fmu2"
unpack "$2" "$OUT/fmu3"
attr() { grep -o "$1=\"[^\"]*\"" "$2" | head -1 | cut -d'"' -f2; }
GUID=$(attr guid "$OUT/fmu2/modelDescription.xml")
TOKEN=$(attr instantiationToken "$OUT/fmu3/modelDescription.xml")
if [ -z "$GUID" ] || [ -z "$TOKEN" ]; then
  echo "cross: no guid in $1's or no instantiationToken in $2's modelDescription.xml" >&2
  exit 2
fi
cp tests/cross/sequences.txt "$OUT/"

# The binary of a platform: the FMI 2.0 and the FMI 3.0 FMU carry the same
# library (one file exports both interfaces); lib DIR2 DIR3 FILE prints its
# path under $OUT, or nothing when neither FMU carries it.
lib() {
  local a="fmu2/binaries/$1/$3" b="fmu3/binaries/$2/$3"
  if [ -n "$1" ] && [ -f "$OUT/$a" ] && [ -f "$OUT/$b" ] && ! cmp -s "$OUT/$a" "$OUT/$b"; then
    echo "cross: $a and $b differ: both FMUs must carry the same library" >&2
    exit 1
  fi
  if [ -n "$1" ] && [ -f "$OUT/$a" ]; then echo "$a"; elif [ -f "$OUT/$b" ]; then echo "$b"; fi
}
LIB_LINUX64=$(lib linux64 x86_64-linux GearPair.so)
LIB_WIN64=$(lib win64 x86_64-windows GearPair.dll)
LIB_AARCH64=$(lib "" aarch64-linux GearPair.so) # FMI 2.0 names no ARM Linux platform
if [ -z "$LIB_LINUX64" ]; then
  echo "cross: the FMUs carry no linux64 binary, the reference" >&2
  exit 1
fi
# CROSS_REQUIRE_ALL=1 (tests/run_all.sh): a platform the FMUs lack fails.
lacking() {
  echo "cross: $1: $2 not tested" >&2
  [ "${CROSS_REQUIRE_ALL:-0}" != 1 ] || { echo "cross: every platform is required (CROSS_REQUIRE_ALL=1)" >&2; exit 1; }
}
[ -n "$LIB_WIN64" ] || lacking "the FMUs carry no win64 binary" win64
[ -n "$LIB_AARCH64" ] || lacking "GearPair-fmi3.fmu carries no aarch64-linux binary" aarch64

# ---- toolchains ----

need=()
want_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed' || need+=("$1"); }
if [ -n "$LIB_WIN64" ]; then
  for p in mingw-w64 wine wine64; do want_pkg "$p"; done
fi
if [ -n "$LIB_AARCH64" ]; then
  for p in qemu-user gcc-aarch64-linux-gnu libc6-dev-arm64-cross; do want_pkg "$p"; done
fi
if [ ${#need[@]} -gt 0 ]; then
  echo "cross: installing ${need[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq && $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi

# ---- the host, for each platform ----

CFLAGS=(-O1 -std=c11 -Wall -Wextra)
mkdir -p "$OUT/bin/linux64"
gcc "${CFLAGS[@]}" -o "$OUT/bin/linux64/host" tests/cross/host.c -ldl -lm
if [ -n "$LIB_WIN64" ]; then
  mkdir -p "$OUT/bin/win64"
  x86_64-w64-mingw32-gcc "${CFLAGS[@]}" -static-libgcc -o "$OUT/bin/win64/host.exe" tests/cross/host.c
  x86_64-w64-mingw32-gcc -O2 -shared -o "$OUT/bin/win64/bcryptprimitives.dll" \
    tests/cross/shims/bcryptprimitives.c tests/cross/shims/bcryptprimitives.def -ladvapi32
  x86_64-w64-mingw32-gcc -O2 -shared -o "$OUT/bin/win64/api-ms-win-core-synch-l1-2-0.dll" \
    tests/cross/shims/synch.c tests/cross/shims/synch.def
fi
if [ -n "$LIB_AARCH64" ]; then
  mkdir -p "$OUT/bin/aarch64"
  aarch64-linux-gnu-gcc "${CFLAGS[@]}" -o "$OUT/bin/aarch64/host" tests/cross/host.c -ldl -lm
fi

# ---- wine ----

export WINEPREFIX="$ROOT/target/wineprefix" WINEDEBUG=-all WINEARCH=win64
# No Mono or Gecko installer dialogs (nothing here needs .NET or HTML).
export WINEDLLOVERRIDES="mscoree,mshtml="
wine_ready() {
  [ -f "$WINEPREFIX/system.reg" ] && return 0
  echo "cross: making the wine prefix $WINEPREFIX (once)"
  rm -rf "$WINEPREFIX"
  if ! env -u DISPLAY -u WAYLAND_DISPLAY timeout 300 wineboot -i </dev/null >"$OUT/wineboot.log" 2>&1; then
    cat "$OUT/wineboot.log" >&2
    echo "cross: wineboot -i failed" >&2
    return 1
  fi
  timeout 120 wineserver -w
}
stop_wine() { [ -n "$LIB_WIN64" ] && wineserver -k >/dev/null 2>&1 || true; }
trap stop_wine EXIT

# ---- running and comparing ----

# run_host PLATFORM MODE ARGS...: the host of PLATFORM in $OUT, its stdout
# into PLATFORM/MODE.txt; 0 when it exits 0.
run_host() {
  local plat=$1 mode=$2 lib
  shift 2
  case $plat in
    linux64) set -- bin/linux64/host "$LIB_LINUX64" ;;
    win64) set -- env -u DISPLAY -u WAYLAND_DISPLAY wine bin/win64/host.exe "$LIB_WIN64" ;;
    aarch64) set -- qemu-aarch64 -L /usr/aarch64-linux-gnu bin/aarch64/host "$LIB_AARCH64" ;;
  esac
  local args=("$@")
  (cd "$OUT" && timeout 600 "${args[@]}" "$GUID" "$TOKEN" "$mode" "${MODE_ARGS[@]}" \
    >"$plat/$mode.txt" 2>"$plat/$mode.err" </dev/null)
  local rc=$?
  if [ $rc -ne 0 ]; then
    echo "$plat: host $mode exited $rc" >&2
    head -20 "$OUT/$plat/$mode.err" >&2 # the host's first 20 FAIL lines, or why it stopped
  fi
  return $rc
}

# The continuations of a save or restore printout.
continuation() { awk '/^== FMI .* continuation$/ {on = 1; next} /^== |^(save|restore): / {on = 0} on' "$1"; }

# same WHAT REF GOT: 0 when the files are equal, else the first differing lines.
same() {
  cmp -s "$2" "$3" && return 0
  echo "$1: $3 differs from $2: $(cmp "$2" "$3" 2>&1 | head -1)" >&2
  diff "$2" "$3" | head -20 >&2 || true
  return 1
}

passed=0
failed=0
# platform NAME: runs the host's three modes and compares with linux64.
platform() {
  local p=$1 t0=$EPOCHREALTIME ok=1
  mkdir -p "$OUT/$p"
  MODE_ARGS=(sequences.txt); run_host "$p" run || ok=0
  MODE_ARGS=("$p/state2.bin" "$p/state3.bin"); run_host "$p" save || ok=0
  MODE_ARGS=(linux64/state2.bin linux64/state3.bin); run_host "$p" restore || ok=0
  continuation "$OUT/$p/restore.txt" >"$OUT/$p/restore.cont"
  continuation "$OUT/linux64/save.txt" >"$OUT/linux64/save.cont"
  [ -s "$OUT/linux64/save.cont" ] || { echo "$p: no continuation printed" >&2; ok=0; }
  same "$p" "$OUT/linux64/save.cont" "$OUT/$p/restore.cont" || ok=0
  if [ "$p" != linux64 ]; then
    for f in run.txt save.txt state2.bin state3.bin; do
      same "$p" "$OUT/linux64/$f" "$OUT/$p/$f" || ok=0
    done
  fi
  local checks secs
  checks=$(grep -h -o '[0-9]* checks, [0-9]* failed' "$OUT/$p/run.txt" "$OUT/$p/save.txt" "$OUT/$p/restore.txt" |
    awk '{c += $1; f += $3} END {print c " checks, " f " failed"}')
  secs=$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN {printf "%.1f", b - a}')
  if [ $ok -eq 1 ]; then
    passed=$((passed + 1))
    echo "$p: passed: host $checks; run, save, restore bitwise linux64's ($(wc -l <"$OUT/$p/run.txt") + $(wc -l <"$OUT/$p/save.txt") lines, states $(wc -c <"$OUT/$p/state2.bin") + $(wc -c <"$OUT/$p/state3.bin") bytes, continuation from linux64's states $(wc -l <"$OUT/$p/restore.cont") lines); ${secs} s"
  else
    failed=$((failed + 1))
    echo "$p: FAILED (host $checks; ${secs} s; printouts in $OUT/$p)"
  fi
}

platform linux64
if [ -n "$LIB_WIN64" ]; then
  t0=$EPOCHREALTIME
  if wine_ready; then
    [ -f "$OUT/wineboot.log" ] && echo "cross: wine prefix ready in $(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN {printf "%.1f", b - a}') s"
    platform win64
  else
    failed=$((failed + 1))
    echo "win64: FAILED (no wine prefix)"
  fi
fi
[ -n "$LIB_AARCH64" ] && platform aarch64
echo "cross: $passed passed, $failed failed"
[ $failed -eq 0 ]
