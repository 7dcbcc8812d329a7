/* krylov: FGMRES, and asm_lu's factor reuse built on it.  FGMRES with the factorisation of a nearby matrix as preconditioner, the way the time
 * step reuses an earlier step's factors.  A = 5-point convection-diffusion on a g x g grid with
 * convection speed a; preconditioner: the LU of the same operator with speed a'. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "krylov.h"
#include "stokes.h"
#include "lin.h"
#include "reuse.h"
#include "unit.h"

/* -Lap u + a d_x u (upwind), Dirichlet, h = 1/(g+1), row-major grid, CSC. */
static sp_mat *convdiff(int g, double a)
{
  int n = g * g, k = 0;
  sp_mat *A = NULL;
  ck_assert_int_eq(sp_create(n, 5 * n, &A), PF_OK);
  double h = 1.0 / (g + 1), d = 1 / (h * h), c = a / h;
  for (int j = 0; j < n; j++) { /* column j: entries A(i, j) with i the neighbours of j */
    int x = j % g, y = j / g;
    A->Ap[j] = k;
    int rows[5] = {j - g, j - 1, j, j + 1, j + g};
    int ok[5] = {y > 0, x > 0, 1, x < g - 1, y < g - 1};
    /* A(i, j): i = j -> 4d + c; i = j + 1 (east neighbour row uses j as its west) -> -d - c */
    double val[5] = {-d, -d, 4 * d + c, -d - c, -d};
    for (int q = 0; q < 5; q++)
      if (ok[q]) A->Ai[k] = rows[q], A->Ax[k++] = val[q];
  }
  A->Ap[n] = k;
  A->nnz = k;
  return A;
}

typedef struct {
  const sp_mat *A, *P;
  lin_lu *lu;
} ctx;

static void apply(void *c, const double *x, double *y) { sp_matvec(((ctx *)c)->A, x, y); }
static int precond(void *c, const double *r, double *z)
{
  ctx *C = c;
  return lin_lu_solve(C->lu, C->P, r, z);
}

static void run(double a_prec, double tol, int maxit, int *its, double *relres, double *err, int *status)
{
  int g = 30, n = g * g;
  sp_mat *A = convdiff(g, 40), *P = convdiff(g, a_prec);
  lin_lu *lu = NULL;
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  ck_assert_int_eq(lin_lu_factor(lu, P), PF_OK);
  double *b = malloc(sizeof(double) * n), *x = calloc(n, sizeof(double)), *xe = malloc(sizeof(double) * n);
  unsigned long long s = 7;
  for (int i = 0; i < n; i++) xe[i] = unit_rand(&s);
  sp_matvec(A, xe, b);
  ctx C = {A, P, lu};
  krylov_op op = {apply, precond, &C};
  krylov *K = NULL;
  ck_assert_int_eq(krylov_create(n, 10, &K), PF_OK);
  krylov_report rep;
  *status = krylov_fgmres(K, &op, b, x, tol, maxit, &rep);
  *its = rep.its;
  *relres = rep.relres;
  *err = unit_maxdiff(n, x, xe);
  krylov_destroy(&K);
  lin_lu_destroy(&lu);
  sp_destroy(&A);
  sp_destroy(&P);
  free(b);
  free(x);
  free(xe);
}

/* Exact preconditioner: one iteration; nearby one: a few; the true residual meets tol. */
START_TEST(test_fgmres_nearby_factor)
{
  int its, status;
  double relres, err;
  run(40, 1e-10, 50, &its, &relres, &err, &status);
  ck_assert_int_eq(status, PF_OK);
  ck_assert_int_eq(its, 1);
  ck_assert_double_lt(relres, 1e-10);
  run(30, 1e-10, 50, &its, &relres, &err, &status);
  ck_assert_int_eq(status, PF_OK);
  ck_assert_int_gt(its, 1);
  ck_assert_int_lt(its, 15);
  ck_assert_double_lt(relres, 1e-10);
  ck_assert_double_lt(err, 1e-7);
}
END_TEST

