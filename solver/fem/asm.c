#include "asm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "krylov.h"
#include "pf_util.h"

void asm_destroy(asm_system **s)
{
  if (!s || !*s) return;
  free((*s)->pos);
  sp_destroy(&(*s)->A);
  free(*s);
  *s = NULL;
}

void asm_local_dofs(const asm_system *s, int t, int *g)
{
  int d[6];
  for (int f = 0; f < s->nfield; f++) {
    int nl = fe_ndof_local(s->order[f]);
    fe_dofs(s->m, s->order[f], t, d);
    for (int i = 0; i < nl; i++) g[s->loff[f] + i] = s->offset[f] + d[i];
  }
}

static int cmp_int(const void *a, const void *b) { return *(const int *)a - *(const int *)b; }

/* Field of local index i. */
static int field_of(const asm_system *s, int i)
{
  int f = 0;
  while (i >= s->loff[f + 1]) f++;
  return f;
}

/* The fields' global and local offsets. */
static int asm_layout(asm_system *s, const mesh *m, int nfield, const fe_order *order)
{
  int st = PF_OK;
  PF_CHECK(nfield >= 1 && nfield <= ASM_MAXFIELD, PF_ERR_ARG, "asm_create: nfield = %d", nfield);
  s->m = m;
  s->nfield = nfield;
  for (int f = 0; f < nfield; f++) {
    s->order[f] = order[f];
    s->offset[f + 1] = s->offset[f] + fe_ndof(m, order[f]);
    s->loff[f + 1] = s->loff[f] + fe_ndof_local(order[f]);
  }
  s->n = s->offset[nfield];
  s->nloc = s->loff[nfield];
  PF_CHECK(s->nloc <= ASM_MAXLOC, PF_ERR_ARG, "asm_create: %d local unknowns exceed %d", s->nloc, ASM_MAXLOC);
done:
  return st;
}

/* dof -> elements in CSR form: the elements of dof j are e2[cnt[j] .. cnt[j+1]). */
static int asm_dof_elements(const asm_system *s, int **cnt_out, int **e2_out)
{
  int st = PF_OK, n = s->n, nl = s->nloc, g[ASM_MAXLOC];
  int *cnt = NULL, *e2 = NULL, *colp = NULL;
  PF_CALLOC(cnt, n + 1);
  for (int t = 0; t < s->m->nt; t++) {
    asm_local_dofs(s, t, g);
    for (int i = 0; i < nl; i++) cnt[g[i] + 1]++;
  }
  for (int i = 0; i < n; i++) cnt[i + 1] += cnt[i];
  PF_ALLOC(e2, cnt[n]);
  PF_ALLOC(colp, n + 1);
  memcpy(colp, cnt, sizeof(int) * (size_t)(n + 1));
  for (int t = 0; t < s->m->nt; t++) {
    asm_local_dofs(s, t, g);
    for (int i = 0; i < nl; i++) e2[colp[g[i]]++] = t;
  }
  *cnt_out = cnt, *e2_out = e2;
  cnt = e2 = NULL;
done:
  free(cnt);
  free(e2);
  free(colp);
  return st;
}

/* The sparsity pattern: column j holds the rows i of every element containing j whose field
 * couples to j's field.  Two passes (count, fill) with a marker.  Built here, not by
 * umfpack_di_triplet_to_col with its Map (which would give pos at once): that route goes through
 * several arrays of nt * nloc^2 ints and took 2.5 times as long (Stokes, 29k unknowns) to 5 times
 * (149k). */
