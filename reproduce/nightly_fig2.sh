#!/usr/bin/env bash
# The nightly's Fig. 2 case (make nightly): both seeds of fig2-coarse.ini (eps 0.04, h_int 0.02,
# dt 0.02) to t = 0.2, through the figure driver's manifest and the ensemble runner (-j 2), then the
# driver's summary and the ensemble summary.  Tables for refcmp against data/reference/:
#   fig2_coarse_short.dat          ensemble --summary rows (direction, u_cell at t = 0.1 and 0.2,
#                                  c_right - c_left, mid-point, drifts)
#   fig2_coarse_short_caseI.dat, fig2_coarse_short_caseII.dat   the runs' timeseries.dat but step_seconds
# usage: nightly_fig2.sh FIGURE ENSEMBLE SOURCE_DIR OUT_DIR   (run from anywhere; OUT_DIR is emptied)
set -euo pipefail
figure=$1 ens=$2 src=$(cd "$3" && pwd) out=$4
rm -rf "$out"
mkdir -p "$out"
cd "$out"
args=("$src/reproduce/figures/fig2.ini" --dir . --scene "$src/data/scenes/fig2-coarse.ini" numerics.t_end=0.2)
"$figure" manifest "${args[@]}"
"$ens" -j 2 --progress 30 manifest.txt
"$figure" summary "${args[@]}"
"$ens" --summary manifest.txt --times 0.1,0.2 --out fig2_coarse_short.dat --stats fig2_coarse_short_directions.dat
# the time series without their last column, step_seconds (a timing: a blessed reference would
# change with every run)
for c in I II; do
  awk '/^# step / { sub(/ step_seconds$/, "") } !/^#/ && NF { NF-- } { print }' "case$c/timeseries.dat" \
    > "fig2_coarse_short_case$c.dat"
done
