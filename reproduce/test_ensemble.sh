#!/usr/bin/env bash
# The ensemble runner (reproduce/ensemble.c) on runs of a few seconds (smoke.ini at eps 0.1,
# 40 steps):
#   manifest errors: each bad manifest exits 2 naming file, line and what is wrong;
#   -j 2: two engines at once; an uninterrupted run of three (the reference);
#   resume: SIGINT to the runner mid-run stops every child with a checkpoint (exit 130); the
#     rerun continues the interrupted runs (no run starts over), starts the rest, and its tables
#     equal the uninterrupted ones; a third pass has nothing to do and changes no file;
#   identity: a changed override on an existing output directory is refused (exit 2), the
#     directory untouched; a raised t_end continues finished runs from their checkpoints to a
#     table equal to the runs made straight to the new end;
#   a run a guard stops is reported failed (exit 1) and not rerun; one the opening guard ends
#     (its cell within the guard's distance of a channel end) is done, and stays done;
#   --task, --done, --summary and its binomial direction statistics, --summary --partial.
# usage: test_ensemble.sh ENSEMBLE SOURCE_DIR WORK_DIR (helpers: test_lib.sh)
set -euo pipefail
ens=$1 src=$2 work=$3/ensemble_test
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "test_ensemble: FAIL: $*" >&2; exit 1; }
scene=$src/data/scenes/smoke.ini
# shellcheck source=reproduce/test_lib.sh
. "$src/reproduce/test_lib.sh"

# expect_error FILE WORDS...: ensemble --plan FILE exits 2 with a message holding every WORD
expect_error() {
  local f=$1 rc=0
  shift
  "$ens" --plan "$f" > out.txt 2> err.txt || rc=$?
  [ "$rc" = 2 ] || fail "$f: exit status $rc, expected 2"
  for w in "$@"; do grep -qF -- "$w" err.txt || fail "$f: message lacks '$w': $(cat err.txt)"; done
}
printf 'a %s\n' "$scene" > few.txt
expect_error few.txt "few.txt:1:" "NAME SCENE OUT_DIR" "2 fields"
printf '# c\n\nbad/name %s o\n' "$scene" > name.txt
expect_error name.txt "name.txt:3:" "run name 'bad/name'"
printf 'a %s o1\na %s o2\n' "$scene" "$scene" > dup.txt
expect_error dup.txt "dup.txt:2:" "'a' already used at line 1"
printf 'a %s o\nb %s o\n' "$scene" "$scene" > dupout.txt
expect_error dupout.txt "dupout.txt:2:" "output directory 'o' already used by run 'a'"
printf 'a %s o model.Pe\n' "$scene" > over.txt
expect_error over.txt "over.txt:1:" "'model.Pe' is not an override"
printf 'a %s o\nengine fig2\n' "$scene" > eng.txt
expect_error eng.txt "eng.txt:2:" "'engine' must come before the first run"
printf 'a %s o model.eps=0\n' "$scene" > range.txt
expect_error range.txt "range.txt:1:" "run 'a'" "model.eps = 0: out of range"
printf 'a %s o model.nokey=1\n' "$scene" > key.txt
expect_error key.txt "key.txt:1:" "nokey"
printf 'a missing.ini o\n' > scn.txt
expect_error scn.txt "scn.txt:1:" "missing.ini"
printf '# nothing\n' > empty.txt
expect_error empty.txt "empty.txt: no runs"

# three runs, two manifests: A uninterrupted, B interrupted and resumed
for m in A B; do tiny_runs "$m.txt" "$m" "$scene" 0.8; done
"$ens" --plan A.txt > plan.txt || fail "--plan of a good manifest"
[ "$(grep -c ': fresh (' plan.txt)" = 3 ] || fail "--plan: $(cat plan.txt)"
t0=$(date +%s.%N)
"$ens" -j 2 --progress 1 A.txt > A.log || fail "runner A: $(tail -3 A.log)"
t1=$(date +%s.%N)
# -j 2: the second run starts before the first finishes, and a progress line counts 2 running
[ "$(grep -n -m1 'finished (' A.log | cut -d: -f1)" -gt "$(grep -n 'r2: starts' A.log | cut -d: -f1)" ] \
  || fail "-j 2: r2 did not start before the first run finished: $(cat A.log)"
grep -q ' 2 running, ' A.log || fail "-j 2: no progress line with 2 running"
grep -q 'ETA [0-9]* s' A.log || fail "no ETA from the runs' step times"
grep -q '^ensemble: 3 done, 0 running, 0 failed, 0 left' A.log || fail "runner A: $(tail -2 A.log)"
grep -q 'ensemble: starts r1' A/r1/ensemble.log || fail "no A/r1/ensemble.log"
echo "test_ensemble: runner -j 2, three runs: $(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}') s"

