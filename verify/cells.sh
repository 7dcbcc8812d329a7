#!/usr/bin/env bash
# Per-cell outputs (cells.dat, issue 21).
#
# apart: two cells far apart each report what a lone cell in the same place reports.  Coarse
# cigars (eps 0.08, h_int 0.04) at z = -4 and +4 (spacing 8, gap 4.76) in a closed channel of
# length 20, uniform c (the bulk c of the mode start depends on the nearest cell, so it would
# differ between the runs from the start), three steps; the same scene with one cell at -4 and
# with one at +4.  The cells are coupled only through the flow, which in a closed channel decays
# exponentially with the gap (with open ends the two cells would share the channel's fluid
# column at any distance; docs/decisions.md 18).  Measured here (worst row, relative): V 5.2e-10,
# z 4.2e-9, c 7.0e-8, end velocities 3.6e-6; u_cell 1.9e-9 absolute.  In a channel of length 24
# the end velocities differ by 3.9e-5, 3.4e-6 and 5.5e-8 at spacings 6, 8 and 12.  Tolerances: V,
# V_rel, z_left, z_right, c_left, c_right 1e-6 relative; u_left, u_right 1e-4 relative; u_cell
# (about 1e-7: the cigars round up symmetrically) 1e-6 absolute.
# Also: cell 0 is the left one in every row; the regions partition the channel (the cells'
# volumes and V0-weighted speeds add up to timeseries.dat's V and u_cell to 1e-9); a lone cell's
# cells.dat row prints the same numbers as its timeseries.dat row.
#
# merge: two cigars 3.41 apart (gap 2 eps), polarised (c = 1 + 0.9 cos theta), dt 0.08, merge at
# step 4: one event line "# event step=4 ... cells 2 -> 1 merged", the stderr line, ncells 2 then
# 1 and V_rel nan after the merge; the same run stopped at steps 2 and 4 and restarted twice
# writes the same cells.dat (no duplicate rows or events, the event after the first restart once).
# The pair fills the channel of 8 (0.68 from its ends), so the opening guard is off.
# Usage: cells.sh apart|merge PFCELL SOURCE_DIR OUT_DIR
set -u
mode=$1 pf=$2 src=$3 work=$4/cells_$1
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1" >&2; fi; }
rows() { grep -v '^#' "$1"; }
rm -rf "$work"
mkdir -p "$work"