static int asm_pattern(asm_system *s, const int *couple, const int *cnt, const int *e2)
{
  int st = PF_OK, n = s->n, nl = s->nloc, nfield = s->nfield, g[ASM_MAXLOC];
  int *mark = NULL, *Ap = NULL, *Ai = NULL;
  PF_ALLOC(mark, n);
  for (int i = 0; i < n; i++) mark[i] = -1;
  for (int pass = 0; pass < 2; pass++) {
    long long nnz = 0;
    for (int j = 0; j < n; j++) {
      if (pass == 1) Ap[j] = (int)nnz;
      for (int k = cnt[j]; k < cnt[j + 1]; k++) {
        int t = e2[k], jl = -1;
        asm_local_dofs(s, t, g);
        for (int i = 0; i < nl; i++) if (g[i] == j) { jl = i; break; }
        int fj = field_of(s, jl);
        for (int i = 0; i < nl; i++) {
          int fi = field_of(s, i);
          if (couple && !couple[fi * nfield + fj]) continue;
          if (mark[g[i]] == j) continue;
          mark[g[i]] = j;
          if (pass == 1) Ai[nnz] = g[i];
          nnz++;
        }
      }
      if (pass == 1) qsort(Ai + Ap[j], (size_t)(nnz - Ap[j]), sizeof(int), cmp_int);
    }
    if (pass == 0) {
      PF_CHECK(nnz < 2147483647LL, PF_ERR_ARG, "asm_create: %lld nonzeros exceed int indices", nnz);
      PF_TRY(sp_create(n, (int)nnz, &s->A));
      Ap = s->A->Ap;
      Ai = s->A->Ai;
      for (int i = 0; i < n; i++) mark[i] = -1;
    } else {
      Ap[n] = (int)nnz;
    }
  }
done:
  free(mark);
  return st;
}

/* pos[t][i][j]: the place of element t's local entry (i, j) in A->Ax, -1 where the fields do not couple. */
static int asm_positions(asm_system *s, const int *couple)
{
  int st = PF_OK, nl = s->nloc, nfield = s->nfield, g[ASM_MAXLOC];
  PF_ALLOC(s->pos, (size_t)s->m->nt * nl * nl);
  for (int t = 0; t < s->m->nt; t++) {
    int *p = s->pos + (size_t)t * nl * nl;
    asm_local_dofs(s, t, g);
    for (int i = 0; i < nl; i++)
      for (int j = 0; j < nl; j++) {
        int fi = field_of(s, i), fj = field_of(s, j);
        p[i * nl + j] = (couple && !couple[fi * nfield + fj]) ? -1 : sp_find(s->A, g[i], g[j]);
      }
  }
done:
  return st;
}

int asm_create(const mesh *m, int nfield, const fe_order *order, const int *couple, asm_system **out)
{
  int st = PF_OK;
  asm_system *s = NULL;
  int *cnt = NULL, *e2 = NULL;
  *out = NULL;
  PF_CALLOC(s, 1);
  PF_TRY(asm_layout(s, m, nfield, order));
  PF_TRY(asm_dof_elements(s, &cnt, &e2));
  PF_TRY(asm_pattern(s, couple, cnt, e2));
  PF_TRY(asm_positions(s, couple));
  *out = s;
  s = NULL;
done:
  free(cnt);
  free(e2);
  asm_destroy(&s);
  return st;
}

void asm_zero(asm_system *s) { memset(s->A->Ax, 0, sizeof(double) * (size_t)s->A->nnz); }

void asm_add(asm_system *s, int t, const double *K)
{
  int nl = s->nloc;
  const int *p = s->pos + (size_t)t * nl * nl;
  double *Ax = s->A->Ax;
  for (int k = 0; k < nl * nl; k++)
    if (p[k] >= 0) Ax[p[k]] += K[k];
}

int asm_dirichlet(asm_system *s, int nd, const int *idx, const double *val, double *b)
{
  asm_lift L = {0};
  int st = asm_dirichlet_matrix(s, nd, idx, val, &L);
  if (st == PF_OK) asm_dirichlet_rhs(&L, b);
  asm_lift_free(&L);
  return st;
}

