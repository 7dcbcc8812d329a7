#!/usr/bin/env bash
# make nightly: the quick tiers of the verification programs (ctest label fast: unit tests and
# the fast studies, each compared with reports/verify/fast/), the full studies of make verify
# (label verify, compared with reports/verify/, so that a study that fails shows within a day)
# and a short, cheap case of every figure (label nightly, compared with data/reference/ within
# data/reference/tolerances.ini),
# then one line per check: the figures' entries (value, reference, tolerance, pass or FAIL), the
# studies' tables (entries compared, pass or FAIL) and every test with its wall time.
# Exit status 1 if any check fails.  NIGHTLY_BLESS=1: rewrite data/reference/ instead (make
# nightly-bless: the nightly cases only).
# usage: nightly.sh BUILD_DIR
set -euo pipefail
cd "$1"
t0=$(date +%s)
labels='fast|verify|nightly'
if [ "${NIGHTLY_BLESS:-0}" = 1 ]; then labels=nightly; export REFCMP_BLESS=1; fi
rc=0
ctest -L "$labels" -j 2 --timeout 3000 > nightly_ctest.txt || rc=$?
log=Testing/Temporary/LastTest.log # every test's output, passed or not
echo "nightly: checks (every test's output: $PWD/$log)"
grep -E '^(check |refcmp: )' "$log" || true
echo "nightly: tests and their wall times"
grep -E '^ *[0-9]+/[0-9]+ Test +#' nightly_ctest.txt | sed 's/^ *[0-9]*\/[0-9]* //'
fails=$(grep -c ': FAIL$' "$log" || true)
echo "nightly: $(grep -c '^check ' "$log" || true) figure checks, $fails table or entry failures;" \
  "$(grep -E 'tests passed|tests failed' nightly_ctest.txt | tail -1); $(($(date +%s) - t0)) s"
if [ "$rc" != 0 ]; then
  grep -E '^(check .*FAIL|refcmp: .*(FAIL|difference [^ ]*,))' "$log" | sed 's/^/nightly: FAILED: /' || true
  grep -E 'Failed|Not Run|Timeout' nightly_ctest.txt | sed 's/^/nightly: FAILED: /' || true
  exit 1
fi