if [ "$mode" = apart ]; then
  args=("$src/data/scenes/smoke.ini" model.eps=0.08 numerics.h_int=0.04 init.concentration=uniform
        boundary.ends=closed domain.length=20 numerics.t_end=0.03 output.table_interval=0.01)
  "$pf" run "${args[@]}" cell.count=2 cell.spacing=8 --out "$work/two" --quiet
  rc=$?
  check "two cells: exit status $rc" '[ $rc -eq 0 ]'
  "$pf" run "${args[@]}" cell.center=-4 --out "$work/left" --quiet
  "$pf" run "${args[@]}" cell.center=4 --out "$work/right" --quiet
  check "two cells: 8 rows of 2 cells" '[ "$(rows "$work/two/cells.dat" | awk "\$4 == 2" | wc -l)" -eq 8 ]'
  check "cell 0 is the left one" '[ "$(rows "$work/two/cells.dat" | awk "\$3 == 0 && \$9 > 0 || \$3 == 1 && \$8 < 0" | wc -l)" -eq 0 ]'
  # cell k of the pair against the lone cell: name, column, tolerance, relative (1) or absolute (0)
  cmp_cols='V 5 1e-6 1|V_rel 6 1e-6 1|u_cell 7 1e-6 0|z_left 8 1e-6 1|z_right 9 1e-6 1|u_left 10 1e-4 1|u_right 11 1e-4 1|c_left 12 1e-6 1|c_right 13 1e-6 1'
  report=$(awk -v cols="$cmp_cols" '
    FNR == 1 { f++ }
    /^#/ { next }
    f == 1 { two[$1, $3] = $0; next }
    { one[f - 2, $1] = $0; steps[$1] = 1 }
    END {
      nc = split(cols, C, "|")
      for (s in steps) for (k = 0; k < 2; k++) {
        split(two[s, k], a, " "); split(one[k, s], b, " ")
        for (j = 1; j <= nc; j++) {
          split(C[j], c, " "); d = a[c[2]] - b[c[2]]; d = d < 0 ? -d : d
          if (c[4]) { y = b[c[2]] < 0 ? -b[c[2]] : b[c[2]]; d = y > 0 ? d / y : d }
          if (d > worst[j]) worst[j] = d
        }
      }
      for (j = 1; j <= nc; j++) {
        split(C[j], c, " ")
        printf "%s %.2e %s %s\n", c[1], worst[j], c[3], (worst[j] <= c[3] ? "ok" : "FAIL")
      }
    }' "$work/two/cells.dat" "$work/left/cells.dat" "$work/right/cells.dat")
  echo "cells apart: column, largest difference (relative but u_cell), tolerance"
  echo "$report"
  check "pair against lone cells within the tolerances" '! grep -q FAIL <<< "$report"'
  check "regions partition the channel (volumes and speeds add up to timeseries.dat)" '
    awk "FNR == 1 { f++ } /^#/ { next }
         f == 1 { V[\$1] += \$5; if (\$1 == 0) V0[\$3] = \$5; u[\$1, \$3] = \$7; next }
         { Vt = V0[0] + V0[1]; dv = V[\$1] / Vt - \$3; du = u[\$1, 0] * V0[0] + u[\$1, 1] * V0[1] - \$5 * Vt
           if (dv < -1e-9 || dv > 1e-9 || du < -1e-12 || du > 1e-12) bad++ }
         END { exit bad > 0 }" "$work/two/cells.dat" "$work/two/timeseries.dat"'
  check "a lone cell: cells.dat prints timeseries.dat's V_rel, u_cell, ends" '
    diff <(rows "$work/left/cells.dat" | cut -d" " -f1,2,6-13) \
         <(rows "$work/left/timeseries.dat" | cut -d" " -f1-3,5-11) >&2'
else
  args=("$src/data/scenes/smoke.ini" model.eps=0.08 numerics.h_int=0.04 cell.count=2 cell.spacing=3.41
        domain.length=8 init.concentration=mode init.amplitude=0.9 numerics.dt=0.08 output.table_interval=0.08
        guards.volume_action=warn guards.courant_action=warn guards.opening_action=off)
  "$pf" run "${args[@]}" numerics.t_end=0.4 --out "$work/whole" --quiet 2> "$work/whole.stderr"
  rc=$?
  check "whole: exit status $rc" '[ $rc -eq 0 ]'
  check "one event line, the merge at step 4" \
    '[ "$(grep "^# event" "$work/whole/cells.dat")" = "# event step=4 t=0.320000 cells 2 -> 1 merged" ]'
  check "stderr says the cells merged" 'grep -q "step 4, t = 0.32: the cells merged: 2 -> 1 cells" "$work/whole.stderr"'
  check "ncells 2 to step 3 (8 rows), 1 after (2 rows, V_rel nan)" '
    [ "$(rows "$work/whole/cells.dat" | awk "\$1 <= 3 && \$4 == 2" | wc -l)" -eq 8 ] &&
    [ "$(rows "$work/whole/cells.dat" | awk "\$1 > 3 && \$4 == 1 && \$6 == \"nan\"" | wc -l)" -eq 2 ]'
  "$pf" run "${args[@]}" numerics.t_end=0.16 --out "$work/split" --quiet 2> "$work/split1.stderr"
  for t in 0.32 0.4; do
    "$pf" run "${args[@]}" numerics.t_end=$t --out "$work/split" --restart "$work/split/checkpoint.h5" --quiet \
      2> "$work/split_$t.stderr"
  done
  check "restarted at steps 2 and 4: the same cells.dat" 'diff "$work/whole/cells.dat" "$work/split/cells.dat" >&2'
  check "the merge reported by the segment that made it, only" '
    ! grep -q merged "$work/split1.stderr" && grep -q merged "$work/split_0.32.stderr" &&
    ! grep -q merged "$work/split_0.4.stderr"'
fi
echo "cells $mode: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
