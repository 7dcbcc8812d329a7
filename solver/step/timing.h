/* timing: the run's timing.dat, where the time goes.  One row per process segment of a run (a
 * fresh start, then one per restart): the steps it took, the mean number of unknowns and the sums
 * of the phase times (sim_timing) over its steps, rewritten atomically at every checkpoint and at
 * the end.  A restart keeps the rows of the segments that ended at or before its checkpoint, so
 * the column sums over the rows are the run's whole cost. */
#ifndef PF_TIMING_H
#define PF_TIMING_H

#include "sim.h"

typedef struct {
  long from, to;
  double ndof_sum, ch, assemble, factor, solve, extension, concentration, adapt, output, total;
  long factorisations, krylov_its;
  char *kept; /* earlier segments' rows, as read */
} timing_table;

/* Start a segment at step `step`; unless fresh, keep the rows of path whose segment ended at or
 * before that step (a restart). */
int timing_open(timing_table *T, const char *path, long step, int fresh);
/* Add one step that ended at `step`: phase times tm, unknowns, output and total seconds. */
void timing_add(timing_table *T, long step, const sim_timing *tm, int ndof, double output, double total);
int timing_write(const timing_table *T, const char *path);
void timing_close(timing_table *T);

#endif
