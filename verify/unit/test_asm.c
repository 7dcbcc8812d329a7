/* asm: block assembly into CSC against a dense reference built from asm_local_dofs, the coupling
 * mask, re-assembly on the fixed pattern, and Dirichlet elimination against a dense solve of
 * the reduced system. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "asm.h"
#include "unit.h"

/* Configurations (loop index):
 *  0: Stokes-like [P2 | P2 | P1], all blocks coupled;
 *  1: the same with the pressure-pressure block masked out;
 *  2: [P1 | P2] with field 1's rows not coupled to field 0's columns (an unsymmetric mask). */
typedef struct {
  int nfield;
  fe_order order[3];
  int couple[9];
  int masked;
} config;

static const config configs[3] = {
    {3, {FE_P2, FE_P2, FE_P1}, {1, 1, 1, 1, 1, 1, 1, 1, 1}, 0},
    {3, {FE_P2, FE_P2, FE_P1}, {1, 1, 1, 1, 1, 1, 1, 1, 0}, 1},
    {2, {FE_P1, FE_P2}, {1, 1, 0, 1}, 1},
};

typedef struct {
  mesh *m;
  asm_system *s;
  const config *c;
  int n, nl;
  double *K;      /* [nt nl nl] element matrices */
  double *D;      /* [n n] dense reference */
  char *touched;  /* [n n] entries some coupled element matrix writes */
} fixture;

static int field_of(const asm_system *s, int i)
{
  int f = 0;
  while (i >= s->loff[f + 1]) f++;
  return f;
}

/* Random element matrices (diag_shift on the diagonal; symmetric when sym) and the reference. */
static void setup(fixture *F, int cfg, double diag_shift, int sym)
{
  const config *c = &configs[cfg];
  F->c = c;
  F->m = unit_channel(0, 1, 0.5, 0, 2, 1);
  ck_assert_int_eq(asm_create(F->m, c->nfield, c->order, c->masked ? c->couple : NULL, &F->s), PF_OK);
  asm_system *s = F->s;
  int n = s->n, nl = s->nloc, nt = F->m->nt, g[ASM_MAXLOC];
  F->n = n;
  F->nl = nl;
  F->K = malloc(sizeof(double) * (size_t)(nt * nl * nl));
  F->D = calloc((size_t)(n * n), sizeof(double));
  F->touched = calloc((size_t)(n * n), 1);
  ck_assert(F->K && F->D && F->touched);
  unsigned long long seed = 2024 + (unsigned long long)cfg;
  for (int t = 0; t < nt; t++) {
    double *K = F->K + t * nl * nl;
    for (int i = 0; i < nl; i++)
      for (int j = 0; j < nl; j++) K[i * nl + j] = unit_rand(&seed);
    if (sym)
      for (int i = 0; i < nl; i++)
        for (int j = 0; j < i; j++) K[i * nl + j] = K[j * nl + i];
    for (int i = 0; i < nl; i++) K[i * nl + i] += diag_shift;
    asm_local_dofs(s, t, g);
    for (int i = 0; i < nl; i++)
      for (int j = 0; j < nl; j++) {
        if (!c->couple[field_of(s, i) * c->nfield + field_of(s, j)]) continue;
        F->D[g[i] * n + g[j]] += K[i * nl + j];
        F->touched[g[i] * n + g[j]] = 1;
      }
  }
}

static void assemble(fixture *F)
{
  asm_zero(F->s);
  for (int t = 0; t < F->m->nt; t++) asm_add(F->s, t, F->K + t * F->nl * F->nl);
}

static void teardown(fixture *F)
{
  asm_destroy(&F->s);
  ck_assert_ptr_null(F->s);
  mesh_destroy(&F->m);
  free(F->K);
  free(F->D);
  free(F->touched);
}

