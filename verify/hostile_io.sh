#!/usr/bin/env bash
# Hostile files around a run (issue 20).  A cheap run (eps 0.08, 2 steps) writes a checkpoint;
# then
#   - truncated, emptied and foreign copies of it given to --restart must be refused: exit
#     status 1, a message naming the file as not a readable checkpoint, no crash; so must most
#     copies with one byte flipped (the checksum of the state), and any flipped copy that a
#     restart accepts must continue as the pristine one in every column of the table;
#   - a full disk (the checkpoint's temporary file, then timeseries.dat's, a link to /dev/full)
#     must give exit status 1 with "No space left on device", leave the previous checkpoint
#     and table byte for byte as they were, record "error" in run_status.txt, and the kept
#     checkpoint must still restart.
# Usage: hostile_io.sh PFCELL SOURCE_DIR OUT_DIR
set -u
pf=$1 src=$2 work=$3/hostile_io
args=("$src/data/scenes/smoke.ini" model.eps=0.08 numerics.h_int=0.04 numerics.t_end=0.02
      output.table_interval=0.01 output.field_interval=0.01 output.checkpoint_interval=0.01)
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1" >&2; fi; }
rm -rf "$work"
mkdir -p "$work"
"$pf" run "${args[@]}" --out "$work/good" --quiet
check "the cheap run finishes" '[ $? -eq 0 ] && [ -s "$work/good/checkpoint.h5" ]'
ck=$work/good/checkpoint.h5
size=$(stat -c %s "$ck")

# copy DIR: a run directory holding the good run's scene.ini (a restart checks it) and a copy
# of its checkpoint
copy() { mkdir -p "$work/$1"; cp "$work/good/scene.ini" "$ck" "$work/$1/"; }
# flip DIR OFFSET: complement the byte at OFFSET of DIR/checkpoint.h5
flip() {
  local b
  b=$(od -An -tu1 -j "$2" -N1 "$work/$1/checkpoint.h5" | tr -d ' ')
  printf "$(printf '\\%03o' $((255 - b)))" | dd of="$work/$1/checkpoint.h5" bs=1 seek="$2" conv=notrunc status=none
}
# the continuation of the good run by one step, from its pristine checkpoint
copy ref
"$pf" run "${args[@]}" numerics.t_end=0.03 --restart "$work/ref/checkpoint.h5" --out "$work/ref/run" --quiet
check "the reference continuation finishes" '[ $? -eq 0 ]'
rows() { grep -v '^#' "$1" | awk '{NF--; print}'; } # without the wall-clock step_seconds
# refused DIR WHAT [harmless]: --restart from DIR/checkpoint.h5 is refused with a clear message;
# with harmless, a restart that goes ahead must continue as the reference in every column but
# the wall clock (without the checksum, 6 of the 7 flips below go ahead, most of them unseen in
# the table: a flip in p, mu or u is recomputed away)
refused() {
  local d=$work/$1
  "$pf" run "${args[@]}" numerics.t_end=0.03 --restart "$d/checkpoint.h5" --out "$d/run" --quiet 2> "$d/stderr"
  local rc=$?
  if [ $rc -eq 0 ] && [ -n "${3:-}" ]; then
    check "$2: the restart went ahead, so it must continue as the reference" \
      '[ "$(rows "$d/run/timeseries.dat")" = "$(rows "$work/ref/run/timeseries.dat")" ]'
    echo "hostile_io: $2: not refused, and the continuation equals the reference" >&2
    return
  fi
  check "$2: exit status $rc, expected 1 ($(head -c 300 "$d/stderr"))" '[ $rc -eq 1 ]'
  check "$2: the message names the file as not a readable checkpoint" \
    'grep -q "$d/checkpoint.h5 is not a readable pfcell checkpoint" "$d/stderr"'
}
copy half && truncate -s $((size / 2)) "$work/half/checkpoint.h5" && refused half "truncated to half"
copy short && truncate -s 100 "$work/short/checkpoint.h5" && refused short "truncated to 100 bytes"
copy empty && truncate -s 0 "$work/empty/checkpoint.h5" && refused empty "empty"
copy text && cp "$work/good/scene.ini" "$work/text/checkpoint.h5" && refused text "a text file"
nref=0
for pct in 5 20 35 50 65 80 95; do
  copy "flip$pct" && flip "flip$pct" $((size * pct / 100)) &&
    refused "flip$pct" "a byte flipped at $pct% of the file" harmless
  grep -q "is not a readable pfcell checkpoint" "$work/flip$pct/stderr" && nref=$((nref + 1))
done
check "most byte flips are refused ($nref of 7)" '[ $nref -ge 4 ]'
copy noscene && rm "$work/noscene/scene.ini" && truncate -s $((size / 3)) "$work/noscene/checkpoint.h5" &&
  refused noscene "truncated, without a scene.ini beside it"

# full disk: the checkpoint of step 3 goes to /dev/full
cp -r "$work/good" "$work/full"
cp "$work/full/checkpoint.h5" "$work/ck_before.h5"
ln -s /dev/full "$work/full/checkpoint.tmp.h5"
"$pf" run "${args[@]}" numerics.t_end=0.03 --restart "$work/full/checkpoint.h5" --out "$work/full" --quiet \
  2> "$work/full.stderr"
rc=$?
check "full disk (checkpoint): exit status $rc, expected 1" '[ $rc -eq 1 ]'
check "full disk (checkpoint): the message says so ($(head -c 300 "$work/full.stderr"))" \
  'grep -q "No space left on device" "$work/full.stderr"'
check "full disk (checkpoint): the previous checkpoint is unchanged" 'cmp -s "$work/full/checkpoint.h5" "$work/ck_before.h5"'
check "full disk (checkpoint): run_status.txt says error" 'head -n 1 "$work/full/run_status.txt" | grep -q "^error status=io"'
rm -f "$work/full/checkpoint.tmp.h5"
"$pf" run "${args[@]}" numerics.t_end=0.03 --restart "$work/full/checkpoint.h5" --out "$work/full" --quiet
check "the kept checkpoint restarts and finishes" '[ $? -eq 0 ] && head -n 1 "$work/full/run_status.txt" | grep -q "^finished step=3"'

# full disk: the restart's rewrite of timeseries.dat goes to /dev/full
cp "$work/full/timeseries.dat" "$work/ts_before.dat"
cp "$work/full/checkpoint.h5" "$work/ck_before.h5"
ln -s /dev/full "$work/full/timeseries.dat.tmp"
"$pf" run "${args[@]}" numerics.t_end=0.04 --restart "$work/full/checkpoint.h5" --out "$work/full" --quiet \
  2> "$work/full_ts.stderr"
rc=$?
check "full disk (table): exit status $rc, expected 1" '[ $rc -eq 1 ]'
check "full disk (table): the message says so ($(head -c 300 "$work/full_ts.stderr"))" \
  'grep -q "timeseries.dat: No space left on device" "$work/full_ts.stderr"'
check "full disk (table): the table is unchanged" 'cmp -s "$work/full/timeseries.dat" "$work/ts_before.dat"'
check "full disk (table): the checkpoint is unchanged" 'cmp -s "$work/full/checkpoint.h5" "$work/ck_before.h5"'
rm -f "$work/full/timeseries.dat.tmp"

echo "hostile_io: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
