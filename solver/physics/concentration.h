/* concentration: the diffuse-domain surface concentration (paper eq. phase_field:conc and
 * appendix "Time Discretization"):
 *
 *   (|grad phi^n|* c^n - |grad phi^{n-1}|* c^{n-1}) / dt + div(|grad phi^n|* c^n v^n)
 *     - div(D grad c^n) = s |grad phi^n|* / dt,       D = max(|grad phi^n|*, d_floor).
 *
 * Weak form (rho weight), the advection integrated by parts (no flux through the boundary,
 * where |grad phi| = 0):
 *   int [|grad phi^n|* c psi / dt - |grad phi^n|* c v . grad psi + D grad c . grad psi] rho
 *     = int [|grad phi^{n-1}|* c^{n-1} / dt + s |grad phi^n|* / dt] psi rho.
 * With psi = 1 the surface mass m = 2 pi int |grad phi|* c rho obeys m^n = m^{n-1} + 2 pi s A^n
 * exactly, A^n = int |grad phi^n|* rho: with s = 0 it is conserved to round-off on a fixed mesh.
 *
 * Mass correction.  The paper adds (alpha / dt) |grad phi| (m(t) - m(0)); integrated it gives
 * m^n - m(0) = (1 + alpha A)(m^{n-1} - m(0)): it amplifies a mass error.  The restoring form
 * used here (correction = restoring):
 *   s = alpha (m(0) - m^{n-1}) / (2 pi A^n),   so   m^n - m(0) = (1 - alpha)(m^{n-1} - m(0)),
 * which removes a mass error (from remeshing) geometrically for 0 < alpha < 2 (monotonically
 * for alpha <= 1) and is unstable for alpha > 2.  correction = paper keeps the printed form for
 * comparison; alpha = 0 switches it off. */
#ifndef PF_CONCENTRATION_H
#define PF_CONCENTRATION_H

#include "asm.h"
#include "lin.h"

typedef enum { CONC_CORR_RESTORING = 0, CONC_CORR_PAPER } conc_correction;

typedef struct {
  double dt, grad_cut, d_floor, alpha;
  conc_correction correction;
  double m0, m_prev; /* m(0) and m(t^{n-1}) (3D surface masses) */
  asm_reuse reuse;   /* factor reuse of the solve (asm.h); zero: factorise every time */
} conc_params;

typedef struct conc conc;

void conc_params_default(conc_params *P);
int conc_create(const mesh *m, lin_ordering ord, conc **out);
void conc_destroy(conc **c);
/* c^n from c^{n-1} on phi^{n-1}, phi^n, advected by v^n (vz, vr may be NULL: no advection).
 * phi_old2, c_old2 (step n-2) NULL: the backward Euler step above; otherwise BDF2,
 *   (3 |grad phi^n|* c^n - 4 |grad phi^{n-1}|* c^{n-1} + |grad phi^{n-2}|* c^{n-2}) / (2 dt),
 * with the correction source scaled by 3/2 so that it removes the same fraction of a mass error
 * per step; with s = 0, m^n = (4 m^{n-1} - m^{n-2}) / 3 keeps a conserved mass exactly. */
int conc_step(conc *c, const conc_params *P, const double *phi_old2, const double *phi_old, const double *phi,
              const double *c_old2, const double *c_old, const double *vz, const double *vr, double *c_new);
const lin_stats *conc_lin_stats(const conc *c);
/* The last solve: iterations, factorisation, seconds (asm.h). */
const asm_solve_info *conc_last_solve(const conc *c);

#endif
