#!/usr/bin/env bash
# Two threads give bitwise the result of one (solver/step/step.c runs Cahn-Hilliard beside the Stokes
# matrix): the polarised Fig. 2 cell (inflow ends, so the Dirichlet lifting of nonzero values is
# exercised too) for 12 steps with OMP_NUM_THREADS 1 and 2; the time series (all columns but the
# wall-clock step_seconds) and every profile table must be equal byte for byte.
# Usage: threads.sh PFCELL SOURCE_DIR OUT_DIR
set -u
pf=$1 src=$2 out=$3
args=("$src/data/scenes/fig2.ini" init.concentration=mode init.amplitude=0.9 model.eps=0.04 numerics.h_int=0.04
      numerics.dt=0.01 numerics.t_end=0.12 numerics.adapt_interval=5 boundary.ends=inflow boundary.u_in=0.1
      output.table_interval=0.01 output.field_interval=0.06)
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1" >&2; fi; }
for k in 1 2; do
  rm -rf "$out/threads_$k"
  OMP_NUM_THREADS=$k OPENBLAS_NUM_THREADS=1 "$pf" run "${args[@]}" --out "$out/threads_$k" --quiet
  check "run with $k thread(s) finishes" '[ $? -eq 0 ]'
done
strip() { grep -v '^#' "$1" | awk '{NF--; print}'; }
check "time series of 1 and 2 threads equal" 'cmp -s <(strip "$out/threads_1/timeseries.dat") <(strip "$out/threads_2/timeseries.dat")'
check "12 steps tabulated" '[ "$(grep -vc "^#" "$out/threads_1/timeseries.dat")" -eq 13 ]'
n=0
for f in "$out"/threads_1/profiles/*.dat; do
  n=$((n + 1))
  check "profile $(basename "$f") equal" 'cmp -s "$f" "$out/threads_2/profiles/$(basename "$f")"'
done
check "profiles written ($n)" '[ "$n" -ge 4 ]'
echo "threads: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