/* Sizes, offsets and the local-to-global map. */
START_TEST(test_asm_layout)
{
  fixture F;
  setup(&F, _i, 0, 0);
  const asm_system *s = F.s;
  const config *c = F.c;
  int n = 0, nl = 0, g[ASM_MAXLOC], d[6];
  for (int f = 0; f < c->nfield; f++) {
    ck_assert_int_eq(s->offset[f], n);
    ck_assert_int_eq(s->loff[f], nl);
    n += fe_ndof(F.m, c->order[f]);
    nl += fe_ndof_local(c->order[f]);
  }
  ck_assert_int_eq(s->n, n);
  ck_assert_int_eq(s->nloc, nl);
  ck_assert_int_eq(s->A->n, n);
  for (int t = 0; t < F.m->nt; t++) {
    asm_local_dofs(s, t, g);
    for (int f = 0; f < c->nfield; f++) {
      fe_dofs(F.m, c->order[f], t, d);
      for (int i = 0; i < fe_ndof_local(c->order[f]); i++) ck_assert_int_eq(g[s->loff[f] + i], s->offset[f] + d[i]);
    }
  }
  teardown(&F);
}
END_TEST

/* The pattern: Ap consistent, rows sorted without duplicates, and exactly the entries some
 * coupled element matrix touches (so masked blocks are absent). */
START_TEST(test_asm_pattern)
{
  fixture F;
  setup(&F, _i, 0, 0);
  const sp_mat *A = F.s->A;
  int n = F.n, blocked = 0;
  ck_assert_int_eq(A->Ap[0], 0);
  ck_assert_int_eq(A->Ap[n], A->nnz);
  char *in = calloc((size_t)(n * n), 1);
  ck_assert_ptr_nonnull(in);
  for (int j = 0; j < n; j++) {
    ck_assert_int_le(A->Ap[j], A->Ap[j + 1]);
    for (int p = A->Ap[j]; p < A->Ap[j + 1]; p++) {
      ck_assert(A->Ai[p] >= 0 && A->Ai[p] < n);
      if (p > A->Ap[j]) ck_assert_msg(A->Ai[p] > A->Ai[p - 1], "column %d: rows not increasing at %d", j, p);
      in[A->Ai[p] * n + j] = 1;
    }
  }
  for (int i = 0; i < n * n; i++) {
    ck_assert_msg(in[i] == F.touched[i], "entry (%d, %d): in pattern %d, touched %d", i / n, i % n, in[i],
                  F.touched[i]);
    blocked += !F.touched[i];
  }
  ck_assert_int_gt(blocked, 0);
  /* a masked block has no entry at all */
  const config *c = F.c;
  for (int fi = 0; fi < c->nfield; fi++)
    for (int fj = 0; fj < c->nfield; fj++) {
      if (!c->masked || c->couple[fi * c->nfield + fj]) continue;
      for (int i = F.s->offset[fi]; i < F.s->offset[fi + 1]; i++)
        for (int j = F.s->offset[fj]; j < F.s->offset[fj + 1]; j++)
          ck_assert_msg(sp_find(A, i, j) == -1, "masked block (%d, %d) holds entry (%d, %d)", fi, fj, i, j);
    }
  free(in);
  teardown(&F);
}
END_TEST

/* Values against the dense reference; sp_matvec against dense; re-assembly after asm_zero is
 * bitwise identical on the same Ap/Ai. */
