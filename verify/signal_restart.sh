#!/usr/bin/env bash
# Ctrl-C (SIGINT) writes a checkpoint and stops cleanly with status 130; --restart then
# finishes the run, and the time series equals that of an uninterrupted run (all columns but
# the wall-clock step_seconds).  Usage: signal_restart.sh PFCELL SOURCE_DIR OUT_DIR
set -u
pf=$1 src=$2 out=$3
args=("$src/data/scenes/droplet.ini" domain.length=6 model.extension=off model.eps=0.08 numerics.h_int=0.04
      numerics.t_end=0.15 numerics.adapt_interval=3 output.table_interval=0.01 output.field_interval=0.05)
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1" >&2; fi; }
rm -rf "$out/sig_whole" "$out/sig_split"
"$pf" run "${args[@]}" --out "$out/sig_whole" --quiet
"$pf" run "${args[@]}" --out "$out/sig_split" --quiet &
pid=$!
for _ in $(seq 1 600); do   # wait (at most 60 s) until a few steps are written
  n=$(grep -vc '^#' "$out/sig_split/timeseries.dat" 2>/dev/null || true)
  [ "${n:-0}" -ge 4 ] && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
rc=$?
check "exit status after SIGINT is $rc, expected 130" '[ $rc -eq 130 ]'
check "checkpoint written on SIGINT" '[ -s "$out/sig_split/checkpoint.h5" ]'
rows_before=$(grep -vc '^#' "$out/sig_split/timeseries.dat")
check "the run was interrupted before its end ($rows_before rows of 16)" '[ "$rows_before" -lt 16 ]'
"$pf" run "${args[@]}" --out "$out/sig_split" --restart "$out/sig_split/checkpoint.h5" --quiet
check "restart completes" '[ $? -eq 0 ]'
strip() { grep -v '^#' "$1" | awk '{NF--; print}'; }
check "time series of the interrupted + restarted run equals the uninterrupted one" \
  'diff <(strip "$out/sig_whole/timeseries.dat") <(strip "$out/sig_split/timeseries.dat") >&2'
check "16 rows (t = 0 .. 0.15)" '[ "$(grep -vc "^#" "$out/sig_split/timeseries.dat")" -eq 16 ]'
echo "signal_restart: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
