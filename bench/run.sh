#!/usr/bin/env bash
# Every GearPair benchmark in one command, with its baselines run
# in the same command (the machine is shared and noisy: read the ratios).
#
#   bash bench/run.sh          # full run (about 2-3 minutes)
#   QUICK=1 bash bench/run.sh  # shorter runs, same table
#
# Builds what it needs with the `profiling` profile (the release code with
# debug info, Cargo.toml): the core's bench binary, the FMU's shared library
# and an FMU of it in target/bench/; and the C loop and the DoStep harness
# with gcc -O2. Makes the fmpy_tests venv if missing, writes every figure as
# a `key value` line to target/bench/results.txt and prints the table
# (bench/report.py). docs/performance.md quotes a run of it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
OUT=target/bench
mkdir -p "$OUT"
RES=$OUT/results.txt
: >"$RES"
QUICK=${QUICK:-0}
say() { printf '==> %s\n' "$*" >&2; }
rec() { tee -a "$RES" >&2; }

say "build (profiling profile): core bench binary, libgearpair.so, an FMU of it"
cargo build --profile profiling -p gearpair --lib 2>&1 | tail -1 >&2
PERF=$(cargo build --profile profiling -p gearpair-study --bench perf --message-format=json 2>/dev/null |
  python3 -c 'import sys,json
for l in sys.stdin:
    m=json.loads(l)
    if m.get("reason")=="compiler-artifact" and m["target"]["name"]=="perf" and m.get("executable"): print(m["executable"])')
LIB=$PWD/target/profiling/libgearpair.so
FMU=$OUT/GearPair.fmu
cargo run --release -p gearpair-build --bin package-fmu -- --native-only --library "$LIB" --out "$FMU" 2>&1 | tail -1 >&2
GUID=$(unzip -p "$FMU" modelDescription.xml | grep -o 'guid="[^"]*"' | head -1 | cut -d'"' -f2)
TOKEN=$(unzip -p "$OUT/GearPair-fmi3.fmu" modelDescription.xml | grep -o 'instantiationToken="[^"]*"' | head -1 | cut -d'"' -f2)
# The harness sets the FMU's solver.h to the core's default step
# (Params::default().h) so that the figures compare.
VR_H=$(unzip -p "$FMU" modelDescription.xml | grep 'name="solver.h"' | grep -o 'valueReference="[0-9]*"' | cut -d'"' -f2)
H_CORE=$("$PERF" h)
FMI=("$OUT/fmi_dostep" 2 "$LIB" "$GUID" "$VR_H" "$H_CORE")
FMI3=("$OUT/fmi_dostep" 3 "$LIB" "$TOKEN" "$VR_H" "$H_CORE")

say "dump constants, tables, samples and reference trajectories for the baselines"
"$PERF" dump "$OUT" 0.02
gcc -O2 -o "$OUT/c_loop" bench/c_loop.c -I"$OUT" -lm
gcc -O2 -o "$OUT/fmi_dostep" bench/fmi_dostep.c -ldl

PY=fmpy_tests/.venv/bin/python
if [ ! -x "$PY" ]; then
  say "make the fmpy_tests venv"
  python3 -m venv fmpy_tests/.venv
  "$PY" -m pip install --quiet --disable-pip-version-check -r fmpy_tests/requirements.txt
fi

{
  echo "machine_ncpu $(nproc)"
  echo "machine_cpu $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//; s/ /_/g')"
  echo "machine_avx2 $(grep -m1 -c avx2 /proc/cpuinfo)"
  echo "machine_load $(cut -d' ' -f1 /proc/loadavg)"
} | rec

say "RK4 steps/s of one core vs the C loop (interleaved, best of each)"
T_RK4=1
[ "$QUICK" = 1 ] && T_RK4=0.2
for i in 1 2 3; do
  "$PERF" rk4 "$T_RK4" 3 | sed "s/^/run${i}_/"
  "$OUT/c_loop" time "$T_RK4" | sed "s/^/run${i}_/"
done | python3 -c '
import sys
best = {}
for l in sys.stdin:
    k, v = l.split()
    k = k.split("_", 1)[1]
    best[k] = max(best.get(k, float("-inf")), float(v)) if k.endswith(("per_s_best", "per_s_median")) else float(v)
for k, v in best.items(): print(k, v)' | rec
echo "rk4_sim_s $T_RK4" | rec

say "the Python package's cancel poll: advance_to against the polled advance (interleaved, best of each)"
"$PERF" cancel "$T_RK4" 5 | rec

say "instructions per RK4 step (callgrind, difference of two run lengths)"
icount() { # label, command... (the last argument is N, replaced)
  local label=$1; shift
  local a=20000 b=120000 ia ib
  ia=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" "$a" 2>&1 >/dev/null | awk '/refs:/{gsub(",","",$4); print $4}')
  ib=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" "$b" 2>&1 >/dev/null | awk '/refs:/{gsub(",","",$4); print $4}')
  echo "$label $(( (ib - ia) / (b - a) ))"
}
{
  icount instr_per_step_core "$PERF" count
  icount instr_per_step_core_baseline_x86_64 "$PERF" count-baseline
  icount instr_per_step_c_loop "$OUT/c_loop" count
  # A batch's step is one step of each of its four lanes.
  icount instr_per_batch_step_vector "$PERF" count-batch
  icount instr_per_batch_step_portable "$PERF" count-batch-portable
} | rec

say "realisations in vector lanes: realisation-steps per CPU second, scalar against batched (interleaved, best of each)"
if [ "$QUICK" = 1 ]; then "$PERF" batch 0.2 3; else "$PERF" batch 1.0 5; fi | rec

say "set-up time and memory"
"$PERF" setup 20 | rec
"${FMI[@]}" mem 200 | rec

say "ensemble throughput, 1 and 2 threads"
if [ "$QUICK" = 1 ]; then "$PERF" ensemble 8 0.05; else "$PERF" ensemble 16 0.1; fi | rec

say "sweep throughput, 1 and 2 threads, beside plain RK4 steps"
if [ "$QUICK" = 1 ]; then "$PERF" sweep 8 2; else "$PERF" sweep 18 4; fi | rec

say "the sweep's tasks on one thread, one by one against each leg's realisations in vector lanes (interleaved, best of each)"
if [ "$QUICK" = 1 ]; then "$PERF" sweep-batch 8 4 1; else "$PERF" sweep-batch 18 8 2; fi | rec

say "fmi2DoStep through the C API"
T_FMI=0.2
[ "$QUICK" = 1 ] && T_FMI=0.05
"${FMI[@]}" time "$T_FMI" 1e-5 1e-4 1e-3 | sed 's/^dostep_ns \(.*\) /dostep_ns_\1 /' | rec
# Instructions per DoStep at 1e-5 s and per RK4 step at 1e-3 s (the
# integration's own), both from two run lengths.
dcount() { # H, n_a, n_b, harness...
  local h=$1 na=$2 nb=$3 ia ib
  shift 3
  ia=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" count "$na" "$h" 2>&1 >/dev/null | awk '/refs:/{gsub(",","",$4); print $4}')
  ib=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" count "$nb" "$h" 2>&1 >/dev/null | awk '/refs:/{gsub(",","",$4); print $4}')
  echo $(( (ib - ia) / (nb - na) ))
}
{
  echo "instr_per_dostep_1e-5 $(dcount 1e-5 4000 24000 "${FMI[@]}")"
  echo "instr_per_dostep_1e-3 $(dcount 1e-3 40 240 "${FMI[@]}")"
  echo "fmi_solver_h $H_CORE"
} | rec

say "fmi3DoStep through the C API (the same core behind the FMI 3.0 functions)"
"${FMI3[@]}" time "$T_FMI" 1e-5 1e-4 1e-3 | sed 's/^dostep_ns \(.*\) /dostep3_ns_\1 /' | rec
{
  echo "instr_per_dostep3_1e-5 $(dcount 1e-5 4000 24000 "${FMI3[@]}")"
  echo "instr_per_dostep3_1e-3 $(dcount 1e-3 40 240 "${FMI3[@]}")"
} | rec

say "doStep through fmpy"
"$PY" bench/fmpy_dostep.py "$FMU" "$T_FMI" 1e-5 1e-4 1e-3 | sed 's/^\(fmpy_[a-z_]*\) \(.*\) /\1_\2 /' | rec

say "Python baselines: SciPy solve_ivp RK45 and a NumPy RK4 loop"
T_SCIPY=0.01; T_NP=0.002
[ "$QUICK" = 1 ] && { T_SCIPY=0.004; T_NP=0.001; }
"$PY" bench/baseline.py "$OUT/model.json" "$T_SCIPY" "$T_NP" | rec

python3 bench/report.py "$RES"
