#!/usr/bin/env bash
# surface_support (reproduce/surface_support.c) on the initial tanh profile of the droplet scene
# (a checkpoint at t = 0, a few seconds):
#   - A_near + A_far and m_near + m_far at the first cut equal the library's fe_surface_mass
#     (printed in the header) to 1e-7 relative (the tables' digits);
#   - the far share is that of the tanh tails beyond 6 eps (2 phi(6 eps) = 4.1e-4 of the planar
#     profile's measure; 2.7e-4 here, where the wall cuts the outer tail): within [2e-4, 4e-4];
#     its part at the wall is positive and at most the far part;
#   - the near area falls as the cut rises, and the total loss at the cut 0.5 is that of the
#     planar profile times [0.8, 0.95]: the droplet's flank lies 4 eps from the wall (phi 3.5e-3
#     there), which truncates the outer tail on some 40% of the interface, so less is lost (0.86
#     here; the exact tanh profile on this mesh gives the same to 0.1%, an independent review
#     measured);
#   - bad arguments exit 2 naming the argument; a failing run leaves an existing OUT untouched and
#     no temporary file.
# usage: test_surface_support.sh SURFACE_SUPPORT PFCELL SOURCE_DIR WORK_DIR
set -euo pipefail
tool=$1 pfcell=$2 src=$3 work=$4/surface_support_test
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "test_surface_support: FAIL: $*" >&2; exit 1; }
"$pfcell" run "$src/data/scenes/droplet.ini" numerics.t_end=0 --out run --quiet
eps=$(awk '$1 == "eps" { print $3 }' run/scene.ini)
"$tool" out.dat run/checkpoint.h5 "$eps" || fail "exit status $?"
awk 'function rel(a, b) { return (a - b) / b < 0 ? (b - a) / b : (a - b) / b }
  /^# fe_surface_mass/ { A = $(NF - 2); sub(",", "", A); M = $NF }
  !/^#/ {
    n++
    if (n == 1) {
      if (rel($2 + $3, A) > 1e-7) { print "A " $2 + $3 " against fe_surface_mass " A; bad = 1 }
      if (rel($4 + $5, M) > 1e-7) { print "m " $4 + $5 " against fe_surface_mass " M; bad = 1 }
      if ($7 < 2e-4 || $7 > 4e-4) { print "far share " $7; bad = 1 }
      if (!($6 > 0) || $6 > $5) { print "far mass at the wall " $6 " of " $5; bad = 1 }
    }
    if (n > 1 && $2 > prev * (1 + 1e-12)) { print "A_near rises at cut " $1; bad = 1 }
    prev = $2
    if ($1 == 0.5) { r = $9 / $10; seen = 1; if (r < 0.8 || r > 0.95) { print "total_rel / tail_rel " r " at cut 0.5"; bad = 1 } }
  }
  END { if (A == "" || M == "") { print "no fe_surface_mass line"; bad = 1 }
        if (!seen) { print "no row for cut 0.5"; bad = 1 }; exit bad }' out.dat > why.txt || fail "$(cat why.txt)"
expect2() { # expect2 WORD ARGS...: exit 2 with WORD in the message
  local word=$1 rc=0
  shift
  "$tool" out2.dat "$@" 2> err.txt || rc=$?
  [ "$rc" = 2 ] && grep -q "$word" err.txt || fail "$*: exit $rc, $(cat err.txt)"
}
expect2 EPS run/checkpoint.h5 -1
expect2 EPS run/checkpoint.h5 inf
expect2 D_NEAR run/checkpoint.h5 0.02 x
expect2 D_NEAR run/checkpoint.h5 0.02 1e12
echo keep > out2.dat
rc=0
"$tool" out2.dat run/missing.h5 0.02 2> err.txt || rc=$?
[ "$rc" = 1 ] && [ "$(cat out2.dat)" = keep ] && [ -z "$(ls out2.dat.* 2> /dev/null)" ] ||
  fail "a missing checkpoint: exit $rc, out2.dat '$(cat out2.dat)', $(ls out2.dat.* 2>&1)"
echo "test_surface_support: pass ($(awk '$1 == 0.5 { print "cut 0.5: total_rel " $9 ", tail_rel " $10 }' out.dat))"
