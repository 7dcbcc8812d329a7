/* lin: UMFPACK and CHOLMOD wrappers: accuracy, symbolic reuse while the pattern is unchanged,
 * failures reported as PF_ERR_SOLVER with readable messages, every ordering, and recovery after
 * a failed call. */
#define _GNU_SOURCE /* fegetexcept */
#include <fenv.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lin.h"
#include "unit.h"

enum { N5 = 5 };

/* An unsymmetric 5 x 5 matrix, the same pattern with other values, and one more entry. */
static const double D5[N5 * N5] = {4, 1, 0, 0, 2,  0, 3, -1, 0, 0, 1, 0, 5, 2, 0,
                                   0, -2, 0, 6, 1, 3, 0, 0, 1, 7};
static const double D5b[N5 * N5] = {2, 1, 0, 0, -3, 0, 3, -1, 0, 0, 1, 0, 9, 2, 0,
                                    0, -2, 0, 6, 1, 0.5, 0, 0, 1, 7};
static const double D5c[N5 * N5] = {2, 1, 0, 0, -3, 0, 3, -1, 0, 0.7, 1, 0, 9, 2, 0,
                                    0, -2, 0, 6, 1, 0.5, 0, 0, 1, 7};
/* D5b with the entry (4, 0) moved to (1, 0): same n, nnz and Ap, different Ai. */
static const double D5d[N5 * N5] = {2, 1, 0, 0, -3, 0.5, 3, -1, 0, 0, 1, 0, 9, 2, 0,
                                    0, -2, 0, 6, 1, 0, 0, 0, 1, 7};
static const double b5[N5] = {1, -2, 3, 0.5, -1};

/* ||A x - b||_inf / ||b||_inf */
static double residual(const sp_mat *A, const double *x, const double *b)
{
  int n = A->n;
  double *r = malloc(sizeof(double) * n), bn = 0;
  ck_assert_ptr_nonnull(r);
  sp_matvec(A, x, r);
  double d = unit_maxdiff(n, r, b);
  for (int i = 0; i < n; i++) bn = fmax(bn, fabs(b[i]));
  free(r);
  return d / bn;
}

/* x = D \ b densely. */
static void dense_reference(int n, const double *D, const double *b, double *x)
{
  memcpy(x, b, sizeof(double) * (size_t)n);
  ck_assert_int_eq(unit_dense_solve(n, D, x), 0);
}

/* Factor + solve; returns the status of the first failing call. */
static int lu_solve(lin_lu *lu, const sp_mat *A, const double *b, double *x)
{
  int st = lin_lu_factor(lu, A);
  return st != PF_OK ? st : lin_lu_solve(lu, A, b, x);
}