"$ens" -j 2 --progress 100 B.txt > B1.log &
interrupt_at_rows $! B/r1/timeseries.dat 8
[ "$rc" = 130 ] || fail "interrupted runner: exit status $rc, expected 130: $(cat B1.log)"
grep -q 'asking 2 running engines to checkpoint' B1.log || fail "SIGINT not forwarded: $(cat B1.log)"
interrupted=0
for s in 1 2 3; do
  st=$(head -1 "B/r$s/run_status.txt" 2>/dev/null || echo none)
  case $st in
    interrupted*) interrupted=$((interrupted + 1)) ;;
    finished*|none) ;;
    *) fail "B/r$s after SIGINT: $st" ;;
  esac
done
[ "$interrupted" -ge 1 ] || fail "no run was interrupted: $(cat B1.log)"
resumed=$(grep -c 'interrupted after' B1.log)
"$ens" -j 2 --progress 100 B.txt > B2.log || fail "resumed runner: $(tail -3 B2.log)"
[ "$(grep -c ': resumes (pid' B2.log)" = "$resumed" ] || fail "expected $resumed resumed runs: $(cat B2.log)"
for s in 1 2 3; do
  if grep -q "r$s: interrupted after" B1.log; then
    grep -q "r$s: starts (pid" B2.log && fail "r$s was interrupted but started over"
    [ "$(grep -c '^ensemble: starts' "B/r$s/ensemble.log")" = 1 ] || fail "r$s ran from step 0 twice"
  fi
  # equal to the uninterrupted run: every column but step_seconds (the last), every row
  cmp <(grep -v '^#' "A/r$s/timeseries.dat" | awk 'NF{NF--; print}') \
      <(grep -v '^#' "B/r$s/timeseries.dat" | awk 'NF{NF--; print}') || fail "r$s: tables differ after the resume"
  cmp "A/r$s/profiles/surface_00000040.dat" "B/r$s/profiles/surface_00000040.dat" || fail "r$s: end profiles differ"
done
before=$(md5sum B/r*/timeseries.dat B/r*/checkpoint.h5)
"$ens" B.txt > B3.log || fail "third pass"
grep -q '3 done, 0 failed earlier, 0 to run' B3.log || fail "third pass: $(cat B3.log)"
[ "$before" = "$(md5sum B/r*/timeseries.dat B/r*/checkpoint.h5)" ] || fail "the third pass changed a file"
echo "test_ensemble: SIGINT, $resumed run(s) interrupted, resumed equal to the uninterrupted runs"

# identity: another Pe for r2 on its existing directory
sed 's/^\(r2 .*\)$/\1 model.Pe=20/' B.txt > B_changed.txt
rc=0
"$ens" B_changed.txt > C.log 2> C.err || rc=$?
[ "$rc" = 2 ] || fail "changed scene: exit status $rc, expected 2"
grep -q 'B_changed.txt:2: run r2 refused: B/r2/scene.ini has scene [0-9a-f]*, .*model.Pe = [0-9.]* against 20' C.err \
  || fail "refusal message: $(cat C.err)"
grep -q 'starts\|resumes' C.log && fail "a run started despite the refusal"
[ "$before" = "$(md5sum B/r*/timeseries.dat B/r*/checkpoint.h5)" ] || fail "the refused run changed a file"

# extension: E to t = 0.4, then the same manifest with t_end 0.8 continues every run (no run starts
# over) to the tables of A (straight to 0.8)
tiny_runs E2.txt E "$scene" 0.8
sed 's/numerics.t_end=0.8/numerics.t_end=0.4/' E2.txt > E1.txt
"$ens" -j 2 E1.txt > E1.log || fail "runner E1: $(tail -3 E1.log)"
grep -q '^ensemble: 3 done, 0 running, 0 failed, 0 left' E1.log || fail "runner E1: $(tail -2 E1.log)"
"$ens" -j 2 E2.txt > E2.log || fail "extended runner E2: $(tail -3 E2.log)"
[ "$(grep -c ': resumes (pid' E2.log)" = 3 ] || fail "raised t_end: expected 3 resumed runs: $(cat E2.log)"
for s in 1 2 3; do
  [ "$(grep -c '^ensemble: starts' "E/r$s/ensemble.log")" = 1 ] || fail "E/r$s ran from step 0 twice"
  cmp <(grep -v '^#' "A/r$s/timeseries.dat" | awk 'NF{NF--; print}') \
      <(grep -v '^#' "E/r$s/timeseries.dat" | awk 'NF{NF--; print}') || fail "E/r$s: extended table differs from A/r$s"
done
"$ens" E1.txt > E3.log || fail "lowered t_end"
grep -q '3 done, 0 failed earlier, 0 to run' E3.log || fail "lowered t_end: $(cat E3.log)"
echo "test_ensemble: raised t_end continues the finished runs to the straight runs' tables"

