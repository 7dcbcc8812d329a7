#!/usr/bin/env bash
# Speed against accuracy for Fig. 2 (make reproduce-fig2-ladder): the fig2.ini scene at a ladder
# of resolutions, then a table of the speed at each rung against the finest, and its chart.
#   usage: fig2_ladder.sh PFCELL OUTDIR [GNUPLOT [FIG2_COLUMN]]
# Two methods (LADDER_METHOD):
#   figures (default): fig2.ini as it is, the figures' method (docs/decisions.md 23: h_int = eps,
#     adapt_margin 1, remesh_mass conserve, two sub-steps per step before t = 0.5); its rungs
#     refine h_int from eps to eps/2.9 and its runs and tables carry the suffix _d23
#     (ladder_polar_d23/, convergence_d23.dat, channel_polar_d23.dat); polar start only
#   old: the step every rung ran until 2026-12-20 (scripts/old_step.sh pinned: adapt_margin 2,
#     remesh_mass interpolate, no sub-stepped start), the committed ladder_polar/, ladder/,
#     convergence.dat, convergence_noise.dat and channel*.dat
# Two protocols (LADDER_START):
#   polar (default): the paper's own eps study (its appendix): every rung starts from the same
#     polarised 1-mode concentration c = 1 + A cos(theta) (A = LADDER_AMP, default 0.9; the
#     myosin-rich end is the right one, so the cell moves left) and runs to T = LADDER_T
#     (default 2).  The speed is about 0.68 from t = 0.2 on (not steady: it creeps up, 0.76 at
#     t = 4, as the front nears the channel opening), and u_cell_end is the mean of u_cell over the last time unit, [T - 1, T]
#     (trapezoid rule over the table rows, every 0.1), which averages its slow oscillation
#     (about 3%).  Runs: OUTDIR/ladder_polar/,
#     table OUTDIR/convergence.dat and convergence.png.
#   noise: the figure's own start (seed 1 noise) to T = LADDER_T (default 15).  From noise the
#     speed at T is still growing exponentially, so it magnifies small changes of the growth
#     rate; the eps 0.02 rungs finer than the default need 3.5 to 6 hours to t = 15.  Runs:
#     OUTDIR/ladder/, table OUTDIR/convergence_noise.dat (T = 15) or convergence_noise_tT.dat,
#     u_cell_end = u_cell at T.  The rung eps 0.02, h_int 0.01, dt 0.01 is the figure's case I
#     as it was run until 2026-12-20 (OUTDIR/h0.01/caseI; the figure now runs the method of
#     docs/decisions.md 23), the one at fig2-coarse.ini's resolution is OUTDIR/../fig2-coarse/caseI;
#     both are used as they are when they have reached T.
# The channel-length check: one rung (CHANNEL_RES, "eps h_int dt") rerun with other channel
# ends and lengths (CHANNEL_CASES, lines "ends length"), against the rung itself (open ends,
# length 12): table OUTDIR/channel_polar.dat (polar; default rung 0.02 0.01 0.01, cases open 24,
# closed 12, closed 24) or OUTDIR/channel.dat (noise, T = 15; rung 0.04 0.02 0.02, case open 24),
# columns ends length u_cell_end rel_diff_to_open_12, u_cell_end as in the ladder's table.
# With FIG2_COLUMN (reproduce/fig2_column.c) it also tabulates the fluid column of every channel
# case at T (OUTDIR/CHT_column.dat: axis velocity and pressure gradient of the column on either
# side of the cell, their Poiseuille ratio, the pressure difference across the cell).
# Every run is a pfcell run with its own checkpoint: an interrupted ladder continues where it
# stopped (runs that reached T are not repeated).  A run whose run_status.txt says a guard
# stopped it (or it failed) is not rerun and is listed as failed, never tabulated.
# Columns of the table:
#   h_int dt eps ndof wall_s u_cell_end rel_diff_to_finest
# ndof: Stokes unknowns at T; wall_s: the sum of the step times (from timeseries.dat, each row's
# step time for the steps since the previous row); rel_diff_to_finest: |u - u_finest| / |u_finest|
# with the last ladder entry as the finest.
# LADDER_RUN=0 starts no run and tabulates what the runs have reached: rows only for the rungs
# that reached T, the finest of those as the reference (named in the header), and a comment line
# for each rung still short of T.
set -euo pipefail
PFCELL=${1:?usage: fig2_ladder.sh PFCELL OUTDIR [GNUPLOT]}
OUT=${2:?usage: fig2_ladder.sh PFCELL OUTDIR [GNUPLOT]}
GNUPLOT=${3:-gnuplot}
COLUMN=${4:-}
START=${LADDER_START:-polar}
# everything that depends on the protocol: T, the run directory, the table (TAB), the channel
# table (CHT) with its rung (CRES) and cases (CCASES), MEAN (1: u_cell_end is the mean over [T - 1, T]), the extra run
# arguments (INIT), the table's header lines (DESC) and the chart's title (WHAT)
case "$START" in
  polar)
    T=${LADDER_T:-2} AMP=${LADDER_AMP:-0.9} RUNS=ladder_polar TAB=convergence CHT=channel_polar MEAN=1
    CRES="0.02 0.01 0.01" CCASES="open 24