START_TEST(test_asm_values)
{
  fixture F;
  setup(&F, _i, 0, 0);
  int n = F.n, nnz = F.s->A->nnz;
  double *E = malloc(sizeof(double) * (size_t)(n * n)), *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n),
         *yd = malloc(sizeof(double) * n);
  int *Ap = malloc(sizeof(int) * (n + 1)), *Ai = malloc(sizeof(int) * nnz);
  double *Ax = malloc(sizeof(double) * nnz);
  ck_assert(E && x && y && yd && Ap && Ai && Ax);
  assemble(&F);
  sp_to_dense(F.s->A, E);
  double d = unit_maxdiff(n * n, E, F.D);
  ck_assert_msg(d < 1e-13, "assembled matrix differs from the dense reference by %g", d);

  unsigned long long seed = 5;
  for (int i = 0; i < n; i++) x[i] = unit_rand(&seed);
  sp_matvec(F.s->A, x, y);
  unit_dense_matvec(n, F.D, x, yd);
  ck_assert_msg(unit_maxdiff(n, y, yd) < 1e-12, "sp_matvec differs from dense by %g", unit_maxdiff(n, y, yd));
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      int p = sp_find(F.s->A, i, j);
      ck_assert((p >= 0) == F.touched[i * n + j]);
      if (p >= 0) ck_assert(fabs(F.s->A->Ax[p] - F.D[i * n + j]) < 1e-13);
    }

  memcpy(Ap, F.s->A->Ap, sizeof(int) * (n + 1));
  memcpy(Ai, F.s->A->Ai, sizeof(int) * nnz);
  memcpy(Ax, F.s->A->Ax, sizeof(double) * nnz);
  asm_zero(F.s);
  for (int p = 0; p < nnz; p++) ck_assert_msg(F.s->A->Ax[p] == 0.0, "asm_zero left Ax[%d] = %g", p, F.s->A->Ax[p]);
  assemble(&F);
  ck_assert_int_eq(F.s->A->nnz, nnz);
  ck_assert(memcmp(Ap, F.s->A->Ap, sizeof(int) * (n + 1)) == 0);
  ck_assert(memcmp(Ai, F.s->A->Ai, sizeof(int) * nnz) == 0);
  ck_assert_msg(memcmp(Ax, F.s->A->Ax, sizeof(double) * nnz) == 0, "re-assembly changed the values");
  free(E), free(x), free(y), free(yd), free(Ap), free(Ai), free(Ax);
  teardown(&F);
}
END_TEST

/* Dirichlet elimination (configurations 0 and 2, loop index 0..3: cfg = 2 * (i / 2), symmetric
 * element matrices when i is odd).  The eliminated system, solved densely, gives the fixed
 * values on the fixed dofs and the solution of A_FF x_F = b_F - A_FD val on the free ones; rows
 * and columns of fixed dofs are unit vectors; the pattern does not change; symmetry is kept
 * (configuration 0; configuration 2's mask is unsymmetric). */
START_TEST(test_asm_dirichlet)
{
  int cfg = 2 * (_i / 2), sym = _i % 2;
  fixture F;
  setup(&F, cfg, 20.0, sym); /* diagonally dominant element matrices: nonsingular */
  assemble(&F);
  int n = F.n, nnz = F.s->A->nnz, nd = 0, nf = 0;
  int *idx = malloc(sizeof(int) * n), *fr = malloc(sizeof(int) * n), *Ai = malloc(sizeof(int) * nnz),
      *Ap = malloc(sizeof(int) * (n + 1));
  char *isfix = calloc((size_t)n, 1);
  double *val = malloc(sizeof(double) * n), *b = malloc(sizeof(double) * n), *b0 = malloc(sizeof(double) * n),
         *Aff = malloc(sizeof(double) * (size_t)(n * n)), *bf = malloc(sizeof(double) * n),
         *A1 = malloc(sizeof(double) * (size_t)(n * n));
  ck_assert(idx && fr && Ai && Ap && isfix && val && b && b0 && Aff && bf && A1);
  unsigned long long seed = 77;
  for (int i = 0; i < n; i++) b0[i] = b[i] = unit_rand(&seed);
  for (int i = 0; i < n; i++)
    if (i % 4 == 1 || i == n - 1) {
      isfix[i] = 1;
      val[nd] = 0.5 + 0.1 * nd;
      idx[nd++] = i;
    } else {
      fr[nf++] = i;
    }
  /* reference: the reduced system */
  for (int a = 0; a < nf; a++) {
    bf[a] = b0[fr[a]];
    for (int k = 0; k < nd; k++) bf[a] -= F.D[fr[a] * n + idx[k]] * val[k];
    for (int c = 0; c < nf; c++) Aff[a * nf + c] = F.D[fr[a] * n + fr[c]];
  }
  ck_assert_int_eq(unit_dense_solve(nf, Aff, bf), 0);

  memcpy(Ap, F.s->A->Ap, sizeof(int) * (n + 1));
  memcpy(Ai, F.s->A->Ai, sizeof(int) * nnz);
  ck_assert_int_eq(asm_dirichlet(F.s, nd, idx, val, b), PF_OK);
  ck_assert_int_eq(F.s->A->nnz, nnz);
  ck_assert(memcmp(Ap, F.s->A->Ap, sizeof(int) * (n + 1)) == 0);
  ck_assert(memcmp(Ai, F.s->A->Ai, sizeof(int) * nnz) == 0);
  sp_to_dense(F.s->A, A1);
  for (int k = 0; k < nd; k++) {
    int d = idx[k];
    ck_assert_msg(b[d] == val[k], "b[%d] = %g, fixed value %g", d, b[d], val[k]);
    for (int j = 0; j < n; j++) {
      ck_assert_msg(A1[d * n + j] == (j == d), "row %d of fixed dof: A(%d, %d) = %g", d, d, j, A1[d * n + j]);
      ck_assert_msg(A1[j * n + d] == (j == d), "column %d of fixed dof: A(%d, %d) = %g", d, j, d, A1[j * n + d]);
    }
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      if (!isfix[i] && !isfix[j]) ck_assert(fabs(A1[i * n + j] - F.D[i * n + j]) < 1e-13);
      if (sym && cfg == 0) ck_assert_msg(A1[i * n + j] == A1[j * n + i], "symmetry lost at (%d, %d)", i, j);
    }
  ck_assert_int_eq(unit_dense_solve(n, A1, b), 0);
  for (int k = 0; k < nd; k++) ck_assert_msg(fabs(b[idx[k]] - val[k]) < 1e-12, "x[%d] = %g, fixed %g", idx[k], b[idx[k]], val[k]);
  for (int a = 0; a < nf; a++)
    ck_assert_msg(fabs(b[fr[a]] - bf[a]) < 1e-12 * (1 + fabs(bf[a])), "free dof %d: %.15g vs reduced solve %.15g", fr[a],
                  b[fr[a]], bf[a]);
  free(idx), free(fr), free(Ai), free(Ap), free(isfix), free(val), free(b), free(b0), free(Aff), free(bf), free(A1);
  teardown(&F);
}
END_TEST

