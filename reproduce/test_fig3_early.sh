#!/usr/bin/env bash
# fig3_early.sh on synthetic runs: the row nearest T (not the first or last), the low side from
# the name (gradient right, left, uniform, passive), the faster end and the myosin side, the
# per-case counts over seeds, a run without a row near T left out, and a bad call refused.
# usage: test_fig3_early.sh SCRIPT WORK_DIR
set -uo pipefail
sh=$1 work=$2
rm -rf "$work/fig3_early_test"
mkdir -p "$work/fig3_early_test/runs" && cd "$work/fig3_early_test" || exit 1
fail() { echo "test_fig3_early: FAIL: $*"; exit 1; }
# run NAME U_LEFT U_RIGHT C_LEFT C_RIGHT [T_LAST]: rows at t = 0, 1.6, 1.7 (only the middle one has
# the given values), or one row at T_LAST
run() {
  mkdir -p "runs/$1"
  {
    echo "# step t V_rel m_rel u_cell z_left z_right u_left u_right c_left c_right"
    if [ $# -ge 6 ]; then echo "0 $6 1 1 0 -1 1 $2 $3 $4 $5"
    else
      echo "0 0 1 1 0 -1 1 9 -9 9 9"
      echo "160 1.6 1 1 0 -1 1 $2 $3 $4 $5"
      echo "170 1.7 1 1 0 -1 1 -9 9 -9 -9"
    fi
  } > "runs/$1/timeseries.dat"
}
run friction_fright_pe22_s1_x 0.05 -0.04 1.2 1.1   # low left: faster left, myosin left
run friction_fright_pe22_s2_x 0.04 -0.05 1.2 1.1   # faster right, myosin left
run friction_fleft_pe22_s1_x 0.04 -0.05 1.1 1.2    # low right: both right
run friction_funiform_pe22_s1_x 0.05 -0.04 1.1 1.2 # no low side
run friction_passive_x 0.01 -0.02 0.9 1.0          # low left: both right
run friction_fright_pe22_s3_x 0.05 -0.04 1.2 1.1 0.5 # no row near 1.65
run other_thing 0.05 -0.04 1.2 1.1                 # not matching the suffix
bash "$sh" out.dat 1.65 runs _x || fail "exit $?"
awk '!/^#/ && NF && $1 !~ /^friction_.*_x$/ { bad = 1 } END { exit bad }' out.dat || fail "a run outside the suffix"
grep -q "fright_pe22_s3" out.dat && fail "a run without a row near T"
grep -qx 'friction_fright_pe22_s1_x 1.6 left 5.000000e-02 -4.000000e-02 1.200000e+00 1.100000e+00 left left 1 1' out.dat ||
  fail "s1 row: $(grep fright_pe22_s1 out.dat)"
grep -q '^friction_fright_pe22_s2_x 1.6 left .* right left 0 1$' out.dat || fail "s2 row: $(grep fright_pe22_s2 out.dat)"
grep -q '^friction_fleft_pe22_s1_x 1.6 right .* right right 1 1$' out.dat || fail "fleft row: $(grep fleft out.dat)"
grep -q '^friction_funiform_pe22_s1_x 1.6 none .* left right - -$' out.dat || fail "uniform row: $(grep funiform out.dat)"
grep -q '^friction_passive_x 1.6 left .* right right 0 0$' out.dat || fail "passive row: $(grep passive out.dat)"
grep -qx 'friction_fright_pe22_x left 2 1 2' out.dat || fail "case row: $(grep '^friction_fright_pe22_x' out.dat)"
grep -qx 'friction_funiform_pe22_x none 1 - -' out.dat || fail "uniform case row: $(grep '^friction_funiform_pe22_x' out.dat)"
bash "$sh" out.dat 1.65 2> err.txt && fail "a missing argument accepted"
grep -q usage err.txt || fail "no usage line"
echo "test_fig3_early: all checks passed"
