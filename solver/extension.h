/* extension: the velocity extension v of u off the interface (paper eq. v_extended):
 *
 *   |grad phi|* v - div(D n n . grad v) = |grad phi|* u,   per component,  D = max(|grad phi|*, d_floor),
 *
 * so that v = u on the interface and n . grad v = 0 across it (constant normal extension).
 * n = grad phi / |grad phi| where |grad phi| > grad_cut, n = 0 elsewhere.  Weak form (rho weight):
 *   int [(|grad phi|* + delta_m) v w + D (n . grad v)(n . grad w) + delta_d grad v . grad w] rho
 *     = int |grad phi|* u w rho.
 * Far from the interface |grad phi|* = 0 and the operator above degenerates (no mass term and
 * a rank-one or zero diffusion tensor), so two small terms make the matrix regular:
 * delta_m = 1e-4 (mass) and delta_d = 1e-4 (isotropic diffusion), both tiny against
 * |grad phi| ~ 1/(4 eps) on the interface; there v decays to 0 away from the band, where it is
 * never used (phi and c are constant there).  The matrix is symmetric positive definite and the
 * same for both components (CHOLMOD, one factorisation, two right-hand sides); walls carry
 * v = 0 (no slip).  The axis condition v_rho = 0 would need a second matrix; instead v_rho is set
 * to 0 at the axis nodes after the solve.  In the band (0.05 < phi < 0.95, where v advects phi
 * and c) the values removed are at the level of the extension error, since u_rho = 0 on the axis
 * (ext_axis_residual reports the largest); deep inside a cell, where the normal lines of the
 * interface meet on the axis, the extension is not defined by the interface and v_rho there is
 * whatever the regularisation makes it (an average), irrelevant to the dynamics. */
#ifndef PF_EXTENSION_H
#define PF_EXTENSION_H

#include "asm.h"
#include "lin.h"

typedef struct {
  double grad_cut, d_floor;  /* paper: 1e-4 and 0.1 */
  double delta_m, delta_d;   /* regularisation, 1e-4 each */
} ext_params;

typedef struct ext ext;

void ext_params_default(ext_params *P);
int ext_create(const mesh *m, ext **out);
void ext_destroy(ext **e);
/* v from u (P2 components) on the geometry of phi (P2). */
int ext_solve(ext *e, const ext_params *P, const double *phi, const double *uz, const double *ur, double *vz,
              double *vr);
/* The largest |v_rho| removed at axis nodes in the band in the last solve; solver timings. */
double ext_axis_residual(const ext *e);
const lin_stats *ext_lin_stats(const ext *e);

#endif
