#include "lin.h"

#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

#include "pf_util.h"

/* ---- pattern memory shared by both solvers ---- */
typedef struct { int n, nnz; int *Ap, *Ai; } pattern;

static int pattern_same(const pattern *p, const sp_mat *A)
{
  return p->Ap && p->n == A->n && p->nnz == A->nnz &&
         memcmp(p->Ap, A->Ap, sizeof(int) * (size_t)(A->n + 1)) == 0 &&
         memcmp(p->Ai, A->Ai, sizeof(int) * (size_t)A->nnz) == 0;
}

static void pattern_free(pattern *p)
{
  free(p->Ap);
  free(p->Ai);
  p->Ap = p->Ai = NULL;
}

static int pattern_store(pattern *p, const sp_mat *A)
{
  int st = PF_OK;
  pattern_free(p);
  p->n = A->n;
  p->nnz = A->nnz;
  PF_ALLOC(p->Ap, A->n + 1);
  PF_ALLOC(p->Ai, A->nnz);
  memcpy(p->Ap, A->Ap, sizeof(int) * (size_t)(A->n + 1));
  memcpy(p->Ai, A->Ai, sizeof(int) * (size_t)A->nnz);
done:
  if (st != PF_OK) pattern_free(p); /* never leave a half-stored pattern that could match */
  return st;
}

/* ---- UMFPACK ---- */
struct lin_lu {
  void *symbolic, *numeric;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  pattern pat;
  int factored; /* the last numeric factorisation succeeded */
  lin_stats stats;
  double anorm; /* ||A||_inf of the factored matrix (the backward error of lin_lu_solve) */
  double *r;    /* work: the residual (rn values), then the refinement's correction (rn) */
  int rn;
};

const char *lin_ordering_name(lin_ordering ord)
{
  static const char *names[] = {"default", "amd", "metis", "cholmod", "best"};
  return (ord >= 0 && ord <= LIN_ORDER_BEST) ? names[ord] : "?";
}

static const char *umf_message(int status)
{
  switch (status) {
  case UMFPACK_WARNING_singular_matrix: return "matrix is singular (a zero pivot; missing boundary condition?)";
  case UMFPACK_ERROR_out_of_memory: return "out of memory";
  case UMFPACK_ERROR_invalid_matrix: return "invalid matrix (unsorted or out-of-range row indices)";
  case UMFPACK_ERROR_different_pattern: return "pattern changed since the symbolic analysis";
  case UMFPACK_ERROR_n_nonpositive: return "matrix dimension must be positive";
  case UMFPACK_ERROR_ordering_failed: return "fill-reducing ordering failed";
  default: return "UMFPACK failure";
  }
}

int lin_lu_create(lin_ordering ord, lin_lu **out)
{
  int st = PF_OK;
  lin_lu *lu = NULL;
  *out = NULL;
  PF_CALLOC(lu, 1);
  umfpack_di_defaults(lu->control);
  lu->control[UMFPACK_PRL] = 0; /* the library prints nothing */
  switch (ord) {
  case LIN_ORDER_AMD: lu->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_AMD; break;
  case LIN_ORDER_METIS: lu->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_METIS; break;
  case LIN_ORDER_CHOLMOD: lu->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_CHOLMOD; break;
  case LIN_ORDER_BEST: lu->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_BEST; break;
  default: break;
  }
  *out = lu;
done:
  return st;
}

void lin_lu_prefer_symmetric(lin_lu *lu) { lu->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC; }

void lin_lu_destroy(lin_lu **lu)
{
  if (!lu || !*lu) return;
  if ((*lu)->symbolic) umfpack_di_free_symbolic(&(*lu)->symbolic);
  if ((*lu)->numeric) umfpack_di_free_numeric(&(*lu)->numeric);
  pattern_free(&(*lu)->pat);
  free((*lu)->r);
  free(*lu);
  *lu = NULL;
}

