/* cahn_hilliard: the wall conditions for phi (CH_WALL_*) and asm_constrain_rows, which the
 * variational Dirichlet condition is built on.
 *
 * With the planar div(M grad mu) and no advection or volume correction, summing the phi rows
 * (test function 1) gives int phi^n dA = int phi^{n-1} dA exactly, as long as every phi row is
 * kept.  CH_WALL_DIRICHLET and CH_WALL_NATURAL keep them (the Dirichlet value takes the place of
 * the wall nodes' mu rows), so the planar mass is conserved to round-off.  CH_WALL_OVERDETERMINED
 * replaces the wall nodes' phi rows, so mass can cross the wall; the test shows that it does for
 * a cell 2.5 eps from the wall, which is what makes the variational condition different. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "asm.h"
#include "cahn_hilliard.h"
#include "fe.h"
#include "unit.h"

typedef struct {
  double zc, a, eps;
} cell_ctx;

/* A spherical cell of radius a centred on the axis at zc: tanh profile in the distance. */
static double cell_phi(const double *x, void *ctx)
{
  const cell_ctx *c = ctx;
  double r = c->a - hypot(x[0] - c->zc, x[1]);
  return 0.5 * (1 + tanh(r / (sqrt(2.0) * c->eps)));
}

static double planar_mass(const mesh *m, const double *phi)
{
  const fe_quad *q = fe_quad_degree(4);
  fe_elem E;
  int d[6];
  double s = 0, pl[6];
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]];
    for (int k = 0; k < E.nq; k++) s += E.wp[k] * fe_eval(&E, FE_P2, pl, k);
  }
  return s;
}

/* Runs nstep steps with the given wall condition; returns the relative drift of the planar mass
 * and the largest |phi| on wall nodes at the end. */
static void run_wall(int wall, int nstep, double *drift, double *wallmax)
{
  mesh *m = unit_channel(-1, 1, 1, 0, 24, 12);
  int n2 = fe_ndof(m, FE_P2);
  double *po = malloc(sizeof(double) * n2), *phi = malloc(sizeof(double) * n2), *mu = malloc(sizeof(double) * n2);
  char *onwall = calloc((size_t)n2, 1);
  ck_assert(po && phi && mu && onwall);
  for (int e = 0; e < m->ne; e++)
    if (m->elabel[e] == MESH_WALL) onwall[m->ev[2 * e]] = onwall[m->ev[2 * e + 1]] = onwall[m->nv + e] = 1;
  cell_ctx c = {0, 0.8, 0.08};
  fe_interpolate(m, FE_P2, cell_phi, &c, po);
  for (int i = 0; i < n2; i++)
    if (onwall[i]) po[i] = 0; /* a state that satisfies phi = 0 on the wall */
  double m0 = planar_mass(m, po);
  ch_params P;
  ch_params_default(&P);
  P.M = 1e-2;
  P.eps = c.eps;
  P.beta = 0;
  P.dt = 0.01;
  P.planar_mu = 1;
  P.wall = wall;
  P.wall_value = 0;
  ch *S = NULL;
  ck_assert_int_eq(ch_create(m, LIN_ORDER_DEFAULT, &S), PF_OK);
  for (int k = 0; k < nstep; k++) {
    ck_assert_int_eq(ch_step(S, &P, po, NULL, NULL, NULL, phi, mu), PF_OK);
    memcpy(po, phi, sizeof(double) * n2);
  }
  *drift = fabs(planar_mass(m, phi) - m0) / m0;
  *wallmax = 0;
  for (int i = 0; i < n2; i++)
    if (onwall[i]) *wallmax = fmax(*wallmax, fabs(phi[i]));
  ch_destroy(&S);
  free(po), free(phi), free(mu), free(onwall);
  mesh_destroy(&m);
}

START_TEST(test_ch_wall_dirichlet_conserves)
{
  double drift, wallmax;
  run_wall(CH_WALL_DIRICHLET, 20, &drift, &wallmax);
  ck_assert_msg(drift < 1e-12, "dirichlet: planar mass drift %.3e over 20 steps", drift);
  ck_assert_msg(wallmax < 1e-14, "dirichlet: |phi| = %.3e on the wall", wallmax);
}
END_TEST

