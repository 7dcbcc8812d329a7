/* Helpers shared by the unit tests: random numbers, dense reference solve and product (GSL),
 * CSC from dense, channel meshes, coarse sims and painted phase fields. */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "scene.h"
#include "unit.h"

double unit_rand(unsigned long long *state)
{
  *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*state >> 11) * (2.0 / 9007199254740992.0) - 1.0; /* top 53 bits */
}

int unit_dense_solve(int n, const double *A, double *b)
{
  double scale = 0;
  int sign = 0, ok = 1;
  gsl_matrix *LU = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_permutation *p = gsl_permutation_alloc((size_t)n);
  gsl_vector_view x = gsl_vector_view_array(b, (size_t)n);
  ck_assert(LU && p);
  memcpy(LU->data, A, sizeof(double) * (size_t)n * (size_t)n);
  for (int i = 0; i < n * n; i++) scale = fmax(scale, fabs(A[i]));
  gsl_linalg_LU_decomp(LU, p, &sign);
  for (int k = 0; k < n; k++) ok &= fabs(gsl_matrix_get(LU, k, k)) > 1e-13 * scale;
  if (ok) gsl_linalg_LU_svx(LU, p, &x.vector);
  gsl_permutation_free(p);
  gsl_matrix_free(LU);
  return ok ? 0 : -1;
}

void unit_dense_matvec(int n, const double *A, const double *x, double *y)
{
  gsl_matrix_const_view M = gsl_matrix_const_view_array(A, (size_t)n, (size_t)n);
  gsl_vector_const_view xv = gsl_vector_const_view_array(x, (size_t)n);
  gsl_vector_view yv = gsl_vector_view_array(y, (size_t)n);
  gsl_blas_dgemv(CblasNoTrans, 1.0, &M.matrix, &xv.vector, 0.0, &yv.vector);
}

sp_mat *unit_csc_from_dense(int n, const double *D)
{
  int nnz = 0;
  sp_mat *A = NULL;
  for (int i = 0; i < n * n; i++) nnz += D[i] != 0.0;
  if (sp_create(n, nnz, &A) != PF_OK) return NULL;
  for (int j = 0, p = 0; j < n; j++) {
    A->Ap[j] = p;
    for (int i = 0; i < n; i++)
      if (D[i * n + j] != 0.0) { A->Ai[p] = i; A->Ax[p++] = D[i * n + j]; }
    A->Ap[j + 1] = p;
  }
  return A;
}

double unit_maxdiff(int n, const double *a, const double *b)
{
  double d = 0;
  for (int i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

double unit_relerr(double a, double b) { return b == 0 ? fabs(a - b) : fabs(a - b) / fabs(b); }

mesh *unit_channel(double z0, double z1, double R, double slant_deg, int nz, int nr)
{
  mesh_channel geo = {z0, z1, R, slant_deg};
  mesh *m = NULL;
  int st = mesh_create_channel(&geo, nz, nr, &m);
  ck_assert_msg(st == PF_OK && m, "mesh_create_channel(%d x %d) failed with status %d", nz, nr, st);
  return m;
}

void unit_perturb_interior(mesh *m, double hz, double hr, double frac)
{
  char *onb = calloc((size_t)m->nv, 1);
  ck_assert_ptr_nonnull(onb);
  for (int e = 0; e < m->ne; e++)
    if (m->elabel[e] != MESH_INTERIOR) onb[m->ev[2 * e]] = onb[m->ev[2 * e + 1]] = 1;
  for (int v = 0; v < m->nv; v++)
    if (!onb[v]) {
      m->x[2 * v] += frac * hz * sin(3.1 * v + 0.3);
      m->x[2 * v + 1] += frac * hr * cos(1.7 * v + 0.1);
    }
  free(onb);
}

sim *unit_sim(int count, double length)
{
  scene sc;
  ck_assert_int_eq(scene_defaults(&sc), PF_OK);
  sc.model.eps = 0.08;
  sc.numerics.h_int = 0.04;
  sc.domain.length = length;
  sc.cell.count = count;
  sc.init.concentration = SCENE_INIT_UNIFORM;
  sim *S = NULL;
  ck_assert_int_eq(sim_create(&sc, &S), PF_OK);
  return S;
}

void unit_paint(sim *S, int (*inside)(double z, double r))
{
  int n2 = fe_ndof(S->F->m, FE_P2);
  for (int i = 0; i < n2; i++) {
    double x[2];
    fe_dof_coord(S->F->m, FE_P2, i, x);
    S->F->f[FIELD_PHI][i] = inside(x[0], x[1]) ? 1.0 : 0.0;
  }
}
