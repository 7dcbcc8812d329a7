#!/usr/bin/env bash
# A nightly case of a figure (make nightly): a few runs of the figure's own description, cut
# short, through the driver's manifest, the ensemble runner (-j 2) and the driver's summary, then
# the figure's post-processing on that summary.  Tables for refcmp against data/reference/:
# OUT/NAME_summary.dat (the driver's summary.dat) and what the post-processing writes.
# usage: nightly_short.sh FIGURE ENSEMBLE SOURCE_DIR OUT_DIR NAME DESCRIPTION RUN,RUN,... T0,T1
#          [section.key=value ...] [-- COMMAND ARGS ...]
#   T0,T1: the window of the growth-rate and mean columns (figure --fit); COMMAND runs in OUT_DIR
#   after the summary (OUT_DIR is emptied first)
set -euo pipefail
figure=$1 ens=$2 src=$(cd "$3" && pwd) out=$4 name=$5 desc=$6 only=$7 fit=$8
shift 8
over=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do over+=("$1"); shift; done
[ $# -gt 0 ] && shift
rm -rf "$out"
mkdir -p "$out"
cd "$out"
ln -s "$src/data" data # the description names its scene relative to the source tree
args=("$src/$desc" --dir . --only "$only" --fit "$fit" "${over[@]}")
"$figure" manifest "${args[@]}"
"$ens" -j 2 --progress 30 manifest.txt
"$figure" summary "${args[@]}"
cp summary.dat "${name}_summary.dat"
if [ $# -gt 0 ]; then "$@"; fi