int lin_lu_factor(lin_lu *lu, const sp_mat *A)
{
  int st = PF_OK, s;
  double t0;
  PF_CHECK(A && A->n > 0, PF_ERR_ARG, "lin_lu_factor: empty matrix");
  lu->stats.t_symbolic = 0;
  lu->factored = 0;
  if (!lu->symbolic || !pattern_same(&lu->pat, A)) {
    /* forget the old analysis first, so a failed one is redone next time */
    pattern_free(&lu->pat);
    if (lu->symbolic) umfpack_di_free_symbolic(&lu->symbolic);
    t0 = pf_time();
    s = umfpack_di_symbolic(A->n, A->n, A->Ap, A->Ai, A->Ax, &lu->symbolic, lu->control, lu->info);
    lu->stats.t_symbolic = pf_time() - t0;
    PF_CHECK(s == UMFPACK_OK, PF_ERR_SOLVER, "UMFPACK symbolic analysis (n = %d, nnz = %d): %s (status %d)", A->n,
             A->nnz, umf_message(s), s);
    PF_TRY(pattern_store(&lu->pat, A));
    lu->stats.n_symbolic++;
  }
  if (!lu->r || lu->rn != A->n) { /* apart from the analysis: a failed allocation is retried next call */
    free(lu->r);
    lu->r = NULL;
    PF_ALLOC(lu->r, 2 * (size_t)A->n);
    lu->rn = A->n;
  }
  if (lu->numeric) umfpack_di_free_numeric(&lu->numeric);
  t0 = pf_time();
  s = umfpack_di_numeric(A->Ap, A->Ai, A->Ax, lu->symbolic, &lu->numeric, lu->control, lu->info);
  lu->stats.t_numeric = pf_time() - t0;
  lu->stats.n_numeric++;
  PF_CHECK(s == UMFPACK_OK, PF_ERR_SOLVER, "UMFPACK numeric factorisation (n = %d): %s (status %d)", A->n,
           umf_message(s), s);
  /* ||A||_inf: the largest row sum of |a_ij| (CSC: rows accumulated in the work array) */
  memset(lu->r, 0, sizeof(double) * (size_t)A->n);
  for (int j = 0; j < A->n; j++)
    for (int k = A->Ap[j]; k < A->Ap[j + 1]; k++) lu->r[A->Ai[k]] += fabs(A->Ax[k]);
  lu->anorm = 0;
  for (int i = 0; i < A->n; i++) lu->anorm = fmax(lu->anorm, lu->r[i]);
  lu->factored = 1;
done:
  return st;
}

/* Normwise backward error ||b - A x||_inf / (||A||_inf ||x||_inf + ||b||_inf), with r = b - A x. */
static double backward_error(const lin_lu *lu, const sp_mat *A, const double *b, const double *x, double *r)
{
  double rn = 0, xn = 0, bn = 0;
  sp_matvec(A, x, r);
  for (int i = 0; i < A->n; i++) {
    r[i] = b[i] - r[i];
    rn = fmax(rn, fabs(r[i]));
    xn = fmax(xn, fabs(x[i]));
    bn = fmax(bn, fabs(b[i]));
  }
  double den = lu->anorm * xn + bn;
  return den > 0 ? rn / den : 0;
}