START_TEST(test_lu_reuse)
{
  sp_mat *A = unit_csc_from_dense(N5, D5), *B = unit_csc_from_dense(N5, D5b), *C = unit_csc_from_dense(N5, D5c);
  lin_lu *lu = NULL;
  double x[N5], xr[N5], xa[N5];
  ck_assert(A && B && C);
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);

  ck_assert_int_eq(lu_solve(lu, A, b5, x), PF_OK);
  ck_assert_msg(residual(A, x, b5) < 1e-12, "residual %g", residual(A, x, b5));
  dense_reference(N5, D5, b5, xr);
  ck_assert(unit_maxdiff(N5, x, xr) < 1e-12);
  memcpy(xa, x, sizeof x);
  ck_assert_int_eq(lin_lu_stats(lu)->n_symbolic, 1);
  ck_assert_int_eq(lin_lu_stats(lu)->n_numeric, 1);

  /* same pattern, new values: numeric only, and the new values are used */
  ck_assert_int_eq(lu_solve(lu, B, b5, x), PF_OK);
  ck_assert_int_eq(lin_lu_stats(lu)->n_symbolic, 1);
  ck_assert_int_eq(lin_lu_stats(lu)->n_numeric, 2);
  ck_assert_msg(residual(B, x, b5) < 1e-12, "residual %g after refactorisation", residual(B, x, b5));
  ck_assert(unit_maxdiff(N5, x, xa) > 1e-3);

  /* changed pattern: a new analysis */
  ck_assert_int_eq(lu_solve(lu, C, b5, x), PF_OK);
  ck_assert_int_eq(lin_lu_stats(lu)->n_symbolic, 2);
  ck_assert_int_eq(lin_lu_stats(lu)->n_numeric, 3);
  ck_assert_msg(residual(C, x, b5) < 1e-12, "residual %g after a pattern change", residual(C, x, b5));
  dense_reference(N5, D5c, b5, xr);
  ck_assert(unit_maxdiff(N5, x, xr) < 1e-12);

  /* same size, nnz and column counts, rows moved: still a new analysis */
  sp_mat *Dd = unit_csc_from_dense(N5, D5d);
  ck_assert_ptr_nonnull(Dd);
  ck_assert(Dd->nnz == B->nnz && memcmp(Dd->Ap, B->Ap, sizeof(int) * (N5 + 1)) == 0);
  ck_assert_int_eq(lu_solve(lu, B, b5, x), PF_OK);
  ck_assert_int_eq(lin_lu_stats(lu)->n_symbolic, 3);
  ck_assert_int_eq(lu_solve(lu, Dd, b5, x), PF_OK);
  ck_assert_int_eq(lin_lu_stats(lu)->n_symbolic, 4);
  ck_assert_msg(residual(Dd, x, b5) < 1e-12, "residual %g after moving an entry", residual(Dd, x, b5));
  sp_destroy(&Dd);

  lin_lu_destroy(&lu);
  ck_assert_ptr_null(lu);
  sp_destroy(&A), sp_destroy(&B), sp_destroy(&C);
}
END_TEST

/* Singular: numerically (an exact zero pivot, loop 0) and structurally (an empty row, loop 1).
 * The factorisation runs under the Debug traps: UMFPACK's numeric phase does not divide by the
 * zero pivot.  A solve with that failed factorisation must report an error too; there UMFPACK's
 * back substitution (umfdi_usolve) does divide by the zero pivot and raises FE_DIVBYZERO, which
 * would kill a Debug process, so the traps are lifted around that one call. */
START_TEST(test_lu_singular)
{
  static const double S[2][9] = {{1, 2, 0, 2, 4, 0, 0, 0, 1}, {1, 2, 0, 0, 0, 0, 0, 1, 3}};
  sp_mat *A = unit_csc_from_dense(3, S[_i]);
  lin_lu *lu = NULL;
  double b[3] = {1, 1, 1}, x[3];
  ck_assert_ptr_nonnull(A);
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  pf_error_clear();
  int st = lu_solve(lu, A, b, x);
  ck_assert_int_eq(st, PF_ERR_SOLVER);
  ck_assert_msg(strstr(pf_error_message(), "singular"), "message: %s", pf_error_message());
  int traps = fegetexcept();
  fedisableexcept(FE_ALL_EXCEPT);
  st = lin_lu_solve(lu, A, b, x);
  feclearexcept(FE_ALL_EXCEPT);
  feenableexcept(traps);
  ck_assert_msg(st != PF_OK, "lin_lu_solve with a singular factorisation returned PF_OK");
  lin_lu_destroy(&lu);
  sp_destroy(&A);
}
END_TEST

/* After a singular matrix, a regular one with the same pattern factors correctly. */
START_TEST(test_lu_recover_singular)
{
  static const double S[9] = {1, 2, 0, 2, 4, 0, 0, 0, 1}, R[9] = {1, 2, 0, 2, 5, 0, 0, 0, 1};
  sp_mat *As = unit_csc_from_dense(3, S), *Ar = unit_csc_from_dense(3, R);
  lin_lu *lu = NULL;
  double b[3] = {1, -1, 2}, x[3];
  ck_assert(As && Ar);
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  ck_assert_int_eq(lu_solve(lu, As, b, x), PF_ERR_SOLVER);
  ck_assert_int_eq(lu_solve(lu, Ar, b, x), PF_OK);
  ck_assert_msg(residual(Ar, x, b) < 1e-12, "residual %g", residual(Ar, x, b));
  lin_lu_destroy(&lu);
  sp_destroy(&As), sp_destroy(&Ar);
}
END_TEST

