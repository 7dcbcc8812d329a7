#!/usr/bin/env bash
# fig6_pairs (reproduce/fig6_pairs.c) on a synthetic Fig. 6 summary:
#   - each pair row finds the lone cells of its own Pe and rung (not another rung's, not another
#     Pe's), and its ratio |u_pair_end| / |u_polar| is right to 1e-4;
#   - a pair without a polarised lone cell gets nan, not a number from elsewhere; a rung of
#     several tokens (m011_gc05) and a Pe with 'p' (18p6) are matched whole; seed 1 is the lone
#     cell even where a seed 0 or 2 exists; a pair without u_pair_end gets nan and is left out of
#     its Pe's mean; a name with a bare "s" (no seed number) is skipped;
#   - the per-Pe block counts the pairs and those that end the same way, and averages |u_pair_end|;
#   - names of other forms (check runs) are skipped; a summary without the columns is refused.
# usage: test_fig6_pairs.sh FIG6_PAIRS WORK_DIR
set -uo pipefail
tool=$1 work=$2
rm -rf "$work/fig6_pairs_test"
mkdir -p "$work/fig6_pairs_test" && cd "$work/fig6_pairs_test" || exit 1
fail() { echo "test_fig6_pairs: FAIL: $*"; exit 1; }
cat > summary.dat <<'END'
# Fig. 6 runs (synthetic)
# case seed direction u_cell_end pair_direction t_pair u_pair_end t_polarised t_last wall_s (notes)
pair_pe20_s1_m011 1 right 2.0e-02 same_right 0 2.0e-02 nan 30 100
pair_pe20_s2_m011 2 left -4.0e-02 same_left 0 -4.0e-02 nan 30 100
pair_pe20_s3_m011 3 right 1.0e-03 opposite 12.5 1.0e-03 nan 30 100
pair_pe22_s1_m011 1 right 3.5e-01 same_right 0 3.5e-01 20.7 22.5 100
pair_pe20_s1_r02 1 right 2.4e-02 same_right 0 2.4e-02 nan 30 100
single_pe20_s1_m011 1 right 7.7e-05 none nan nan nan 30 100
single_polar_pe20_s1_m011 1 left -5.0e-01 none nan nan nan 8.5 100
single_polar_pe18p6_s1_m011 1 left -9.9e-01 none nan nan nan 8.5 100
single_polar_pe20_s1_e02 1 left -9.0e-01 none nan nan nan 8.5 100
check_rung 1 right 1 none nan nan nan 30 100
pair_pe18p6_s1_m011_gc05 1 left -2.0e-01 same_left 0 -2.0e-01 10 30 100
pair_pe18p6_s2_m011_gc05 2 right nan none nan nan nan 3 100
single_polar_pe18p6_s2_m011_gc05 2 left -1.0e-01 none nan nan nan 8.5 100
single_polar_pe18p6_s1_m011_gc05 1 left -8.0e-01 none nan nan nan 8.5 100
single_polar_pe18p6_s0_m011_gc05 0 left 0 none nan nan nan 8.5 100
pair_pe18p6_s_m011_gc05 1 left -3.0e-01 same_left 0 -3.0e-01 10 30 100
END
"$tool" summary.dat out.dat || fail "exit $?"
# block 0: pair rows
awk 'BEGIN { b = 0 } /^$/ { b++ } !/^#/ && NF && b == 0 {
       k = $1 "_" $2 "_" $3
       if (k == "20_m011_1") ok += ($12 - 0.04)^2 < 1e-8 && $8 == 7.7e-05 && $10 == -0.5 && $11 == 8.5 && $4 == "same_right"
       if (k == "20_m011_2") ok += ($12 - 0.08)^2 < 1e-8
       if (k == "20_m011_3") ok += ($12 - 0.002)^2 < 1e-10 && $4 == "opposite" && $5 == 12.5
       if (k == "22_m011_1") ok += $12 == "nan" && $10 == "nan" && $8 == "nan"
       if (k == "20_r02_1") ok += $12 == "nan" && $8 == "nan"
       if (k == "18.6_m011_gc05_1") ok += ($12 - 0.25)^2 < 1e-10 && $10 == -0.8
       if (k == "18.6_m011_gc05_2") ok += $12 == "nan" && $10 == -0.8
       n++ } END { exit !(ok == 7 && n == 7) }' out.dat || fail "pair rows (a multi-token rung, seed 1 preferred, a pair without u): $(cat out.dat)"
# block 1: per Pe and rung
awk 'BEGIN { b = 0 } /^$/ { b++ } !/^#/ && NF && b >= 1 {
       if ($1 == 20 && $2 == "m011") ok += $3 == 3 && $4 == 2 && $5 == 3 && ($6 - 0.061 / 3)^2 < 1e-12 && ($8 - 0.061 / 1.5)^2 < 1e-8
       if ($1 == 22 && $2 == "m011") ok += $3 == 1 && $4 == 1 && $8 == "nan"
       if ($1 == 18.6 && $2 == "m011_gc05") ok += $3 == 2 && $4 == 1 && $5 == 1 && $6 == 0.2 && ($8 - 0.25)^2 < 1e-10
       n++ } END { exit !(ok == 3 && n == 4) }' out.dat || fail "per-Pe block: $(cat out.dat)"
echo "# case seed direction (synthetic, no pair columns)" > bad.dat
echo "pair_pe20_s1_m011 1 right" >> bad.dat
"$tool" bad.dat out2.dat 2> err.txt && fail "a summary without the pair columns accepted"
grep -q "pair_direction" err.txt || fail "the refusal does not name the columns: $(cat err.txt)"
"$tool" summary.dat 2> err.txt && fail "a missing argument accepted"
grep -q usage err.txt || fail "no usage line: $(cat err.txt)"
echo "test_fig6_pairs: all checks passed"