closed 12
closed 24"
    INIT=("init.concentration=mode" "init.amplitude=$AMP")
    DESC="# Fig. 2 speed against accuracy: fig2.ini from the polarised start c = 1 + $AMP cos(theta) to t = $T at each resolution (reproduce/fig2_ladder.sh)
# u_cell_end: the mean of u_cell over t in [$(awk -v T="$T" 'BEGIN {print T - 1}'), $T]"
    WHAT="polarised start: mean speed over the last time unit to t = $T" ;;
  noise)
    T=${LADDER_T:-15} RUNS=ladder MEAN=0 INIT=()
    if [ "$T" = 15 ]; then TAB=convergence_noise CHT=channel
    else TAB=convergence_noise_t$T CHT=channel_t$T; fi
    CRES="0.04 0.02 0.02" CCASES="open 24"
    DESC="# Fig. 2 speed against accuracy: fig2.ini (seed 1) to t = $T at each resolution (reproduce/fig2_ladder.sh)
# u_cell_end: u_cell at t = $T"
    WHAT="from noise: cell speed at t = $T" ;;
  *) echo "fig2_ladder.sh: LADDER_START is '$START'; expected polar or noise" >&2; exit 2 ;;
esac
METHOD=${LADDER_METHOD:-figures}
case "$METHOD" in
  figures) RUNS=${RUNS}_d23 TAB=${TAB}_d23 CHT=${CHT}_d23 ;;
  old) ;;
  *) echo "fig2_ladder.sh: LADDER_METHOD is '$METHOD'; expected figures or old" >&2; exit 2 ;;