/* After UMFPACK rejects a matrix in the symbolic analysis (unsorted rows: invalid), the
 * previous, valid matrix must factor again. */
START_TEST(test_lu_recover_invalid)
{
  sp_mat *A = unit_csc_from_dense(N5, D5), *B = unit_csc_from_dense(N5, D5);
  lin_lu *lu = NULL;
  double x[N5];
  ck_assert(A && B);
  int t = B->Ai[B->Ap[0]]; /* column 0 has 3 entries: unsort them */
  B->Ai[B->Ap[0]] = B->Ai[B->Ap[0] + 1];
  B->Ai[B->Ap[0] + 1] = t;
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  ck_assert_int_eq(lu_solve(lu, A, b5, x), PF_OK);
  pf_error_clear();
  ck_assert_int_eq(lin_lu_factor(lu, B), PF_ERR_SOLVER);
  ck_assert(strlen(pf_error_message()) > 0);
  int st = lu_solve(lu, A, b5, x);
  ck_assert_msg(st == PF_OK, "refactoring the valid matrix after a failed analysis: status %d (%s)", st,
                pf_error_message());
  ck_assert(residual(A, x, b5) < 1e-12);
  lin_lu_destroy(&lu);
  sp_destroy(&A), sp_destroy(&B);
}
END_TEST

START_TEST(test_lu_errors)
{
  sp_mat *A = unit_csc_from_dense(N5, D5), *E = NULL;
  lin_lu *lu = NULL;
  double x[N5];
  ck_assert_ptr_nonnull(A);
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  ck_assert_int_ne(lin_lu_solve(lu, A, b5, x), PF_OK); /* no factorisation yet */
  ck_assert_int_eq(sp_create(0, 0, &E), PF_OK);
  ck_assert_int_eq(lin_lu_factor(lu, E), PF_ERR_ARG);
  lin_lu_destroy(&lu);
  sp_destroy(&A), sp_destroy(&E);
}
END_TEST

/* Convection-diffusion on a 6 x 6 grid (5-point, upwind-free): unsymmetric, n = 36. */
static double *convdiff(int g)
{
  int n = g * g;
  double *D = calloc((size_t)(n * n), sizeof(double));
  ck_assert_ptr_nonnull(D);
  for (int i = 0; i < g; i++)
    for (int j = 0; j < g; j++) {
      int r = i * g + j;
      D[r * n + r] = 4.5;
      if (i > 0) D[r * n + r - g] = -1.3;
      if (i < g - 1) D[r * n + r + g] = -0.7;
      if (j > 0) D[r * n + r - 1] = -1.2;
      if (j < g - 1) D[r * n + r + 1] = -0.8;
    }
  return D;
}

/* The convection-diffusion system of a g x g grid: dense D, its CSC copy A, a random b (seed),
 * work arrays x and x0. */
typedef struct { int n; double *D, *b, *x, *x0; sp_mat *A; } cd_system;

static cd_system cd_create(int g, unsigned long long seed)
{
  cd_system c = {g * g, convdiff(g), NULL, NULL, NULL, NULL};
  c.b = malloc(sizeof(double) * c.n), c.x = malloc(sizeof(double) * c.n), c.x0 = malloc(sizeof(double) * c.n);
  c.A = unit_csc_from_dense(c.n, c.D);
  ck_assert(c.A && c.b && c.x && c.x0);
  for (int i = 0; i < c.n; i++) c.b[i] = unit_rand(&seed);
  return c;
}

