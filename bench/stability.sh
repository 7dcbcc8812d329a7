#!/usr/bin/env bash
# stability.sh PFCELL: the stability map of the Fig. 2 step, dt against h_int at eps 0.04 and 0.02,
# for both time schemes (numerics.time_scheme = euler, bdf2) and the figures' method, from the
# polarised start c = 1 + 0.9 cos(theta) to T = 0.5 (the figures' method: to 1).  Writes reports/bench/stability.dat and stability.png.
#
# A run is stable when it reaches T (run_status.txt: finished) and unstable when a guard stops
# it (solver/step/guard.h: non-finite values, volume or surface-mass drift, topology, c < 0), which
# the table records with the step and time; the Courant guard only warns here (it marks a risk,
# not a blow-up; its largest value is in the table, and a run that reaches T with a Courant number
# above 2, which the default guard would have stopped, is drawn apart: such runs can be far off,
# e.g. moving the wrong way).  For each (eps, h_int, scheme) the scan
# starts at dt 0.01 and goes up while runs are stable, or down while they are not, so it finds
# the largest stable dt of the list 0.0025 0.005 0.01 0.02 0.04 with two or three runs.
# Three columns per (eps, h_int): the plain step of both time schemes (euler, bdf2; the step
# pinned by scripts/old_step.sh, as the map has measured it since 2026-12-19), and "figures", the
# figures' method of docs/decisions.md 23 (fig2.ini as it is: euler, adapt_margin 1, remesh_mass
# conserve, two sub-steps per step before t = 0.5) at h_int = eps, run to $T_FIG (default 1) so
# that the full step runs as long as the sub-stepped start; column t_end says which.
# Runs go to $STAB_RUNS (default build/bench-stability); a classified run is not repeated.
# STAB_FIG_ONLY="EPS:H_INT ...": only the figures' column, at these (eps, h_int) (with STAB_RUNS and
# BENCH_OUT elsewhere, so that the map's own table is not rewritten from a part of its runs).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
. "$root/scripts/old_step.sh"
[ $# -ge 1 ] || { echo "usage: $0 PFCELL" >&2; exit 2; }
pfcell=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
T=${STAB_T:-0.5}
T_FIG=${STAB_T_FIG:-1}
runs=${STAB_RUNS:-$root/build/bench-stability}
out=${BENCH_OUT:-$root/reports/bench}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
mkdir -p "$runs" "$out"
log() { echo "[bench-stability] $*" >&2; }
DTS=(0.0025 0.005 0.01 0.02 0.04)

tend_of() { if [ "$1" = figures ]; then echo "$T_FIG"; else echo "$T"; fi; } # SCHEME: its t_end

# classify DIR SCHEME OVERRIDES...: prints "stable" or "unstable", running the case first unless it
# has a final status
classify() {
  local dir=$1 scheme=$2 t_end
  t_end=$(tend_of "$2")
  shift 2
  local step=("${OLD_STEP[@]}" "numerics.time_scheme=$scheme")
  [ "$scheme" = figures ] && step=(numerics.time_scheme=euler)
  local first=""
  [ -f "$dir/run_status.txt" ] && first=$(head -1 "$dir/run_status.txt")
  case $first in
    finished* | stopped*) ;;
    *)
      log "$(basename "$dir"): $*"
      local rc=0
      "$pfcell" run "$root/data/scenes/fig2.ini" init.concentration=mode init.amplitude=0.9 "numerics.t_end=$t_end" \
        output.table_interval=0.01 "output.field_interval=$t_end" "output.checkpoint_interval=$t_end" \
        guards.courant_action=warn "${step[@]}" "$@" --out "$dir" --quiet > "$dir.log" 2>&1 || rc=$?
      [ $rc -eq 0 ] || [ $rc -eq 3 ] || { echo "stability.sh: $dir: pfcell failed (status $rc), see $dir.log" >&2; exit 1; }
      first=$(head -1 "$dir/run_status.txt")
      ;;
  esac
  case $first in finished*) echo stable ;; *) echo unstable ;; esac
}

