/* asm: finite-element assembly of block systems into one CSC matrix.
 *
 * A system couples nfield fields (each P1 or P2 on the same mesh); field f occupies the global
 * rows offset[f] .. offset[f+1]-1 and the local rows loff[f] .. loff[f+1]-1 of an element
 * matrix.  asm_create builds the sparsity pattern once, with the position in Ax of every
 * entry of every element matrix (pos), so re-assembly on an unchanged mesh is a scatter with
 * no search, and the pattern (hence a solver's symbolic factorisation) stays the same. */
#ifndef PF_ASM_H
#define PF_ASM_H

#include "fe.h"
#include "lin.h"
#include "reuse.h"
#include "sp.h"

#define ASM_MAXFIELD 6
#define ASM_MAXLOC 36

typedef struct {
  const mesh *m;
  int nfield;
  fe_order order[ASM_MAXFIELD];
  int offset[ASM_MAXFIELD + 1]; /* global */
  int loff[ASM_MAXFIELD + 1];   /* local */
  int n, nloc;
  int *pos;  /* [nt * nloc * nloc], -1 for blocks not coupled */
  sp_mat *A;
} asm_system;

/* couple[f * nfield + g] != 0: field f's rows couple to field g's columns (NULL: all). */
int asm_create(const mesh *m, int nfield, const fe_order *order, const int *couple, asm_system **out);
void asm_destroy(asm_system **s);
/* Global indices of the nloc local unknowns of triangle t. */
void asm_local_dofs(const asm_system *s, int t, int *g);
void asm_zero(asm_system *s);
/* A += K for the element matrix K (nloc x nloc, row-major: K[i * nloc + j] is row i, col j). */
void asm_add(asm_system *s, int t, const double *K);
/* Impose u[idx[k]] = val[k] by symmetric elimination: b -= A(:, d) val, zero row and column d,
 * A(d, d) = 1, b[d] = val.  Entries stay in the pattern (set to zero). */
int asm_dirichlet(asm_system *s, int nd, const int *idx, const double *val, double *b);
/* asm_dirichlet in two halves, for a matrix assembled before its right-hand side: the matrix
 * half clears the rows and columns and records in L the products A(i, d) val_d it would subtract
 * from b; the right-hand side half subtracts them in the same order and sets b[d] = val_d, so
 * the two give bitwise the b of asm_dirichlet. */
typedef struct {
  int n, cap;   /* recorded products */
  int *row;
  double *prod;
  int nd;       /* fixed unknowns and their values */
  int *idx;
  double *val;
} asm_lift;
int asm_dirichlet_matrix(asm_system *s, int nd, const int *idx, const double *val, asm_lift *L);
void asm_dirichlet_rhs(const asm_lift *L, double *b);
void asm_lift_free(asm_lift *L);
/* Replace equation row[k] by u[col[k]] = val[k]: zero the row, A(row, col) = 1, b[row] = val.
 * The unknown col[k] keeps its own row (e.g. a Dirichlet value for phi that takes the place of the
 * mu equation, so the phi equation stays).  (row, col) must be in the pattern; repeats are fine. */
int asm_constrain_rows(asm_system *s, int nd, const int *row, const int *col, const double *val, double *b);

/* asm_lu: an assembled system with its UMFPACK solver, right-hand side b and solution x: what
 * every linear step owns (symmetric: prefer UMFPACK's symmetric strategy, lin.h). */
typedef struct krylov krylov;

/* The last solve of a linear step: Krylov iterations (0: direct), whether it factorised, and the
 * seconds of the factorisation and of the rest (Krylov or direct solve). */
typedef struct {
  int its, factored;
  double t_factor, t_solve;
} asm_solve_info;

/* Factor reuse of a linear step (scene numerics.solver = reuse): max_its 0 means a new
 * factorisation at every solve. */
typedef struct {
  int max_its;
  double tol;
} asm_reuse;

typedef struct {
  asm_system *sys;
  lin_lu *lu;
  double *b, *x;
  /* factor reuse (asm_lu_set_reuse): the last factors precondition FGMRES on the new matrix */
  krylov *K;
  reuse_acct R; /* its account (linalg/reuse.h) */
  int fresh;    /* asm_lu_factor factorised the current matrix: the next solve uses it */
  double t_fresh;
  asm_solve_info last;
} asm_lu;

int asm_lu_create(const mesh *m, int nfield, const fe_order *order, lin_ordering ord, int symmetric, asm_lu **out);
void asm_lu_destroy(asm_lu **s);
/* x = A \ b, checked finite; `what` names the system in messages.  Without reuse: a numeric
 * factorisation (symbolic analysis reused) and a direct solve.  With reuse (max_its > 0) and
 * factors from an earlier solve: FGMRES from the previous x, preconditioned by those factors, to
 * ||b - A x|| <= tol ||b||, within the budget of the account; a new factorisation and a direct
 * solve when that fails.  The account (linalg/reuse.h) decides, from UMFPACK's flop count and
 * the entries of L and U, when to factorise anew, the same on every machine and load. */
int asm_lu_solve(asm_lu *s, const char *what);
/* Factorise the current matrix now (symbolic analysis reused), so that the next asm_lu_solve
 * only solves: a factorisation that can run before the right-hand side is known. */
int asm_lu_factor(asm_lu *s);
void asm_lu_set_reuse(asm_lu *s, const asm_reuse *r);

#endif