static void cd_free(cd_system *c)
{
  sp_destroy(&c->A);
  free(c->D), free(c->b), free(c->x), free(c->x0);
}

/* Every ordering gives the same solution. */
START_TEST(test_lu_orderings)
{
  cd_system c = cd_create(6, 3);
  int n = c.n;
  double *D = c.D, *b = c.b, *x = c.x, *x0 = c.x0;
  sp_mat *A = c.A;
  dense_reference(n, D, b, x0);
  const lin_ordering ord[] = {LIN_ORDER_DEFAULT, LIN_ORDER_AMD, LIN_ORDER_METIS, LIN_ORDER_CHOLMOD, LIN_ORDER_BEST};
  for (size_t k = 0; k < sizeof ord / sizeof ord[0]; k++) {
    lin_lu *lu = NULL;
    ck_assert_int_eq(lin_lu_create(ord[k], &lu), PF_OK);
    int st = lu_solve(lu, A, b, x);
    ck_assert_msg(st == PF_OK, "ordering %s: status %d (%s)", lin_ordering_name(ord[k]), st, pf_error_message());
    double d = unit_maxdiff(n, x, x0);
    ck_assert_msg(d < 1e-12, "ordering %s: solution differs by %g", lin_ordering_name(ord[k]), d);
    ck_assert(residual(A, x, b) < 1e-13);
    lin_lu_destroy(&lu);
    for (size_t l = 0; l < k; l++) ck_assert_str_ne(lin_ordering_name(ord[k]), lin_ordering_name(ord[l]));
  }
  ck_assert_str_eq(lin_ordering_name((lin_ordering)99), "?");
  cd_free(&c);
}
END_TEST

/* lin_lu_solve's backward error and refinement: solved with the factors of A itself the
 * convection-diffusion system needs no refinement and reports a backward error below
 * LIN_BACKWARD_ERROR; solved for A' = A with every entry scaled by 1 + 1e-6 k (same pattern) on
 * the factors of A, the first answer is off by about 1e-6, the refinement steps (at least one,
 * at most LIN_MAX_REFINE) bring the backward error below LIN_BACKWARD_ERROR and x to A' \ b. */
START_TEST(test_lu_refinement)
{
  cd_system c = cd_create(6, 5);
  int n = c.n;
  double *D = c.D, *b = c.b, *x = c.x, *x0 = c.x0;
  sp_mat *A = c.A;
  lin_lu *lu = NULL;
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  ck_assert_int_eq(lu_solve(lu, A, b, x), PF_OK);
  const lin_stats *ls = lin_lu_stats(lu);
  ck_assert_int_eq(ls->refinements, 0);
  ck_assert_msg(ls->backward_error <= LIN_BACKWARD_ERROR, "backward error %.2e", ls->backward_error);
  for (int k = 0; k < A->nnz; k++) A->Ax[k] *= 1 + 1e-6 * (k % 7);
  for (int j = 0; j < n; j++)
    for (int k = A->Ap[j]; k < A->Ap[j + 1]; k++) D[A->Ai[k] * n + j] = A->Ax[k];
  dense_reference(n, D, b, x0);
  ck_assert_int_eq(lin_lu_solve(lu, A, b, x), PF_OK);
  ck_assert_msg(ls->refinements >= 1 && ls->refinements <= LIN_MAX_REFINE, "%d refinements", ls->refinements);
  ck_assert_msg(ls->backward_error <= LIN_BACKWARD_ERROR, "backward error %.2e after %d refinements",
                ls->backward_error, ls->refinements);
  ck_assert_msg(unit_maxdiff(n, x, x0) < 1e-12, "refined solution off by %g", unit_maxdiff(n, x, x0));
  lin_lu_destroy(&lu);
  cd_free(&c);
}
END_TEST

