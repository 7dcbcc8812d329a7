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
 * never used (phi and c are constant there).  The matrix is symmetric positive definite
 * (CHOLMOD).  Boundary conditions: v = 0 on the walls (no slip) and v_rho = 0 on the axis.
 * The paper solves one matrix for all Cartesian components; in the meridian plane the axis
 * condition applies to v_rho only, so the two components share the assembled operator but
 * not the Dirichlet rows: two factorisations (each symbolic analysis reused while the mesh is
 * unchanged).  Setting v_rho = 0 on the axis after a solve with the natural condition instead
 * left an error of 3e-3 on the interface near the axis that did not fall with eps
 * (verify/extension.c). */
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
/* Timings of the last factorisation and solve (of the v_rho system). */
const lin_stats *ext_lin_stats(const ext *e);

#endif
