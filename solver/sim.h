/* sim: the state of one simulation and its time step (MODEL.md "Time step").
 *
 * Step n (the paper's appendix scheme, coupling = split):
 *   1. Cahn-Hilliard for (phi^n, mu^n), advected by v^{n-1}, W' linearised about phi^{n-1},
 *      volume correction with the sharp volume of phi^{n-1}          (cahn_hilliard.h)
 *   2. Stokes for (u^n, p^n) with geometry phi^{n-1}, c^{n-1} and the new mu^n:
 *      force Pe 3 sqrt 2 sigma(c^{n-1}) mu^n grad phi^{n-1}            (stokes.h)
 *   3. velocity extension v^n from phi^n and u^n (extension = off: v^n = u^n)
 *   4. concentration c^n from phi^n, phi^{n-1}, v^n
 * then, every adapt_interval steps or when the interface reaches the edge of the fine band,
 * the mesh is rebuilt around phi^n and every field transferred (adapt.h).
 * coupling = monolithic solves steps 1 and 2 as one system (coupled.h): phi advected by
 * u^n (linearised about phi^{n-1}), the capillary force with mu^n on the left-hand side.
 * Sub-models (scene [model]): interface = frozen keeps phi (mu is its chemical potential,
 * computed once per mesh); flow = off keeps u = 0; surface = passive has sigma = 1, off has
 * sigma = 0 (no surface forces); both keep c fixed (step 4 runs for surface = active only).
 * surface = active adds the Marangoni force Pe |grad phi|* sigma'(c^{n-1}) P grad c^{n-1} to
 * step 2, sigma(c) = 2 c^2 / (c^2 + 1).
 * Fields: phi, mu, u_z, u_rho, v_z, v_rho, c (P2) and p (P1) on the current mesh. */
#ifndef PF_SIM_H
#define PF_SIM_H

#include "adapt.h"
#include "cahn_hilliard.h"
#include "concentration.h"
#include "coupled.h"
#include "extension.h"
#include "mesh.h"
#include "scene.h"
#include "stokes.h"

enum { SIM_PHI, SIM_MU, SIM_UZ, SIM_UR, SIM_VZ, SIM_VR, SIM_C, SIM_NP2 };

typedef struct {
  double ch, stokes_assemble, stokes_factor, stokes_solve, extension, concentration, adapt, total; /* s, last step */
} sim_timing;

typedef struct {
  scene sc;
  mesh *macro, *m;
  double *f[SIM_NP2]; /* P2 fields */
  double *p;          /* P1 pressure */
  double t;
  long step;
  double V0, m0;       /* initial sharp volume and surface mass */
  long last_adapt;     /* step of the last remesh */
  int fixed_mesh;      /* never remesh (verification of the conservation on a fixed mesh) */
  int nremesh;
  adapt_params ap;
  adapt_report last_remesh;
  stokes *st;
  ch *chs;
  ext *ex;
  conc *cc;
  coupled *cp; /* coupling = monolithic */
  sim_timing tm;
} sim;

/* Observables of MODEL.md at the current state. */
typedef struct {
  double t, V, V_rel, m_rel, u_cell;
  double z_left, z_right, u_left, u_right, c_left, c_right;
  int ndof; /* Stokes unknowns */
} sim_obs;

/* Mesh around the initial cell(s), initial fields. */
int sim_create(const scene *sc, sim **out);
void sim_destroy(sim **S);
int sim_step(sim *S);
int sim_observe(const sim *S, sim_obs *o);
/* Replace mesh and fields (restart); takes ownership of m and the arrays. */
int sim_set_state(sim *S, mesh *m, double **f, double *p, double t, long step, double V0, double m0, long last_adapt);
/* The Stokes problem of step 2, for verification programs that change parts of it:
 * sim_stokes_params fills viscosity, surface viscosity, friction and the channel boundary
 * conditions from the scene; sim_surface_force is the force callback (stokes_params.force)
 * with a sim_force_ctx: Pe (3 sqrt 2 sigma(c) mu grad phi + |grad phi|* sigma'(c) P grad c),
 * sigma = 1 and no Marangoni term unless surface = active.  Set t = -1 before use. */
typedef struct {
  const mesh *m;
  const double *phi, *mu, *c;
  double Pe, grad_cut;
  int surface; /* scene_surface */
  int capillary; /* include the capillary term (0 in the monolithic step, where it is implicit) */
  int t;       /* cache: element whose local values are held */
  double pl[6], ml[6], cl[6];
} sim_force_ctx;
void sim_stokes_params(const scene *sc, stokes_params *P);
void sim_surface_force(const fe_elem *E, int q, double *f, void *ctx);
/* sigma(c) = 2 c^2 / (c^2 + 1) and its derivative (surface = active). */
double sim_sigma(double c);
double sim_dsigma(double c);
const char *sim_field_name(int k);

#endif
