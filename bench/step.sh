#!/usr/bin/env bash
# step.sh PFCELL [quick|full]: seconds per step and per simulated time unit of the Fig. 2 scene,
# today's method against the new one, one run after the other, with their accuracy against a
# reference run of the same rung.  Writes reports/bench/step.dat and step.png (quick) or
# step_full.dat and step_full.png (full) (bench/step.gp).
#
# Scene: data/scenes/fig2.ini from the polarised start c = 1 + 0.9 cos(theta), to T = 0.5
# (quick) or 2 (full).  Rungs (eps, dt): coarse (0.04, 0.02), coarse_dt01 (0.04, 0.01) and default
# (0.02, 0.01).  From this start dt 0.02 is beyond the split step's stable step at eps 0.04 (u_cell
# rings between +0.4 and -1.6 with both methods, notes/2026-12-20-performance-5.md), so the coarse
# rung's accuracy is compared at dt 0.01 as well; the new method also runs it at dt 0.005
# (coarse_dt005: about today's cost per time unit at dt 0.01, an equal-cost comparison).
# Methods, as scene overrides on top of the rung:
#   today  numerics.solver = direct, h_int = eps/2 (the rule until 2026-12), adapt_margin 2,
#          remesh_mass interpolate, no sub-stepped start (pinned: fig2.ini runs the new method)
#   new    $NEW_METHOD with h_int = eps * $NEW_H_RATIO on $NEW_THREADS threads (OMP_NUM_THREADS:
#          Cahn-Hilliard beside the Stokes matrix, solver/step/step.c; bitwise the one-thread result)
#          (docs/time-stepping.md, notes/2026-12-16-performance.md); NEW_METHOD defaults to
#          numerics.solver = direct with numerics.remesh_mass = conserve (decisions 22), the
#          fine band reaching 1 eps beyond the interface instead of 2 (adapt_margin) and the
#          steps before t = 0.5 taken as two sub-steps each (start_time, start_substeps;
#          docs/time-stepping.md 2b, notes/2026-12-20-performance-5.md); the sub-steps are in the
#          seconds of every measure (s_step and s_per_time count the steps, not the sub-steps)
# plus the scaling runs: today at the paper's h_int 5.52e-3 and new at h_int = eps/2 (default
# rung), so each method has three sizes for the fitted exponent of the chart.
# Third method, issue 34's baseline: base = $BASE_METHOD (default: the new method with
# numerics.memory = system and numerics.cholesky = auto, i.e. the figures' method as it ran
# before 2026-12-24, notes/2026-12-24-performance-8.md and -9.md) at the default rung (h_int = eps * $NEW_H_RATIO), at
# h_int = eps/2 (scale) and at the paper's h_int 5.52e-3 (paper), beside new at the paper's mesh,
# so that new/base is measured at the figures' rung, at r02 and at the paper's resolution.
# Fourth method, reuse = $REUSE_METHOD (default: the new method with the solves of the Fig. 3 and
# Fig. 6 ensembles, numerics.solver = reuse at krylov_tol 1e-11, decisions 32) at the same three
# sizes as base (REUSE_METHOD=none: not run).
# BASE_PFCELL=path: the base rows run that binary instead (a build of the code as it was when
# issue 34 was filed, so that base is the baseline itself, not the new code with two keys set
# back); BASE_METHOD then defaults to $NEW_METHOD (the keys that build knows), and the base runs are
# named *_basebin; BASE_COMMIT names its commit in the table's header.  BENCH_SET=issue34: only the six rows issue 34 is judged by (default, scale and
# paper, new and base) and the reuse rows (unless REUSE_METHOD=none), into $base_issue34.dat and
# .png, without the h_int = eps/2 rows of issue 17's comparison; the default, all, runs every row.
# Accuracy, against a time-converged reference of the same rung (notes/2026-12-19-time-accuracy.md:
# euler at dt/4 is itself 0.7% and 1.8% off at t = 0.2): the coarse rung's is computed here with
# numerics.time_scheme = bdf2 at dt 0.0025; the default rung's is the committed bdf2 run at
# dt 0.00125 and h_int 0.02 (reports/fig2/ladder_polar/bdf2_eps0.02_h0.02_dt0.00125, to t = 0.5;
# its mesh is 1e-3 from h_int 0.01) where it reaches T, else the ladder's euler run at dt 0.0025
# (eps0.02_h0.01_dt0.0025, to t = 2); the header names the one used.  Measures: the mean of u_cell over the last half of
# [0, T] (rows at multiples of 0.1, as in the ladder's tables), c_R - c_L at T, and the largest |V/V0 - 1| and |m/m0 - 1| of the run.
# Runs go to $BENCH_RUNS (default build/bench-step); a finished run (its last table row at T)
# is not repeated, so an interrupted benchmark continues.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
[ $# -ge 1 ] || { echo "usage: $0 PFCELL [quick|full]" >&2; exit 2; }
pfcell=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
variant=${2:-quick}
case $variant in quick) T=0.5 base=step ;; full) T=2 base=step_full ;; *) echo "step.sh: variant must be quick or full" >&2; exit 2 ;; esac
T=${BENCH_T:-$T} # a shorter end time, only to check the script itself
runs=${BENCH_RUNS:-$root/build/bench-step}/$variant
out=${BENCH_OUT:-$root/reports/bench}
NEW_METHOD=${NEW_METHOD:-numerics.solver=direct numerics.remesh_mass=conserve numerics.start_time=0.5 numerics.start_substeps=2 numerics.adapt_margin=1}
NEW_THREADS=${NEW_THREADS:-2}
BASE_PFCELL=${BASE_PFCELL:-}
if [ -n "$BASE_PFCELL" ]; then
  BASE_PFCELL=$(cd "$(dirname "$BASE_PFCELL")" && pwd)/$(basename "$BASE_PFCELL")
  [ -x "$BASE_PFCELL" ] || { echo "step.sh: BASE_PFCELL $BASE_PFCELL is not an executable" >&2; exit 2; }
  BASE_METHOD=${BASE_METHOD:-$NEW_METHOD}
  bsuf=_basebin
