#!/usr/bin/env bash
# stokes_solvers.sh BENCH_STOKES_SCHUR: the Stokes system of a real step solved by UMFPACK and by
# the block-preconditioned FGMRES of numerics.stokes_solver = block (solver/linalg/saddle.h),
# against the mesh, eps and the viscosity ratio of the viscotaxis scene; writes
# reports/bench/stokes_solvers.dat (one row per case and method).
#
# Each case steps its scene 3 steps from the polarised start (bench/bench_stokes_schur.c: the
# system of the third step), one thread.  Columns: the case, its unknowns, the method (lu, or
# block at the tolerance named), the factorisation's and the solve's seconds, the FGMRES
# iterations from x = 0 with a fresh velocity factor, the true relative residual, and
# du_rel = max |u - u_LU| / max |u|.  Seconds are of one invocation (a busy machine inflates
# them; the iterations and errors do not depend on it).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
[ $# -ge 1 ] || { echo "usage: $0 BENCH_STOKES_SCHUR" >&2; exit 2; }
prog=$1
out=${BENCH_OUT:-$root/reports/bench}
mkdir -p "$out"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
polar=(init.concentration=mode init.amplitude=0.9)
# name scene overrides...
cases=(
  "e04_h04 data/scenes/fig2.ini model.eps=0.04 numerics.h_int=0.04"
  "e02_h02 data/scenes/fig2.ini model.eps=0.02 numerics.h_int=0.02"
  "e02_h01 data/scenes/fig2.ini model.eps=0.02 numerics.h_int=0.01"
  "e02_h02_nu0 data/scenes/fig2.ini model.eps=0.02 numerics.h_int=0.02 model.nu=0"
  "visc_e02_h02 data/scenes/fig3-viscosity.ini model.eps=0.02 numerics.h_int=0.02 model.Pe=15"
)
tmp=$(mktemp "$out/stokes_solvers.dat.XXXXXX")
trap 'rm -f "$tmp"' EXIT
{
  echo "# the Stokes system of the third step from the polarised start, one thread (bench/stokes_solvers.sh)"
  echo "# machine: $(nproc --all) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
  echo "# case unknowns method factor_s solve_s total_s its relres du_rel"
} > "$tmp"
for c in "${cases[@]}"; do
  set -- $c
  name=$1 scene=$2
  shift 2
  echo "[stokes_solvers] $name" >&2
  "$prog" "$root/$scene" "${polar[@]}" "$@" --steps 2 --tol 1e-6 --tol 1e-9 2> /dev/null |
    awk -v name="$name" '
      /^# t / { for (i = 1; i <= NF; i++) if ($i == "unknowns") n = $(i + 1); sub(",", "", n) }
      /^lu / { printf "%s %s lu %s %s %s 0 %s 0\n", name, n, $2, $3, $4, $7 }
      /^schur0 / { printf "%s %s block_1e-6 %s %s %s %s %s %s\n", name, n, $2, $3, $4, $5, $7, $8; fac = $2 }
      /^schur_tol/ { t = $1; sub("schur_tol", "", t); printf "%s %s block_%s %s %s %.4f %s %s %s\n", name, n, t, fac, $3, fac + $3, $5, $7, $8 }' >> "$tmp"
done
mv "$tmp" "$out/stokes_solvers.dat"
trap - EXIT
echo "[stokes_solvers] wrote $out/stokes_solvers.dat" >&2
