#include "saddle.h"

#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

struct saddle {
  int n, nu, np;
  sp_mat *A;    /* velocity block: the pattern of K's leading nu x nu block */
  int *apos;    /* position in K->Ax of each entry of A */
  int *bp, *bi; /* B' (nu x np) by velocity column: rows bi (pressure index) of column j */
  int *bpos;    /* position in K->Ax of each entry */
  double *bx;
  double *D;    /* np: the inverse Schur approximation */
  char *pinned;
  lin_chol *ch;
  int factored;
  krylov *kr;
  double *w; /* nu */
  const sp_mat *K; /* the matrix of the solve in progress */
};

int saddle_create(const sp_mat *K, int nu, int restart, saddle **out)
{
  int st = PF_OK;
  saddle *s = NULL;
  *out = NULL;
  PF_CHECK(K && nu > 0 && nu < K->n, PF_ERR_ARG, "saddle_create: %d velocity unknowns of %d", nu, K ? K->n : 0);
  PF_CALLOC(s, 1);
  s->n = K->n, s->nu = nu, s->np = K->n - nu;
  int na = 0, nb = 0;
  for (int j = 0; j < nu; j++)
    for (int k = K->Ap[j]; k < K->Ap[j + 1]; k++) {
      if (K->Ai[k] < nu) na++;
      else nb++;
    }
  PF_TRY(sp_create(nu, na, &s->A));
  PF_ALLOC(s->apos, na + 1);
  PF_CALLOC(s->bp, nu + 1);
  PF_ALLOC(s->bi, nb + 1);
  PF_ALLOC(s->bpos, nb + 1);
  PF_CALLOC(s->bx, nb + 1);
  na = nb = 0;
  for (int j = 0; j < nu; j++) {
    s->A->Ap[j] = na;
    s->bp[j] = nb;
    for (int k = K->Ap[j]; k < K->Ap[j + 1]; k++) {
      if (K->Ai[k] < nu) s->A->Ai[na] = K->Ai[k], s->apos[na++] = k;
      else s->bi[nb] = K->Ai[k] - nu, s->bpos[nb++] = k;
    }
  }
  s->A->Ap[nu] = na;
  s->bp[nu] = nb;
  PF_CALLOC(s->D, s->np);
  PF_CALLOC(s->pinned, s->np);
  PF_ALLOC(s->w, nu);
  PF_TRY(lin_chol_create(&s->ch));
  PF_TRY(krylov_create(K->n, restart, &s->kr));
  *out = s;
  s = NULL;
done:
  saddle_destroy(&s);
  return st;
}

void saddle_destroy(saddle **s)
{
  if (!s || !*s) return;
  saddle *p = *s;
  sp_destroy(&p->A);
  free(p->apos);
  free(p->bp);
  free(p->bi);
  free(p->bpos);
  free(p->bx);
  free(p->D);
  free(p->pinned);
  free(p->w);
  lin_chol_destroy(&p->ch);
  krylov_destroy(&p->kr);
  free(p);
  *s = NULL;
}

int saddle_factor(saddle *s, const sp_mat *K)
{
  int st = PF_OK;
  PF_CHECK(K->n == s->n, PF_ERR_ARG, "saddle_factor: %d unknowns, created for %d", K->n, s->n);
  s->factored = 0;
  for (int k = 0; k < s->A->nnz; k++) s->A->Ax[k] = K->Ax[s->apos[k]];
  for (int k = 0; k < s->bp[s->nu]; k++) s->bx[k] = K->Ax[s->bpos[k]];
  PF_TRY(lin_chol_factor(s->ch, s->A));
  s->factored = 1;
done:
  return st;
}

void saddle_set_schur(saddle *s, const double *D, const char *pinned)
{
  memcpy(s->D, D, sizeof(double) * (size_t)s->np);
  if (pinned) memcpy(s->pinned, pinned, (size_t)s->np);
  else memset(s->pinned, 0, (size_t)s->np);
}

static void apply_K(void *ctx, const double *x, double *y) { sp_matvec(((saddle *)ctx)->K, x, y); }

static int apply_P(void *ctx, const double *r, double *z)
{
  saddle *s = ctx;
  const double *rp = r + s->nu;
  double *zp = z + s->nu;
  for (int i = 0; i < s->np; i++) zp[i] = s->pinned[i] ? rp[i] : -s->D[i] * rp[i];
  for (int j = 0; j < s->nu; j++) {
    double a = r[j];
    for (int k = s->bp[j]; k < s->bp[j + 1]; k++) a -= s->bx[k] * zp[s->bi[k]];
    s->w[j] = a;
  }
  return lin_chol_solve(s->ch, 1, s->w, z);
}

int saddle_solve(saddle *s, const sp_mat *K, const double *b, double *x, double tol, int maxit, krylov_report *rep)
{
  int st = PF_OK;
  PF_CHECK(s->factored, PF_ERR_ARG, "saddle_solve: the velocity block is not factorised");
  PF_CHECK(K->n == s->n, PF_ERR_ARG, "saddle_solve: %d unknowns, created for %d", K->n, s->n);
  s->K = K;
  krylov_op op = {apply_K, apply_P, s};
  st = krylov_fgmres(s->kr, &op, b, x, tol, maxit, rep);
  s->K = NULL;
done:
  return st;
}

int saddle_factored(const saddle *s) { return s->factored; }

const lin_stats *saddle_stats(const saddle *s) { return lin_chol_stats(s->ch); }
