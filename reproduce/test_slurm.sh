#!/usr/bin/env bash
# The Slurm path of the ensemble runner, for real: a single-node Slurm (slurmctld and slurmd on
# localhost, munge for authentication) configured and started in a temporary directory, a
# manifest of three short runs (smoke.ini at eps 0.1, 20 steps) submitted with
# `ensemble --slurm` as a job array with an aggregation job after it.  One run is interrupted
# beforehand (SIGINT to `ensemble --task`), so its task resumes from the checkpoint.  Checks:
# every task and the aggregation job ran, the aggregation ran after the array, the tables and
# end profiles equal those of the local runner (-j 2) entry by entry (they are bitwise equal on
# one machine; the comparison allows round-off, 1e-12 relative), and a second submission has
# nothing left to run.  Exit 77 (ctest: skipped) with the reason when slurm-wlm or munge is not
# installed (bash scripts/install-deps.sh --slurm).
# usage: test_slurm.sh ENSEMBLE SOURCE_DIR WORK_DIR (helpers: test_lib.sh)
set -euo pipefail
ens=$1 src=$2 work=$3/slurm_test
for p in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  if ! command -v "$p" > /dev/null; then
    echo "test_slurm: SKIPPED: $p not found; slurm-wlm and munge are not installed (bash scripts/install-deps.sh --slurm)"
    exit 77
  fi
done
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
T=$(mktemp -d /tmp/pfcell-slurm.XXXXXX)
chmod 755 "$T"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  rm -rf "$T"
}
trap cleanup EXIT
fail() {
  echo "test_slurm: FAIL: $*" >&2
  for f in "$T"/log/*; do echo "--- $f" >&2; tail -5 "$f" >&2; done
  exit 1
}
mkdir -p "$T/state" "$T/spool" "$T/log"
mungekey -c -k "$T/munge.key" -b 1024
chmod 600 "$T/munge.key"
munged -F -f --socket="$T/munge.sock" --key-file="$T/munge.key" --log-file="$T/log/munged.log" \
  --pid-file="$T/munged.pid" --seed-file="$T/munged.seed" > "$T/log/munged.out" 2>&1 &
pids+=($!)
port=$((20000 + $$ % 20000))
node=$(hostname -s)
cat > "$T/slurm.conf" << EOF
ClusterName=pfcelltest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge.sock
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf
for _ in $(seq 50); do [ -S "$T/munge.sock" ] && break; sleep 0.1; done
slurmctld -D -i -f "$SLURM_CONF" > "$T/log/slurmctld.out" 2>&1 &
pids+=($!)
sleep 1
slurmd -D -f "$SLURM_CONF" > "$T/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 120); do
  sinfo -h -o %T 2> /dev/null | grep -q '^idle' && break
  sleep 0.5
done
sinfo -h -o %T | grep -q '^idle' || fail "the node did not come up: $(sinfo 2>&1)"
echo "test_slurm: slurmctld and slurmd up on $node, port $port"

cd "$work"
# shellcheck source=reproduce/test_lib.sh
. "$src/reproduce/test_lib.sh"
for m in L S; do tiny_runs "$m.txt" "$m" "$src/data/scenes/smoke.ini" 0.4; done
"$ens" -j 2 --progress 100 L.txt > L.log || fail "local runner: $(tail -3 L.log)"

# run 0 of S interrupted before the submission: its task must resume it
"$ens" --task 0 S.txt > pre.log 2>&1 &
interrupt_at_rows $! S/r1/timeseries.dat 4
[ "$rc" = 130 ] || fail "interrupting --task 0: exit status $rc"
grep -q '^interrupted' S/r1/run_status.txt || fail "S/r1 not interrupted: $(head -1 S/r1/run_status.txt)"

"$ens" --slurm --slurm-dir "$work/slurm" --then "touch $work/aggregated" S.txt > submit.log \
  || fail "submission: $(cat submit.log)"
cat submit.log
array=$(sed -n 's/^ensemble: submitted array job \([0-9]*\):.*/\1/p' submit.log)
[ -n "$array" ] || fail "no array job id in the submission"
for _ in $(seq 600); do
  [ -z "$(squeue -h 2> /dev/null)" ] && [ -f aggregated ] && break
  sleep 0.5
done
[ -f aggregated ] || fail "the aggregation job did not run: $(squeue 2>&1); $(cat slurm/aggregate.out 2>&1)"
grep -q 'all 3 runs finished' slurm/aggregate.out || fail "aggregation: $(cat slurm/aggregate.out)"
for i in 0 1 2; do [ -f "slurm/task-$i.out" ] || fail "no output of task $i"; done
grep -q 'task 0, run r1: resume' slurm/task-0.out || fail "task 0 did not resume: $(cat slurm/task-0.out)"
grep -q 'task 1, run r2: fresh' slurm/task-1.out || fail "task 1: $(cat slurm/task-1.out)"
[ "$(stat -c %Y aggregated)" -ge "$(stat -c %Y S/r3/run_status.txt)" ] || fail "aggregation before the array ended"

# every entry of the tables (but step_seconds) and the end profiles against the local runner's
same() {
  awk 'NR == FNR { if ($0 !~ /^#/) a[++n] = $0; next }
       $0 !~ /^#/ { m++; k = split(a[m], x); j = split($0, y); if (k != j) exit 1
         for (i = 1; i <= k - d; i++) { if (x[i] == y[i]) continue
           if (x[i] + 0 != x[i] || (x[i] - y[i]) ^ 2 > 1e-24 * (x[i] ^ 2 + y[i] ^ 2)) exit 1 } }
       END { if (m != n) exit 1 }' d="$3" "$1" "$2"
}
for s in 1 2 3; do
  same "L/r$s/timeseries.dat" "S/r$s/timeseries.dat" 1 || fail "r$s: table differs from the local runner's"
  same "L/r$s/profiles/surface_00000020.dat" "S/r$s/profiles/surface_00000020.dat" 0 || fail "r$s: end profile"
  cmp -s <(grep -v '^#' "L/r$s/timeseries.dat" | awk '{NF--; print}') \
         <(grep -v '^#' "S/r$s/timeseries.dat" | awk '{NF--; print}') && echo "test_slurm: r$s bitwise equal"
done

# the same rules on a second submission: nothing left, only the aggregation job
rm -f aggregated
"$ens" --slurm --slurm-dir "$work/slurm" --then "touch $work/aggregated" S.txt > submit2.log || fail "resubmission"
grep -q 'no run left to submit' submit2.log || fail "resubmission: $(cat submit2.log)"
for _ in $(seq 120); do [ -f aggregated ] && break; sleep 0.5; done
[ -f aggregated ] || fail "the second aggregation job did not run"
echo "test_slurm: passed (array job $array: 3 tasks, aggregation after it, outputs equal the local runner's)"
