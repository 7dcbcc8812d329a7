#!/usr/bin/env bash
# The solver's include rule (solver/CMakeLists.txt): a file in layer k includes solver headers
# of layers 0..k only, every header name is unique across the layers, and every source and
# header lives in a listed layer.  Prints each violation (file, line, header, both layers).
# usage: layers.sh SOLVER_DIR LAYER... (bottom first, as in PFCELL_LAYERS)
set -uo pipefail
dir=$1
shift
declare -A rank home
bad=0
k=0
for l in "$@"; do rank[$l]=$k; k=$((k + 1)); done
for f in "$dir"/*.[ch]; do
  [ -e "$f" ] && { echo "layers: ${f#"$dir"/} is in no layer (solver/ holds only the layer folders)"; bad=1; }
done
for d in "$dir"/*/; do
  l=$(basename "$d")
  [ -n "${rank[$l]+x}" ] || { echo "layers: folder $l is not in PFCELL_LAYERS"; bad=1; continue; }
  for h in "$d"*.h; do
    [ -e "$h" ] || continue
    n=$(basename "$h")
    [ -z "${home[$n]+x}" ] || { echo "layers: $n is in both $l and ${home[$n]}"; bad=1; }
    home[$n]=$l
  done
done
checked=0
for l in "$@"; do
  for f in "$dir/$l"/*.[ch]; do
    [ -e "$f" ] || continue
    while IFS=: read -r line inc; do
      h=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"([^"]+)".*/\1/' <<< "$inc")
      checked=$((checked + 1))
      if [ -z "${home[$h]+x}" ]; then
        echo "layers: $l/$(basename "$f"):$line includes \"$h\", which is no solver header"
        bad=1
      elif [ "${rank[${home[$h]}]}" -gt "${rank[$l]}" ]; then
        echo "layers: $l/$(basename "$f"):$line includes $h of layer ${home[$h]}, above $l"
        bad=1
      fi
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f")
  done
done
echo "layers: $# layers, ${#home[@]} headers, $checked includes checked: $([ $bad = 0 ] && echo pass || echo FAIL)"
exit $bad
