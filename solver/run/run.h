/* run: a whole simulation from a scene, with its outputs (README "Outputs"):
 *   scene.ini        the fully resolved scene
 *   timeseries.dat   one row per table interval (columns named in the '#' header)
 *   cells.dat        one row per cell (cells.h) and table interval (sim_observe_cells), and an
 *                    event line "# event step=N ..." where the number of cells changes
 *   profiles/surface_SSSSSSSS.dat, profiles/centreline_SSSSSSSS.dat   at the table interval
 *   fields.h5 + fields.xdmf                                           at the field interval
 *   checkpoint.h5    the full state, written atomically at the start of a fresh run, at the
 *                    checkpoint interval, at the end and when stopped (not when a guard stops
 *                    the run: the checkpoint of an earlier step stays); `--restart` continues
 *                    from it.
 *   run_status.txt   first line: running | finished | interrupted | stopped guard=NAME ... |
 *                    error ..., each with step=N t=T (README "Outputs"); then one line per guard
 *                    warning (warning guard=NAME step=N t=T value=X threshold=H).
 * After every step the guards (guard.h) are evaluated before any output of the step.
 * Output times are whole numbers of steps (interval / dt rounded, at least 1), so a
 * restarted run writes exactly what the uninterrupted one would (the tables keep their rows and
 * events up to the checkpoint's step and go on from there).  Every table row is flushed
 * as it is written; files rewritten whole go through a temporary file and a rename. */
#ifndef PF_RUN_H
#define PF_RUN_H

#include <signal.h>

#include "guard.h"
#include "scene.h"
#include "sim.h"

typedef struct {
  const char *out;           /* output directory (created) */
  const char *restart;       /* checkpoint to continue from, or NULL; the scene.ini beside it must
                                equal the scene but for numerics.t_end and output.* (PF_ERR_INPUT) */
  volatile sig_atomic_t *stop; /* set asynchronously (SIGINT/SIGTERM): checkpoint and return */
  long max_steps;            /* stop after this many steps in this call (0: no limit; tests) */
  /* progress after each step (may be NULL) */
  void (*progress)(const sim *S, const sim_obs *o, double step_seconds, double eta_seconds, void *ctx);
  void *progress_ctx;
  /* a guard reports (guard.h): a warning, or the stop that ends the run; checkpoint_step: the
   * step of the checkpoint on disk (-1: none).  May be NULL. */
  void (*on_guard)(const guard_event *ev, long checkpoint_step, void *ctx);
  void *on_guard_ctx;
  /* the number of cells (cells.h) changed from `from` at the step before to `to` (merged, split;
   * also a line in cells.dat).  May be NULL. */
  void (*on_cells)(long step, double t, int from, int to, void *ctx);
  void *on_cells_ctx;
} run_options;

/* How a run that returns PF_OK ended. */
enum { RUN_FINISHED = 0, RUN_INTERRUPTED = 1, RUN_GUARD_STOP = 2, RUN_ENDED = 3 };

/* Returns PF_OK when t_end is reached (*stopped = RUN_FINISHED), the run was stopped by opt->stop
 * or max_steps (RUN_INTERRUPTED, checkpoint written) or by a guard (RUN_GUARD_STOP: no output of
 * the step that tripped it, the checkpoint of an earlier step kept), or ended by a guard whose
 * action is end (RUN_ENDED: the opening guard; the step that tripped it, a table step, is the
 * last one, with all its outputs and a checkpoint; run_status.txt says "ended"). */
int run_scene(const scene *sc, const run_options *opt, int *stopped);
/* Write the checkpoint of S to dir/checkpoint.h5 (atomically). */
int run_checkpoint_write(const sim *S, const char *dir);
/* The surface profile of S (the profiles/surface_*.dat format: columns cell s z rho c u_z u_rho
 * u_tangential sigma along the phi = 1/2 contour of each cell, from its left end), atomically. */
int run_write_surface(const sim *S, const char *path);
/* Replace the state of S by the checkpoint at path. */
int run_checkpoint_read(sim *S, const char *path);

#endif