int asm_dirichlet_matrix(asm_system *s, int nd, const int *idx, const double *val, asm_lift *L)
{
  int st = PF_OK, n = s->n;
  sp_mat *A = s->A;
  double *fixed = NULL;
  char *isfix = NULL;
  L->n = 0;
  L->nd = 0;
  free(L->idx);
  free(L->val);
  L->idx = NULL;
  L->val = NULL;
  PF_CALLOC(isfix, n);
  PF_CALLOC(fixed, n);
  for (int k = 0; k < nd; k++) {
    PF_CHECK(idx[k] >= 0 && idx[k] < n, PF_ERR_ARG, "asm_dirichlet: dof %d outside [0, %d)", idx[k], n);
    isfix[idx[k]] = 1;
    fixed[idx[k]] = val[k];
  }
  /* the products A(:, fixed) * val for the free rows, then clear rows and columns of fixed dofs */
  int np = 0;
  for (int j = 0; j < n; j++)
    if (isfix[j])
      for (int p = A->Ap[j]; p < A->Ap[j + 1]; p++) np += !isfix[A->Ai[p]];
  if (np > L->cap) {
    free(L->row);
    free(L->prod);
    L->row = NULL;
    L->prod = NULL;
    L->cap = 0;
    PF_ALLOC(L->row, np);
    PF_ALLOC(L->prod, np);
    L->cap = np;
  }
  for (int j = 0; j < n; j++) {
    for (int p = A->Ap[j]; p < A->Ap[j + 1]; p++) {
      int i = A->Ai[p];
      if (isfix[j] && !isfix[i]) L->row[L->n] = i, L->prod[L->n++] = A->Ax[p] * fixed[j];
      if (isfix[i] || isfix[j]) A->Ax[p] = (i == j) ? 1.0 : 0.0;
    }
  }
  for (int i = 0; i < n; i++)
    if (isfix[i]) {
      PF_CHECK(sp_find(A, i, i) >= 0, PF_ERR_ARG, "asm_dirichlet: dof %d has no diagonal entry", i);
      L->nd++;
    }
  PF_ALLOC(L->idx, L->nd > 0 ? L->nd : 1);
  PF_ALLOC(L->val, L->nd > 0 ? L->nd : 1);
  L->nd = 0;
  for (int i = 0; i < n; i++)
    if (isfix[i]) L->idx[L->nd] = i, L->val[L->nd++] = fixed[i];
done:
  free(isfix);
  free(fixed);
  return st;
}

void asm_dirichlet_rhs(const asm_lift *L, double *b)
{
  for (int k = 0; k < L->n; k++) b[L->row[k]] -= L->prod[k];
  for (int k = 0; k < L->nd; k++) b[L->idx[k]] = L->val[k];
}

void asm_lift_free(asm_lift *L)
{
  if (!L) return;
  free(L->row);
  free(L->prod);
  free(L->idx);
  free(L->val);
  *L = (asm_lift){0};
}

int asm_constrain_rows(asm_system *s, int nd, const int *row, const int *col, const double *val, double *b)
{
  int st = PF_OK, n = s->n;
  sp_mat *A = s->A;
  int *target = NULL;
  PF_ALLOC(target, n);
  for (int i = 0; i < n; i++) target[i] = -1;
  for (int k = 0; k < nd; k++) {
    PF_CHECK(row[k] >= 0 && row[k] < n && col[k] >= 0 && col[k] < n, PF_ERR_ARG,
             "asm_constrain_rows: (%d, %d) outside [0, %d)", row[k], col[k], n);
    PF_CHECK(target[row[k]] < 0 || target[row[k]] == col[k], PF_ERR_ARG,
             "asm_constrain_rows: row %d constrained to two unknowns", row[k]);
    PF_CHECK(sp_find(A, row[k], col[k]) >= 0, PF_ERR_ARG, "asm_constrain_rows: (%d, %d) not in the pattern",
             row[k], col[k]);
    target[row[k]] = col[k];
    b[row[k]] = val[k];
  }
  for (int j = 0; j < n; j++)
    for (int p = A->Ap[j]; p < A->Ap[j + 1]; p++) {
      int i = A->Ai[p];
      if (target[i] >= 0) A->Ax[p] = (j == target[i]) ? 1.0 : 0.0;
    }
done:
  free(target);
  return st;
}

