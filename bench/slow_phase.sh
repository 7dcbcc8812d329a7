#!/usr/bin/env bash
# slow_phase.sh PFCELL: the time step in the slow phase of a Fig. 3 run (docs/time-stepping.md 2c,
# notes/2026-12-24-performance-10.md).  Writes reports/bench/slow_phase.dat.
#
# Scene: data/scenes/fig3-friction.ini at Pe 28.4, seed 1 (the gradient to the right), eps 0.02 on
# h_int 0.02 with the figures' method (adapt_margin 1, remesh_mass conserve, steps of 0.005 to
# t = 0.5), to t = 14: the contraction (t < 3.5, interface Courant number 0.1 to 0.2 at dt 0.01),
# then the slow growth of the response (0.01 to 0.03).  Variants, as overrides on top:
#   euler_dt0.01       the figures' step
#   euler_dt0.02/0.04  the same at twice and four times the step
#   euler_c0.1         whole steps of 0.05, split into up to 5 sub-steps by numerics.substep_courant 0.1
#   bdf2_dt0.01        bdf2 from t = 0 at dt 0.01: the reference (within about 1% of the Richardson
#                      extrapolation of the two Euler runs); bdf2_dt0.02 the same at twice the step
#   bdf2h_c0.1/_c0.2   bdf2 at dt 0.02, split into two Euler sub-steps of 0.01 where the Courant
#                      number of the step's starting velocity exceeds 0.1 (0.2): level bdf2h of
#                      reproduce/figures/fig3.ini
#   bdf2h_dt0.04       bdf2 at dt 0.04, up to four Euler sub-steps, bound 0.1
#   euler_reuse11      the figures' step with the solves reusing factors (numerics.solver = reuse,
#                      krylov_tol 1e-11, krylov_max_its 40: fig3.ini's method_reuse, decisions 32)
# Columns: sub-steps (the UMFPACK factorisations of timing.dat, three per sub-step), wall seconds
# and seconds per simulated time unit (one thread, as measured: runs beside other processes are
# slower, compare sub-steps across machines), u_cell and c_R - c_L at t = 6 and 12 with their
# errors against bdf2_dt0.01, and lambda, the least-squares slope of ln |c_R - c_L| over the table
# rows in [4, 12]; status: finished, or stopped (by a guard: end_t is its last table row, the
# values nan).
# Runs go to $BENCH_RUNS (default build/bench-slow); a finished run is not repeated.
# BENCH_VARIANTS="a b ...": only these variants (with BENCH_OUT elsewhere, so that the committed
# table is not replaced by a partial one).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
[ $# -ge 1 ] || { echo "usage: $0 PFCELL" >&2; exit 2; }
pfcell=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
T=${BENCH_T:-14} # a shorter end time, only to check the script itself
runs=${BENCH_RUNS:-$root/build/bench-slow}
out=${BENCH_OUT:-$root/reports/bench}
mkdir -p "$runs" "$out"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
log() { echo "[bench-slow] $*" >&2; }

scene=(model.Pe=28.4 init.seed=1 model.eps=0.02 numerics.h_int=0.02 "numerics.t_end=$T"
       numerics.adapt_margin=1 numerics.remesh_mass=conserve numerics.start_time=0.5 numerics.start_substeps=2)
names=(euler_dt0.01 euler_dt0.02 euler_dt0.04 euler_c0.1 bdf2_dt0.01 bdf2_dt0.02 bdf2h_c0.1 bdf2h_c0.2 bdf2h_dt0.04 euler_reuse11)
if [ -n "${BENCH_VARIANTS:-}" ]; then
  read -r -a names <<< "$BENCH_VARIANTS"
fi
declare -A over=(
  [euler_dt0.01]=""
  [euler_dt0.02]="numerics.dt=0.02"
  [euler_dt0.04]="numerics.dt=0.04"
  [euler_c0.1]="numerics.dt=0.05 numerics.start_substeps=10 numerics.substep_courant=0.1 numerics.max_substeps=5"
  [bdf2_dt0.01]="numerics.time_scheme=bdf2 numerics.start_time=0"
  [bdf2_dt0.02]="numerics.time_scheme=bdf2 numerics.dt=0.02 numerics.start_time=0"
  [bdf2h_c0.1]="numerics.time_scheme=bdf2 numerics.dt=0.02 numerics.start_substeps=4 numerics.substep_courant=0.1 numerics.max_substeps=2"
  [bdf2h_c0.2]="numerics.time_scheme=bdf2 numerics.dt=0.02 numerics.start_substeps=4 numerics.substep_courant=0.2 numerics.max_substeps=2"
  [bdf2h_dt0.04]="numerics.time_scheme=bdf2 numerics.dt=0.04 numerics.start_substeps=8 numerics.substep_courant=0.1 numerics.max_substeps=4"
  [euler_reuse11]="numerics.solver=reuse numerics.krylov_tol=1e-11 numerics.krylov_max_its=40"
)

for n in "${names[@]}"; do
  [ -n "${over[$n]+set}" ] || { log "unknown variant '$n' (BENCH_VARIANTS); known: ${!over[*]}"; exit 2; }
done
for n in "${names[@]}"; do
  dir=$runs/$n
  if [ -f "$dir/run_status.txt" ] && grep -q '^\(finished\|stopped\)' "$dir/run_status.txt"; then
    log "$n: done before ($(cut -d' ' -f1-2 "$dir/run_status.txt"))"
    continue
  fi
  restart=()
  [ -f "$dir/checkpoint.h5" ] && restart=(--restart "$dir/checkpoint.h5")
  log "$n: ${over[$n]}"
  # a guard's stop (exit 3) is a result of this benchmark, not a failure of it
  # shellcheck disable=SC2086
  "$pfcell" run "$root/data/scenes/fig3-friction.ini" "${scene[@]}" ${over[$n]} --out "$dir" --quiet "${restart[@]}" ||
    [ $? -eq 3 ] || { log "$n: pfcell failed"; exit 1; }
done

# one row per run: name end_t substeps seconds u6 d6 u12 d12 lambda (nan where not reached)
row() {
  awk -v n="$1" -v T="$T" 'FNR == NR { if (!/^#/) { fs += $14; sec += $13 }; next }
    !/^#/ { t = $2; d = $11 - $10; last = t
      if (t >= 3.999 && t <= 12.001) { y = log(d < 0 ? -d : d); k++; sx += t; sy += y; sxx += t * t; sxy += t * y }
      if (t > 5.999 && t < 6.001) { u6 = $5; d6 = d }
      if (t > 11.999 && t < 12.001) { u12 = $5; d12 = d } }
    END { lam = (last >= 12 - 1e-9 && k > 2) ? sprintf("%.4f", (k * sxy - sx * sy) / (k * sxx - sx * sx)) : "nan"
      printf "%s %g %.0f %.1f %s %s %s %s %s\n", n, last, fs / 3, sec,
        u6 == "" ? "nan" : u6, d6 == "" ? "nan" : d6, u12 == "" ? "nan" : u12, d12 == "" ? "nan" : d12, lam }' \
    "$runs/$1/timing.dat" "$runs/$1/timeseries.dat"
}
tmp=$(mktemp "$out/slow_phase.dat.XXXXXX")
trap 'rm -f "$tmp" "$tmp.rows"' EXIT
for n in "${names[@]}"; do echo "$(row "$n") $(cut -d' ' -f1 "$runs/$n/run_status.txt")"; done > "$tmp.rows"
awk -v T="$T" -v host="$(uname -m), $(getconf _NPROCESSORS_ONLN) cores" '
  NR == FNR { if ($1 == "bdf2_dt0.01") { ru6 = $5; rd6 = $6; ru12 = $7; rd12 = $8 }; if ($1 == "euler_dt0.01") sub01 = $3; next }
  FNR == 1 { print "# the slow phase of a Fig. 3 run (bench/slow_phase.sh): fig3-friction.ini, Pe 28.4, seed 1, eps 0.02 on h_int 0.02, to t = " T
             print "# machine: " host "; one thread; seconds: each run as it ran (not comparable between runs made under different loads; sub-steps are)"
             print "# errors (%) against bdf2_dt0.01; lambda: slope of ln|c_R - c_L| over the rows in [4, 12]"
             print "# name end_t substeps seconds s_per_time u6 dc6 u12 dc12 err_u6 err_dc6 err_u12 err_dc12 lambda status" }
  # a reuse run factorises less than three times per sub-step: its sub-steps are those of euler_dt0.01
  $1 ~ /reuse/ { $3 = sub01 }
  { eu6 = ($5 == "nan" || ru6 == "") ? "nan" : sprintf("%.2f", 100 * ($5 - ru6) / ru6)
    ed6 = ($6 == "nan" || rd6 == "") ? "nan" : sprintf("%.2f", 100 * ($6 - rd6) / rd6)
    eu12 = ($7 == "nan" || ru12 == "") ? "nan" : sprintf("%.2f", 100 * ($7 - ru12) / ru12)
    ed12 = ($8 == "nan" || rd12 == "") ? "nan" : sprintf("%.2f", 100 * ($8 - rd12) / rd12)
    spt = $2 > 0 ? sprintf("%.1f", $4 / $2) : "nan"
    print $1, $2, $3, $4, spt, $5, $6, $7, $8, eu6, ed6, eu12, ed12, $9, $10 }' "$tmp.rows" "$tmp.rows" > "$tmp"
rm -f "$tmp.rows"
mv "$tmp" "$out/slow_phase.dat"
trap - EXIT
log "wrote $out/slow_phase.dat"