int lin_lu_solve(lin_lu *lu, const sp_mat *A, const double *b, double *x)
{
  int st = PF_OK, s;
  PF_CHECK(lu->numeric && lu->factored, PF_ERR_ARG, "lin_lu_solve: no valid factorisation (the last one failed)");
  PF_CHECK(A->n == lu->pat.n, PF_ERR_ARG, "lin_lu_solve: A has %d rows, the factorisation %d", A->n, lu->pat.n);
  double t0 = pf_time(), control[UMFPACK_CONTROL];
  /* the factors alone, then refinement only while the backward error is above
   * LIN_BACKWARD_ERROR (UMFPACK's own refinement takes a step and a second residual on every
   * solve; the unrefined solves of the step's systems are already below it) */
  memcpy(control, lu->control, sizeof control);
  control[UMFPACK_IRSTEP] = 0;
  s = umfpack_di_solve(UMFPACK_A, A->Ap, A->Ai, A->Ax, x, b, lu->numeric, control, lu->info);
  PF_CHECK(s == UMFPACK_OK, PF_ERR_SOLVER, "UMFPACK solve: %s (status %d)", umf_message(s), s);
  lu->stats.refinements = 0;
  lu->stats.backward_error = backward_error(lu, A, b, x, lu->r);
  while (lu->stats.backward_error > LIN_BACKWARD_ERROR && lu->stats.refinements < LIN_MAX_REFINE) {
    double *d = lu->r + A->n;
    s = umfpack_di_solve(UMFPACK_A, A->Ap, A->Ai, A->Ax, d, lu->r, lu->numeric, control, lu->info);
    PF_CHECK(s == UMFPACK_OK, PF_ERR_SOLVER, "UMFPACK solve (refinement): %s (status %d)", umf_message(s), s);
    for (int i = 0; i < A->n; i++) x[i] += d[i];
    lu->stats.refinements++;
    lu->stats.backward_error = backward_error(lu, A, b, x, lu->r);
  }
  lu->stats.t_solve = pf_time() - t0;
done:
  return st;
}

int lin_lu_apply(lin_lu *lu, const sp_mat *A, const double *b, double *x)
{
  int st = PF_OK, s;
  double control[UMFPACK_CONTROL];
  PF_CHECK(lu->numeric && lu->factored, PF_ERR_ARG, "lin_lu_apply: no valid factorisation (the last one failed)");
  memcpy(control, lu->control, sizeof control);
  control[UMFPACK_IRSTEP] = 0; /* the factors alone: A is not the factored matrix */
  s = umfpack_di_solve(UMFPACK_A, A->Ap, A->Ai, A->Ax, x, b, lu->numeric, control, lu->info);
  PF_CHECK(s == UMFPACK_OK, PF_ERR_SOLVER, "UMFPACK solve: %s (status %d)", umf_message(s), s);
done:
  return st;
}

int lin_lu_factored(const lin_lu *lu) { return lu->numeric && lu->factored; }

void lin_lu_work(const lin_lu *lu, double *factor_flops, double *lu_entries)
{
  *factor_flops = lu->info[UMFPACK_FLOPS];
  *lu_entries = lu->info[UMFPACK_LNZ] + lu->info[UMFPACK_UNZ];
}

const lin_stats *lin_lu_stats(const lin_lu *lu) { return &lu->stats; }

/* ---- CHOLMOD ---- */
struct lin_chol {
  cholmod_common cm;
  cholmod_factor *L;
  cholmod_sparse Aw; /* wraps the caller's arrays, upper triangle read (stype = 1) */
  pattern pat;
  int n;
  lin_stats stats;
};

int lin_chol_create(lin_chol **out)
{
  int st = PF_OK;
  lin_chol *ch = NULL;
  *out = NULL;
  PF_CALLOC(ch, 1);
  cholmod_start(&ch->cm);
  ch->cm.print = 0;
  *out = ch;
done:
  return st;
}

void lin_chol_set_method(lin_chol *ch, lin_chol_method method)
{
  int s = method == LIN_CHOL_SIMPLICIAL ? CHOLMOD_SIMPLICIAL : method == LIN_CHOL_SUPERNODAL ? CHOLMOD_SUPERNODAL
                                                                                               : CHOLMOD_AUTO;
  if (ch->cm.supernodal == s) return;
  ch->cm.supernodal = s;
  if (ch->L) cholmod_free_factor(&ch->L, &ch->cm);
  pattern_free(&ch->pat);
}

