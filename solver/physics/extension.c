#include "extension.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

struct ext {
  const mesh *m;
  asm_system *sys;
  lin_chol *chz, *chr; /* v_z: walls fixed; v_rho: walls and axis fixed */
  double *b, *x, *Ax;  /* Ax: the operator before boundary conditions */
  asm_lift lift[2];    /* the Dirichlet elimination of each component (ext_prepare) */
  int prepared;
};

void ext_params_default(ext_params *P)
{
  P->grad_cut = 1e-4;
  P->d_floor = 0.1;
  P->delta_m = 1e-4;
  P->delta_d = 1e-4;
  P->wall = EXT_WALL_FREE;
  P->chol = LIN_CHOL_SIMPLICIAL;
}

int ext_create(const mesh *m, ext **out)
{
  int st = PF_OK;
  ext *e = NULL;
  const fe_order order[1] = {FE_P2};
  *out = NULL;
  PF_CALLOC(e, 1);
  e->m = m;
  PF_TRY(asm_create(m, 1, order, NULL, &e->sys));
  PF_TRY(lin_chol_create(&e->chz));
  PF_TRY(lin_chol_create(&e->chr));
  PF_ALLOC(e->b, 2 * e->sys->n);
  PF_ALLOC(e->x, 2 * e->sys->n);
  PF_ALLOC(e->Ax, e->sys->A->nnz);
  *out = e;
  e = NULL;
done:
  ext_destroy(&e);
  return st;
}

void ext_destroy(ext **e)
{
  if (!e || !*e) return;
  asm_destroy(&(*e)->sys);
  lin_chol_destroy(&(*e)->chz);
  lin_chol_destroy(&(*e)->chr);
  asm_lift_free(&(*e)->lift[0]);
  asm_lift_free(&(*e)->lift[1]);
  free((*e)->Ax);
  free((*e)->b);
  free((*e)->x);
  free(*e);
  *e = NULL;
}

/* The operator on phi into e->sys (K: matrix) and the right-hand side of (uz, ur) into e->b
 * (uz NULL: none), in one loop over the triangles. */
static void assemble(ext *e, const ext_params *P, const double *phi, int K_too, const double *uz, const double *ur)
{
  const mesh *m = e->m;
  const fe_quad *q = fe_quad_degree(6);
  int n = e->sys->n, d[6];
  double K[36], F[12], pl[6], zl[6], rl[6];
  fe_elem E;
  if (K_too) asm_zero(e->sys);
  if (uz) memset(e->b, 0, sizeof(double) * 2 * (size_t)n);
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]];
    if (uz)
      for (int i = 0; i < 6; i++) zl[i] = uz[d[i]], rl[i] = ur[d[i]];
    memset(K, 0, sizeof K);
    memset(F, 0, sizeof F);
    for (int k = 0; k < E.nq; k++) {
      double g[2], w = E.w[k];
      fe_eval_grad(&E, FE_P2, pl, k, g);
      double ng = sqrt(g[0] * g[0] + g[1] * g[1]), gs = ng > P->grad_cut ? ng : 0.0;
      double nz = gs > 0 ? g[0] / ng : 0, nr = gs > 0 ? g[1] / ng : 0, D = fmax(gs, P->d_floor);
      double uzq = uz ? fe_eval(&E, FE_P2, zl, k) : 0, urq = uz ? fe_eval(&E, FE_P2, rl, k) : 0;
      double cm = w * (gs + P->delta_m), cn = w * D, cg = w * P->delta_d; /* per point */
      for (int i = 0; i < 6; i++) {
        const double *gi = E.dp2[k][i];
        double vi = E.p2[k][i], dni = nz * gi[0] + nr * gi[1];
        /* symmetric: the upper triangle, mirrored below */
        for (int j = i; K_too && j < 6; j++) {
          const double *gj = E.dp2[k][j];
          double dnj = nz * gj[0] + nr * gj[1];
          K[i * 6 + j] += cm * vi * E.p2[k][j] + cn * dni * dnj + cg * (gi[0] * gj[0] + gi[1] * gj[1]);
        }
        F[i] += w * gs * uzq * vi;
        F[6 + i] += w * gs * urq * vi;
      }
    }
    for (int i = 0; K_too && i < 6; i++)
      for (int j = i + 1; j < 6; j++) K[j * 6 + i] = K[i * 6 + j];
    if (K_too) asm_add(e->sys, t, K);
    if (uz)
      for (int i = 0; i < 6; i++) e->b[d[i]] += F[i], e->b[n + d[i]] += F[6 + i];
  }
}

