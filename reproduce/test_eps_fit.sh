#!/usr/bin/env bash
# eps_fit (reproduce/eps_fit.c) on a synthetic Fig. 7 summary: film = 2 eps^0.5 and
# u = -0.7 - 3 eps^2 on three rungs give b = 0.5, a = 2, p = 2 and u0 = -0.7 (to 1e-6); a
# channel whose speed differences change sign has nan for p and u0; the faster_at_smaller column;
# rows with h_int != eps stay out.
# usage: test_eps_fit.sh EPS_FIT WORK_DIR
set -uo pipefail
ef=$1 work=$2
rm -rf "$work/eps_fit_test"
mkdir -p "$work/eps_fit_test" && cd "$work/eps_fit_test" || exit 1
fail() { echo "test_eps_fit: FAIL: $*"; exit 1; }
{
  echo "# case eps h_int u_cell_mean film_end (synthetic)"
  for e in 0.04 0.02 0.01; do
    awk -v e=$e 'BEGIN { printf "open_e%s %g %g %.12e %.12e\n", e, e, e, -0.7 - 3 * e * e, 2 * sqrt(e)
                         printf "closed_e%s %g %g %.12e %.12e\n", e, e, e, (e == 0.02 ? -0.5 : -0.6), 0.1 }'
  done
  echo "open_e02h 0.02 0.01 -9 9"
} > summary.dat
"$ef" summary.dat fit.dat || fail "exit $?"
awk 'NF == 11 && $1 == "open" { ok += $2 == 3 && ($5 - 2)^2 < 1e-12 && ($6 - 0.5)^2 < 1e-8 && ($10 - 2)^2 < 1e-6 && ($11 + 0.7)^2 < 1e-12 }
     NF == 11 && $1 == "closed" { ok += $10 == "nan" && $11 == "nan" }
     NF == 7 && $2 == "open_e0.04" { ok += $7 == 0 } NF == 7 && $2 == "closed_e0.04" { ok += $7 == 0 }
     NF == 7 && $2 == "closed_e0.02" { ok += $7 == 1 } END { exit ok != 5 }' fit.dat || fail "fits: $(cat fit.dat)"
grep -q "open_e02h" fit.dat && fail "a row with h_int != eps was used"
"$ef" summary.dat 2> err.txt && fail "a missing argument accepted"
echo "test_eps_fit: all checks passed"
