#!/usr/bin/env bash
# surface_support (reproduce/surface_support.c) on the initial tanh profile of the droplet scene
# (a checkpoint at t = 0, a few seconds): nothing beyond 6 eps (far share < 1e-3), the near
# area falls as the cut rises, and the share a cut of 0.5 removes is that of the tanh profile
# (near_rel / tail_rel within [0.7, 1]: the P2 tails on the graded mesh lose less); bad
# arguments exit 2 naming the argument.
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
awk '!/^#/ {
    n++
    if (n == 1 && $7 >= 1e-3) { print "far share " $7 " at cut " $1; bad = 1 }
    if (n > 1 && $2 > prev * (1 + 1e-12)) { print "A_near rises at cut " $1; bad = 1 }
    prev = $2
    if ($1 == 0.5) { r = $8 / $9; seen = 1; if (r < 0.7 || r > 1) { print "near_rel / tail_rel " r " at cut 0.5"; bad = 1 } }
  }
  END { if (!seen) { print "no row for cut 0.5"; bad = 1 }; exit bad }' out.dat > why.txt || fail "$(cat why.txt)"
rc=0
"$tool" out2.dat run/checkpoint.h5 -1 2> err.txt || rc=$?
[ "$rc" = 2 ] && grep -q "EPS" err.txt || fail "EPS = -1: exit $rc, $(cat err.txt)"
rc=0
"$tool" out2.dat run/checkpoint.h5 0.02 x 2> err.txt || rc=$?
[ "$rc" = 2 ] && grep -q "D_NEAR" err.txt || fail "D_NEAR = x: exit $rc, $(cat err.txt)"
rc=0
"$tool" out2.dat run/missing.h5 0.02 2> err.txt || rc=$?
[ "$rc" = 1 ] && [ ! -e out2.dat ] || fail "a missing checkpoint: exit $rc, out2.dat $(ls out2.dat 2>&1)"
echo "test_surface_support: pass ($(awk '$1 == 0.5 { print "cut 0.5: near_rel " $8 ", tail_rel " $9 }' out.dat))"