else
  BASE_METHOD=${BASE_METHOD:-$NEW_METHOD numerics.memory=system numerics.cholesky=auto}
  bsuf=_base
fi
BENCH_SET=${BENCH_SET:-all}
case $BENCH_SET in all) ;; issue34) base=${base}_issue34 ;; *) echo "step.sh: BENCH_SET must be all or issue34" >&2; exit 2 ;; esac
NEW_H_RATIO=${NEW_H_RATIO:-1}
REUSE_METHOD=${REUSE_METHOD:-$NEW_METHOD numerics.solver=reuse numerics.krylov_tol=1e-11 numerics.krylov_max_its=40}
unset RUN_PFCELL # set per run below (the base rows' binary); never taken from the caller
mkdir -p "$runs" "$out"
log() { echo "[bench-step] $*" >&2; }
# single-threaded BLAS, as the ensembles run (one process per core); OpenBLAS takes every core otherwise
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}

# the Courant guard warns instead of stopping: the coarse rung at dt 0.02 passes 2 (decisions 15),
# and the benchmark measures cost and error, the stability map classifies
start=(init.concentration=mode init.amplitude=0.9 "numerics.t_end=$T" output.table_interval=0.01
       "output.field_interval=$T" output.checkpoint_interval=0.5 guards.courant_action=warn)

# run NAME overrides...: one pfcell run (skipped when finished, continued when interrupted)
run() {
  local name=$1 dir=$runs/$1
  shift
  if [ -f "$dir/timeseries.dat" ] && awk -v T="$T" '!/^#/ {t = $2} END {exit !(t >= T - 1e-9)}' "$dir/timeseries.dat"; then
    log "$name: done before"
    return
  fi
  local restart=()
  [ -f "$dir/checkpoint.h5" ] && restart=(--restart "$dir/checkpoint.h5")
  log "$name: $*"
  OMP_NUM_THREADS=${RUN_THREADS:-1} "${RUN_PFCELL:-$pfcell}" run "$root/data/scenes/fig2.ini" "${start[@]}" "$@" --out "$dir" --quiet "${restart[@]}"
}

half() { awk -v a="$1" 'BEGIN {print a / 2}'; }
# today's method, every key it depends on pinned (fig2.ini itself runs the new one since 2026-12-20)
. "$root/scripts/old_step.sh"
today=(numerics.solver=direct "${OLD_STEP[@]}")

