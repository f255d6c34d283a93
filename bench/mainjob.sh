#!/usr/bin/env bash
# The main job's runs of the model with the command line of another
# revision and of the work tree, alternately, in one command: wall and CPU
# seconds of each and the ratios work tree / REV.
#
#   bash bench/mainjob.sh REV [REPS]   # e.g. ed8b091, before the sweep's and Python's batches
#
# The runs are the main job's study, its sweep with relief and its
# diagnosis (the commands its report.md prints as "alone: ..."). The FMU
# and wheel builds of the main job are left out: they compile the model,
# they do not run it. Builds `gearpair` (release) of REV in a git worktree
# under target/bench/rev-REV and of the work tree; the best of REPS (2)
# runs each, alternating, so both see the same machine; then checks that
# both revisions wrote the same results (their wall times and command
# lines aside). Prints `key value` lines.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
REV=${1:?usage: bash bench/mainjob.sh REV [REPS]}
REPS=${2:-2}
OUT=target/bench/mainjob
mkdir -p "$OUT"
[ -x /usr/bin/time ] || { echo "GNU time is needed (apt-get install time)" >&2; exit 1; }

WT=target/bench/rev-$REV
if [ ! -d "$WT" ]; then git worktree add --detach "$WT" "$REV" >&2; fi
(cd "$WT" && cargo build --locked --release -p gearpair-cli 2>&1 | tail -1 >&2)
cargo build --locked --release -p gearpair-cli 2>&1 | tail -1 >&2
declare -A BIN=([rev]="$WT/target/release/gearpair" [worktree]="target/release/gearpair")

# The main job's crack sizes: 0, 25, 50 and 75 % of the deepest crack at the default crack angle.
SIZES=0e0,2.3968987724370546e-3,4.793797544874109e-3,7.190696317311163e-3
declare -A ARGS=(
  [study]="study"
  [sweep]="sweep --with-relief"
  [diagnose]="diagnose --fault pinion.crack.q --sizes $SIZES --set pinion.crack.tooth=0"
)
PARTS=(study sweep diagnose)

declare -A WALL CPU
for part in "${PARTS[@]}"; do
  for who in rev worktree; do WALL[$part.$who]=1e9; CPU[$part.$who]=1e9; done
done
for ((r = 0; r < REPS; r++)); do
  for part in "${PARTS[@]}"; do
    for who in rev worktree; do
      dir=$OUT/$who-$part
      rm -rf "$dir"
      # shellcheck disable=SC2086 # ARGS holds words
      /usr/bin/time -f "%e %U %S" -o "$OUT/time" "${BIN[$who]}" ${ARGS[$part]} --out "$dir" >/dev/null 2>"$OUT/$who-$part.err" ||
        { cat "$OUT/$who-$part.err" >&2; exit 1; }
      read -r wall user sys <"$OUT/time"
      WALL[$part.$who]=$(python3 -c "print(min(${WALL[$part.$who]}, $wall))")
      CPU[$part.$who]=$(python3 -c "print(round(min(${CPU[$part.$who]}, $user + $sys), 2))")
    done
  done
done

same=1
for part in "${PARTS[@]}"; do
  for f in $(cd "$OUT/rev-$part" && find . -name '*.json' -o -name '*.csv' | sort); do
    if ! diff -q <(grep -v -e wall -e '"command"' "$OUT/rev-$part/$f") <(grep -v -e wall -e '"command"' "$OUT/worktree-$part/$f") >/dev/null; then
      echo "differs: $part $f" >&2
      same=0
    fi
  done
done

echo "load_average $(cut -d' ' -f1-3 /proc/loadavg)"
for part in "${PARTS[@]}"; do
  echo "${part}_wall_s_$REV ${WALL[$part.rev]}"
  echo "${part}_wall_s_worktree ${WALL[$part.worktree]}"
  echo "${part}_cpu_s_$REV ${CPU[$part.rev]}"
  echo "${part}_cpu_s_worktree ${CPU[$part.worktree]}"
  python3 -c "print(f'${part}_ratio_worktree_over_${REV} wall {${WALL[$part.worktree]} / ${WALL[$part.rev]}:.3f} cpu {${CPU[$part.worktree]} / ${CPU[$part.rev]}:.3f}')"
done
echo "same_results $same"