esac
HERE=$(cd "$(dirname "$0")" && pwd)
# relative to the working directory, so the runs' scene.ini (committed) names no machine path
SCENE=$(realpath --relative-to=. "$HERE/../data/scenes/fig2.ini")
mkdir -p "$OUT/$RUNS"
# eps h_int dt, coarse to fine; the last is the finest: the paper's resolution (dt is refined at
# h_int = 0.01, where a run costs a quarter as much).  noise: about 25 core-hours to t = 15;
# polar: about 4 core-hours to t = 2, and 1 more for the channel cases (dt is refined to 0.0025
# for an observed order in time).
# The eps 0.02 rungs start at h_int 0.01 = eps/2 (the scene rule until 2026-12-16; h_int = eps is
# allowed now, docs/decisions.md 12; h_int 0.02 and 0.015 are the eps 0.04 and 0.03 rungs).  Two settings are not on the polar ladder because the strong
# start is unstable with them (dt > h_int; docs/decisions.md, 13): dt 0.02 at eps 0.02
# (h_int 0.01), and eps 0.01 (h_int 0.005, the paper's smallest eps, its Fig. 7) at dt 0.01,
# which blows up within 10 steps; eps 0.01 is stable at dt 0.0025 but costs about 16 s per step.
# The figures' method (decisions 23) runs h_int = eps: its polar ladder refines h_int from eps to
# eps/2.9 at dt 0.01 and dt from 0.01 to 0.0025 at h_int = eps, at eps 0.04, 0.03, 0.02; its
# channel rung is the figure's own (0.02 0.02 0.01).  The noise ladder is the old method's only
# (its finer rungs cost 1 to 6 core-hours each to t = 15; the figure's own runs, reports/fig2/caseI
# and caseII, are the figures' method at its rung).
if [ "$METHOD" = figures ]; then
  if [ "$START" = noise ]; then
    echo "fig2_ladder.sh: the noise ladder runs the old step only (LADDER_METHOD=old); the figures' method runs the polar ladder" >&2
    exit 2
  fi
  CRES="0.02 0.02 0.01"
  LADDER=${LADDER:-"0.04 0.04 0.01
0.03 0.03 0.01
0.02 0.02 0.01
0.02 0.02 0.005
0.02 0.02 0.0025
0.02 0.01 0.01
0.02 0.0069 0.01"}
elif [ "$START" = polar ]; then
  LADDER=${LADDER:-"0.04 0.02 0.02
0.03 0.015 0.01
0.02 0.01 0.01
0.02 0.01 0.005
0.02 0.01 0.0025
0.02 0.0069 0.01
0.02 0.00552 0.01"}
else
  LADDER=${LADDER:-"0.04 0.02 0.02
0.04 0.02 0.01
0.04 0.014 0.02
0.02 0.01 0.01
0.02 0.01 0.005
0.02 0.0069 0.01
0.02 0.00552 0.01"}
fi

# with_rel COL REF: append |$COL - REF| / |REF| to every line of standard input
with_rel() {
  awk -v c="$1" -v f="$2" '{d = $c - f; if (d < 0) d = -d; printf "%s %.3e\n", $0, d / (f < 0 ? -f : f)}'
}
# run_stats DIR DT: "ndof wall_s u_cell_end" of a run that reached T: ndof at T, the sum of the
# step times, and u_cell at T (noise) or its mean over [T - 1, T] (polar; trapezoid rule)
run_stats() {
  awk -v dt="$2" -v T="$T" -v mean="$MEAN" '!/^#/ && NF >= 13 && $2 <= T + dt / 2 {
      w += $NF * ($1 - prev); prev = $1; u = $5; n = $12
      if ($2 >= T - 1 - dt / 2) { if (have) { I += 0.5 * (u + pu) * ($2 - pt); L += $2 - pt }; have = 1 }
      pu = u; pt = $2 }
      END {if (mean) u = I / L; printf "%d %.1f %.8e\n", n, w, u}' "$1/timeseries.dat"
}

RUN=${LADDER_RUN:-1}
JOBS=${LADDER_JOBS:-2} # runs side by side, each single-threaded (the two-thread step is bitwise the
# one-thread step, solver/step/step.c; wall_s is then the one-thread cost)
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}

# failed DIR: the run's run_status.txt (solver/run/run.h) says a guard stopped it or it failed
failed() { [ -f "$1/run_status.txt" ] && head -n 1 "$1/run_status.txt" | grep -qE '^(stopped|error)'; }
# reached DIR DT: the run in DIR has not failed and has a table row at t >= T - DT/2
reached() {
  failed "$1" && return 1
  awk -v T="$T" -v dt="$2" '!/^#/ && NF >= 13 {t = $2} END {exit !(t + 0 >= T - dt / 2)}' "$1/timeseries.dat" \
    2>/dev/null
}
# run (or continue) one rung to T: run_rung DIR DT pfcell-arguments...
run_rung() {
  local dir=$1 dt=$2
  shift 2
  reached "$dir" "$dt" && return 0
  if failed "$dir"; then
    echo "ladder: $dir: failed earlier, not rerun: $(head -n 1 "$dir/run_status.txt")" >&2
    return 3
  fi
  if [ -f "$dir/checkpoint.h5" ]; then
    echo "ladder: $dir: continuing from its checkpoint" >&2
    "$PFCELL" "$@" --out "$dir" --quiet --restart "$dir/checkpoint.h5"
  else
    echo "ladder: $dir: running to t = $T" >&2
    "$PFCELL" "$@" --out "$dir" --quiet
  fi
}
# the directory of a rung: from noise, the figure's own case I run where it is the same computation
rung_dir() {
  local eps=$1 h=$2 dt=$3 r="$START $1 $2 $3"
  if [ "$r" = "noise 0.02 0.01 0.01" ] && reached "$OUT/h0.01/caseI" "$dt"; then echo "$OUT/h0.01/caseI"
  elif [ "$r" = "noise 0.04 0.02 0.02" ] && reached "$OUT/../fig2-coarse/caseI" "$dt"; then
    echo "$OUT/../fig2-coarse/caseI"
  else echo "$OUT/$RUNS/eps${eps}_h${h}_dt${dt}"; fi
}

# LADDER_METHOD=old pins the step the rungs of ladder_polar/ and ladder/ ran (fig2.ini's own
# method since 2026-12-20 adds a sub-stepped start, adapt_margin 1 and remesh_mass conserve:
# docs/decisions.md 23); the figures' method is fig2.ini's own
STEP=()
if [ "$METHOD" = old ]; then . "$HERE/../scripts/old_step.sh"; STEP=("${OLD_STEP[@]}"); fi
common=("output.field_interval=$T" "output.table_interval=0.1" "numerics.t_end=$T" ${STEP[@]+"${STEP[@]}"}
        ${INIT[@]+"${INIT[@]}"})
read -r ceps ch cdt <<< "${CHANNEL_RES:-$CRES}"
CCASES=${CHANNEL_CASES:-$CCASES}
# the run directory of a channel case: chan_dir ENDS LENGTH (open ends: lengthL_..., as before)
chan_dir() {
  local tag="length$2"
  [ "$1" = open ] || tag="$1_length$2"
  echo "$OUT/$RUNS/${tag}_eps${ceps}_h${ch}_dt${cdt}"
}
pids=()
[ "$RUN" = 0 ] && LADDER_RUNS="" || LADDER_RUNS=$LADDER
while read -r eps h dt; do
  [ -z "$eps" ] && continue
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  run_rung "$(rung_dir "$eps" "$h" "$dt")" "$dt" run "$SCENE" "model.eps=$eps" "numerics.h_int=$h" \
    "numerics.dt=$dt" "${common[@]}" &
  pids+=($!)
done <<< "$LADDER_RUNS"
# channel length: the channel rung with other ends and lengths
[ "$RUN" = 0 ] && CRUNS="" || CRUNS=$CCASES
while read -r ends len; do
  [ -z "$ends" ] && continue
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  run_rung "$(chan_dir "$ends" "$len")" "$cdt" run "$SCENE" "boundary.ends=$ends" "domain.length=$len" \
    "model.eps=$ceps" "numerics.h_int=$ch" "numerics.dt=$cdt" "${common[@]}" &
  pids+=($!)
done <<< "$CRUNS"
fail=0
for p in "${pids[@]}"; do wait "$p" || fail=1; done
[ "$fail" = 0 ] || { echo "ladder: a run failed" >&2; exit 1; }

rows=() short=()
while read -r eps h dt; do
  [ -z "$eps" ] && continue
  d=$(rung_dir "$eps" "$h" "$dt")
  if failed "$d"; then
    short+=("# failed: eps $eps h_int $h dt $dt: $(head -n 1 "$d/run_status.txt")")
    continue
  fi
  if ! reached "$d" "$dt"; then
    short+=("$(awk -v r="eps $eps h_int $h dt $dt" '!/^#/ && NF >= 13 {t = $2; u = $5
        d = $3 - 1; if (d < 0) d = -d; if (d > dv) dv = d}
      END {if (t == "") print "# not started: " r
        else printf "# short of T: %s at t = %s, u_cell %s, volume drift up to %.2g\n", r, t, u, dv}' \
      "$d/timeseries.dat" 2>/dev/null || echo "# not started: eps $eps h_int $h dt $dt")")
    continue
  fi
  rows+=("$h $dt $eps $(run_stats "$d" "$dt")")
done <<< "$LADDER"
[ "${#rows[@]}" -ge 1 ] || { echo "ladder: no rung has reached t = $T" >&2; exit 1; }
[ "$RUN" != 0 ] && [ "${#short[@]}" -gt 0 ] && { echo "ladder: a run stopped short of t = $T" >&2; exit 1; }

fin=$(printf '%s\n' "${rows[@]}" | tail -n 1 | awk '{print $6}')
tmp="$OUT/$TAB.dat.tmp"
{
  echo "$DESC"
  echo "# method: $METHOD (LADDER_METHOD; figures: fig2.ini as it is, docs/decisions.md 23; old: scripts/old_step.sh pinned)"
  if [ "${#short[@]}" -gt 0 ]; then
    echo "# PARTIAL LADDER: the reference is the finest rung that has reached t = $T, not the ladder's finest"
    printf '%s\n' "${short[@]}"
  fi
  echo "# finest: the last row; rel_diff_to_finest = |u_cell_end - u_finest| / |u_finest|"
  echo "# h_int dt eps ndof wall_s u_cell_end rel_diff_to_finest"
  printf '%s\n' "${rows[@]}" | with_rel 6 "$fin"
} > "$tmp"
mv "$tmp" "$OUT/$TAB.dat"

c12=$(rung_dir "$ceps" "$ch" "$cdt")
if reached "$c12" "$cdt"; then
  u12=$(run_stats "$c12" "$cdt" | awk '{print $3}')
  crow=() cshort=0 cdirs=("$c12")
  while read -r ends len; do
    [ -z "$ends" ] && continue
    cd_=$(chan_dir "$ends" "$len")
    if reached "$cd_" "$cdt"; then
      crow+=("$ends $len $(run_stats "$cd_" "$cdt" | awk '{print $3}')")
      cdirs+=("$cd_")
    else cshort=1; fi
  done <<< "$CCASES"
  {
    echo "# Fig. 2 channel ends and length: the rung eps $ceps, h_int $ch, dt $cdt; u_cell_end as in $TAB.dat (reproduce/fig2_ladder.sh); method: $METHOD"
    [ "$cshort" = 0 ] || echo "# PARTIAL: a channel case has not reached t = $T"
    echo "# ends length u_cell_end rel_diff_to_open_12"
    echo "open 12 $u12 0"
    [ "${#crow[@]}" = 0 ] || printf '%s\n' "${crow[@]}" | with_rel 3 "$u12"
  } > "$OUT/$CHT.dat.tmp"
  mv "$OUT/$CHT.dat.tmp" "$OUT/$CHT.dat"
  echo "ladder: $OUT/$CHT.dat" >&2
  # the column table reads each run's fields.h5, which git does not keep: on a fresh clone the
  # committed table stays as it is until the channel runs are made again
  nofields=""
  for d in "${cdirs[@]}"; do [ -f "$d/fields.h5" ] || nofields=$d; done
  if [ -n "$COLUMN" ] && [ -z "$nofields" ]; then
    "$COLUMN" "$OUT/${CHT}_column.dat" "${cdirs[@]}"
    echo "ladder: $OUT/${CHT}_column.dat" >&2
  elif [ -n "$COLUMN" ]; then
    echo "ladder: $nofields has no fields.h5 (not kept in git): ${CHT}_column.dat not rewritten" >&2
  fi
else
  echo "ladder: channel check: the rung eps $ceps h_int $ch dt $cdt has not reached t = $T, no $CHT.dat" >&2
fi
# the chart needs two rungs (the finest has no difference to plot)
if [ "${#rows[@]}" -ge 2 ]; then "$GNUPLOT" -e "dir='$OUT'; tab='$TAB'; what='$WHAT'" "$HERE/fig2_ladder.gp"; fi
echo "ladder: $OUT/$TAB.dat, $OUT/$TAB.png" >&2