# rung NAME EPS DT
declare -A EPS DT
EPS[coarse]=0.04; DT[coarse]=0.02
EPS[coarse_dt01]=0.04; DT[coarse_dt01]=0.01
EPS[default]=0.02; DT[default]=0.01
if [ "$BENCH_SET" = all ]; then
for r in coarse coarse_dt01 default; do
  e=${EPS[$r]} dt=${DT[$r]}
  run "${r}_today" "model.eps=$e" "numerics.h_int=$(half "$e")" "numerics.dt=$dt" "${today[@]}"
  # shellcheck disable=SC2086
  RUN_THREADS=$NEW_THREADS run "${r}_new" "model.eps=$e" "numerics.h_int=$(awk -v a="$e" -v k="$NEW_H_RATIO" 'BEGIN {print a * k}')" "numerics.dt=$dt" $NEW_METHOD
done
# shellcheck disable=SC2086
RUN_THREADS=$NEW_THREADS run coarse_dt005_new model.eps=0.04 "numerics.h_int=$(awk -v k="$NEW_H_RATIO" 'BEGIN {print 0.04 * k}')" numerics.dt=0.005 $NEW_METHOD
run coarse_ref model.eps=0.04 numerics.h_int=0.02 numerics.dt=0.0025 "${today[@]}" numerics.time_scheme=bdf2
run scale_today model.eps=0.02 numerics.h_int=5.52e-3 numerics.dt=0.01 "${today[@]}"
fi
# eps02 NAME H_INT METHOD...: a run at eps 0.02, dt 0.01 on the new method's threads
eps02() { local name=$1 h=$2; shift 2; RUN_THREADS=$NEW_THREADS run "$name" model.eps=0.02 "numerics.h_int=$h" numerics.dt=0.01 "$@"; }
# shellcheck disable=SC2086
{
  if [ "$BENCH_SET" != all ]; then eps02 default_new "$(awk -v k="$NEW_H_RATIO" 'BEGIN {print 0.02 * k}')" $NEW_METHOD; fi
  eps02 scale_new 0.01 $NEW_METHOD
  # issue 34's baseline beside the new method (same threads)
  RUN_PFCELL=$BASE_PFCELL eps02 "default$bsuf" "$(awk -v k="$NEW_H_RATIO" 'BEGIN {print 0.02 * k}')" $BASE_METHOD
  RUN_PFCELL=$BASE_PFCELL eps02 "scale$bsuf" 0.01 $BASE_METHOD
  eps02 paper_new 5.52e-3 $NEW_METHOD
  if [ "$REUSE_METHOD" != none ]; then
    eps02 default_reuse "$(awk -v k="$NEW_H_RATIO" 'BEGIN {print 0.02 * k}')" $REUSE_METHOD
    eps02 scale_reuse 0.01 $REUSE_METHOD
    eps02 paper_reuse 5.52e-3 $REUSE_METHOD
  fi
  RUN_PFCELL=$BASE_PFCELL eps02 "paper$bsuf" 5.52e-3 $BASE_METHOD
}

