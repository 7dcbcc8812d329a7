#!/bin/bash
# Keep the checkpoints of interrupted ensemble runs in git, so that a run longer than a working
# session (a Fig. 6 pair: about 4.5 hours) continues in the next one from a fresh clone.
#
#   scripts/keep-checkpoints.sh [--dry-run] [REPORTS_DIR]     (default: reports)
#
# For every run directory REPORTS_DIR/fig*/runs/NAME: if its run_status.txt says "interrupted"
# (or "running": a run still going, whose last periodic checkpoint is complete, since checkpoints
# are replaced atomically) and it has a checkpoint.h5, the checkpoint is staged (git add -f: *.h5 of runs are ignored);
# if the run has finished, ended or stopped, a checkpoint still tracked is removed from the index
# (the file stays on disk, so the run can still be extended here).  Nothing is committed: the
# caller commits.  The checkpoints are 5 MB (one cell, r02) to 11 MB (two cells); only runs that
# cannot finish within a session should be left interrupted at its end.
set -euo pipefail
dry=0
if [ "${1:-}" = "--dry-run" ]; then dry=1; shift; fi
reports=${1:-reports}
[ -d "$reports" ] || { echo "keep-checkpoints: no directory $reports" >&2; exit 2; }
git rev-parse --git-dir > /dev/null 2>&1 || { echo "keep-checkpoints: not inside a git work tree" >&2; exit 2; }
kept=0 dropped=0
for status in "$reports"/fig*/runs/*/run_status.txt; do
  [ -f "$status" ] || continue
  dir=$(dirname "$status")
  ck="$dir/checkpoint.h5"
  word=$(awk 'NR == 1 {print $1}' "$status")
  tracked=0
  git ls-files --error-unmatch "$ck" > /dev/null 2>&1 && tracked=1
  live=0
  case $word in interrupted | running) live=1 ;; esac
  if [ $live = 1 ] && [ -f "$ck" ]; then
    echo "keep-checkpoints: keep $ck ($(cat "$status"))"
    [ $dry = 1 ] || git add -f "$ck"
    kept=$((kept + 1))
  elif [ $live = 0 ] && [ $tracked = 1 ]; then
    echo "keep-checkpoints: drop $ck from git ($word)"
    [ $dry = 1 ] || git rm -q --cached "$ck"
    dropped=$((dropped + 1))
  fi
done
echo "keep-checkpoints: $kept kept, $dropped dropped$([ $dry = 1 ] && echo ' (dry run)')"
