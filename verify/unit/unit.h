/* unit: Check unit tests of the solver core, one suite per module (test_<module>.c), and the
 * small helpers they share (unit_util.c).  Tests are tiny, deterministic (fixed-seed LCG) and
 * silent unless something fails. */
#ifndef PF_UNIT_H
#define PF_UNIT_H

#include <check.h>

#include "mesh.h"
#include "pf_util.h"
#include "sim.h"
#include "sp.h"

Suite *suite_util(void);
Suite *suite_quad(void);
Suite *suite_fe(void);
Suite *suite_mesh(void);
Suite *suite_sp(void);
Suite *suite_asm(void);
Suite *suite_lin(void);
Suite *suite_stokes(void);
Suite *suite_alloc(void);
Suite *suite_io(void);
Suite *suite_scene(void);
Suite *suite_adapt(void);
Suite *suite_sim(void);
Suite *suite_ch(void);
Suite *suite_docs(void);
Suite *suite_krylov(void);
Suite *suite_guard(void);
Suite *suite_cells(void);

/* Pseudo-random number in [-1, 1) from a 64-bit LCG (Knuth's MMIX constants). */
double unit_rand(unsigned long long *state);
/* x = A \ b for a dense row-major n x n matrix (GSL's LU with partial pivoting); x replaces b,
 * A is not changed.  Returns 0, or -1 when a pivot is below 1e-13 max |A_ij| (b then unchanged). */
int unit_dense_solve(int n, const double *A, double *b);
/* y = A x for a dense row-major n x n matrix (gsl_blas_dgemv). */
void unit_dense_matvec(int n, const double *A, const double *x, double *y);
/* CSC copy of the nonzeros of the dense row-major matrix D (NULL when allocation fails). */
sp_mat *unit_csc_from_dense(int n, const double *D);
/* max_i |a_i - b_i| */
double unit_maxdiff(int n, const double *a, const double *b);
/* |a - b| / |b|, or |a - b| when b = 0. */
double unit_relerr(double a, double b);
/* Channel mesh z in [z0, z1], radius R, slant in degrees; fails the test if it cannot be built. */
mesh *unit_channel(double z0, double z1, double R, double slant_deg, int nz, int nr);
/* Move every vertex not on a boundary edge by up to frac * (hz, hr), deterministically. */
void unit_perturb_interior(mesh *m, double hz, double hr, double frac);

/* A coarse sim (eps 0.08, h_int 0.04, uniform c) with count cells in a channel of this length. */
sim *unit_sim(int count, double length);
/* phi = 1 at the P2 nodes where inside(z, rho), 0 elsewhere (hand-made shapes and topologies). */
void unit_paint(sim *S, int (*inside)(double z, double r));

/* Check timeout per test case (seconds): generous for sanitizer builds. */
#define UNIT_TIMEOUT 60.0

#endif
