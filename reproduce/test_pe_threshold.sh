#!/usr/bin/env bash
# pe_threshold (reproduce/pe_threshold.c) on a synthetic Fig. 8 summary whose growth rates are
# exactly linear in Pe, lambda = 0.02 (Pe - Pe_c), with Pe_c(eps) = 20 - 3125 eps^2:
#   - each rung's bracket and its interpolated Pe_c (15, 17.1875, 18.75) to 1e-4;
#   - the extrapolation through the three rungs: p = 2 and Pe_c(0) = 20 to 1e-3; the same on a
#     second ladder on h_int = eps/2 (Pe_c = 19.5 - 2500 eps^2: p = 2, Pe_c(0) = 19.5);
#   - a rate that is nan (the mode decayed through zero) replaced by lambda_first, and said so;
#   - the suspects table: a suspect 0.04 above the reference's rate implies a shift of -2 (slope
#     0.02), one with the reference given (=friction) uses that channel, one not run is listed;
#   - a bad command line is refused.
# usage: test_pe_threshold.sh PE_THRESHOLD WORK_DIR
set -uo pipefail
pt=$1 work=$2
rm -rf "$work/pe_threshold_test"
mkdir -p "$work/pe_threshold_test" && cd "$work/pe_threshold_test" || exit 1
fail() { echo "test_pe_threshold: FAIL: $*"; exit 1; }
{
  echo "# case Pe eps h_int lambda lambda_first (synthetic)"
  for e in 0.04 0.03 0.02; do
    for pe in 10 25; do
      awk -v e=$e -v pe=$pe 'BEGIN { pc = 20 - 3125 * e * e; l = 0.02 * (pe - pc);
        printf "plain_e_%s %g %g %g %.10e %.10e\n", pe, pe, e, e, (pe == 10 && e == 0.02) ? "nan" : l, l }'
    done
  done
  for e in 0.04 0.03 0.02; do  # the ladder on h_int = eps/2: Pe_c(eps) = 19.5 - 2500 eps^2
    for pe in 10 25; do
      awk -v e=$e -v pe=$pe 'BEGIN { pc = 19.5 - 2500 * e * e; l = 0.02 * (pe - pc);
        printf "plain_h_%s %g %g %g %.10e %.10e\n", pe, pe, e, e / 2, l, l }'
    done
  done
  echo "friction_e04_pe10 10 0.04 0.04 -0.1 -0.1"
  echo "friction_e04_pe30 30 0.04 0.04 0.1 0.1"
  echo "floor_e04_pe20 20 0.04 0.04 0.14 0.14"
  echo "sampled_e04_pe20 20 0.04 0.04 0.03 0.03"
} > summary.dat
"$pt" summary.dat th.dat --suspects sus.dat floor sampled=friction relaxed || fail "exit $?"
awk '$1 == "plain" && $2 == 0.04 && $3 == 0.04 { ok += ($11 - 15)^2 < 1e-8 }
     $1 == "plain" && $2 == 0.03 && $3 == 0.03 { ok += ($11 - 17.1875)^2 < 1e-8 }
     $1 == "plain" && $2 == 0.02 && $3 == 0.02 { ok += ($11 - 18.75)^2 < 1e-8 && $12 == "lambda_first" }
     $1 == "plain" && $2 == 0.03 && $3 == 0.015 { ok += ($11 - 17.25)^2 < 1e-8 }
     $1 == "friction" { ok += ($11 - 20)^2 < 1e-8 } END { exit ok != 5 }' th.dat || fail "brackets: $(cat th.dat)"
awk '/^plain 0.04 0.03 0.02/ { ok = ($8 - 2)^2 < 1e-6 && ($9 - 20)^2 < 1e-6 } END { exit !ok }' th.dat ||
  fail "extrapolation: $(grep '^plain 0.04 0.03' th.dat)"
awk '/^plain:h=eps\/2 0.04 0.03 0.02/ { ok = ($8 - 2)^2 < 1e-6 && ($9 - 19.5)^2 < 1e-6 } END { exit !ok }' th.dat ||
  fail "extrapolation on h_int = eps/2: $(grep '^plain:h' th.dat)"
awk '$1 == "floor" { ok += $2 == "plain" && ($7 - 0.1)^2 < 1e-12 && ($9 - 0.02)^2 < 1e-12 && ($12 + 2)^2 < 1e-8 && ($11 - 13)^2 < 1e-8 }
     $1 == "sampled" { ok += $2 == "friction" && ($7 - 0)^2 < 1e-12 && ($9 - 0.01)^2 < 1e-12 && ($11 - 17)^2 < 1e-8 }
     /^# relaxed: not run yet/ { ok++ } END { exit ok != 3 }' sus.dat || fail "suspects: $(cat sus.dat)"
"$pt" summary.dat th.dat --suspect 2> err.txt && fail "a bad option accepted"
grep -q usage err.txt || fail "no usage line: $(cat err.txt)"
echo "test_pe_threshold: all checks passed"