void lin_chol_destroy(lin_chol **ch)
{
  if (!ch || !*ch) return;
  if ((*ch)->L) cholmod_free_factor(&(*ch)->L, &(*ch)->cm);
  cholmod_finish(&(*ch)->cm);
  pattern_free(&(*ch)->pat);
  free(*ch);
  *ch = NULL;
}

static void chol_wrap(lin_chol *ch, const sp_mat *A)
{
  cholmod_sparse *W = &ch->Aw;
  memset(W, 0, sizeof *W);
  W->nrow = W->ncol = (size_t)A->n;
  W->nzmax = (size_t)A->nnz;
  W->p = A->Ap;
  W->i = A->Ai;
  W->x = A->Ax;
  W->stype = 1;
  W->itype = CHOLMOD_INT;
  W->xtype = CHOLMOD_REAL;
  W->dtype = CHOLMOD_DOUBLE;
  W->sorted = 1;
  W->packed = 1;
}

int lin_chol_factor(lin_chol *ch, const sp_mat *A)
{
  int st = PF_OK;
  double t0;
  PF_CHECK(A && A->n > 0, PF_ERR_ARG, "lin_chol_factor: empty matrix");
  chol_wrap(ch, A);
  ch->n = A->n;
  ch->stats.t_symbolic = 0;
  if (!ch->L || !pattern_same(&ch->pat, A)) {
    pattern_free(&ch->pat);
    if (ch->L) cholmod_free_factor(&ch->L, &ch->cm);
    t0 = pf_time();
    ch->L = cholmod_analyze(&ch->Aw, &ch->cm);
    ch->stats.t_symbolic = pf_time() - t0;
    PF_CHECK(ch->L && ch->cm.status >= CHOLMOD_OK, PF_ERR_SOLVER, "CHOLMOD analysis (n = %d) failed (status %d)",
             A->n, ch->cm.status);
    PF_TRY(pattern_store(&ch->pat, A));
    ch->stats.n_symbolic++;
  }
  t0 = pf_time();
  int ok = cholmod_factorize(&ch->Aw, ch->L, &ch->cm);
  ch->stats.t_numeric = pf_time() - t0;
  ch->stats.n_numeric++;
  PF_CHECK(ok && ch->cm.status != CHOLMOD_OUT_OF_MEMORY, PF_ERR_SOLVER, "CHOLMOD factorisation: out of memory");
  PF_CHECK(ch->cm.status != CHOLMOD_NOT_POSDEF && ch->L->minor >= ch->L->n, PF_ERR_SOLVER,
           "CHOLMOD factorisation: matrix is not positive definite (leading minor %ld of %ld)", (long)ch->L->minor,
           (long)ch->L->n);
done:
  return st;
}

int lin_chol_solve(lin_chol *ch, int nrhs, const double *b, double *x)
{
  int st = PF_OK;
  cholmod_dense B, *X = NULL;
  PF_CHECK(ch->L && ch->L->minor >= ch->L->n, PF_ERR_ARG, "lin_chol_solve: no valid factorisation");
  memset(&B, 0, sizeof B);
  B.nrow = (size_t)ch->n;
  B.ncol = (size_t)nrhs;
  B.nzmax = B.d = (size_t)ch->n;
  B.nzmax *= (size_t)nrhs;
  B.x = (void *)b;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  double t0 = pf_time();
  X = cholmod_solve(CHOLMOD_A, ch->L, &B, &ch->cm);
  ch->stats.t_solve = pf_time() - t0;
  PF_CHECK(X, PF_ERR_SOLVER, "CHOLMOD solve failed (status %d)", ch->cm.status);
  memcpy(x, X->x, sizeof(double) * (size_t)ch->n * (size_t)nrhs);
done:
  if (X) cholmod_free_dense(&X, &ch->cm);
  return st;
}

const lin_stats *lin_chol_stats(const lin_chol *ch) { return &ch->stats; }
