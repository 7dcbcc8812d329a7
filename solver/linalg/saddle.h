/* saddle: a symmetric saddle-point system
 *
 *     K = [A  B']     A (nu x nu) symmetric positive definite, B (np x nu),
 *         [B  C ]     C zero apart from identity rows of eliminated unknowns,
 *
 * (the Taylor-Hood Stokes system after its Dirichlet elimination, velocity unknowns first) solved
 * by right-preconditioned FGMRES (krylov.h) with the block upper-triangular preconditioner
 *
 *     P = [A  B' ]      P^-1 r:  z_p = -D r_p,  z_u = A^-1 (r_u - B' z_p),
 *         [0  -D^-1]
 *
 * A by a CHOLMOD factorisation (lin.h), D a diagonal approximation of the inverse Schur
 * complement (B A^-1 B')^-1 given by the caller (for Stokes: the lumped pressure mass matrix
 * weighted with 1 / eta, inverted).  With the exact A^-1 and a spectrally equivalent D the
 * preconditioned operator has eigenvalues bounded independently of h (Elman, Silvester and
 * Wathen, "Finite elements and fast iterative solvers", ch. 9), so the iteration count does not
 * grow with the mesh.  The factor of A may be older than K (saddle_solve takes the current K):
 * the Krylov method then corrects for the difference, at the price of more iterations.
 * Pressure rows with `pinned` set are identity rows of K (z_p = r_p). */
#ifndef PF_SADDLE_H
#define PF_SADDLE_H

#include "krylov.h"
#include "lin.h"
#include "sp.h"

typedef struct saddle saddle;

/* For systems with the pattern of K (n unknowns, the first nu of them velocities); restart: the
 * FGMRES cycle length. */
int saddle_create(const sp_mat *K, int nu, int restart, saddle **out);
void saddle_destroy(saddle **s);
/* Factorise the velocity block of K now (CHOLMOD; the symbolic analysis is kept: the block's
 * pattern is K's, fixed at saddle_create).  B' is taken from K as well. */
int saddle_factor(saddle *s, const sp_mat *K);
/* D: np values; pinned: np flags (may be NULL). Copied. */
void saddle_set_schur(saddle *s, const double *D, const char *pinned);
/* x (in: first guess, out: solution) with ||b - K x||_2 <= tol ||b||_2 (the true residual), at
 * most maxit iterations; PF_ERR_SOLVER if not met (x is then the last iterate). */
int saddle_solve(saddle *s, const sp_mat *K, const double *b, double *x, double tol, int maxit, krylov_report *rep);
int saddle_factored(const saddle *s);
/* The CHOLMOD factorisation's timings and counts. */
const lin_stats *saddle_stats(const saddle *s);

#endif
