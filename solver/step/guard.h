/* guard: is the run still sane?  Measured on the state after each whole step (step_advance,
 * remeshing included).  run_scene (run.h) evaluates the guards after every step, before it
 * writes any output of that step; step_advance does not, so a program that calls step_advance
 * directly (the verification studies) runs unguarded unless it calls guard_check itself.
 *
 *   guard       value                                              trips when       key ([guards])
 *   finite      number of non-finite values in phi, mu, u, v, c, p > 0                finite_action
 *   volume      |V/V0 - 1|, V the sharp volume of phi > 1/2        > volume         volume_action
 *   mass        |m/m0 - 1|, m = int |grad phi|* c (surface active) > mass           mass_action
 *   courant     max |v| dt / h_int over the P2 nodes with          > courant        courant_action
 *               0.05 < phi < 0.95, v = (v_z, v_rho) the extended velocity
 *   cells       number of cells (components of phi > 1/2)          != cell.count    topology_action
 *   axis        number of those cells that do not touch the axis   > 0              topology_action
 *   c_negative  -min c over the P2 nodes with 0.05 < phi < 0.95    > c_negative     c_negative_action
 *               (surface active)
 *   opening     distance of the cells' outermost phi = 1/2 crossings < opening        opening_action
 *               on the axis from the channel ends z = -+length/2
 *               (sim_axis_extent; with at least one cell)
 * Cells (cells_count, cells.h): the P2 nodes with phi > 1/2, two of them joined when they belong
 * to one triangle (union-find); a cell touches the axis when it holds a node of an axis edge.  So
 * a neck narrower than a triangle separates two cells, and a cell whose axis nodes all fall below
 * 1/2 (a ring: its ends have met) is off the axis.
 * Actions (scene_guard_action): off; warn: report once per run; stop: report and stop the run;
 * auto (topology only): stop when cell.count = 1, warn when it is 2; end (opening only): the run
 * ends as finished, at the first table row at which the guard trips (run.c): the cell has reached
 * the end of the channel, where the open end's flow is no longer the channel's (docs/decisions.md
 * 28), and the run has nothing more to say.  The guards are measured after every step, the end
 * is taken at a table step, so that the run's last row is its end. */
#ifndef PF_GUARD_H
#define PF_GUARD_H

#include "sim.h"

typedef enum {
  GUARD_FINITE, GUARD_VOLUME, GUARD_MASS, GUARD_COURANT, GUARD_CELLS, GUARD_AXIS, GUARD_C_NEGATIVE, GUARD_OPENING,
  GUARD_N
} guard_kind;

/* Every guard's value on one state, its threshold and the action of the scene for it. */
typedef struct {
  double value[GUARD_N], threshold[GUARD_N];
  int action[GUARD_N];  /* SCENE_GUARD_OFF, _WARN, _STOP or _END (auto resolved) */
  int applies[GUARD_N]; /* 0 where the scene makes the guard meaningless (mass, c with a passive surface) */
} guard_values;

/* One report: guard k tripped at this step with this value. */
typedef struct {
  guard_kind kind;
  int action; /* SCENE_GUARD_WARN, SCENE_GUARD_STOP or SCENE_GUARD_END */
  long step;
  double t, value, threshold;
} guard_event;

/* What a run remembers between steps: which guards have warned already. */
typedef struct {
  int warned[GUARD_N];
} guard_state;

/* "finite", "volume", ...; NULL outside the range. */
const char *guard_name(guard_kind k);
/* The guard of that name, or -1. */
int guard_lookup(const char *name);
/* The value, in words, with its threshold: "|V/V0 - 1| = 0.031 > 0.02 (guards.volume)". */
void guard_describe(const guard_event *ev, char *buf, size_t n);
/* Measure every guard on S. */
int guard_measure(const sim *S, guard_values *g);

/* max |v| over the band nodes 0.05 < phi < 0.95 (the speed of the Courant guard and of the
 * adaptive sub-steps, numerics.substep_courant). */
double guard_band_speed(const sim *S);
/* Whether guard k trips with value x against threshold h. */
int guard_trips(guard_kind k, double x, double h);
/* Measure S and list the guards that report at this step (stops and ends always; warnings the
 * first time only, marking them in gs) in ev[0 .. *nev - 1] (room for GUARD_N), stops first, then
 * ends; the values in *g if g is not NULL. */
int guard_check(const sim *S, guard_state *gs, guard_event *ev, int *nev, guard_values *g);

#endif
