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
  int max_its;  /* 0: factor at every solve */
  double tol;   /* relative residual of the Krylov solve */
  krylov *K;
  int misses;   /* consecutive reuse attempts that needed a new factorisation */
  /* the cost model of the reuse, in units of one solve with the factors (asm_lu_solve) */
  double f_units; /* the last factorisation and its solve */
  double spent;   /* units spent since the last factorisation, its own included */
  int nsince;     /* solves since the last factorisation, its own included */
  int refactor;   /* the last Krylov solve cost more than the average since: factorise next */
  int its_prev;   /* iterations of the last Krylov solve since the last factorisation (0: none) */
  int grow;       /* expected growth of the iterations from one solve to the next (at least 1) */
  int fresh;    /* asm_lu_factor factorised the current matrix: the next solve uses it */
  double t_fresh;
  asm_solve_info last;
} asm_lu;

int asm_lu_create(const mesh *m, int nfield, const fe_order *order, lin_ordering ord, int symmetric, asm_lu **out);
void asm_lu_destroy(asm_lu **s);
/* x = A \ b, checked finite; `what` names the system in messages.  Without reuse: a numeric
 * factorisation (symbolic analysis reused) and a direct solve.  With reuse (max_its > 0) and
 * factors from an earlier solve: FGMRES from the previous x, preconditioned by those factors, to
 * ||b - A x|| <= tol ||b||, within a budget of iterations; a new factorisation and a direct solve
 * when that fails.  The budget and the choice to factorise follow a cost model counted in
 * operations, not seconds, so that a run's decisions (hence its results) do not depend on the
 * machine or its load: a factorisation costs ASM_FACTOR_EFFICIENCY times UMFPACK's flop count
 * over the flops of a solve with the factors (2 per entry of L and U), the j-th FGMRES iteration
 * one such solve, a product with A and the Gram-Schmidt step against j vectors.  The budget is
 * the iterations that cost no more than a new factorisation and its solve (at most max_its).
 * After a successful Krylov solve whose cost exceeds the mean cost per solve since the last
 * factorisation (that factorisation included), the next solve factorises: the mean is then at
 * its lowest, as the iterations grow while the factors age.  It factorises too when the next
 * solve is expected to exceed the budget: its iterations predicted as the last solve's plus their
 * growth per solve (the last observed increase between two Krylov solves on the same factors; after
 * a failure at least what that failure showed; 1 at the start), since a failed attempt costs its
 * whole budget on top of the factorisation.  After two failures in a row the
 * system stops trying (its matrix moves too fast for the factors of the step before) and
 * factorises at every solve, until it is rebuilt (a remesh). */
int asm_lu_solve(asm_lu *s, const char *what);
/* Seconds per flop of UMFPACK's numeric factorisation against its solves (the solves are memory
 * bound, the factorisation runs dense kernels on small fronts): 0.23, 0.38 and 0.48 for the
 * Stokes, Cahn-Hilliard and concentration systems at 67,000 to 76,000 unknowns (Fig. 3 scene,
 * h_int 0.0111, notes/2026-12-25-performance-11.md); the smallest, so that the model does not
 * overrate a factorisation. */
#define ASM_FACTOR_EFFICIENCY 0.25
/* The reuse budget of s: FGMRES iterations that cost no more than a new factorisation and its
 * solve, at most max_its, at least 1 (0 without factors). */
int asm_lu_budget(const asm_lu *s);
/* The failure prediction of the reuse (asm_lu_solve), a function of the iteration counts alone:
 * after a Krylov solve of its iterations (its < 0: a failure within budget) on factors whose
 * previous Krylov solve took its_prev (0: none since the factorisation), update *grow (the
 * expected increase of the iterations per solve, at least 1: the last observed increase, and
 * after a failure at least budget + 1 - its_prev) and return 1 if the next solve is expected to
 * exceed the budget, so that it factorises instead of trying. */
int asm_reuse_predict(int its, int its_prev, int budget, int *grow);
/* Factorise the current matrix now (symbolic analysis reused), so that the next asm_lu_solve
 * only solves: a factorisation that can run before the right-hand side is known. */
int asm_lu_factor(asm_lu *s);
void asm_lu_set_reuse(asm_lu *s, const asm_reuse *r);

#endif
