/* reuse: the account of a factor reuse (scene numerics.solver = reuse), for any direct solver
 * whose last factors precondition FGMRES (krylov.h) on a newer matrix of the same pattern:
 * UMFPACK's LU (fem/asm.h, asm_lu).  (Not the extension's CHOLMOD LDL': its factorisation costs
 * about 23 solves there, and FGMRES on the last step's factors needs more than that to reach
 * 1e-11 even in a slow phase, 2026-12-25, notes/2026-12-25-performance-13.md.)
 *
 * Every cost is counted in operations, not seconds, so that a run's choices (hence its results)
 * do not depend on the machine or its load.  The unit is one solve with the factors: 2 flops per
 * entry of the factors it reads.  A factorisation costs its flop count in those units times an
 * efficiency (the measured seconds per flop of a factorisation against a solve,
 * REUSE_EFFICIENCY_*), the j-th FGMRES iteration one solve, a product with A (2 flops per entry)
 * and modified Gram-Schmidt against j vectors (4 n j: one pass counted, though krylov.c makes
 * a second, reorthogonalising one; the model is kept as it was measured and calibrated).
 * - budget: the iterations that cost no more than a new factorisation and its solve (at most
 *   max_its, at least 1);
 * - after a successful Krylov solve whose cost exceeds the mean cost per solve since the last
 *   factorisation (that factorisation included), the next solve factorises: the mean is then at
 *   its lowest, as the iterations grow while the factors age;
 * - it factorises too when the next solve is expected to exceed the budget (reuse_predict);
 * - after two failures in a row it stops trying (the matrix moves too fast for the factors of
 *   the step before) until the account is reset (a new object on a remesh). */
#ifndef PF_REUSE_H
#define PF_REUSE_H

/* Seconds per flop of UMFPACK's numeric factorisation against its solves (the solves are memory
 * bound, the factorisation runs dense kernels on small fronts): 0.23, 0.38 and 0.48 for the
 * Stokes, Cahn-Hilliard and concentration systems at 67,000 to 76,000 unknowns (Fig. 3 scene,
 * h_int 0.0111, notes/2026-12-25-performance-11.md); the smallest, so that the model does not
 * overrate a factorisation. */
#define REUSE_EFFICIENCY_UMFPACK 0.25

typedef struct {
  int max_its;    /* 0: factorise at every solve */
  double tol;     /* relative residual of the Krylov solve */
  int factored;   /* reuse_factored was called (a failed factorisation does not clear it: the
                     caller also asks its solver whether factors exist) */
  double entries; /* entries read by one solve with the factors (L and U, or L twice) */
  double nnz, n;  /* of the matrix */
  double f_units; /* the last factorisation and its solve */
  double spent;   /* units spent since the last factorisation, its own included */
  int nsince;     /* solves since the last factorisation, its own included */
  int refactor;   /* factorise at the next solve */
  int misses;     /* consecutive attempts that failed */
  int its_prev;   /* iterations of the last Krylov solve since the last factorisation (0: none) */
  int grow;       /* expected growth of the iterations from one solve to the next (at least 1) */
} reuse_acct;

void reuse_set(reuse_acct *R, int max_its, double tol);
/* A factorisation of factor_flops at `efficiency` (REUSE_EFFICIENCY_*) whose solves read
 * `entries` factor entries, of a matrix with nnz entries and n unknowns: it starts the account. */
void reuse_factored(reuse_acct *R, double factor_flops, double efficiency, double entries, double nnz, int n);
/* 1 if the next solve should try FGMRES on the old factors. */
int reuse_should_try(const reuse_acct *R);
/* The iterations the next attempt may take (0 without factors or reuse). */
int reuse_budget(const reuse_acct *R);
/* After an attempt within `budget`: ok and its iterations. */
void reuse_attempted(reuse_acct *R, int ok, int its, int budget);
/* The failure prediction, a function of the iteration counts alone: after a Krylov solve of its
 * iterations (its < 0: a failure within budget) on factors whose previous Krylov solve took
 * its_prev (0: none since the factorisation), update *grow (the expected increase of the
 * iterations per solve, at least 1: the last observed increase, and after a failure at least
 * budget + 1 - its_prev, but not more than its_prev: a larger step is a jump of the matrix, and a
 * growth learned from it would forbid the second reuses that could correct it) and return 1 if the next solve is expected to exceed the budget, so that
 * it factorises instead of trying (a failed attempt costs its whole budget on top). */
int reuse_predict(int its, int its_prev, int budget, int *grow);

#endif
