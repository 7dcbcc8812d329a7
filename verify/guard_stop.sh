#!/usr/bin/env bash
# A run that goes wrong says so (issue 20), on a cheap version of the README's bad command: the
# polarised start c = 1 + 0.9 cos(theta) at eps 0.08, h_int 0.04 with dt 0.16, four times what
# the interface allows.  The Courant guard (guards.courant = 2) must stop it at step 1: exit status
# 3, a message naming the guard, its value, threshold, step and time, run_status.txt
# "stopped guard=courant step=1 ... checkpoint_step=0", no table row of the bad step, and the
# step-0 checkpoint kept and readable (a restart with the same guards stops at the same step
# with the same value).  The same scene at dt 0.01 finishes two steps without a guard report,
# and a Courant threshold below its value with courant_action = warn warns once and finishes; a
# restart of that run keeps the warning in run_status.txt and does not repeat it.
# Usage: guard_stop.sh PFCELL SOURCE_DIR OUT_DIR
set -u
pf=$1 src=$2 work=$3/guard_stop
args=("$src/data/scenes/smoke.ini" model.eps=0.08 numerics.h_int=0.04 init.concentration=mode init.amplitude=0.9
      output.table_interval=0.01)
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1" >&2; fi; }
rm -rf "$work"
mkdir -p "$work"

"$pf" run "${args[@]}" numerics.dt=0.16 numerics.t_end=8 --out "$work/bad" --quiet 2> "$work/bad.stderr"
rc=$?
status=$(head -n 1 "$work/bad/run_status.txt" 2>/dev/null)
check "bad dt: exit status $rc, expected 3 ($(head -c 400 "$work/bad.stderr"))" '[ $rc -eq 3 ]'
check "bad dt: the message names the guard, step and time" \
  'grep -q "stopped by guard courant at step 1, t = 0.16: interface Courant number" "$work/bad.stderr"'
check "bad dt: run_status.txt says stopped ($status)" \
  '[[ "$status" =~ ^stopped\ guard=courant\ step=1\ t=0.16\ value=[0-9.e+]+\ threshold=2\ checkpoint_step=0$ ]]'
value=$(sed -n 's/.* value=\([^ ]*\) .*/\1/p' <<< "$status")
check "bad dt: the Courant number $value exceeds 2" 'awk -v v="$value" "BEGIN {exit !(v > 2)}"'
check "bad dt: no table row of the bad step" '[ "$(grep -vc "^#" "$work/bad/timeseries.dat")" -eq 1 ]'
"$pf" run "${args[@]}" numerics.dt=0.16 numerics.t_end=8 --restart "$work/bad/checkpoint.h5" --out "$work/bad" \
  --quiet 2> "$work/again.stderr"
rc=$?
check "the kept checkpoint restarts and the guard stops it again (exit status $rc)" '[ $rc -eq 3 ]'
check "the same stop from the checkpoint ($(head -n 1 "$work/bad/run_status.txt"))" \
  '[ "$(head -n 1 "$work/bad/run_status.txt")" = "$status" ]'

"$pf" run "${args[@]}" numerics.dt=0.01 numerics.t_end=0.02 --out "$work/good" --quiet 2> "$work/good.stderr"
rc=$?
check "good dt: exit status $rc, expected 0" '[ $rc -eq 0 ]'
check "good dt: run_status.txt is just finished" \
  '[ "$(cat "$work/good/run_status.txt")" = "finished step=2 t=0.02 checkpoint_step=2" ]'
check "good dt: no guard report on stderr" '! grep -q guard "$work/good.stderr"'
courant=$(grep -v '^#' "$work/good/timeseries.dat" | awk 'END {print $15}')
check "good dt: Courant number $courant below 1" 'awk -v v="$courant" "BEGIN {exit !(v > 0 && v < 1)}"'

"$pf" run "${args[@]}" numerics.dt=0.01 numerics.t_end=0.02 guards.courant=0.01 guards.courant_action=warn \
  --out "$work/warn" --quiet 2> "$work/warn.stderr"
rc=$?
check "warn: exit status $rc, expected 0" '[ $rc -eq 0 ]'
check "warn: one warning on stderr" '[ "$(grep -c "warning: guard courant at step 1" "$work/warn.stderr")" -eq 1 ]'
check "warn: run_status.txt finished, then the warning" \
  '[ "$(sed -n 1p "$work/warn/run_status.txt")" = "finished step=2 t=0.02 checkpoint_step=2" ] &&
   sed -n 2p "$work/warn/run_status.txt" | grep -q "^warning guard=courant step=1 t=0.01 value=.* threshold=0.01$" &&
   [ "$(wc -l < "$work/warn/run_status.txt")" -eq 2 ]'

"$pf" run "${args[@]}" numerics.dt=0.01 numerics.t_end=0.03 guards.courant=0.01 guards.courant_action=warn \
  --restart "$work/warn/checkpoint.h5" --out "$work/warn" --quiet 2> "$work/warn2.stderr"
rc=$?
check "warn, restarted: exit status $rc, expected 0; the warning is not repeated" \
  '[ $rc -eq 0 ] && ! grep -q "warning" "$work/warn2.stderr"'
check "warn, restarted: run_status.txt keeps the warning of step 1" \
  '[ "$(sed -n 1p "$work/warn/run_status.txt")" = "finished step=3 t=0.03 checkpoint_step=3" ] &&
   sed -n 2p "$work/warn/run_status.txt" | grep -q "^warning guard=courant step=1 "'

echo "guard_stop: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
