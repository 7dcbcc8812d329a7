#!/usr/bin/env bash
# Speed against accuracy for Fig. 2 (make reproduce-fig2-ladder): the fig2.ini scene (seed 1)
# at a ladder of resolutions, each to T (default 8, when the speed is established; LADDER_T
# overrides), then reports/fig2/convergence.dat and convergence.png.
#   usage: fig2_ladder.sh PFCELL OUTDIR [GNUPLOT]
# Every run is a pfcell run with its own checkpoint: an interrupted ladder continues where it
# stopped (runs that reached T are not repeated).  Columns of convergence.dat:
#   h_int dt eps ndof wall_s u_cell_end rel_diff_to_finest
# and reports/fig2/channel.dat: the default resolution (CHANNEL_RES, "eps h_int dt") in a
# channel of length 16 against 12, u_cell at T and the relative change.
# ndof: Stokes unknowns at T; wall_s: the sum of the step times (from timeseries.dat, each row's
# step time for the steps since the previous row); rel_diff_to_finest: |u - u_finest| / |u_finest|
# with the last ladder entry as the finest.
set -euo pipefail
PFCELL=${1:?usage: fig2_ladder.sh PFCELL OUTDIR [GNUPLOT]}
OUT=${2:?usage: fig2_ladder.sh PFCELL OUTDIR [GNUPLOT]}
GNUPLOT=${3:-gnuplot}
T=${LADDER_T:-8}
HERE=$(cd "$(dirname "$0")" && pwd)
SCENE="$HERE/../data/scenes/fig2.ini"
mkdir -p "$OUT/ladder"
# eps h_int dt, coarse to fine; the last is the finest: the paper's resolution (dt is refined at
# h_int = 0.01, where a run costs a quarter as much).  Cost on 2 cores: about 6.5 core-hours.
LADDER=${LADDER:-"0.04 0.02 0.02
0.04 0.02 0.01
0.02 0.01 0.02
0.02 0.01 0.01
0.02 0.01 0.005
0.02 0.0069 0.01
0.02 0.00552 0.01"}

JOBS=${LADDER_JOBS:-2} # runs side by side (each solver process is single-threaded apart from BLAS)

# run (or continue) one rung to T: run_rung DIR pfcell-arguments...
run_rung() {
  local dir=$1 dt=$2
  shift 2
  local last_t
  last_t=$(awk '!/^#/ && NF >= 13 {t = $2} END {print t + 0}' "$dir/timeseries.dat" 2>/dev/null || echo 0)
  if awk -v t="$last_t" -v T="$T" -v dt="$dt" 'BEGIN {exit !(t < T - dt / 2)}'; then
    if [ -f "$dir/checkpoint.h5" ]; then
      echo "ladder: $dir: continuing from t = $last_t" >&2
      "$PFCELL" "$@" --out "$dir" --quiet --restart "$dir/checkpoint.h5"
    else
      echo "ladder: $dir: running to t = $T" >&2
      "$PFCELL" "$@" --out "$dir" --quiet
    fi
  fi
}

common=("output.field_interval=$T" "output.table_interval=0.1" "numerics.t_end=$T")
read -r ceps ch cdt <<< "${CHANNEL_RES:-0.02 0.01 0.01}"
cdir="$OUT/ladder/length16_eps${ceps}_h${ch}_dt${cdt}"
pids=()
while read -r eps h dt; do
  [ -z "$eps" ] && continue
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  run_rung "$OUT/ladder/eps${eps}_h${h}_dt${dt}" "$dt" run "$SCENE" "model.eps=$eps" "numerics.h_int=$h" \
    "numerics.dt=$dt" "${common[@]}" &
  pids+=($!)
done <<< "$LADDER"
# channel length: the default resolution in a channel of length 16 against 12
while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
run_rung "$cdir" "$cdt" run "$SCENE" "domain.length=16" "model.eps=$ceps" "numerics.h_int=$ch" "numerics.dt=$cdt" \
  "${common[@]}" &
pids+=($!)
fail=0
for p in "${pids[@]}"; do wait "$p" || fail=1; done
[ "$fail" = 0 ] || { echo "ladder: a run failed" >&2; exit 1; }

rows=()
while read -r eps h dt; do
  [ -z "$eps" ] && continue
  rows+=("$(awk -v h="$h" -v dt="$dt" -v eps="$eps" '!/^#/ && NF >= 13 {
      w += $13 * ($1 - prev); prev = $1; u = $5; n = $12 }
      END {printf "%s %s %s %d %.1f %.8e\n", h, dt, eps, n, w, u}' "$OUT/ladder/eps${eps}_h${h}_dt${dt}/timeseries.dat")")
done <<< "$LADDER"

fin=$(printf '%s\n' "${rows[@]}" | tail -n 1 | awk '{print $6}')
tmp="$OUT/convergence.dat.tmp"
{
  echo "# Fig. 2 speed against accuracy: fig2.ini (seed 1) to t = $T at each resolution (reproduce/fig2_ladder.sh)"
  echo "# finest: the last row; rel_diff_to_finest = |u_cell_end - u_finest| / |u_finest|"
  echo "# h_int dt eps ndof wall_s u_cell_end rel_diff_to_finest"
  printf '%s\n' "${rows[@]}" | awk -v f="$fin" '{d = $6 - f; if (d < 0) d = -d; printf "%s %.3e\n", $0, d / (f < 0 ? -f : f)}'
} > "$tmp"
mv "$tmp" "$OUT/convergence.dat"

u12=$(awk '!/^#/ && NF >= 13 {u = $5} END {printf "%.8e", u}' "$OUT/ladder/eps${ceps}_h${ch}_dt${cdt}/timeseries.dat")
u16=$(awk '!/^#/ && NF >= 13 {u = $5} END {printf "%.8e", u}' "$cdir/timeseries.dat")
{
  echo "# Fig. 2 channel length: u_cell at t = $T, eps $ceps, h_int $ch, dt $cdt (reproduce/fig2_ladder.sh)"
  echo "# length u_cell_end rel_diff_to_length_12"
  echo "12 $u12 0"
  awk -v a="$u12" -v b="$u16" 'BEGIN {d = b - a; if (d < 0) d = -d; printf "16 %s %.3e\n", b, d / (a < 0 ? -a : a)}'
} > "$OUT/channel.dat.tmp"
mv "$OUT/channel.dat.tmp" "$OUT/channel.dat"
"$GNUPLOT" -e "dir='$OUT'" "$HERE/fig2_ladder.gp"
echo "ladder: $OUT/convergence.dat, $OUT/convergence.png, $OUT/channel.dat" >&2
