#!/usr/bin/env bash
# fig3_early.sh OUT T RUNS_DIR [SUFFIX]: Fig. 3's early asymmetry against the caption ("the cell
# contracts faster and gathers myosin first on the low-resistance side (t = 1.65)"), per run and
# per case, for the runs RUNS_DIR/*SUFFIX (SUFFIX default empty: every run), from each run's
# timeseries.dat at the row nearest T (the earlier of two equally near).
# The low-resistance side is read from the run's name: *_fright_* and *_vright_* (friction or
# exterior viscosity rising to the right) and the passive droplets (*_passive*, in the scenes'
# default gradient, rising to the right) have it on the left; *_fleft_* and *_vleft_* on the
# right; the uniform cases (*_funiform_*, *_vuniform_*) have none.  A contracting cell's left end
# moves right (u_left > 0) and its right end left (u_right < 0): the faster side is the end with
# the larger |u|; the myosin side the end with the larger c.  Runs without a row within 0.05 of T
# are left out.  Writes OUT (gnuplot-ready, two blocks, atomically): per run, and per case (the
# name without its _sN seed) the runs and how many agree with the caption on each count.
set -euo pipefail
[ $# -eq 3 ] || [ $# -eq 4 ] || { echo "usage: $0 OUT T RUNS_DIR [SUFFIX]" >&2; exit 2; }
out=$1 T=$2 runs=$3 suffix=${4:-}
[ -d "$runs" ] || { echo "fig3_early.sh: $runs is not a directory" >&2; exit 2; }
tmp=$out.tmp
{
  echo "# Fig. 3 early asymmetry at t = $T (reproduce/fig3_early.sh): the caption says the cell contracts faster and"
  echo "# gathers myosin first on the low-resistance side; low: that side from the run's name (none: uniform);"
  echo "# faster: the end with the larger |u| (u_left > 0, u_right < 0 while it contracts); myosin: the end with the"
  echo "# larger c; agree_u, agree_c: 1 where they are the low side, 0 where not, - without a low side"
  echo "# run t low u_left u_right c_left c_right faster myosin agree_u agree_c"
  for d in "$runs"/*"$suffix"; do
    f=$d/timeseries.dat
    [ -f "$f" ] || continue
    name=$(basename "$d")
    case $name in
      *_fright_* | *_vright_* | *_passive*) low=left ;;
      *_fleft_* | *_vleft_*) low=right ;;
      *) low=none ;;
    esac
    awk -v T="$T" -v name="$name" -v low="$low" '
      !/^#/ { d = $2 - T; if (d < 0) d = -d; if (!n || d < best - 1e-12) { best = d; t = $2; ul = $8; ur = $9; cl = $10; cr = $11 } n++ }
      END {
        if (!n || best > 0.05) exit
        fast = (ul < 0 ? -ul : ul) > (ur < 0 ? -ur : ur) ? "left" : "right"
        my = cl > cr ? "left" : "right"
        au = low == "none" ? "-" : (fast == low ? 1 : 0); ac = low == "none" ? "-" : (my == low ? 1 : 0)
        printf "%s %g %s %.6e %.6e %.6e %.6e %s %s %s %s\n", name, t, low, ul, ur, cl, cr, fast, my, au, ac
      }' "$f"
  done
} > "$tmp.runs"
{
  cat "$tmp.runs"
  printf '\n\n# per case (the run name without its _sN seed): runs, agree_u and agree_c (runs where the faster end /\n'
  printf '# the myosin is on the low-resistance side; - for the uniform cases)\n# case low runs agree_u agree_c\n'
  awk '!/^#/ && NF { c = $1; sub(/_s[0-9]+_/, "_", c); sub(/_s[0-9]+$/, "", c)
         if (!(c in n)) order[++k] = c; n[c]++; low[c] = $3; u[c] += ($10 == 1); m[c] += ($11 == 1) }
       END { for (i = 1; i <= k; i++) { c = order[i]
               printf "%s %s %d %s %s\n", c, low[c], n[c], low[c] == "none" ? "-" : u[c], low[c] == "none" ? "-" : m[c] } }' "$tmp.runs"
} > "$tmp"
rm -f "$tmp.runs"
mv "$tmp" "$out"
