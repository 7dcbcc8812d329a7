#!/usr/bin/env bash
# Deliberate breaks of every committed verification table (issue 36): the tolerances must still
# catch a real change.  For each table of REF_DIR with a section in TOLERANCES and each column
# that measures the method (its name starts with err, rate or order, or contains _err), the
# entry of largest magnitude is changed the way a real change of the method shows (errors by 1%,
# orders and rates by 0.05) in a copy of the table, and refcmp must report the copy as differing.
# Columns whose largest entry is below 1e-8 are round-off bounds (exact solutions, residuals):
# their tolerances say "still round-off", so they are listed but not required to catch 1%.
# Prints one line per break (caught, MISSED, or round-off); exits 1 if a method column misses.
# usage: refcmp_breaks.sh REFCMP TOLERANCES REF_DIR...
set -uo pipefail
refcmp=$1 tol=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bad=0 caught=0 exempt=0
for ref in "$@"; do
  for f in "$ref"/*.dat; do
    t=$(basename "$f")
    grep -q "^\[$t\]" "$tol" || continue
    # one line per method column: "field_index row_index value name" (row: data rows counted from 1)
    awk '
      /^#/ { line = $0; sub(/^# */, "", line); sub(/ *\(.*$/, "", line); sub(/^block [0-9]+: */, "", line)
             hdr[++nh] = line; next }
      NF == 0 { next }
      { row++
        names = ""
        for (k = nh; k >= 1 && k >= nh - 15; k--) { n = split(hdr[k], w, " "); if (n == NF) { names = hdr[k]; break } }
        if (names == "") next
        split(names, w, " ")
        for (j = 1; j <= NF; j++) {
          if (w[j] !~ /^(err|rate|order)/ && w[j] !~ /_err/) continue
          if ($j !~ /^[-+0-9.eE]+$/) continue
          key = w[j]; x = $j + 0; a = x < 0 ? -x : x
          if (!(key in best) || a > best[key]) { best[key] = a; at[key] = j " " row " " $j }
        }
      }
      END { for (k in best) print at[k], k }' "$f" | sort -k4 > "$tmp/cols"
    # the section's ignored columns (timings, derived rates): not compared, so not broken
    ignored=$(awk -v s="[$t]" '$0 == s { on = 1; next } /^\[/ { on = 0 } on && $2 == "=" && $3 == "ignore" { print $1 }' "$tol")
    while read -r j r v name; do
      a=${v#-}
      if grep -qx "$name" <<< "$ignored"; then
        echo "break $t column $name: ignored by the tolerances"
        continue
      fi
      if awk -v a="$a" 'BEGIN { exit !(a + 0 < 1e-8) }'; then
        echo "break $t column $name row $r: $v is at round-off: bound only"
        exempt=$((exempt + 1))
        continue
      fi
      mkdir -p "$tmp/out"
      awk -v j="$j" -v r="$r" -v name="$name" '
        /^#/ || NF == 0 { print; next }
        { row++; if (row == r) { if (name ~ /^(rate|order)/) $j = sprintf("%.6g", $j + 0.05); else $j = sprintf("%.9e", $j * 1.01) } print }' \
        "$f" > "$tmp/out/$t"
      if "$refcmp" "$tol" "$ref" "$tmp/out" "$t" > "$tmp/log" 2>&1; then
        echo "break $t column $name row $r: $v changed $( [[ $name =~ ^(rate|order) ]] && echo 'by 0.05' || echo 'by 1%'): MISSED"
        bad=1
      else
        echo "break $t column $name row $r: $v changed $( [[ $name =~ ^(rate|order) ]] && echo 'by 0.05' || echo 'by 1%'): caught"
        caught=$((caught + 1))
      fi
    done < "$tmp/cols"
  done
done
echo "refcmp_breaks: $caught breaks caught, $exempt round-off bounds, $([ $bad = 0 ] && echo 'none missed: pass' || echo 'some MISSED: FAIL')"
exit $bad
