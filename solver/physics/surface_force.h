/* surface_force: the force the active cortex exerts on the fluid (paper Sec. II B, docs/model.md
 * "Momentum"), shared by the split step (a body force of stokes.h) and the monolithic step
 * (coupled.h, where the capillary part is implicit):
 *   f = Pe (3 sqrt 2 sigma(c) mu grad phi  +  |grad phi|* sigma'(c) P grad c),
 * the capillary (normal) force with the Cahn-Hilliard potential mu and the Marangoni
 * (tangential) force, P = I - n n, n = grad phi / |grad phi|.  3 sqrt 2 is the scaling that
 * makes int 3 sqrt 2 eps |grad phi|^2 dx the interface area for the tanh profile of width eps.
 * Active surface: sigma(c) = 2 c^2 / (c^2 + 1); passive: sigma = 1, no Marangoni force;
 * off: no surface force. */
#ifndef PF_SURFACE_FORCE_H
#define PF_SURFACE_FORCE_H

#include "fe.h"

/* sigma(c) = 2 c^2 / (c^2 + 1) and sigma'(c) = 4 c / (c^2 + 1)^2. */
double sforce_sigma(double c);
double sforce_dsigma(double c);
/* The capillary coefficient Pe 3 sqrt 2 sigma (the one place 3 sqrt 2 is written). */
double sforce_capillary(double Pe, double sigma);

/* Context of sforce_eval: the P2 fields at time level n-1 (phi, c) and the new mu. */
typedef struct {
  const mesh *m;
  const double *phi, *mu, *c;
  double Pe, grad_cut;
  int active;    /* 1: sigma(c) and the Marangoni force; 0: passive, sigma = 1 */
  int capillary; /* include the capillary term (0 in the monolithic step, where it is implicit) */
  int t;         /* cache: element whose local values are held (-1: none) */
  double pl[6], ml[6], cl[6];
} sforce_ctx;

/* A context for mesh m and the given fields (c may be NULL when not active). */
sforce_ctx sforce_context(const mesh *m, const double *phi, const double *mu, const double *c, double Pe,
                          double grad_cut, int active, int capillary);
/* f at quadrature point q of element E (the stokes_params.force callback; ctx a sforce_ctx). */
void sforce_eval(const fe_elem *E, int q, double *f, void *ctx);

#endif