/* Tridiagonal (-1, d, -1), full symmetric storage. */
static double *tridiag(int n, double d)
{
  double *D = calloc((size_t)(n * n), sizeof(double));
  ck_assert_ptr_nonnull(D);
  for (int i = 0; i < n; i++) {
    D[i * n + i] = d;
    if (i > 0) D[i * n + i - 1] = D[(i - 1) * n + i] = -1;
  }
  return D;
}

/* 1D Laplacian + identity: SPD; two right-hand sides at once; new values reuse the analysis. */
START_TEST(test_chol_spd)
{
  enum { n = 8 };
  double *D = tridiag(n, 3.0), *D2 = tridiag(n, 4.0), b[2 * n], x[2 * n], xr[n];
  sp_mat *A = unit_csc_from_dense(n, D), *A2 = unit_csc_from_dense(n, D2);
  lin_chol *ch = NULL;
  ck_assert(A && A2);
  for (int i = 0; i < n; i++) b[i] = 1.0 + i, b[n + i] = (i % 2 ? -1.0 : 2.0);
  ck_assert_int_eq(lin_chol_create(&ch), PF_OK);
  ck_assert_int_eq(lin_chol_factor(ch, A), PF_OK);
  ck_assert_int_eq(lin_chol_solve(ch, 2, b, x), PF_OK);
  for (int r = 0; r < 2; r++) {
    ck_assert_msg(residual(A, x + r * n, b + r * n) < 1e-13, "rhs %d: residual %g", r, residual(A, x + r * n, b + r * n));
    dense_reference(n, D, b + r * n, xr);
    ck_assert(unit_maxdiff(n, x + r * n, xr) < 1e-13);
  }
  ck_assert_int_eq(lin_chol_factor(ch, A2), PF_OK);
  ck_assert_int_eq(lin_chol_stats(ch)->n_symbolic, 1);
  ck_assert_int_eq(lin_chol_stats(ch)->n_numeric, 2);
  ck_assert_int_eq(lin_chol_solve(ch, 1, b, x), PF_OK);
  ck_assert(residual(A2, x, b) < 1e-13);
  lin_chol_destroy(&ch);
  ck_assert_ptr_null(ch);
  sp_destroy(&A), sp_destroy(&A2);
  free(D), free(D2);
}
END_TEST

/* Only the upper triangle is read: a lower triangle holding other values changes nothing. */
START_TEST(test_chol_upper_only)
{
  enum { n = 6 };
  double *D = tridiag(n, 3.0), *G = tridiag(n, 3.0), b[n], x[n], xr[n];
  for (int i = 1; i < n; i++) G[i * n + i - 1] = 0.25 * i; /* garbage below the diagonal */
  sp_mat *A = unit_csc_from_dense(n, G);
  lin_chol *ch = NULL;
  ck_assert_ptr_nonnull(A);
  for (int i = 0; i < n; i++) b[i] = 1.0 - 0.3 * i;
  dense_reference(n, D, b, xr);
  ck_assert_int_eq(lin_chol_create(&ch), PF_OK);
  ck_assert_int_eq(lin_chol_factor(ch, A), PF_OK);
  ck_assert_int_eq(lin_chol_solve(ch, 1, b, x), PF_OK);
  ck_assert_msg(unit_maxdiff(n, x, xr) < 1e-13, "solution differs by %g from the upper-triangle matrix's",
                unit_maxdiff(n, x, xr));
  lin_chol_destroy(&ch);
  sp_destroy(&A);
  free(D), free(G);
}
END_TEST

/* Symmetric indefinite (-1, 1, -1): PF_ERR_SOLVER, "not positive definite"; no solve afterwards;
 * an SPD matrix with the same pattern then factors. */