/* A far preconditioner and too few iterations: PF_ERR_SOLVER with the residual reached. */
START_TEST(test_fgmres_reports_failure)
{
  int its, status;
  double relres, err;
  run(0, 1e-12, 3, &its, &relres, &err, &status);
  ck_assert_int_eq(status, PF_ERR_SOLVER);
  ck_assert_int_eq(its, 3);
  ck_assert_double_gt(relres, 1e-12);
  ck_assert(strstr(pf_error_message(), "relative residual") != NULL);
}
END_TEST

/* Restarts: with restart 10 and a poor preconditioner it still converges over several cycles. */
START_TEST(test_fgmres_restarts)
{
  int its, status;
  double relres, err;
  run(0, 1e-8, 200, &its, &relres, &err, &status);
  ck_assert_int_eq(status, PF_OK);
  ck_assert_int_gt(its, 10);
  ck_assert_double_lt(relres, 1e-8);
}
END_TEST

/* Stokes solve of a pressure-driven channel with viscosity eta; reuse as given. */
static void stokes_with(stokes *S, const mesh *m, double eta, const asm_reuse *r, double *u)
{
  stokes_params P;
  stokes_params_default(&P);
  P.eta_out_right = eta; /* a viscosity gradient from 1 on the left: the solution is not Poiseuille */
  P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_PARALLEL, 1.0, NULL, NULL};
  P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0.0, NULL, NULL};
  P.reuse = *r;
  int n2 = fe_ndof(m, FE_P2);
  ck_assert_int_eq(stokes_assemble(S, &P, NULL), PF_OK);
  ck_assert_int_eq(stokes_solve(S, u, u + n2, u + 2 * n2), PF_OK);
}

/* asm_lu with reuse: a nearby matrix is solved by FGMRES on the old factors (no factorisation)
 * to the direct solution; one that needs more than max_its iterations is factorised anew. */
START_TEST(test_reuse_stokes)
{
  mesh *m = unit_channel(0, 2, 0.5, 0, 64, 16); /* large enough for the cost model to try FGMRES */
  stokes *S = NULL, *R = NULL;
  ck_assert_int_eq(stokes_create(m, LIN_ORDER_DEFAULT, &S), PF_OK);
  ck_assert_int_eq(stokes_create(m, LIN_ORDER_DEFAULT, &R), PF_OK);
  int n = stokes_ndof(S);
  double *u = malloc(sizeof(double) * n), *ur = malloc(sizeof(double) * n);
  asm_reuse reuse = {8, 1e-11}, direct = {0, 0}, tight = {1, 1e-14};
  stokes_with(S, m, 1.2, &reuse, u);
  ck_assert_int_eq(stokes_last_solve(S)->factored, 1); /* nothing to reuse yet */
  stokes_with(S, m, 1.22, &reuse, u);
  ck_assert_int_eq(stokes_last_solve(S)->factored, 0);
  ck_assert_int_gt(stokes_last_solve(S)->its, 0);
  stokes_with(R, m, 1.22, &direct, ur);
  ck_assert_int_eq(stokes_last_solve(R)->its, 0);
  ck_assert_double_lt(unit_maxdiff(n, u, ur), 1e-8);
  stokes_with(S, m, 3.0, &tight, u); /* one iteration cannot reach 1e-14: factorise */
  ck_assert_int_eq(stokes_last_solve(S)->factored, 1);
  stokes_with(R, m, 3.0, &direct, ur);
  ck_assert_double_lt(unit_maxdiff(n, u, ur), 1e-12);
  stokes_with(S, m, 5.0, &tight, u); /* the second miss in a row */
  ck_assert_int_eq(stokes_last_solve(S)->factored, 1);
  ck_assert_int_gt(stokes_last_solve(S)->its, 0);
  stokes_with(S, m, 5.02, &reuse, u); /* would converge, but the system has stopped trying */
  ck_assert_int_eq(stokes_last_solve(S)->factored, 1);
  ck_assert_int_eq(stokes_last_solve(S)->its, 0);
  free(u);
  free(ur);
  stokes_destroy(&S);
  stokes_destroy(&R);
  mesh_destroy(&m);
}
END_TEST


