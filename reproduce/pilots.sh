#!/usr/bin/env bash
# pilots.sh ENSEMBLE OUT [GNUPLOT]: the guidance pilots of issue 21 (make pilots).
#
# Every guidance mode of Figs. 3 to 6 and its mirror, from a uniform concentration (no noise: the
# cue alone breaks the symmetry), to t = 3 (friction, viscosity and slant: t = 12, see below), at
# four rungs, plus a passive droplet (sigma = 1) per cue at the converged rung:
#   rungs   r02: eps 0.02, h_int 0.01 (the converged rung of Fig. 2, docs/decisions.md 13)
#           r03: eps 0.03, h_int 0.015;  r04: eps 0.04, h_int 0.02   (all at dt 0.01: the
#           stability map, reports/bench/stability.dat, finds dt 0.02 wrong at eps 0.04)
#           r02e: eps 0.02, h_int 0.02 (= eps): the converged rung's interface width on the mesh
#           of issue 17's new method, a third of r02's unknowns; for Fig. 2 its u_cell is within
#           1e-3 of h_int eps/2 (the ladder), so it asks whether the width or the mesh sets the
#           difference between the rungs
#           r02f: r02e with the rest of the figures' method (docs/decisions.md 23: adapt_margin 1,
#           remesh_mass conserve, two sub-steps per step before t = 0.5), each mode once (no
#           mirror: mirrors.dat measures the bias at r02e): does the figures' method reproduce r02?
#   modes   friction   fig3-friction.ini   k 0 -> 1000, mirror 1000 -> 0     snapshot t = 1.65
#           viscosity  fig3-viscosity.ini  eta_0 0.25 -> 1, mirror 1 -> 0.25  1.65
#           inflow     fig4-inflow.ini     u_in 0.1, mirror -0.1 (flow to the left)   3
#           pressure   fig4-pressure.ini   p 5 | 0, mirror 0 | 5                      3
#           slant      fig5.ini            1 degree wider on the right, mirror -1     0.75
#           twocell    fig6.ini            symmetric: no mirror, no droplet           0.9
# Friction and viscosity run to t = 12 (at r03 and r04: 3, see WIDE): from the uniform start their asymmetry is still of order
# 1e-4 to 1e-3 in u_cell at t = 3 and changes sign between t = 2 and 3 (r04, notes/
# 2026-12-20-pilots.md); the paper's own outlines (Fig. 3) are at t = 8 to 20.  The slant runs to
# t = 12 too: at eps 0.02 the cell still moves to the narrow side at t = 3 with its polarity
# falling towards the reversal the paper puts at t = 2 (Fig. 5: outlines to t = 12).  A run
# finished at an earlier T continues from its checkpoint (the runner leaves t_end out of a run's
# identity).
# Writes OUT/manifest.txt, runs it with the ensemble runner (resumable: finished runs are
# skipped, interrupted ones continue from their checkpoints; -j $PILOT_JOBS, default every core),
# then OUT/pilots.dat (one row per run), OUT/rungs.dat (each cheaper rung against r02),
# OUT/mirrors.dat (each run against its mirror: the cue's part and the scheme's bias) and, with
# gnuplot, OUT/pilots.png (u_cell against t).
# PILOT_MODES restricts the modes (default: all six); PILOT_RUN=0 only tabulates existing runs.
# The manifest is written here, not by the figure driver (reproduce/figure.c): the pilots are a
# rung study whose end times depend on mode and rung (WIDE, TEND) and whose mirrors are per-mode
# override sets under one name (MIR), which the description's products of levels do not express;
# their tables compare runs across rungs and mirrors rather than summarise one figure.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 ENSEMBLE OUT [GNUPLOT]" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
ens=$1 out=$2 gp=${3:-}
modes=${PILOT_MODES:-friction viscosity inflow pressure slant twocell}
jobs=${PILOT_JOBS:-$(nproc --all)}
T=3
declare -A TEND
TEND[friction]=12 TEND[viscosity]=12 TEND[inflow]=$T TEND[pressure]=$T TEND[slant]=12 TEND[twocell]=$T
cd "$root"
mkdir -p "$out/runs"
out_rel=${out#"$root"/}

declare -A SCENE FWD MIR SNAP
SCENE[friction]=fig3-friction;  FWD[friction]="";  MIR[friction]="model.friction_left=1000 model.friction_right=0"
SCENE[viscosity]=fig3-viscosity; FWD[viscosity]=""; MIR[viscosity]="model.eta_out_left=1 model.eta_out_right=0.25"
SCENE[inflow]=fig4-inflow;      FWD[inflow]="";    MIR[inflow]="boundary.u_in=-0.1"
SCENE[pressure]=fig4-pressure;  FWD[pressure]="";  MIR[pressure]="boundary.p_left=0 boundary.p_right=5"
SCENE[slant]=fig5;              FWD[slant]="";     MIR[slant]="domain.slant_deg=-1"
SCENE[twocell]=fig6;            FWD[twocell]="";   MIR[twocell]=""
SNAP[friction]=1.65 SNAP[viscosity]=1.65 SNAP[inflow]=3 SNAP[pressure]=3 SNAP[slant]=0.75 SNAP[twocell]=0.9
# The long modes at the wide rungs (r03, r04) stop at the issue's t = 3.  By then each long mode
# at r04 has parted from r02 in sign (friction and viscosity reverse between t = 2 and 3, the
# slant turns to the wide side at t = 0.8 where r02 still goes the other way at t = 3), both wide
# rungs miss r02's speed by 10% to 87% in the short modes, and they cost more per time unit than
# r02e (185 and 128 s against 55 to 92), which reproduces r02 there: neither can be a figure's
# rung whatever it does later.  (Friction at r04 once ran to t = 8.45: notes/2026-12-20-pilots.md.)
WIDE="r03 r04"
declare -A EPS HINT METHOD
EPS[r02]=0.02 HINT[r02]=0.01 EPS[r03]=0.03 HINT[r03]=0.015 EPS[r04]=0.04 HINT[r04]=0.02 EPS[r02e]=0.02 HINT[r02e]=0.02
EPS[r02f]=0.02 HINT[r02f]=0.02
METHOD[r02f]="numerics.adapt_margin=1 numerics.remesh_mass=conserve numerics.start_time=0.5 numerics.start_substeps=2"
FWD_ONLY="r02f" # rungs that run each mode once, without its mirror
in_list() { case " $2 " in *" $1 "*) return 0 ;; esac; return 1; } # WORD LIST
common="init.concentration=uniform numerics.dt=0.01 output.table_interval=0.05 output.field_interval=0.75 output.checkpoint_interval=0.25"

