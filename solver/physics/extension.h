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
 * delta_m = 1e-4 (mass) and delta_d = 1e-4 (isotropic diffusion); there v decays to 0 away from
 * the band, where it is never used (phi and c are constant there).  The matrix is symmetric
 * positive definite (CHOLMOD); delta_m alone keeps it so (delta_d = 0 solves).  Measured effect
 * (verify/extension.c, notes/2026-12-19-extension-order.md): on v - u at the interface, delta_m
 * about 1e-5; delta_d, through the regions beyond the band, an eps-independent 1.6e-3 to 2.5e-3
 * in v_rho at the poles, the largest error at eps 0.01 (the eps^2 term is 6e-4 there).  Part of
 * it is that delta_d grad v . grad w acts on v_rho as on a scalar, without the hoop term
 * delta_d v_rho / rho^2 of the 3D isotropic diffusion of a Cartesian component, and so pulls
 * against v_rho ~ rho at the axis (with that term, on the margin-6 mesh below, the remainder at
 * eps 0.01 falls from 1.6e-3 to 4.9e-4; with delta_d = 0 to 2.4e-5).
 * The normal n must be resolved wherever D = d_f matters, i.e. from s_f = (eps/sqrt 2)
 * ln(sqrt 2/(d_f eps)) on (4.64 eps at eps 0.02, 5.13 eps at 0.01): with the adapt margin 2 the
 * mesh coarsens there and the direction of grad phi_h is poor enough to add 1.5e-3 to 1.7e-3 to
 * |v - u| at eps 0.01 (sphere, cigar; delta_d = 0); margin 6 removes it.  Neither is changed here: both change
 * every run that uses the extension.
 * Boundary conditions: v_rho = 0 on the axis; on the walls P->wall (default EXT_WALL_FREE in
 * scenes, boundary.wall_v): free = natural (no flux of n . grad v), normal =
 * v_rho = 0, noslip = v = 0.  noslip is wrong next to a thin film: across a film d the operator
 * |grad phi| (v - u) = (|grad phi| v')' has the tail solution v = A + B exp(sqrt 2 s/eps), which
 * drains a flux (2/eps^2) exp(-sqrt 2 d/eps) A out of the interface, so v/u = 1/(1 + F) on it,
 * F = (2/eps^2) exp(-sqrt 2 d/eps): 0.054 at eps 0.02 and d 0.08 (measured 0.051, the wall study
 * in verify/extension.c).  The Fig. 2 cell's cylindrical side is such a case.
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

/* Wall condition of v.  noslip: v = 0 (the paper's "no-slip (v = 0)" read literally); normal:
 * v_rho = 0 only (no penetration of the wall, v_z free); free: natural (no normal flux of
 * n . grad v).  See the header of this file. */
typedef enum { EXT_WALL_NOSLIP, EXT_WALL_NORMAL, EXT_WALL_FREE } ext_wall;

typedef struct {
  double grad_cut, d_floor;  /* paper: 1e-4 and 0.1 */
  ext_wall wall;             /* default EXT_WALL_FREE */
  double delta_m, delta_d;   /* regularisation, 1e-4 each */
  lin_chol_method chol;      /* the factorisations' method (lin.h); default LIN_CHOL_SIMPLICIAL */
} ext_params;

typedef struct ext ext;

void ext_params_default(ext_params *P);
int ext_create(const mesh *m, ext **out);
void ext_destroy(ext **e);
/* v from u (P2 components) on the geometry of phi (P2). */
int ext_solve(ext *e, const ext_params *P, const double *phi, const double *uz, const double *ur, double *vz,
              double *vr);
/* ext_solve in two halves, bitwise the same: the operator on phi with its boundary rows and
 * both factorisations, which need no u (solver/step/step.c runs it beside the Stokes matrix), then
 * the right-hand side of u and the two solves (same P and phi). */
int ext_prepare(ext *e, const ext_params *P, const double *phi);
int ext_finish(ext *e, const ext_params *P, const double *phi, const double *uz, const double *ur, double *vz,
               double *vr);
/* Timings of the last factorisation and solve (of the v_rho system). */
const lin_stats *ext_lin_stats(const ext *e);

#endif