START_TEST(test_ch_wall_natural_conserves)
{
  double drift, wallmax;
  run_wall(CH_WALL_NATURAL, 20, &drift, &wallmax);
  ck_assert_msg(drift < 1e-12, "natural: planar mass drift %.3e over 20 steps", drift);
  ck_assert_msg(wallmax > 0, "natural: phi is free on the wall but stayed 0");
}
END_TEST

START_TEST(test_ch_wall_overdetermined_leaks)
{
  double drift, wallmax;
  run_wall(CH_WALL_OVERDETERMINED, 20, &drift, &wallmax);
  ck_assert_msg(wallmax == 0, "overdetermined: |phi| = %.3e on the wall", wallmax);
  ck_assert_msg(drift > 1e-9, "overdetermined: planar mass drift %.3e; the wall rows should let mass through", drift);
}
END_TEST

/* asm_constrain_rows on a small dense-checked system: the rows are replaced by unit rows in
 * the named columns, every other row is untouched, and the solve honours the values. */
START_TEST(test_asm_constrain_rows)
{
  mesh *m = unit_channel(0, 1, 0.5, 0, 3, 2);
  fe_order ord[2] = {FE_P2, FE_P2};
  asm_system *s = NULL;
  ck_assert_int_eq(asm_create(m, 2, ord, NULL, &s), PF_OK);
  int n = s->n, nl = 12;
  unsigned long long seed = 5;
  double K[144];
  asm_zero(s);
  for (int t = 0; t < m->nt; t++) {
    for (int i = 0; i < nl; i++)
      for (int j = 0; j < nl; j++) K[i * nl + j] = (i == j ? 30.0 : 0.0) + unit_rand(&seed);
    asm_add(s, t, K);
  }
  double *D0 = malloc(sizeof(double) * (size_t)(n * n)), *D1 = malloc(sizeof(double) * (size_t)(n * n)),
         *b = malloc(sizeof(double) * n), *b0 = malloc(sizeof(double) * n);
  ck_assert(D0 && D1 && b && b0);
  sp_to_dense(s->A, D0);
  for (int i = 0; i < n; i++) b0[i] = b[i] = unit_rand(&seed);
  int n2 = n / 2, row[3] = {n2 + 0, n2 + 3, n2 + 3}, col[3] = {0, 3, 3};
  double val[3] = {0.25, -0.5, -0.5};
  ck_assert_int_eq(asm_constrain_rows(s, 3, row, col, val, b), PF_OK);
  sp_to_dense(s->A, D1);
  for (int i = 0; i < n; i++) {
    int k = i == row[0] ? 0 : i == row[1] ? 1 : -1;
    for (int j = 0; j < n; j++) {
      double want = k >= 0 ? (j == col[k] ? 1.0 : 0.0) : D0[i * n + j];
      ck_assert_msg(D1[i * n + j] == want, "A(%d, %d) = %g, want %g", i, j, D1[i * n + j], want);
    }
    ck_assert(b[i] == (k >= 0 ? val[k] : b0[i]));
  }
  ck_assert_int_eq(unit_dense_solve(n, D1, b), 0);
  ck_assert(fabs(b[0] - 0.25) < 1e-13 && fabs(b[3] + 0.5) < 1e-13);
  /* a row tied to two different unknowns, and an index outside the system, are refused */
  int r2[2] = {n2 + 1, n2 + 1}, c2[2] = {1, 2}, bad = n;
  pf_error_clear();
  ck_assert_int_eq(asm_constrain_rows(s, 2, r2, c2, val, b), PF_ERR_ARG);
  ck_assert_int_eq(asm_constrain_rows(s, 1, &bad, c2, val, b), PF_ERR_ARG);
  free(D0), free(D1), free(b), free(b0);
  asm_destroy(&s);
  mesh_destroy(&m);
}
END_TEST

Suite *suite_ch(void)
{
  Suite *s = suite_create("ch");
  TCase *tc = tcase_create("wall");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_ch_wall_dirichlet_conserves);
  tcase_add_test(tc, test_ch_wall_natural_conserves);
  tcase_add_test(tc, test_ch_wall_overdetermined_leaks);
  tcase_add_test(tc, test_asm_constrain_rows);
  suite_add_tcase(s, tc);
  return s;
}
