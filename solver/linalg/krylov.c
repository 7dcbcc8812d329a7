#include "krylov.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

struct krylov {
  int n, m;
  double *V;  /* [(m + 1) n] orthonormal basis */
  double *Z;  /* [m n] preconditioned directions */
  double *H;  /* [(m + 1) m] Hessenberg, column-major: H[j (m + 1) + i] */
  double *cs, *sn, *g, *y, *r;
};

int krylov_create(int n, int restart, krylov **out)
{
  int st = PF_OK;
  krylov *K = NULL;
  *out = NULL;
  PF_CHECK(n > 0 && restart > 0, PF_ERR_ARG, "krylov_create: n = %d and restart = %d must be positive", n, restart);
  PF_CALLOC(K, 1);
  K->n = n;
  K->m = restart;
  size_t nn = (size_t)n, m = (size_t)restart;
  PF_ALLOC(K->V, (m + 1) * nn);
  PF_ALLOC(K->Z, m * nn);
  PF_CALLOC(K->H, (m + 1) * m);
  PF_ALLOC(K->cs, m);
  PF_ALLOC(K->sn, m);
  PF_ALLOC(K->g, m + 1);
  PF_ALLOC(K->y, m);
  PF_ALLOC(K->r, nn);
  *out = K;
  K = NULL;
done:
  krylov_destroy(&K);
  return st;
}

void krylov_destroy(krylov **K)
{
  if (!K || !*K) return;
  free((*K)->V);
  free((*K)->Z);
  free((*K)->H);
  free((*K)->cs);
  free((*K)->sn);
  free((*K)->g);
  free((*K)->y);
  free((*K)->r);
  free(*K);
  *K = NULL;
}

static double dot(int n, const double *a, const double *b)
{
  double s = 0;
  for (int i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

static void axpy(int n, double a, const double *x, double *y)
{
  for (int i = 0; i < n; i++) y[i] += a * x[i];
}

/* r = b - A x; returns ||r||. */
static double residual(const krylov_op *op, int n, const double *b, const double *x, double *r)
{
  op->apply(op->ctx, x, r);
  for (int i = 0; i < n; i++) r[i] = b[i] - r[i];
  return sqrt(dot(n, r, r));
}

/* w -= sum_i (w . v_i) v_i for i <= j, twice (modified Gram-Schmidt, reorthogonalised);
 * the coefficients go to column j of H. */
static void orthogonalise(krylov *K, int j, double *w)
{
  int n = K->n;
  double *h = K->H + (size_t)j * (K->m + 1);
  for (int i = 0; i <= j; i++) h[i] = 0;
  for (int pass = 0; pass < 2; pass++)
    for (int i = 0; i <= j; i++) {
      const double *v = K->V + (size_t)i * n;
      double c = dot(n, w, v);
      h[i] += c;
      axpy(n, -c, v, w);
    }
}

/* Apply the earlier rotations to column j of H, then a new one that zeroes H(j+1, j). */
static void rotate(krylov *K, int j)
{
  double *h = K->H + (size_t)j * (K->m + 1);
  for (int i = 0; i < j; i++) {
    double a = K->cs[i] * h[i] + K->sn[i] * h[i + 1];
    h[i + 1] = -K->sn[i] * h[i] + K->cs[i] * h[i + 1];
    h[i] = a;
  }
  double d = hypot(h[j], h[j + 1]);
  K->cs[j] = d > 0 ? h[j] / d : 1;
  K->sn[j] = d > 0 ? h[j + 1] / d : 0;
  h[j] = d;
  h[j + 1] = 0;
  K->g[j + 1] = -K->sn[j] * K->g[j];
  K->g[j] *= K->cs[j];
}

/* x += Z y with y = H(0:k, 0:k) \ g(0:k) (upper triangular after the rotations). */
static void update(krylov *K, int k, double *x)
{
  for (int i = k - 1; i >= 0; i--) {
    double s = K->g[i];
    for (int l = i + 1; l < k; l++) s -= K->H[(size_t)l * (K->m + 1) + i] * K->y[l];
    K->y[i] = s / K->H[(size_t)i * (K->m + 1) + i];
  }
  for (int i = 0; i < k; i++) axpy(K->n, K->y[i], K->Z + (size_t)i * K->n, x);
}

int krylov_fgmres(krylov *K, const krylov_op *op, const double *b, double *x, double tol, int maxit,
                  krylov_report *rep)
{
  int st = PF_OK, n = K->n, its = 0;
  double bnorm = sqrt(dot(n, b, b)), rnorm = residual(op, n, b, x, K->r);
  if (bnorm == 0) bnorm = 1;
  while (rnorm > tol * bnorm && its < maxit) {
    memcpy(K->V, K->r, sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) K->V[i] /= rnorm;
    memset(K->g, 0, sizeof(double) * (size_t)(K->m + 1));
    K->g[0] = rnorm;
    int k = 0;
    for (; k < K->m && its < maxit; k++, its++) {
      double *z = K->Z + (size_t)k * n, *w = K->V + (size_t)(k + 1) * n;
      PF_TRY(op->precond(op->ctx, K->V + (size_t)k * n, z));
      op->apply(op->ctx, z, w);
      orthogonalise(K, k, w);
      double hn = sqrt(dot(n, w, w));
      K->H[(size_t)k * (K->m + 1) + k + 1] = hn;
      if (hn > 0)
        for (int i = 0; i < n; i++) w[i] /= hn;
      rotate(K, k);
      if (fabs(K->g[k + 1]) <= 0.5 * tol * bnorm || hn == 0) {
        k++, its++;
        break;
      }
    }
    update(K, k, x);
    rnorm = residual(op, n, b, x, K->r); /* the true residual decides */
  }
  rep->its = its;
  rep->relres = rnorm / bnorm;
  PF_CHECK(rnorm <= tol * bnorm, PF_ERR_SOLVER, "krylov_fgmres: relative residual %.3e after %d iterations (tolerance %.1e)",
           rep->relres, its, tol);
done:
  return st;
}