line() { # NAME MODE RUNG OVERRIDES...
  local name=$1 mode=$2 rung=$3
  shift 3
  local tend=${TEND[$mode]}
  in_list "$rung" "$WIDE" && tend=$T
  echo "$name data/scenes/${SCENE[$mode]}.ini $out_rel/runs/$name $common numerics.t_end=${LINE_TEND:-$tend} model.eps=${EPS[$rung]} numerics.h_int=${HINT[$rung]} ${METHOD[$rung]:-} $*"
}
{
  echo "# guidance pilots (reproduce/pilots.sh): mode, mirror, rung; uniform start to t = $T (friction, viscosity, slant: ${TEND[friction]})"
  echo "# name scene out_dir overrides"
  # cheapest answers first: the short modes (to t = 3) at r04, then at the converged rung r02 with
  # its passive droplets (the reference the cheaper rungs are judged against; passive droplets do
  # not polarise, so t = 3 for every cue), the short modes at r02e and r03 (which completes the
  # short modes at every rung), then the long modes (friction, viscosity, slant) at r02e (the
  # candidate rung, about 20 minutes per run), r02 (about 70), r02f (every mode, no mirror), r03 and
  # r04 (to t = 3; r04 has the first stage's rows).  A run is the unit
  # that survives an interrupted session (its checkpoint may not), so the short runs come first.
  for stage in "r04 short" "r02 short" "r02e short" "r03 short" "r02e long" "r02 long" "r02f short" "r02f long" "r03 long" "r04 long"; do
    read -r rung group <<< "$stage"
    for mode in $modes; do
      long=0; [ "${TEND[$mode]}" != "$T" ] && long=1
      { [ "$group" = long ] && [ $long = 0 ]; } && continue
      { [ "$group" = short ] && [ $long = 1 ]; } && continue
      # shellcheck disable=SC2086
      line "${mode}_fwd_$rung" "$mode" "$rung" ${FWD[$mode]}
      # shellcheck disable=SC2086
      [ -n "${MIR[$mode]}" ] && ! in_list "$rung" "$FWD_ONLY" && line "${mode}_mir_$rung" "$mode" "$rung" ${MIR[$mode]}
    done
    [ "$stage" = "r02 short" ] || continue
    for mode in $modes; do
      [ "$mode" = twocell ] && continue
      LINE_TEND=$T line "${mode}_passive_r02" "$mode" r02 model.surface=passive
    done
  done
} > "$out/manifest.txt.tmp"
mv "$out/manifest.txt.tmp" "$out/manifest.txt"
[ "${PILOT_RUN:-1}" = 0 ] || "$ens" -j "$jobs" "$out/manifest.txt"

