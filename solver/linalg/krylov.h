/* krylov: restarted flexible GMRES (FGMRES, Saad 1993) with right preconditioning, for the
 * linear systems of a time step whose matrix changes a little from step to step: the
 * preconditioner is the previous factorisation (lin.h), so a few iterations replace a new
 * numeric factorisation.
 *
 * Solves A x = b to the true residual ||b - A x||_2 <= tol ||b||_2 (checked on the final
 * iterate, not taken from the Arnoldi recurrence).  Each cycle of `restart` steps builds
 * z_j = P^{-1} v_j, w = A z_j, orthogonalised against v_0..v_j by modified Gram-Schmidt with
 * one reorthogonalisation pass, and Givens rotations give the least-squares residual. */
#ifndef PF_KRYLOV_H
#define PF_KRYLOV_H

typedef struct {
  void (*apply)(void *ctx, const double *x, double *y);  /* y = A x */
  int (*precond)(void *ctx, const double *r, double *z); /* z ~ A^{-1} r (a pf status) */
  void *ctx;
} krylov_op;

typedef struct {
  int its;        /* preconditioned iterations (matrix-vector products) */
  double relres;  /* ||b - A x|| / ||b|| of the returned x */
} krylov_report;

typedef struct krylov krylov;

int krylov_create(int n, int restart, krylov **out);
void krylov_destroy(krylov **K);
/* x (in: initial guess, out: solution).  PF_OK when the residual meets tol within maxit
 * iterations; PF_ERR_SOLVER otherwise (x is then the last iterate and rep says how far it got). */
int krylov_fgmres(krylov *K, const krylov_op *op, const double *b, double *x, double tol, int maxit,
                  krylov_report *rep);

#endif