/* asm_dirichlet rejects a dof outside [0, n) and one without a diagonal entry (configuration 1:
 * the pressure block is masked, so A(p, p) = 1 cannot be stored). */
START_TEST(test_asm_dirichlet_errors)
{
  fixture F;
  setup(&F, 1, 0, 0);
  assemble(&F);
  double *b = calloc((size_t)F.n, sizeof(double)), v = 1.0;
  ck_assert_ptr_nonnull(b);
  int bad[2] = {-1, F.n}, p = F.s->offset[2];
  for (int k = 0; k < 2; k++) {
    pf_error_clear();
    ck_assert_int_eq(asm_dirichlet(F.s, 1, &bad[k], &v, b), PF_ERR_ARG);
    ck_assert(strlen(pf_error_message()) > 0);
  }
  ck_assert_int_eq(asm_dirichlet(F.s, 1, &p, &v, b), PF_ERR_ARG);
  free(b);
  teardown(&F);
}
END_TEST

START_TEST(test_asm_bad_args)
{
  mesh *m = unit_channel(0, 1, 0.5, 0, 2, 1);
  fe_order o[ASM_MAXFIELD + 1];
  for (int f = 0; f <= ASM_MAXFIELD; f++) o[f] = FE_P1;
  asm_system dummy, *s = &dummy;
  ck_assert_int_eq(asm_create(m, 0, o, NULL, &s), PF_ERR_ARG);
  ck_assert_ptr_null(s);
  s = &dummy;
  ck_assert_int_eq(asm_create(m, ASM_MAXFIELD + 1, o, NULL, &s), PF_ERR_ARG);
  ck_assert_ptr_null(s);
  mesh_destroy(&m);
}
END_TEST

Suite *suite_asm(void)
{
  Suite *s = suite_create("asm");
  TCase *tc = tcase_create("core"), *td = tcase_create("dirichlet");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_set_timeout(td, UNIT_TIMEOUT);
  tcase_add_loop_test(tc, test_asm_layout, 0, 3);
  tcase_add_loop_test(tc, test_asm_pattern, 0, 3);
  tcase_add_loop_test(tc, test_asm_values, 0, 3);
  tcase_add_test(tc, test_asm_bad_args);
  tcase_add_loop_test(td, test_asm_dirichlet, 0, 4);
  tcase_add_test(td, test_asm_dirichlet_errors);
  suite_add_tcase(s, tc);
  suite_add_tcase(s, td);
  return s;
}