START_TEST(test_chol_indefinite)
{
  enum { n = 8 };
  double *D = tridiag(n, 1.0), *Dp = tridiag(n, 3.0), b[n], x[n];
  sp_mat *A = unit_csc_from_dense(n, D), *Ap = unit_csc_from_dense(n, Dp);
  lin_chol *ch = NULL;
  ck_assert(A && Ap);
  for (int i = 0; i < n; i++) b[i] = 1;
  ck_assert_int_eq(lin_chol_create(&ch), PF_OK);
  ck_assert_int_ne(lin_chol_solve(ch, 1, b, x), PF_OK); /* nothing factored yet */
  pf_error_clear();
  ck_assert_int_eq(lin_chol_factor(ch, A), PF_ERR_SOLVER);
  ck_assert_msg(strstr(pf_error_message(), "not positive definite"), "message: %s", pf_error_message());
  ck_assert_int_ne(lin_chol_solve(ch, 1, b, x), PF_OK);
  ck_assert_int_eq(lin_chol_factor(ch, Ap), PF_OK);
  ck_assert_int_eq(lin_chol_solve(ch, 1, b, x), PF_OK);
  ck_assert(residual(Ap, x, b) < 1e-13);
  lin_chol_destroy(&ch);
  sp_destroy(&A), sp_destroy(&Ap);
  free(D), free(Dp);
}
END_TEST

/* Each factorisation method (lin_chol_set_method) solves the SPD system to the dense reference's
 * accuracy and rejects the indefinite one; a change of method analyses anew, the same one not. */
START_TEST(test_chol_methods)
{
  enum { n = 40 };
  double *D = tridiag(n, 2.5), *Di = tridiag(n, 1.0), b[n], x[n], xr[n];
  sp_mat *A = unit_csc_from_dense(n, D), *Ai = unit_csc_from_dense(n, Di);
  lin_chol *ch = NULL;
  ck_assert(A && Ai);
  for (int i = 0; i < n; i++) b[i] = cos(0.3 * i);
  dense_reference(n, D, b, xr);
  ck_assert_int_eq(lin_chol_create(&ch), PF_OK);
  const lin_chol_method methods[] = {LIN_CHOL_SIMPLICIAL, LIN_CHOL_SUPERNODAL, LIN_CHOL_AUTO};
  for (int k = 0; k < 3; k++) {
    lin_chol_set_method(ch, methods[k]);
    lin_chol_set_method(ch, methods[k]); /* the same again: nothing to redo */
    ck_assert_int_eq(lin_chol_factor(ch, A), PF_OK);
    ck_assert_int_eq(lin_chol_stats(ch)->n_symbolic, k + 1);
    ck_assert_int_eq(lin_chol_solve(ch, 1, b, x), PF_OK);
    ck_assert_msg(unit_maxdiff(n, x, xr) < 1e-13, "method %d: %g from the dense solution", k, unit_maxdiff(n, x, xr));
    ck_assert_int_eq(lin_chol_factor(ch, Ai), PF_ERR_SOLVER);
    ck_assert_msg(strstr(pf_error_message(), "not positive definite"), "method %d: %s", k, pf_error_message());
    pf_error_clear();
  }
  lin_chol_destroy(&ch);
  sp_destroy(&A), sp_destroy(&Ai);
  free(D), free(Di);
}
END_TEST

Suite *suite_lin(void)
{
  Suite *s = suite_create("lin");
  TCase *tl = tcase_create("lu"), *tc = tcase_create("chol");
  tcase_set_timeout(tl, UNIT_TIMEOUT);
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tl, test_lu_reuse);
  tcase_add_loop_test(tl, test_lu_singular, 0, 2);
  tcase_add_test(tl, test_lu_recover_singular);
  tcase_add_test(tl, test_lu_recover_invalid);
  tcase_add_test(tl, test_lu_errors);
  tcase_add_test(tl, test_lu_orderings);
  tcase_add_test(tl, test_lu_refinement);
  tcase_add_test(tc, test_chol_spd);
  tcase_add_test(tc, test_chol_upper_only);
  tcase_add_test(tc, test_chol_indefinite);
  tcase_add_test(tc, test_chol_methods);
  suite_add_tcase(s, tl);
  suite_add_tcase(s, tc);
  return s;
}