# scan EPS H SCHEME: the runs of one column of the map
scan() {
  local e=$1 h=$2 s=$3 i=2 dir state
  rundir() { echo "$runs/eps${e}_h${h}_${s}_dt${DTS[$1]}"; }
  state=$(classify "$(rundir $i)" "$s" model.eps="$e" numerics.h_int="$h" numerics.dt="${DTS[$i]}")
  if [ "$state" = stable ]; then
    while [ "$state" = stable ] && [ $i -lt $((${#DTS[@]} - 1)) ]; do
      i=$((i + 1))
      state=$(classify "$(rundir $i)" "$s" model.eps="$e" numerics.h_int="$h" numerics.dt="${DTS[$i]}")
    done
  else
    while [ "$state" = unstable ] && [ $i -gt 0 ]; do
      i=$((i - 1))
      state=$(classify "$(rundir $i)" "$s" model.eps="$e" numerics.h_int="$h" numerics.dt="${DTS[$i]}")
    done
  fi
}

# the figures' column at eps:h_int pairs; STAB_FIG_ONLY="EPS:H_INT ..." scans those alone (the
# Fig. 7 limit at eps 0.01: make reproduce-fig7-stability)
if [ -n "${STAB_FIG_ONLY:-}" ]; then
  for c in $STAB_FIG_ONLY; do scan "${c%%:*}" "${c##*:}" figures; done
else
  for s in euler bdf2; do
    scan 0.04 0.04 $s
    scan 0.04 0.02 $s
    scan 0.02 0.02 $s
    scan 0.02 0.01 $s
  done
  scan 0.04 0.04 figures
  scan 0.02 0.02 figures
fi

# one row per run: its scene from the directory name, its status, and what the table says
tmp=$out/stability.dat.tmp
{
  echo "# stability map of the Fig. 2 step from the polarised start to t = $T (figures: to t = $T_FIG) (bench/stability.sh)"
  echo "# scheme: euler, bdf2 (the plain step, scripts/old_step.sh), figures (docs/decisions.md 23: euler with the sub-stepped start to t = 0.5)"
  echo "# machine: $(nproc --all) cores, $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'); one single-threaded run at a time"
  echo "# stable: 1 reached t_end, 0 stopped by the guard named (step, t of the stop); courant_max: largest max|v| dt / h_int"
  echo "# (the Courant guard only warned: above 2, its default threshold, a run that reached T would have been stopped)"
  echo "# u_end, dc_end: u_cell and c_R - c_L of the last row; s_step: mean seconds per step"
  echo "# eps h_int dt scheme stable guard stop_step stop_t courant_max u_end dc_end s_step t_end"
  for d in "$runs"/eps*_h*_*_dt*; do
    [ -f "$d/run_status.txt" ] || continue
    b=$(basename "$d")
    e=${b#eps}; e=${e%%_*}
    h=${b#*_h}; h=${h%%_*}
    s=$(echo "$b" | cut -d_ -f3)
    dt=${b##*_dt}
    te=$(tend_of "$s")
    awk -v e="$e" -v h="$h" -v s="$s" -v dt="$dt" -v te="$te" -v status="$(head -1 "$d/run_status.txt")" '
      !/^#/ { c = $15 + 0; if (c > cmax) cmax = c; u = $5; dc = $11 - $10; sec += $NF; n++ }
      END {
        stable = status ~ /^finished/; g = "-"; st = "-"; tt = "-"
        if (!stable) {
          split(status, w, " ")
          for (i in w) {
            if (w[i] ~ /^guard=/) g = substr(w[i], 7)
            if (w[i] ~ /^step=/) st = substr(w[i], 6)
            if (w[i] ~ /^t=/) tt = substr(w[i], 3)
          }
        }
        printf "%s %s %s %s %d %s %s %s %.3f %.6f %.5f %.3f %s\n", e, h, dt, s, stable, g, st, tt, cmax, u, dc, n ? sec / n : 0, te
      }' "$d/timeseries.dat"
  done | sort -k4,4 -k1,1gr -k2,2gr -k3,3g
} > "$tmp"
mv "$tmp" "$out/stability.dat"
log "wrote $out/stability.dat"
if command -v gnuplot > /dev/null; then
  gnuplot -e "dat='$out/stability.dat'; png='$out/stability.png'" "$here/stability.gp" && log "wrote $out/stability.png"
fi