# row NAME SCENE METHOD REFERENCE_TIMESERIES: one line of step.dat
row() {
  local d=$runs/$1
  awk -v name="$2" -v method="$3" -v T="$T" -v ref="$4" -v hint="$(grep -m1 '^h_int' "$d/scene.ini" | sed 's/.*= *//')" \
      -v dt="$(grep -m1 '^dt' "$d/scene.ini" | sed 's/.*= *//')" '
    function stats(file, tag,   line, f, n) {
      while ((getline line < file) > 0) {
        if (line ~ /^#/) continue
        n = split(line, f, " ")
        if (f[2] > T + 1e-9) continue
        tenth = f[2] * 10 - int(f[2] * 10 + 0.5); if (tenth < 0) tenth = -tenth
        if (f[2] >= T / 2 - 1e-9 && tenth < 1e-6) { S[tag, "u"] += f[5]; S[tag, "n"]++ } # rows at multiples of 0.1
        if (f[2] >= T - 1e-9) S[tag, "dc"] = f[11] - f[10]
        v = f[3] - 1; if (v < 0) v = -v; if (v > S[tag, "V"]) S[tag, "V"] = v
        m = f[4] - 1; if (m < 0) m = -m; if (m > S[tag, "m"]) S[tag, "m"] = m
      }
      close(file)
    }
    FNR == NR && !/^#/ { steps += $3; ndof += $4 * $3; for (k = 5; k <= 13; k++) P[k] += $k; fac += $14; its += $15; next }
    END {
      stats(DIR "/timeseries.dat", "run"); stats(ref, "ref")
      if (!S["run", "n"] || !S["ref", "n"] || !S["ref", "dc"]) { u = ur = eu = ed = "nan" } # T < 0.1: no rows to average
      else {
        u = S["run", "u"] / S["run", "n"]; ur = S["ref", "u"] / S["ref", "n"]
        eu = (u - ur) / ur; if (eu < 0) eu = -eu
        ed = (S["run", "dc"] - S["ref", "dc"]) / S["ref", "dc"]; if (ed < 0) ed = -ed
      }
      printf "%s %s %g %g %.0f %d %.4f", name, method, hint, dt, ndof / steps, steps, P[13] / steps
      for (k = 5; k <= 12; k++) printf " %.4f", P[k] / steps
      printf " %.1f %.2f %.2f %s %s %s %.5f %.5f %s %.3e %.3e\n", P[13] / (steps * dt), fac / steps, its / steps,
        u, ur, eu, S["run", "dc"], S["ref", "dc"], ed, S["run", "V"], S["run", "m"]
    }' DIR="$d" "$d/timing.dat"
}

ref_default=$root/reports/fig2/ladder_polar/bdf2_eps0.02_h0.02_dt0.00125/timeseries.dat
if ! awk -v T="$T" '!/^#/ {t = $2} END {exit !(t >= T - 1e-9)}' "$ref_default" 2> /dev/null; then
  ref_default=$root/reports/fig2/ladder_polar/eps0.02_h0.01_dt0.0025/timeseries.dat
fi
tmp=$out/$base.dat.tmp
{
  echo "# Fig. 2 polarised start to t = $T ($variant), today's method against the new one (bench/step.sh);"
  echo "# new = $NEW_METHOD, h_int = $NEW_H_RATIO eps, $NEW_THREADS threads (today: 1); reuse = $REUSE_METHOD, $NEW_THREADS threads; base (issue 34's baseline) = $BASE_METHOD${BASE_PFCELL:+ on a separate binary built from commit ${BASE_COMMIT:-(BASE_COMMIT not given)}}, $NEW_THREADS threads; machine: $(nproc --all) cores, $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), OPENBLAS_NUM_THREADS $OPENBLAS_NUM_THREADS"
  echo "# s_step and the phases: seconds per step (means over the run); s_per_time: seconds per simulated time unit"
  echo "# u_mean: mean u_cell over [T/2, T]; dc: c_R - c_L at T; err_*: relative to the reference run (ref_*)"
  echo "# references: coarse: bdf2 at dt 0.0025 (run here); default and scale: ${ref_default#"$root"/}"
  echo "# V_drift, m_drift: largest |V/V0 - 1| and |m/m0 - 1|; fact, its: factorisations and Krylov iterations per step"
  echo "# scene method h_int dt ndof steps s_step ch assemble factor solve extension concentration adapt output s_per_time fact its u_mean u_ref err_u dc dc_ref err_dc V_drift m_drift"
  if [ "$BENCH_SET" = all ]; then
  row coarse_today coarse today "$runs/coarse_ref/timeseries.dat"
  row coarse_new coarse new "$runs/coarse_ref/timeseries.dat"
  row coarse_dt01_today coarse_dt01 today "$runs/coarse_ref/timeseries.dat"
  row coarse_dt01_new coarse_dt01 new "$runs/coarse_ref/timeseries.dat"
  row coarse_dt005_new coarse_dt005 new "$runs/coarse_ref/timeseries.dat"
  row default_today default today "$ref_default"
  fi
  row default_new default new "$ref_default"
  if [ "$BENCH_SET" = all ]; then row scale_today scale today "$ref_default"; fi
  row scale_new scale new "$ref_default"
  row "default$bsuf" default base "$ref_default"
  row "scale$bsuf" scale base "$ref_default"
  row paper_new paper new "$ref_default"
  if [ "$REUSE_METHOD" != none ]; then
    row default_reuse default reuse "$ref_default"
    row scale_reuse scale reuse "$ref_default"
    row paper_reuse paper reuse "$ref_default"
  fi
  row "paper$bsuf" paper base "$ref_default"
} > "$tmp"
mv "$tmp" "$out/$base.dat"
log "wrote $out/$base.dat"
if command -v gnuplot > /dev/null; then
  gnuplot -e "dat='$out/$base.dat'; png='$out/$base.png'" "$here/step.gp" && log "wrote $out/$base.png"
fi