runs() { # one line per run of the manifest: name mode kind rung dir
  local name scene dir rest mode kind
  while read -r name scene dir rest; do
    case $name in "#"* | engine) continue ;; esac
    mode=${name%%_*} kind=${name#*_} kind=${kind%_*}
    echo "$name $mode $kind ${name##*_} $dir"
  done < "$out/manifest.txt"
}

write_table() { # NAME FUNCTION: OUT/NAME from FUNCTION's output, replaced whole (no half-written table)
  "$2" > "$out/$1.tmp"
  mv "$out/$1.tmp" "$out/$1"
  echo "pilots: wrote $out/$1"
}

pilots_table() { # pilots.dat: one row per run that has a table
  echo "# guidance pilots (reproduce/pilots.sh, make pilots): uniform start, dt 0.01, to t = $T (friction, viscosity, slant: ${TEND[friction]})"
  echo "# t_snap: the paper's snapshot time of the mode; at t_snap: u_left, u_right (cell-end velocities: the end that"
  echo "#   contracts faster moves faster towards the centre), dc = c_right - c_left; u_cell at t = 1, 2, 3;"
  echo "#   u_last, dc_last: u_cell and c_right - c_left at the last row (t_last), direction: the sign of u_last;"
  echo "#   V_drift: largest |V/V0 - 1|;"
  echo "#   s_step: mean seconds per step (timing.dat), ndof: mean unknowns; nan: no row there"
  echo "# name mode kind rung eps h_int t_snap u_left u_right dc u_t1 u_t2 u_t3 u_last dc_last direction t_last V_drift s_step ndof"
  while read -r name mode kind rung dir; do
    [ -f "$dir/timeseries.dat" ] || continue
    awk -v name="$name" -v mode="$mode" -v kind="$kind" -v rung="$rung" -v eps="${EPS[$rung]}" \
        -v hint="${HINT[$rung]}" -v ts="${SNAP[$mode]}" -v timing="$dir/timing.dat" '
      function at(t, x) { return (t - x < 0.0025 && x - t < 0.0025) }
      BEGIN { ul = ur = dc = u1 = u2 = u3 = "nan" }
      !/^#/ {
        if (at($2, ts)) { ul = $8; ur = $9; dc = $11 - $10 }
        if (at($2, 1)) u1 = $5; if (at($2, 2)) u2 = $5; if (at($2, 3)) u3 = $5
        v = $3 - 1; if (v < 0) v = -v; if (v > V) V = v
        tl = $2; ul_last = $5; dc_last = $11 - $10
      }
      END {
        while ((getline l < timing) > 0) {
          if (l ~ /^#/) continue
          split(l, f, " "); steps += f[3]; nd += f[4] * f[3]; tot += f[13]
        }
        dir = ul_last > 0 ? "right" : ul_last < 0 ? "left" : "none"
        printf "%s %s %s %s %g %g %g %s %s %s %s %s %s %.6e %.6e %s %g %.3e %.3f %.0f\n", name, mode, kind, rung, eps, hint, ts,
          ul, ur, dc, u1, u2, u3, ul_last, dc_last, dir, tl, V, steps ? tot / steps : 0, steps ? nd / steps : 0
      }' "$dir/timeseries.dat"
  done < <(runs)
}
write_table pilots.dat pilots_table