static double scale_of(int n, const double *x)
{
  double a = 0;
  for (int i = 0; i < n; i++) a = fmax(a, fabs(x[i]));
  return a;
}

/* A diagonally dominant system on the P2 pattern of an nz x nr channel: off-diagonal entries
 * -(1 + drift * hash), the diagonal their absolute row sum plus 1 (nonsymmetric for drift != 0). */
static void fill_drifted(asm_lu *L, double drift)
{
  sp_mat *A = L->sys->A;
  int n = L->sys->n;
  double *rowsum = calloc(n, sizeof(double));
  for (int j = 0; j < n; j++)
    for (int k = A->Ap[j]; k < A->Ap[j + 1]; k++)
      if (A->Ai[k] != j) {
        unsigned h = (unsigned)(A->Ai[k] * 2654435761u) ^ (unsigned)j;
        A->Ax[k] = -(1 + drift * (double)(h % 1000) / 1000);
        rowsum[A->Ai[k]] += fabs(A->Ax[k]);
      }
  for (int j = 0; j < n; j++)
    for (int k = A->Ap[j]; k < A->Ap[j + 1]; k++)
      if (A->Ai[k] == j) A->Ax[k] = rowsum[j] + 1;
  for (int i = 0; i < n; i++) L->b[i] = sin(0.1 * i);
  free(rowsum);
}

/* The reuse's cost model (asm.h): the budget is at least one iteration and at most max_its; a
 * slowly drifting matrix is solved by FGMRES on the old factors until one solve costs more than
 * the mean since the factorisation, and then the next solve factorises without trying (a
 * proactive factorisation: no failure before it); a matrix that jumps fails within the budget
 * twice, and then the system factorises at every solve. */
START_TEST(test_reuse_cost_model)
{
  mesh *m = unit_channel(0, 4, 1, 0, 128, 32);
  fe_order ord = FE_P2;
  asm_lu *L = NULL, *D = NULL;
  ck_assert_int_eq(asm_lu_create(m, 1, &ord, LIN_ORDER_DEFAULT, 0, &L), PF_OK);
  ck_assert_int_eq(asm_lu_create(m, 1, &ord, LIN_ORDER_DEFAULT, 0, &D), PF_OK);
  int n = L->sys->n;
  asm_lu_set_reuse(L, &(asm_reuse){40, 1e-11});
  ck_assert_int_eq(reuse_budget(&L->R), 0); /* no factors yet */
  fill_drifted(L, 0);
  ck_assert_int_eq(asm_lu_solve(L, "test"), PF_OK);
  ck_assert_int_eq(L->last.factored, 1);
  int budget = reuse_budget(&L->R);
  ck_assert_int_ge(budget, 3);
  ck_assert_int_le(budget, 40);
  asm_lu_set_reuse(L, &(asm_reuse){2, 1e-11});
  ck_assert_int_eq(reuse_budget(&L->R), 2); /* capped by max_its */
  asm_lu_set_reuse(L, &(asm_reuse){40, 1e-11});
  int proactive = 0, krylov = 0;
  for (int k = 1; k <= 40 && !proactive; k++) {
    fill_drifted(L, 0.002 * k);
    int was_due = L->R.refactor;
    ck_assert_int_eq(asm_lu_solve(L, "test"), PF_OK);
    ck_assert_int_le(L->last.its, budget);
    if (L->last.factored) {
      ck_assert_int_eq(was_due, 1); /* never a failure: every factorisation was planned */
      ck_assert_int_eq(L->last.its, 0);
      proactive = k;
    } else {
      krylov++;
      fill_drifted(D, 0.002 * k);
      ck_assert_int_eq(asm_lu_solve(D, "test"), PF_OK);
      ck_assert_double_lt(unit_maxdiff(n, L->x, D->x), 1e-9 * scale_of(n, D->x));
    }
  }
  ck_assert_int_gt(proactive, 1);
  ck_assert_int_ge(krylov, 2);
  ck_assert_int_eq(L->R.misses, 0);
  /* jumps: two failures within the budget, then no more attempts */
  const double jump[4] = {20, -0.99, 20, -0.99};
  for (int k = 0; k < 4; k++) {
    fill_drifted(L, jump[k]);
    ck_assert_int_eq(asm_lu_solve(L, "test"), PF_OK);
    ck_assert_int_eq(L->last.factored, 1);
    if (k < 2) {
      ck_assert_int_gt(L->last.its, 0); /* tried, within the budget, and failed */
      ck_assert_int_le(L->last.its, 40);
      ck_assert_int_eq(L->R.misses, k + 1);
    } else {
      ck_assert_int_eq(L->last.its, 0);
    }
    fill_drifted(D, jump[k]);
    ck_assert_int_eq(asm_lu_solve(D, "test"), PF_OK);
    ck_assert_double_lt(unit_maxdiff(n, L->x, D->x), 1e-12 * scale_of(n, D->x));
  }
  asm_lu_destroy(&L);
  asm_lu_destroy(&D);
  mesh_destroy(&m);
}
END_TEST

