/* sim: the state of one simulation: the scene, the macro mesh, the fields (fields.h) on the
 * current adaptive mesh, the clock, and the sub-solvers built for that mesh.  The time step
 * itself is in step.h.  Sub-models (scene [model]): interface = frozen keeps phi (mu is its
 * chemical potential, computed once per mesh); flow = off keeps u = 0; surface = passive has
 * sigma = 1, off has no surface force; both keep c fixed (the concentration equation is solved
 * for surface = active only). */
#ifndef PF_SIM_H
#define PF_SIM_H

#include <signal.h>

#include "adapt.h"
#include "cahn_hilliard.h"
#include "cells.h"
#include "concentration.h"
#include "coupled.h"
#include "extension.h"
#include "fields.h"
#include "mesh.h"
#include "scene.h"
#include "stokes.h"

typedef struct {
  double ch, stokes_assemble, stokes_factor, stokes_solve, extension, concentration, adapt, total; /* s, last step */
  int factorisations, krylov_its; /* of the UMFPACK systems in the last step (numerics.solver) */
} sim_timing;

/* Where a run stands besides its fields (what a checkpoint keeps). */
typedef struct {
  double t;
  long step;
  double V0, m0;   /* initial sharp volume and surface mass */
  long last_adapt; /* step of the last remesh */
  int nremesh;
} sim_history;

#define SIM_MAX_CELLS 8 /* cell.count at most (scene: 1 or 2) */

typedef struct {
  scene sc;
  mesh *macro;
  fields *F;
  double t;
  long step;
  double V0, m0;
  /* each initial cell's sharp volume, left to right (cells.h), the targets of the per-cell volume
   * correction; a function of the scene, so sim_create makes the same ones for a restart */
  double V0_cell[SIM_MAX_CELLS];
  long last_adapt;
  int fixed_mesh; /* never remesh (verification of the conservation on a fixed mesh) */
  int nremesh;
  adapt_params ap;
  fields_report last_remesh;
  /* sub-solvers on F->m (NULL where the scene does not use them) */
  stokes *st;
  ch *chs;
  ext *ex;
  conc *cc;
  coupled *cp; /* coupling = monolithic */
  sim_timing tm;
  double dt_sub; /* the size of the sub-step being taken (step_advance), 0 outside a step */
  int nsub;      /* sub-steps of the last step (start-up or numerics.substep_courant; 0 before one) */
} sim;

/* Observables of docs/model.md at the current state. */
typedef struct {
  double t, V, V_rel, m_rel, u_cell;
  double z_left, z_right, u_left, u_right, c_left, c_right;
  int ndof; /* Stokes unknowns */
} sim_obs;

/* Observables of one cell (cells.h): its sharp volume V and V_rel = V / V0_cell; its speed
 * u_cell = 2 pi int phi u_z rho dA over its region / V0_cell (the single cell's u_cell restricted
 * to the region); its ends, the outermost phi = 1/2 crossings on the axis edges of its region,
 * with u_z and c there (NaN without a crossing).  While the cells are not the scene's (their
 * number is not cell.count: merged or split) V_rel is NaN and u_cell is divided by V. */
typedef struct {
  double V, V_rel, u_cell;
  double z_left, z_right, u_left, u_right, c_left, c_right;
  int axis; /* the cell holds an axis node */
} sim_cell_obs;

/* Mesh around the initial cell(s), initial fields. */
int sim_create(const scene *sc, sim **out);
void sim_destroy(sim **S);
/* init.relax_time > 0: step the cell as a passive droplet (surface = passive, c = c0) for that
 * time, then set the clock to t = 0, step 0, initialise c by init.concentration on the relaxed
 * shape and take its surface mass as m0 (V0 stays the initial shape's).  A new run calls it once
 * after sim_create (run.c); a restart does not.  *stop set (a signal): returns PF_OK with
 * *stopped = 1 and the state half relaxed (to be discarded).  Non-finite phi or u: PF_ERR_NUMERIC.
 * sim_create refuses relax_time > 0 where the channel would move the droplet (the mode start is
 * centred on cell.center). */
int sim_relax(sim *S, volatile sig_atomic_t *stop, int *stopped);
int sim_observe(const sim *S, sim_obs *o);
/* The leftmost and rightmost phi = 1/2 crossings on the axis (sim_obs's z_left, z_right; NaN
 * without a crossing), without the rest of sim_observe. */
void sim_axis_extent(const sim *S, double *z_left, double *z_right);
/* o[k], k < C->n, for the cells C of the current state (cells_find on S->F's phi). */
int sim_observe_cells(const sim *S, const cells *C, sim_cell_obs *o);
/* Replace the fields (taking ownership of F) and the history (restart); rebuilds the solvers. */
int sim_set_state(sim *S, fields *F, const sim_history *h);
sim_history sim_get_history(const sim *S);
/* Build the sub-solvers for the current mesh (after sim_create, a remesh or a restart). */
int sim_solvers_rebuild(sim *S);

#endif