/* Dirichlet rows: v_rho = 0 on the axis; on the walls v_z and v_rho (noslip), v_rho (normal) or
 * none (free).  The assembled operator is the same for both components; the Dirichlet rows
 * differ, hence two factorisations with the same (reused) pattern.  With no Dirichlet row
 * (v_z, free) delta_m keeps the matrix positive definite.  rhs: apply each elimination to its
 * part of e->b and solve into (vz, vr) as well (NULL: factorise only). */
static int factor_components(ext *e, const ext_params *P, double *vz, double *vr)
{
  int st = PF_OK;
  const mesh *m = e->m;
  int n = e->sys->n, *idx = NULL, nd = 0;
  double *val = NULL;
  char *wall = NULL;
  memcpy(e->Ax, e->sys->A->Ax, sizeof(double) * (size_t)e->sys->A->nnz);
  PF_CALLOC(wall, n);
  for (int k = 0; k < m->ne; k++) {
    int lab = m->elabel[k];
    if (lab == MESH_WALL || lab == MESH_AXIS) {
      /* bit 1: v_z, bit 2: v_rho */
      char flag = lab == MESH_AXIS ? 2 : P->wall == EXT_WALL_NOSLIP ? 3 : P->wall == EXT_WALL_NORMAL ? 2 : 0;
      int a[3];
      fe_edge_dofs(m, k, a);
      for (int j = 0; j < 3; j++) wall[a[j]] |= flag;
    }
  }
  PF_ALLOC(idx, n);
  PF_CALLOC(val, n);
  for (int comp = 0; comp < 2; comp++) {
    nd = 0;
    for (int i = 0; i < n; i++)
      if (wall[i] & (comp == 0 ? 1 : 2)) idx[nd++] = i;
    if (comp == 1) memcpy(e->sys->A->Ax, e->Ax, sizeof(double) * (size_t)e->sys->A->nnz);
    PF_TRY(asm_dirichlet_matrix(e->sys, nd, idx, val, &e->lift[comp]));
    lin_chol *ch = comp == 0 ? e->chz : e->chr;
    lin_chol_set_method(ch, P->chol);
    PF_TRY(lin_chol_factor(ch, e->sys->A));
    if (!vz) continue;
    asm_dirichlet_rhs(&e->lift[comp], e->b + comp * n);
    PF_TRY(lin_chol_solve(ch, 1, e->b + comp * n, comp == 0 ? vz : vr));
  }
done:
  free(wall);
  free(idx);
  free(val);
  return st;
}

int ext_solve(ext *e, const ext_params *P, const double *phi, const double *uz, const double *ur, double *vz,
              double *vr)
{
  e->prepared = 0;
  assemble(e, P, phi, 1, uz, ur);
  return factor_components(e, P, vz, vr);
}

int ext_prepare(ext *e, const ext_params *P, const double *phi)
{
  int st = PF_OK;
  e->prepared = 0;
  assemble(e, P, phi, 1, NULL, NULL);
  PF_TRY(factor_components(e, P, NULL, NULL));
  e->prepared = 1;
done:
  return st;
}

int ext_finish(ext *e, const ext_params *P, const double *phi, const double *uz, const double *ur, double *vz,
               double *vr)
{
  int st = PF_OK;
  int n = e->sys->n;
  PF_CHECK(e->prepared, PF_ERR_ARG, "ext_finish: no ext_prepare on this mesh and phi");
  e->prepared = 0;
  assemble(e, P, phi, 0, uz, ur);
  for (int comp = 0; comp < 2; comp++) {
    asm_dirichlet_rhs(&e->lift[comp], e->b + comp * n);
    PF_TRY(lin_chol_solve(comp == 0 ? e->chz : e->chr, 1, e->b + comp * n, comp == 0 ? vz : vr));
  }
done:
  return st;
}

const lin_stats *ext_lin_stats(const ext *e) { return lin_chol_stats(e->chr); }