/* The failure prediction (reuse_predict), on the iteration counts of an ensemble member's
 * Stokes solves (the Fig. 3 scene at t = 30, migrating at u_cell 0.6: budget 13, 12 iterations on
 * the factors' first reuse, the second reuse failing) and of its slow phase (7, 8, 8, 9, ...). */
START_TEST(test_reuse_prediction)
{
  int grow = 0;
  /* fast: the first reuse does not know the growth (1) and tries again, which fails */
  ck_assert_int_eq(reuse_predict(12, 0, 13, &grow), 0);
  ck_assert_int_eq(grow, 1);
  ck_assert_int_eq(reuse_predict(-1, 12, 13, &grow), 0);
  ck_assert_int_eq(grow, 2); /* the failure says: more than 13 after 12 */
  /* after the factorisation: the same 12 now predicts the failure */
  ck_assert_int_eq(reuse_predict(12, 0, 13, &grow), 1);
  ck_assert_int_eq(reuse_predict(11, 0, 13, &grow), 0); /* 11 + 2 fits */
  /* slow: the observed growth replaces the learned one */
  ck_assert_int_eq(reuse_predict(12, 11, 13, &grow), 0);
  ck_assert_int_eq(grow, 1);
  grow = 0;
  const int slow[] = {7, 8, 8, 9, 10, 11, 12, 13};
  for (int k = 0; k < 8; k++) {
    int due = reuse_predict(slow[k], k ? slow[k - 1] : 0, 13, &grow);
    ck_assert_int_eq(grow, 1); /* increases of 0 or 1 count as 1 */
    ck_assert_int_eq(due, k == 7); /* 12 + 1 = 13 still fits the budget, 13 + 1 does not */
  }
  /* a bigger observed increase is the new estimate; a failure on the first reuse teaches nothing */
  ck_assert_int_eq(reuse_predict(9, 6, 13, &grow), 0);
  ck_assert_int_eq(grow, 3);
  ck_assert_int_eq(reuse_predict(11, 9, 13, &grow), 0);
  ck_assert_int_eq(grow, 2);
  ck_assert_int_eq(reuse_predict(-1, 0, 13, &grow), 0);
  ck_assert_int_eq(grow, 2);
  ck_assert_int_eq(reuse_predict(12, 11, 13, &grow), 0);
  ck_assert_int_eq(grow, 1);
  /* a failure right after a cheap reuse is a jump of the matrix: it teaches at most its_prev */
  ck_assert_int_eq(reuse_predict(3, 0, 13, &grow), 0);
  ck_assert_int_eq(reuse_predict(-1, 3, 13, &grow), 0);
  ck_assert_int_eq(grow, 3);
  ck_assert_int_eq(reuse_predict(5, 0, 13, &grow), 0); /* 5 + 3 fits: a second reuse follows */
  grow = 5;
  ck_assert_int_eq(reuse_predict(-1, 3, 13, &grow), 0);
  ck_assert_int_eq(grow, 5); /* a failure only raises the estimate */
}
END_TEST