# a run that a guard stops (Courant threshold 1e-6) fails and is not rerun
tiny_runs G.txt G "$scene" 0.8
sed -i '1!d; s/$/ guards.courant=0.000001/' G.txt
rc=0
"$ens" G.txt > G1.log || rc=$?
[ "$rc" = 1 ] || fail "guard-stopped run: exit status $rc, expected 1"
grep -q 'r1: failed, exit status 3' G1.log || fail "guard stop not reported: $(cat G1.log)"
rc=0
"$ens" G.txt > G2.log || rc=$?
[ "$rc" = 1 ] || fail "failed run rerun: exit status $rc"
grep -q '0 done, 1 failed earlier, 0 to run' G2.log || fail "failed run rerun: $(cat G2.log)"

# a run the opening guard ends (the tiny runs' cigar is 0.88 from the ends: with the guard on at
# its default distance 1 it ends at step 0) is done, with exit status 0, and is not rerun
tiny_runs O.txt O "$scene" 0.8
sed -i '1!d; s/ guards.opening_action=off//' O.txt
"$ens" O.txt > O1.log || fail "opening-ended run: $(tail -3 O1.log)"
grep -q '^ended guard=opening step=0 ' O/r1/run_status.txt || fail "opening guard: $(cat O/r1/run_status.txt)"
grep -q '^ensemble: 1 done, 0 running, 0 failed, 0 left' O1.log || fail "opening-ended run not done: $(cat O1.log)"
"$ens" O.txt > O2.log || fail "opening-ended run, second pass"
grep -q '1 done, 0 failed earlier, 0 to run' O2.log || fail "opening-ended run rerun: $(cat O2.log)"
"$ens" --done O.txt > /dev/null || fail "--done of an opening-ended run"

# --task (the Slurm task), --done
"$ens" --task 1 A.txt > T.log || fail "--task 1 of a finished run"
grep -q 'task 1, run r2: done' T.log || fail "--task: $(cat T.log)"
rc=0
"$ens" --task 3 A.txt 2> T.err || rc=$?
[ "$rc" = 2 ] || fail "--task 3 of 3 runs: exit status $rc"
"$ens" --done A.txt > /dev/null || fail "--done of a finished manifest"
rc=0
"$ens" --done G.txt 2> /dev/null || rc=$?
[ "$rc" = 1 ] || fail "--done of a failed manifest: exit status $rc"

# the summary table and the direction statistics (checked against the binomial sum)
"$ens" --summary A.txt --times 0.4,0.8 --out sum.dat --stats dir.dat > S.log || fail "--summary"
[ "$(grep -vc '^#' sum.dat)" = 3 ] || fail "summary rows: $(cat sum.dat)"
grep -q '^# name direction u_cell_t0.4 u_cell_t0.8 t_polarise' sum.dat || fail "summary header"
awk '!/^#/ && $4 == "nan" {exit 1}' sum.dat || fail "u_cell at t = 0.8 missing"
read -r n l r k p1 p2 < <(grep -v '^#' dir.dat)
[ "$((l + r))" = "$n" ] || fail "counts in dir.dat: $(cat dir.dat)"
[ "$k" = "$((l > r ? l : r))" ] || fail "majority in dir.dat: $(cat dir.dat)"
[ "$(grep -c ' left ' sum.dat)" = "$l" ] || fail "left count"
awk -v n="$n" -v k="$k" -v p1="$p1" -v p2="$p2" 'BEGIN {
  c = 1; s = 0
  for (i = 0; i <= n; i++) { if (i >= k) s += c; c = c * (n - i) / (i + 1) }
  s /= 2 ^ n; t = (2 * k == n) ? 1 : (2 * s > 1 ? 1 : 2 * s)
  if ((p1 - s) ^ 2 > 1e-12 || (p2 - t) ^ 2 > 1e-12) { print "p " p1 " " p2 " against " s " " t; exit 1 } }' \
  || fail "binomial probabilities in dir.dat"
# --summary refuses a manifest with an unfinished run; --partial writes the finished runs' rows
# (A's three and G's failed one: 3 of 4) and says so
cat A.txt > P.txt
sed 's/^r1 /g1 /' G.txt >> P.txt
rc=0
"$ens" --summary P.txt --times 0.4 --out psum.dat > /dev/null 2>&1 || rc=$?
[ "$rc" = 1 ] || fail "--summary with a failed run: exit status $rc"
[ -e psum.dat ] && fail "--summary with a failed run wrote a table"
"$ens" --summary P.txt --times 0.4 --out psum.dat --partial > /dev/null 2>&1 || fail "--summary --partial"
grep -q '^# partial: 3 of the 4 runs have finished' psum.dat || fail "--partial header: $(head -3 psum.dat)"
[ "$(grep -vc '^#' psum.dat)" = 3 ] || fail "--partial rows: $(cat psum.dat)"
grep -q '^g1 ' psum.dat && fail "--partial: the failed run has a row"
echo "test_ensemble: passed"