int asm_lu_create(const mesh *m, int nfield, const fe_order *order, lin_ordering ord, int symmetric, asm_lu **out)
{
  int st = PF_OK;
  asm_lu *s = NULL;
  *out = NULL;
  PF_CALLOC(s, 1);
  PF_TRY(asm_create(m, nfield, order, NULL, &s->sys));
  PF_TRY(lin_lu_create(ord, &s->lu));
  if (symmetric) lin_lu_prefer_symmetric(s->lu);
  PF_ALLOC(s->b, s->sys->n);
  PF_ALLOC(s->x, s->sys->n);
  *out = s;
  s = NULL;
done:
  asm_lu_destroy(&s);
  return st;
}

void asm_lu_destroy(asm_lu **s)
{
  if (!s || !*s) return;
  asm_destroy(&(*s)->sys);
  lin_lu_destroy(&(*s)->lu);
  krylov_destroy(&(*s)->K);
  free((*s)->b);
  free((*s)->x);
  free(*s);
  *s = NULL;
}

void asm_lu_set_reuse(asm_lu *s, const asm_reuse *r) { reuse_set(&s->R, r->max_its, r->tol); }

static void lu_matvec(void *ctx, const double *x, double *y) { sp_matvec(((asm_lu *)ctx)->sys->A, x, y); }
static int lu_precond(void *ctx, const double *r, double *z)
{
  asm_lu *s = ctx;
  return lin_lu_apply(s->lu, s->sys->A, r, z);
}

/* After a factorisation: its cost (and its solve's) starts the account; a solve reads the
 * entries of L and U once. */
static void account_factor(asm_lu *s)
{
  double flops, entries;
  lin_lu_work(s->lu, &flops, &entries);
  reuse_factored(&s->R, flops, REUSE_EFFICIENCY_UMFPACK, entries, s->sys->A->nnz, s->sys->n);
}

/* FGMRES on the new matrix with the old factors, within the budget; *ok = 1 if it met the
 * tolerance (otherwise the caller factorises: not converging is no error). */
static int solve_reusing(asm_lu *s, int *ok)
{
  int st = PF_OK;
  krylov_report rep = {0, 0};
  *ok = 0;
  if (!s->K) PF_TRY(krylov_create(s->sys->n, s->R.max_its, &s->K));
  krylov_op op = {lu_matvec, lu_precond, s};
  int budget = reuse_budget(&s->R);
  *ok = krylov_fgmres(s->K, &op, s->b, s->x, s->R.tol, budget, &rep) == PF_OK;
  s->last.its = rep.its;
  reuse_attempted(&s->R, *ok, rep.its, budget);
  if (!*ok) pf_error_clear();
done:
  return st;
}

int asm_lu_factor(asm_lu *s)
{
  int st = PF_OK;
  double t0 = pf_time();
  s->fresh = 0;
  PF_TRY(lin_lu_factor(s->lu, s->sys->A));
  account_factor(s);
  s->fresh = 1;
  s->t_fresh = pf_time() - t0;
done:
  return st;
}

int asm_lu_solve(asm_lu *s, const char *what)
{
  int st = PF_OK;
  double t0 = pf_time();
  s->last = (asm_solve_info){0, 0, 0, 0};
  if (s->fresh) { /* factorised by asm_lu_factor for this matrix */
    s->fresh = 0;
    s->last.factored = 1;
    s->last.t_factor = s->t_fresh;
    PF_TRY(lin_lu_solve(s->lu, s->sys->A, s->b, s->x));
    s->last.t_solve = pf_time() - t0;
    goto finite;
  }
  if (reuse_should_try(&s->R) && lin_lu_factored(s->lu)) {
    int ok;
    PF_TRY(solve_reusing(s, &ok));
    if (ok) goto check;
  }
  double t1 = pf_time();
  PF_TRY(lin_lu_factor(s->lu, s->sys->A));
  account_factor(s);
  s->last.t_factor = pf_time() - t1;
  s->last.factored = 1;
  PF_TRY(lin_lu_solve(s->lu, s->sys->A, s->b, s->x));
check:
  s->last.t_solve = pf_time() - t0 - s->last.t_factor;
finite:
  for (int i = 0; i < s->sys->n; i++)
    PF_CHECK(isfinite(s->x[i]), PF_ERR_NUMERIC, "%s: non-finite solution at unknown %d", what, i);
done:
  return st;
}
