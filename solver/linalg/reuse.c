#include "reuse.h"

void reuse_set(reuse_acct *R, int max_its, double tol)
{
  R->max_its = max_its;
  R->tol = tol;
}

/* The j-th FGMRES iteration (j from 1), in solves with the factors. */
static double iteration_units(const reuse_acct *R, int j)
{
  double e = R->entries > 0 ? R->entries : 1;
  return 1 + R->nnz / e + 2.0 * R->n * j / e;
}

void reuse_factored(reuse_acct *R, double factor_flops, double efficiency, double entries, double nnz, int n)
{
  R->factored = 1;
  R->entries = entries;
  R->nnz = nnz;
  R->n = n;
  R->f_units = efficiency * factor_flops / (2 * (entries > 0 ? entries : 1)) + 1;
  R->spent = R->f_units;
  R->nsince = 1;
  R->refactor = 0;
  R->its_prev = 0;
}

int reuse_should_try(const reuse_acct *R) { return R->max_its > 0 && R->misses < 2 && !R->refactor && R->factored; }

int reuse_budget(const reuse_acct *R)
{
  if (R->max_its <= 0 || !R->factored) return 0;
  int k = 0;
  double c = 0;
  while (k < R->max_its && c + iteration_units(R, k + 1) <= R->f_units) c += iteration_units(R, ++k);
  return k > 0 ? k : 1;
}

int reuse_predict(int its, int its_prev, int budget, int *grow)
{
  if (*grow < 1) *grow = 1;
  if (its < 0) { /* a failure: the iterations grew past the budget since the last success */
    /* by at least budget + 1 - its_prev; more than its_prev again is a jump of the matrix, not a
     * growth to expect at every solve (it would allow no second reuse that could correct it) */
    int g = budget + 1 - its_prev;
    if (g > its_prev) g = its_prev;
    if (its_prev > 0 && g > *grow) *grow = g;
    return 0;
  }
  if (its_prev > 0) *grow = its - its_prev > 1 ? its - its_prev : 1;
  return its + *grow > budget;
}

void reuse_attempted(reuse_acct *R, int ok, int its, int budget)
{
  if (ok) { /* the marginal cost against the mean since the factorisation */
    double c = 0;
    for (int j = 1; j <= its; j++) c += iteration_units(R, j);
    R->spent += c;
    R->nsince++;
    if (c * R->nsince > R->spent) R->refactor = 1;
  }
  if (reuse_predict(ok ? its : -1, R->its_prev, budget, &R->grow)) R->refactor = 1;
  R->its_prev = ok ? its : 0;
  R->misses = ok ? 0 : R->misses + 1;
}
