#!/usr/bin/env bash
# Instructions per RK4 step of the FMU's library at another revision and at
# the work tree, side by side in one command (callgrind counts instructions,
# so the shared machine's noise does not enter; the ratio is the figure).
#
#   bash bench/revisions.sh REV        # e.g. 4946f5a, the last commit before the libm crate
#
# Builds the library (profiling profile: the release code with symbols) of
# REV in a git worktree under target/bench/rev-REV and of the work tree,
# and runs bench/fmi_dostep.c's `count` under callgrind at DoSteps of 1e-3 s
# (100 RK4 steps of the paper's 1e-5 s each, every random source on) for
# two run lengths; the difference over the difference of steps is the cost
# of one RK4 step alone. Prints `key value` lines and the ratio.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
REV=${1:?usage: bash bench/revisions.sh REV}
OUT=target/bench
mkdir -p "$OUT"
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)" >&2; exit 1; }
gcc -O2 -o "$OUT/fmi_dostep" bench/fmi_dostep.c -ldl

WT=$OUT/rev-$REV
if [ ! -d "$WT" ]; then git worktree add --detach "$WT" "$REV" >&2; fi
build() { # dir -> library path
  (cd "$1" && cargo build --locked --profile profiling -p gearpair --lib 2>&1 | tail -1 >&2)
  echo "$1/target/profiling/libgearpair.so"
}
guid() { grep -o 'guid="[^"]*"' "$1/modelDescription/modelDescription.xml" | head -1 | cut -d'"' -f2; }
vr_h() { grep 'name="solver.h"' "$1/modelDescription/modelDescription.xml" | grep -o 'valueReference="[0-9]*"' | cut -d'"' -f2; }
per_step() { # dir lib
  local ia ib args=("$OUT/fmi_dostep" 2 "$2" "$(guid "$1")" "$(vr_h "$1")" 1e-5)
  ia=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "${args[@]}" count 40 1e-3 2>&1 >/dev/null | awk '/refs:/{gsub(",","",$4); print $4}')
  ib=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "${args[@]}" count 240 1e-3 2>&1 >/dev/null | awk '/refs:/{gsub(",","",$4); print $4}')
  echo $(((ib - ia) / (200 * 100)))
}
before=$(per_step "$WT" "$(build "$WT")")
after=$(per_step . "$(build .)")
echo "instr_per_rk4_step_$REV $before"
echo "instr_per_rk4_step_worktree $after"
python3 -c "print(f'ratio worktree / $REV: {$after / $before:.4f}')"
