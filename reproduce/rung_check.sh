#!/bin/bash
# rung_check.sh [--cell K] OUT TIMES REF RUN...: a run against its partners on other rungs (or steps).
# --cell K: cell K (0 the leftmost) of a run with several cells, from its cells.dat (u_cell and
# c_right - c_left of that cell's rows) instead of timeseries.dat.
# REF and RUN are run directories (their timeseries.dat); TIMES a comma list. OUT gets, per time
# that REF has reached, u_cell and c_R - c_L of REF, then per RUN its two values and their
# differences to REF: du_rel = u / u_ref - 1, ddc = dc - dc_ref (nan: that run has not reached t, or has not started: no directory).
# Used for the cheaper rung's check of Fig. 3 (reports/fig3/rung_check_{friction,viscosity}.dat,
# make reproduce-fig3; issue 35).
set -euo pipefail
cell=-1
if [ "${1:-}" = --cell ]; then
  [[ "${2:-}" =~ ^[0-9]+$ ]] || { echo "rung_check: --cell takes a cell number (0, 1, ...), not '${2:-}'" >&2; exit 2; }
  cell=$2
  shift 2
fi
[ $# -ge 4 ] || { echo "usage: rung_check.sh [--cell K] OUT TIMES REF RUN..." >&2; exit 2; }
out=$1 times=$2 ref=$3
shift 3
table=timeseries.dat
[ "$cell" -ge 0 ] && table=cells.dat
# a partner that has not started (no directory) gets nan columns; a directory without its table
# is an error, and so is a reference without one
[ -r "$ref/$table" ] || { echo "rung_check: no $ref/$table" >&2; exit 1; }
for d in "$@"; do
  [ -d "$d" ] || { echo "rung_check: $d not run yet (nan columns)" >&2; continue; }
  [ -r "$d/$table" ] || { echo "rung_check: no $d/$table" >&2; exit 1; }
done
tmp=$(mktemp "$out.XXXXXX")
trap 'rm -f "$tmp" "$tmp".*' EXIT
# the value of column 5 (u_cell) and 11 - 10 (c_right - c_left) at each time, one line per time
at() {
  awk -v times="$times" -v cell="$cell" 'BEGIN { n = split(times, T, ",") }
    /^#/ { next }
    cell >= 0 && $3 != cell { next }
    { if (cell >= 0) { uu = $7; d = $13 - $12 } else { uu = $5; d = $11 - $10 }
      for (i = 1; i <= n; i++) if (($2 - T[i])^2 < 1e-12) { u[i] = uu; dc[i] = d; have[i] = 1 } }
    END { for (i = 1; i <= n; i++) if (have[i]) printf "%.10g %.10g\n", u[i], dc[i]; else print "nan nan" }' "$1/$table"
}
# the columns, one file per run, pasted beside the times; the header names the runs
at "$ref" > "$tmp.ref"
tr ',' '\n' <<< "$times" > "$tmp.t"
cols=("$tmp.t" "$tmp.ref")
names="" heads=""
k=1
for d in "$@"; do
  if [ -d "$d" ]; then at "$d" > "$tmp.$k"; names+="# run $k: $d"$'\n'
  else tr ',' '\n' <<< "$times" | sed 's/.*/nan nan/' > "$tmp.$k"; names+="# run $k: $d (not run yet)"$'\n'; fi
  cols+=("$tmp.$k")
  heads+=" u_$k dc_$k du_rel_$k ddc_$k"
  k=$((k + 1))
done
{
  echo "# rung_check.sh: u_cell and c_R - c_L of the reference run and its partners at fixed times"
  echo "# ref: $ref"
  [ "$cell" -ge 0 ] && echo "# cell $cell of each run (cells.dat)"
  printf "%s" "$names"
  echo "# t u_ref dc_ref$heads"
  paste -d' ' "${cols[@]}" | awk '$2 != "nan" {
      printf "%s %s %s", $1, $2, $3
      for (i = 4; i < NF; i += 2) {
        if ($i == "nan") printf " nan nan nan nan"
        else if ($2 == 0) printf " %s %s nan %.4e", $i, $(i + 1), $(i + 1) - $3
        else printf " %s %s %.4e %.4e", $i, $(i + 1), $i / $2 - 1, $(i + 1) - $3
      }
      printf "\n" }'
} > "$tmp"
chmod 644 "$tmp"
mv "$tmp" "$out" # the EXIT trap removes the column files