# rungs.dat: every cheaper rung against r02 for the same mode and kind, at the paper's snapshot
# time and at the last time both runs reached (rows every 0.05: times are matched to 0.0025)
last_t() { awk '!/^#/ { t = $2 } END { print t }' "$1"; } # FILE: the time of its last row
value() { # FILE T QUANTITY: u_cell (u) or c_right - c_left (dc) at time T
  awk -v T="$2" -v q="$3" '!/^#/ && $2 - T < 0.0025 && T - $2 < 0.0025 { v = (q == "u") ? $5 : $11 - $10 }
    END { if (v == "") print "nan"; else printf "%.6e\n", v }' "$1"
}
rungs_table() {
  echo "# guidance pilots: each cheaper rung against the converged one (r02) for the same mode and kind (reproduce/pilots.sh)"
  echo "# t_snap: the paper's snapshot time; t_cmp: the last time both runs reached; u: u_cell, dc: c_right - c_left;"
  echo "#   rel_*: (rung - r02) / abs(r02); same_dir: 1 if u_cell has the sign of r02's at t_cmp"
  echo "# mode kind rung t_snap dc_snap dc_snap_r02 rel_dc_snap t_cmp u u_r02 rel_u dc dc_r02 rel_dc same_dir"
  while read -r name mode kind rung dir; do
    [ "$rung" = r02 ] && continue
    ref=$out_rel/runs/${mode}_${kind}_r02
    [ -f "$dir/timeseries.dat" ] && [ -f "$ref/timeseries.dat" ] || continue
    t1=$(last_t "$dir/timeseries.dat") t2=$(last_t "$ref/timeseries.dat")
    tc=$(awk -v a="$t1" -v b="$t2" 'BEGIN { t = a < b ? a : b; printf "%.2f", int(t * 20 + 1e-6) / 20 }')
    ts=${SNAP[$mode]}
    a=$(value "$dir/timeseries.dat" "$ts" dc) b=$(value "$ref/timeseries.dat" "$ts" dc)
    u=$(value "$dir/timeseries.dat" "$tc" u) ur=$(value "$ref/timeseries.dat" "$tc" u)
    d=$(value "$dir/timeseries.dat" "$tc" dc) dr=$(value "$ref/timeseries.dat" "$tc" dc)
    awk -v m="$mode" -v k="$kind" -v r="$rung" -v ts="$ts" -v a="$a" -v b="$b" -v tc="$tc" \
        -v u="$u" -v ur="$ur" -v d="$d" -v dr="$dr" '
      function rel(x, y) { return (x == "nan" || y == "nan" || y == 0) ? "nan" : sprintf("%.3e", (x - y) / (y < 0 ? -y : y)) }
      BEGIN { same = (u == "nan" || ur == "nan") ? "nan" : ((u > 0) == (ur > 0)) ? 1 : 0
        print m, k, r, ts, a, b, rel(a, b), tc, u, ur, rel(u, ur), d, dr, rel(d, dr), same }'
  done < <(runs)
}
write_table rungs.dat rungs_table

# mirrors.dat: each mode's run and its mirror at the same rung, split into the cue's part (the
# half-difference, which a reflection flips) and the scheme's own left-right bias (the half-sum,
# which it keeps; zero for an exactly mirror-symmetric discretisation), at the last time both
# reached, with the largest |bias| over the common rows
mirrors_table() {
  echo "# guidance pilots: a run and its mirror at one rung (reproduce/pilots.sh); u: u_cell, dc: c_right - c_left"
  echo "# t_cmp: the last time both reached; cue = (fwd - mir) / 2, bias = (fwd + mir) / 2 at t_cmp;"
  echo "#   bias_max: the largest |(u_fwd + u_mir) / 2| over the common rows (every 0.05), at t_bias_max"
  echo "# mode rung t_cmp u_fwd u_mir u_cue u_bias dc_cue dc_bias bias_max t_bias_max"
  while read -r name mode kind rung dir; do
    [ "$kind" = fwd ] || continue
    mir=$out_rel/runs/${mode}_mir_${rung}
    [ -f "$dir/timeseries.dat" ] && [ -f "$mir/timeseries.dat" ] || continue
    awk -v m="$mode" -v r="$rung" '
      !/^#/ { k = sprintf("%.2f", $2); u = $5; d = $11 - $10 }
      !/^#/ && FNR == NR { uf[k] = u; df[k] = d; next }
      !/^#/ && (k in uf) { t = k; um = u; dm = d; b = (uf[k] + u) / 2; if (b < 0) b = -b
        if (b > bm) { bm = b; tb = k } }
      END { if (t == "") exit
        printf "%s %s %s %.6e %.6e %.6e %.6e %.6e %.6e %.3e %s\n", m, r, t, uf[t], um, (uf[t] - um) / 2,
          (uf[t] + um) / 2, (df[t] - dm) / 2, (df[t] + dm) / 2, bm, tb }' "$dir/timeseries.dat" "$mir/timeseries.dat"
  done < <(runs)
}
write_table mirrors.dat mirrors_table
if [ -n "$gp" ] && command -v "$gp" > /dev/null; then
  "$gp" -e "dir='$out'" "$here/pilots.gp" && echo "pilots: wrote $out/pilots.png"
fi
