/* coupled: the Cahn-Hilliard and Stokes steps (1 and 2 of step.h) solved as one linear system
 * (scene model.coupling = monolithic), in the spirit of the paper's "monolithic" wording:
 *   phi is advected by the new velocity, linearised as u^n . grad phi^{n-1}, and
 *   the capillary force Pe 3 sqrt 2 sigma(c^{n-1}) mu^n grad phi^{n-1} acts with the new mu^n,
 * so the two equations couple through the off-diagonal blocks
 *   phi rows:  + int (u . grad phi^{n-1}) psi dm          (dm as in cahn_hilliard.h)
 *   u rows:    - int Pe 3 sqrt 2 sigma mu grad phi^{n-1} . w rho
 * (the coefficient is sforce_capillary, surface_force.h).
 * Everything else (viscous, surface-viscous, Marangoni and boundary terms; the Cahn-Hilliard
 * operator, volume correction and wall condition) is the same as in the split step: the
 * element blocks come from stokes_element and ch_element.
 * Unknowns [u_z (P2) | u_rho (P2) | p (P1) | phi (P2) | mu (P2)], one UMFPACK factorisation. */
#ifndef PF_COUPLED_H
#define PF_COUPLED_H

#include "cahn_hilliard.h"
#include "fields.h"
#include "stokes.h"

typedef struct coupled coupled;

int coupled_create(const mesh *m, lin_ordering ord, coupled **out);
void coupled_destroy(coupled **c);
/* One step on the fields fl of c's mesh: reads c^{n-1} from fl, writes phi^n, mu^n, u^n, p^n
 * into fl.  SP->force must not contain the capillary force (it is in the matrix); the tension
 * is sigma(c^{n-1}) for an active surface, 1 otherwise (surface_force.h); Pe scales the
 * capillary coupling. */
int coupled_step(coupled *c, const ch_params *CP, const stokes_params *SP, double Pe, int active,
                 const double *phi_old, fields *fl);
const lin_stats *coupled_lin_stats(const coupled *c);
/* The last solve: iterations, factorisation, seconds (asm.h). */
const asm_solve_info *coupled_last_solve(const coupled *c);

#endif