/* The prediction wired into the account (reuse_attempted, reuse_factored): the fast phase's
 * sequence on a budget of 13 (unit costs: n = 0 and nnz = 0, so an iteration is one solve, and a
 * factorisation 13.5 units).  Factorise, reuse 12, fail, factorise: the next reuse of 12 now
 * makes the account factorise without trying; a factorisation forgets the iterations of the
 * factors before; two failures in a row stop the attempts. */
START_TEST(test_reuse_account)
{
  reuse_acct R = {0};
  reuse_set(&R, 40, 1e-11);
  ck_assert_int_eq(reuse_should_try(&R), 0); /* no factors */
  ck_assert_int_eq(reuse_budget(&R), 0);
  reuse_factored(&R, 1e8, REUSE_EFFICIENCY_UMFPACK, 1e6, 0, 0);
  ck_assert_int_eq(reuse_budget(&R), 13);
  ck_assert_int_eq(reuse_should_try(&R), 1);
  reuse_attempted(&R, 1, 12, 13); /* 12 + 1 fits, and 12 is below the mean with the factorisation */
  ck_assert_int_eq(reuse_should_try(&R), 1);
  reuse_attempted(&R, 0, 13, 13); /* fails: the growth was 2 at least */
  ck_assert_int_eq(R.misses, 1);
  ck_assert_int_eq(R.grow, 2);
  reuse_factored(&R, 1e8, REUSE_EFFICIENCY_UMFPACK, 1e6, 0, 0);
  ck_assert_int_eq(R.its_prev, 0);
  ck_assert_int_eq(reuse_should_try(&R), 1);
  reuse_attempted(&R, 1, 12, 13);
  ck_assert_int_eq(R.misses, 0);
  ck_assert_int_eq(reuse_should_try(&R), 0); /* 12 + 2 > 13: factorise instead of failing */
  reuse_factored(&R, 1e8, REUSE_EFFICIENCY_UMFPACK, 1e6, 0, 0);
  ck_assert_int_eq(R.its_prev, 0); /* the new factors' first reuse has no predecessor */
  ck_assert_int_eq(reuse_should_try(&R), 1);
  reuse_attempted(&R, 1, 5, 13); /* slow again: the observed growth replaces the learned one */
  reuse_attempted(&R, 1, 6, 13);
  ck_assert_int_eq(R.grow, 1);
  ck_assert_int_eq(reuse_should_try(&R), 1);
  reuse_attempted(&R, 0, 13, 13);
  reuse_factored(&R, 1e8, REUSE_EFFICIENCY_UMFPACK, 1e6, 0, 0);
  ck_assert_int_eq(reuse_should_try(&R), 1);
  reuse_attempted(&R, 0, 13, 13); /* the second failure in a row */
  ck_assert_int_eq(R.misses, 2);
  reuse_factored(&R, 1e8, REUSE_EFFICIENCY_UMFPACK, 1e6, 0, 0);
  ck_assert_int_eq(reuse_should_try(&R), 0);
}
END_TEST

Suite *suite_krylov(void)
{
  Suite *s = suite_create("krylov");
  TCase *tc = tcase_create("fgmres");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_fgmres_nearby_factor);
  tcase_add_test(tc, test_fgmres_reports_failure);
  tcase_add_test(tc, test_fgmres_restarts);
  tcase_add_test(tc, test_reuse_stokes);
  tcase_add_test(tc, test_reuse_cost_model);
  tcase_add_test(tc, test_reuse_prediction);
  tcase_add_test(tc, test_reuse_account);
  suite_add_tcase(s, tc);
  return s;
}
