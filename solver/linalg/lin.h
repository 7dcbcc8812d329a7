/* lin: sparse direct solvers with symbolic reuse.
 *
 * lin_lu wraps UMFPACK (unsymmetric or indefinite systems such as Stokes); lin_chol wraps
 * CHOLMOD (symmetric positive definite systems; reads the upper triangle of a full CSC
 * matrix).  Both keep the symbolic analysis (ordering, elimination tree) while the sparsity
 * pattern is unchanged and redo only the numeric factorisation; a changed pattern (new mesh)
 * is detected by comparing Ap/Ai with the previous copy.  Their status codes become readable
 * pf_status messages.  Timings of the last call are kept for benchmarks. */
#ifndef PF_LIN_H
#define PF_LIN_H

#include "sp.h"

typedef enum { LIN_ORDER_DEFAULT = 0, LIN_ORDER_AMD, LIN_ORDER_METIS, LIN_ORDER_CHOLMOD, LIN_ORDER_BEST } lin_ordering;

typedef struct {
  double t_symbolic, t_numeric, t_solve; /* seconds, last call */
  int n_symbolic, n_numeric;             /* counts since creation */
  /* lin_lu_solve, last call: refinement steps taken and the final normwise backward error */
  int refinements;
  double backward_error;
} lin_stats;

/* lin_lu_solve refines while ||b - A x||_inf / (||A||_inf ||x||_inf + ||b||_inf) is above
 * LIN_BACKWARD_ERROR, at most LIN_MAX_REFINE times. */
#define LIN_BACKWARD_ERROR 1e-14
#define LIN_MAX_REFINE 3

typedef struct lin_lu lin_lu;
typedef struct lin_chol lin_chol;

int lin_lu_create(lin_ordering ord, lin_lu **out);
/* Ask UMFPACK for its symmetric strategy (AMD on A + A', diagonal pivots preferred) even when
 * the diagonal has zeros: for saddle-point systems such as Taylor-Hood Stokes, whose pressure
 * block has an empty diagonal, it halves the fill and the factorisation time against the
 * unsymmetric strategy that UMFPACK's automatic choice picks (make bench); the structurally
 * symmetric Cahn-Hilliard and concentration systems gain about as much. */
void lin_lu_prefer_symmetric(lin_lu *lu);
void lin_lu_destroy(lin_lu **lu);
/* Factor A (symbolic analysis only when the pattern changed). */
int lin_lu_factor(lin_lu *lu, const sp_mat *A);
/* x = A \ b with the last factorisation (x and b may not alias): the factors' solution, refined
 * against A while its backward error is above LIN_BACKWARD_ERROR (stats.refinements,
 * stats.backward_error); A is the factored matrix, or one of its pattern close to it. */
int lin_lu_solve(lin_lu *lu, const sp_mat *A, const double *b, double *x);
/* x = (L U)^{-1} b with the last factorisation and no iterative refinement: the preconditioner
 * of a Krylov solve (krylov.h) whose matrix A has the factored pattern but newer values. */
int lin_lu_apply(lin_lu *lu, const sp_mat *A, const double *b, double *x);
/* 1 if the last numeric factorisation succeeded. */
int lin_lu_factored(const lin_lu *lu);
/* The last numeric factorisation's floating-point operations (UMFPACK's count) and the entries
 * of its L and U: what a factorisation and a solve with its factors cost, independent of the
 * machine and its load (the factor reuse's cost model, linalg/reuse.h). */
void lin_lu_work(const lin_lu *lu, double *factor_flops, double *lu_entries);
const lin_stats *lin_lu_stats(const lin_lu *lu);
const char *lin_ordering_name(lin_ordering ord);

int lin_chol_create(lin_chol **out);
void lin_chol_destroy(lin_chol **ch);
/* The factorisation's method: LIN_CHOL_AUTO (CHOLMOD's choice by the flop count per entry of L,
 * the default), LIN_CHOL_SIMPLICIAL or LIN_CHOL_SUPERNODAL.  A change drops the factor, so the
 * next lin_chol_factor analyses anew.  On the extension's P2 systems the simplicial factorisation
 * is 2 to 2.6 times faster than the supernodal one CHOLMOD picks (whose OpenMP regions, one per
 * supernode, cost more than the dense kernels save there): notes/2026-12-24-performance-9.md. */
typedef enum { LIN_CHOL_AUTO, LIN_CHOL_SIMPLICIAL, LIN_CHOL_SUPERNODAL } lin_chol_method;
void lin_chol_set_method(lin_chol *ch, lin_chol_method method);
int lin_chol_factor(lin_chol *ch, const sp_mat *A);
/* Solve for nrhs right-hand sides stored one after the other (b and x of length n * nrhs). */
int lin_chol_solve(lin_chol *ch, int nrhs, const double *b, double *x);
const lin_stats *lin_chol_stats(const lin_chol *ch);

#endif
