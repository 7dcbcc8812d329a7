/* run: a whole simulation from a scene, with its outputs (README "Outputs"):
 *   scene.ini        the fully resolved scene
 *   timeseries.dat   one row per table interval (columns named in the '#' header)
 *   profiles/surface_SSSSSSSS.dat, profiles/centreline_SSSSSSSS.dat   at the table interval
 *   fields.h5 + fields.xdmf                                           at the field interval
 *   checkpoint.h5    the full state, written atomically at the checkpoint interval, at the end
 *                    and when stopped; `--restart` continues from it.
 * Output times are whole numbers of steps (interval / dt rounded, at least 1), so a
 * restarted run writes exactly what the uninterrupted one would.  Every table row is flushed
 * as it is written; files rewritten whole go through a temporary file and a rename. */
#ifndef PF_RUN_H
#define PF_RUN_H

#include <signal.h>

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
} run_options;

/* Returns PF_OK when t_end is reached or the run was stopped (then *stopped = 1). */
int run_scene(const scene *sc, const run_options *opt, int *stopped);
/* Write the checkpoint of S to dir/checkpoint.h5 (atomically). */
int run_checkpoint_write(const sim *S, const char *dir);
/* The surface profile of S (the profiles/surface_*.dat format: columns cell s z rho c u_z u_rho
 * u_tangential sigma along the phi = 1/2 contour of each cell, from its left end), atomically. */
int run_write_surface(const sim *S, const char *path);
/* Replace the state of S by the checkpoint at path. */
int run_checkpoint_read(sim *S, const char *path);

#endif
