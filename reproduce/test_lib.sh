# shellcheck shell=bash
# Helpers of the ensemble tests (sourced by test_ensemble.sh and test_slurm.sh).

# tiny_runs MANIFEST DIR SCENE T_END: three runs r1..r3 (seeds 1 to 3) of SCENE at eps 0.1 on a
# channel of length 5, dt 0.02 to T_END (0.09 s per step), a table row every step, in DIR/rN; the
# cigar's ends are 0.88 from the channel's, so the opening guard (which would end the runs at
# step 0) is off
tiny_runs() {
  local o="model.eps=0.1 numerics.h_int=0.1 domain.length=5 numerics.dt=0.02 numerics.t_end=$4 guards.opening_action=off"
  o="$o output.table_interval=0.02 output.checkpoint_interval=0.04 output.field_interval=$4"
  for s in 1 2 3; do echo "r$s $3 $2/r$s init.seed=$s $o"; done > "$1"
}

# interrupt_at_rows PID TABLE N: SIGINT to PID once TABLE has N data rows (or after 30 s);
# rc = PID's exit status (a global, for the caller)
# shellcheck disable=SC2034
interrupt_at_rows() {
  rc=0
  for _ in $(seq 600); do
    [ -f "$2" ] && [ "$(grep -vc '^#' "$2")" -ge "$3" ] && break
    sleep 0.05
  done
  kill -INT "$1"
  wait "$1" || rc=$?
}
