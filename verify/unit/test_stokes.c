/* stokes: smoke tests.  Poiseuille flow in a straight channel of radius R driven by the end
 * pressures (both ends PARALLEL), eta = 1:
 *     u_z = G (R^2 - rho^2) / 4,  u_rho = 0,  p = p_l - G (z - z0),  G = (p_l - p_r) / L,
 * lies in Taylor-Hood P2/P1, so the discrete solution equals it at the nodes to round-off. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stokes.h"
#include "unit.h"

typedef struct {
  mesh *m;
  stokes *S;
  stokes_params P;
  int n2;
  double *uz, *ur, *p;
} flow;

static void flow_setup_mesh(flow *F, mesh *m, double pl, double pr)
{
  F->m = m;
  ck_assert_int_eq(stokes_create(F->m, LIN_ORDER_DEFAULT, &F->S), PF_OK);
  stokes_params_default(&F->P);
  F->P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_PARALLEL, pl, NULL, NULL};
  F->P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, pr, NULL, NULL};
  F->n2 = fe_ndof(F->m, FE_P2);
  F->uz = calloc((size_t)F->n2, sizeof(double)); /* zero: the block solver's first guess */
  F->ur = calloc((size_t)F->n2, sizeof(double));
  F->p = calloc((size_t)F->m->nv, sizeof(double));
  ck_assert(F->uz && F->ur && F->p);
}

static void flow_setup(flow *F, double z0, double z1, double R, double pl, double pr)
{
  flow_setup_mesh(F, unit_channel(z0, z1, R, 0, 4, 2), pl, pr);
}

static void flow_solve(flow *F)
{
  int st = stokes_assemble(F->S, &F->P, NULL);
  ck_assert_msg(st == PF_OK, "stokes_assemble: %s", pf_error_message());
  st = stokes_solve(F->S, F->uz, F->ur, F->p);
  ck_assert_msg(st == PF_OK, "stokes_solve: %s", pf_error_message());
}

static void flow_teardown(flow *F)
{
  stokes_destroy(&F->S);
  ck_assert_ptr_null(F->S);
  mesh_destroy(&F->m);
  free(F->uz), free(F->ur), free(F->p);
}

START_TEST(test_stokes_sizes)
{
  flow F;
  flow_setup(&F, 0, 1, 1, 1, 0);
  ck_assert_int_eq(stokes_ndof(F.S), 2 * F.n2 + F.m->nv);
  ck_assert_int_eq(stokes_system(F.S)->n, stokes_ndof(F.S));
  ck_assert_ptr_nonnull(stokes_rhs(F.S));
  flow_teardown(&F);
}
END_TEST

START_TEST(test_stokes_poiseuille)
{
  const double z0 = -1, z1 = 1.5, R = 0.7, pl = 1, pr = 0, G = (pl - pr) / (z1 - z0), umax = G * R * R / 4;
  flow F;
  flow_setup(&F, z0, z1, R, pl, pr);
  flow_solve(&F);
  for (int i = 0; i < F.n2; i++) {
    double x[2];
    fe_dof_coord(F.m, FE_P2, i, x);
    double ue = G / 4 * (R * R - x[1] * x[1]);
    ck_assert_msg(fabs(F.uz[i] - ue) < 1e-10 * umax, "u_z at (%g, %g) = %.15g, exact %.15g", x[0], x[1], F.uz[i], ue);
    ck_assert_msg(fabs(F.ur[i]) < 1e-10 * umax, "u_rho at (%g, %g) = %g", x[0], x[1], F.ur[i]);
  }
  for (int v = 0; v < F.m->nv; v++) {
    double pe = pl - G * (F.m->x[2 * v] - z0);
    ck_assert_msg(fabs(F.p[v] - pe) < 1e-10, "p at vertex %d (z = %g) = %.15g, exact %.15g", v, F.m->x[2 * v], F.p[v],
                  pe);
  }
  double div, grad;
  stokes_div_norm(F.m, F.uz, F.ur, &div, &grad);
  ck_assert_msg(grad > 0 && div < 1e-10 * grad, "||div u|| = %g, ||grad u|| = %g", div, grad);
  flow_teardown(&F);
}
END_TEST

/* A second assemble + solve on the same mesh reuses the symbolic factorisation (no symbolic
 * time in the last solve) and reproduces the first result bit for bit. */
START_TEST(test_stokes_reuse)
{
  flow F;
  flow_setup(&F, 0, 2, 1, 1, 0);
  flow_solve(&F);
  ck_assert_msg(stokes_timings(F.S)->symbolic > 0, "first solve: symbolic time %g", stokes_timings(F.S)->symbolic);
  double *uz = malloc(sizeof(double) * F.n2), *ur = malloc(sizeof(double) * F.n2), *p = malloc(sizeof(double) * F.m->nv);
  ck_assert(uz && ur && p);
  memcpy(uz, F.uz, sizeof(double) * F.n2);
  memcpy(ur, F.ur, sizeof(double) * F.n2);
  memcpy(p, F.p, sizeof(double) * F.m->nv);
  flow_solve(&F);
  ck_assert_msg(stokes_timings(F.S)->symbolic == 0, "second solve redid the analysis (%g s)",
                stokes_timings(F.S)->symbolic);
  ck_assert(memcmp(uz, F.uz, sizeof(double) * F.n2) == 0);
  ck_assert(memcmp(ur, F.ur, sizeof(double) * F.n2) == 0);
  ck_assert(memcmp(p, F.p, sizeof(double) * F.m->nv) == 0);
  /* a new pressure drop on the same factorisation pattern scales the flow */
  F.P.bc[MESH_LEFT].value = 3;
  flow_solve(&F);
  ck_assert_msg(stokes_timings(F.S)->symbolic == 0, "new values redid the analysis");
  for (int i = 0; i < F.n2; i++) ck_assert(fabs(F.uz[i] - 3 * uz[i]) < 1e-12);
  free(uz), free(ur), free(p);
  flow_teardown(&F);
}
END_TEST

/* The viscous block is the axisymmetric energy a(u, u) = int 2 eta D(u):D(u) rho, hoop entry
 * included.  On [0, L] x [0, R] with eta = 1: u = (z, 0): D:D = 1, a = L R^2;  u = (rho, 0):
 * D:D = 1/2, a = L R^2 / 2;  u = (0, rho): D:D = 1 + 1 (hoop u_rho / rho = 1), a = 2 L R^2;
 * u = (rho, z rho) (the u_z-u_rho coupling blocks): D_rhorho = z, D_zrho = (1 + rho) / 2, hoop z,
 * 2 D:D = 4 z^2 + (1 + rho)^2, a = 2/3 L^3 R^2 + L (R^2 / 2 + 2 R^3 / 3 + R^4 / 4).
 * All boundaries NONE: no velocity dof is eliminated (only the pinned pressure), p = 0 here. */
static double u_of_z(const double *x, void *ctx) { (void)ctx; return x[0]; }
static double u_of_rho(const double *x, void *ctx) { (void)ctx; return x[1]; }
static double u_of_zrho(const double *x, void *ctx) { (void)ctx; return x[0] * x[1]; }

START_TEST(test_stokes_energy)
{
  const double L = 1.5, R = 0.8;
  flow F;
  flow_setup(&F, 0, L, R, 0, 0);
  for (int l = 0; l < MESH_NLABEL; l++) F.P.bc[l].type = STOKES_BC_NONE;
  ck_assert_int_eq(stokes_assemble(F.S, &F.P, NULL), PF_OK);
  int n = stokes_ndof(F.S);
  double *x = calloc((size_t)n, sizeof(double)), *y = malloc(sizeof(double) * n);
  ck_assert(x && y);
  const struct { double (*fz)(const double *, void *), (*fr)(const double *, void *); double a; } cases[4] = {
      {u_of_z, NULL, L * R * R}, {u_of_rho, NULL, L * R * R / 2}, {NULL, u_of_rho, 2 * L * R * R},
      {u_of_rho, u_of_zrho, 2.0 / 3 * L * L * L * R * R + L * (R * R / 2 + 2 * R * R * R / 3 + R * R * R * R / 4)}};
  for (int k = 0; k < 4; k++) {
    memset(x, 0, sizeof(double) * n);
    if (cases[k].fz) fe_interpolate(F.m, FE_P2, cases[k].fz, NULL, x);
    if (cases[k].fr) fe_interpolate(F.m, FE_P2, cases[k].fr, NULL, x + F.n2);
    sp_matvec(stokes_system(F.S)->A, x, y);
    double a = 0;
    for (int i = 0; i < 2 * F.n2; i++) a += x[i] * y[i];
    ck_assert_msg(unit_relerr(a, cases[k].a) < 1e-12, "case %d: a(u, u) = %.15g, expected %.15g", k, a, cases[k].a);
  }
  free(x), free(y);
  flow_teardown(&F);
}
END_TEST

/* stokes_solver = block (saddle.h) against the LU on the systems it is for: a diffuse droplet
 * (surface viscosity nu = 1 in its band, viscosity ratio 4, wall friction) driven by the end
 * pressures, open ends (no pressure pinned) and closed ends (the pinned pressure of vertex 0).
 * The block solve meets its true relative residual tol = 1e-10 (checked with open ends) and its velocity agrees with the LU's to 1e-6
 * of max |u| (measured: 2e-7 with closed ends, whose pressure-balanced force leaves |u| small
 * against ||b||); a second solve on a moved droplet reuses the first factor (no
 * factorisation, some iterations) and agrees as well; a tolerance no Krylov method reaches
 * (1e-30) falls back to a fresh factor and then to UMFPACK, whose result is the LU's to round-off. */
static double drop_x0;
static double drop_phi(const double *x, void *ctx)
{
  (void)ctx;
  double r = hypot(x[0] - drop_x0, x[1]);
  return 0.5 * (1 + tanh((0.45 - r) / (sqrt(2.0) * 0.05)));
}
static void drop_force(const fe_elem *E, int q, double *f, void *ctx)
{
  (void)ctx; /* a smooth body force that is not a gradient */
  f[0] = sin(2 * E->x[q][1]) + 0.3 * E->x[q][0];
  f[1] = E->x[q][0] * E->x[q][1];
}

static double max_abs_diff(int n, const double *a, const double *b, double *amax)
{
  double d = 0;
  *amax = 0;
  for (int i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i])), *amax = fmax(*amax, fabs(b[i]));
  return d;
}

START_TEST(test_stokes_block)
{
  for (int closed = 0; closed <= 1; closed++) {
    flow F, B;
    flow_setup_mesh(&F, unit_channel(-1, 1, 1, 0, 24, 12), 1, 0);
    flow_setup_mesh(&B, unit_channel(-1, 1, 1, 0, 24, 12), 1, 0);
    double *phi = malloc(sizeof(double) * F.n2);
    ck_assert(phi);
    drop_x0 = 0;
    fe_interpolate(F.m, FE_P2, drop_phi, NULL, phi);
    for (int k = 0; k < 2; k++) {
      stokes_params *P = k ? &B.P : &F.P;
      P->eta_in = 4;
      P->nu = 1;
      P->fric_left = P->fric_right = 50;
      P->force = drop_force;
      if (closed) P->bc[MESH_LEFT].type = P->bc[MESH_RIGHT].type = STOKES_BC_NOSLIP;
    }
    B.P.block.on = 1;
    B.P.block.tol = 1e-10;
    B.P.block.refactor_its = 1000;
    for (int pass = 0; pass < 3; pass++) {
      if (pass == 1) { /* the droplet moves by 0.02: the first factor preconditions the new system */
        drop_x0 = 0.02;
        fe_interpolate(F.m, FE_P2, drop_phi, NULL, phi);
      }
      if (pass == 2) B.P.block.tol = 1e-30;
      ck_assert_int_eq(stokes_assemble(F.S, &F.P, phi), PF_OK);
      ck_assert_int_eq(stokes_solve(F.S, F.uz, F.ur, F.p), PF_OK);
      ck_assert_int_eq(stokes_assemble(B.S, &B.P, phi), PF_OK);
      int st = stokes_solve(B.S, B.uz, B.ur, B.p);
      ck_assert_msg(st == PF_OK, "block solve: %s", pf_error_message());
      const asm_solve_info *li = stokes_last_solve(B.S);
      double umax, du = fmax(max_abs_diff(B.n2, B.uz, F.uz, &umax), max_abs_diff(B.n2, B.ur, F.ur, &umax));
      max_abs_diff(B.n2, B.uz, F.uz, &umax);
      double lim = pass == 2 ? 1e-12 : 1e-6;
      ck_assert_msg(du < lim * umax, "closed %d pass %d: max |u_block - u_lu| = %g of max |u| %g (its %d)", closed, pass,
                    du, umax, li->its);
      if (pass == 0) ck_assert_msg(li->factored == 1 && li->its > 0, "pass 0: factored %d its %d", li->factored, li->its);
      if (pass == 1) ck_assert_msg(li->factored == 0 && li->its > 0, "pass 1: factored %d its %d", li->factored, li->its);
      if (pass == 2) ck_assert_msg(li->factored >= 2, "pass 2: the fallback factorised %d times", li->factored);
      /* the residual of the block solution against the assembled system */
      if (pass < 2) {
        const sp_mat *K = stokes_system(B.S)->A;
        int n = K->n;
        double *x = malloc(sizeof(double) * n), *r = malloc(sizeof(double) * n), rn = 0, bn = 0;
        ck_assert(x && r);
        memcpy(x, B.uz, sizeof(double) * B.n2);
        memcpy(x + B.n2, B.ur, sizeof(double) * B.n2);
        memcpy(x + 2 * B.n2, B.p, sizeof(double) * B.m->nv);
        if (!closed) { /* closed: p is shifted to zero mean after the solve, which moves the eliminated
                          pressure of vertex 0 and so every residual row that column touched */
          sp_matvec(K, x, r);
          const double *b = stokes_rhs(B.S);
          for (int i = 0; i < n; i++) rn += (r[i] - b[i]) * (r[i] - b[i]), bn += b[i] * b[i];
          ck_assert_msg(sqrt(rn) <= 1e-10 * sqrt(bn) * (1 + 1e-6), "pass %d: residual %g of ||b|| %g", pass, sqrt(rn),
                        sqrt(bn));
        }
        free(x), free(r);
      }
    }
    free(phi);
    flow_teardown(&F);
    flow_teardown(&B);
  }
}
END_TEST

/* stokes_params.capstab (numerics.capillary_stab and marangoni_stab, both on) on the droplet of test_stokes_block: the term
 * it adds to the operator is symmetric, positive semidefinite (x' (K1 - K0) x >= 0 for a few
 * fields x) and zero on a rigid translation u = e_z (grad u = 0: it penalises only the surface
 * gradient of the velocity); in the increment form, with u_old the solution without it, the
 * solution is unchanged (the term acts on u - u_old only), to 1e-9 of max |u|. */
static double pseudo(int i) { return sin(12.9898 * i + 78.233) * 43758.5453 - floor(sin(12.9898 * i + 78.233) * 43758.5453) - 0.5; }

START_TEST(test_stokes_capstab)
{
  flow F0, F1;
  flow_setup_mesh(&F0, unit_channel(-1, 1, 1, 0, 24, 12), 1, 0);
  flow_setup_mesh(&F1, unit_channel(-1, 1, 1, 0, 24, 12), 1, 0);
  double *phi = malloc(sizeof(double) * F0.n2), *c = malloc(sizeof(double) * F0.n2);
  ck_assert(phi && c);
  drop_x0 = 0;
  fe_interpolate(F0.m, FE_P2, drop_phi, NULL, phi);
  for (int i = 0; i < F0.n2; i++) c[i] = 1 + 0.5 * pseudo(i);
  for (int l = 0; l < MESH_NLABEL; l++) F0.P.bc[l].type = F1.P.bc[l].type = STOKES_BC_NONE;
  F1.P.capstab.coef = 0.5;
  F1.P.capstab.mcoef = 0.3;
  F1.P.capstab.c = c;
  ck_assert_int_eq(stokes_assemble(F0.S, &F0.P, phi), PF_OK);
  ck_assert_int_eq(stokes_assemble(F1.S, &F1.P, phi), PF_OK);
  const sp_mat *K0 = stokes_system(F0.S)->A, *K1 = stokes_system(F1.S)->A;
  int n = K0->n;
  double *x = calloc((size_t)n, sizeof(double)), *y0 = malloc(sizeof(double) * n), *y1 = malloc(sizeof(double) * n);
  ck_assert(x && y0 && y1);
  /* rigid translation: no contribution */
  for (int i = 0; i < F0.n2; i++) x[i] = 1;
  sp_matvec(K0, x, y0);
  sp_matvec(K1, x, y1);
  double big = 0, d = 0;
  for (int i = 0; i < n; i++) big = fmax(big, fabs(y1[i] - y0[i]));
  for (int k = 0; k < K1->nnz; k++) d = fmax(d, fabs(K1->Ax[k]));
  ck_assert_msg(big < 1e-12 * d, "translation: max |(K1 - K0) e_z| = %g (matrix scale %g)", big, d);
  /* positive semidefinite and symmetric, on a few pseudo-random velocity fields */
  for (int k = 0; k < 4; k++) {
    double *z = malloc(sizeof(double) * n);
    ck_assert(z);
    for (int i = 0; i < n; i++) x[i] = i < 2 * F0.n2 ? pseudo(i + 1000 * k) : 0, z[i] = i < 2 * F0.n2 ? pseudo(i + 7 + 1000 * k) : 0;
    sp_matvec(K0, x, y0);
    sp_matvec(K1, x, y1);
    double q = 0, qa = 0, xz = 0, zx = 0;
    for (int i = 0; i < n; i++) q += x[i] * (y1[i] - y0[i]), qa += fabs(x[i] * y1[i]), xz += z[i] * (y1[i] - y0[i]);
    sp_matvec(K0, z, y0);
    sp_matvec(K1, z, y1);
    for (int i = 0; i < n; i++) zx += x[i] * (y1[i] - y0[i]);
    ck_assert_msg(q > 0, "field %d: x'(K1 - K0)x = %g", k, q);
    ck_assert_msg(fabs(xz - zx) <= 1e-12 * qa, "field %d: z'(K1 - K0)x = %.15g, x'(K1 - K0)z = %.15g", k, xz, zx);
    free(z);
  }
  free(x), free(y0), free(y1);
  flow_teardown(&F0);
  flow_teardown(&F1);
  /* the increment form leaves the solution alone when u_old is it */
  flow_setup_mesh(&F0, unit_channel(-1, 1, 1, 0, 24, 12), 1, 0);
  flow_setup_mesh(&F1, unit_channel(-1, 1, 1, 0, 24, 12), 1, 0);
  F0.P.force = F1.P.force = drop_force;
  F0.P.nu = F1.P.nu = 1;
  ck_assert_int_eq(stokes_assemble(F0.S, &F0.P, phi), PF_OK);
  ck_assert_int_eq(stokes_solve(F0.S, F0.uz, F0.ur, F0.p), PF_OK);
  F1.P.capstab.coef = 0.5;
  F1.P.capstab.mcoef = 0.3;
  F1.P.capstab.c = c;
  F1.P.capstab.u_old_z = F0.uz;
  F1.P.capstab.u_old_rho = F0.ur;
  ck_assert_int_eq(stokes_assemble(F1.S, &F1.P, phi), PF_OK);
  ck_assert_int_eq(stokes_solve(F1.S, F1.uz, F1.ur, F1.p), PF_OK);
  double umax, du = fmax(max_abs_diff(F1.n2, F1.uz, F0.uz, &umax), max_abs_diff(F1.n2, F1.ur, F0.ur, &umax));
  max_abs_diff(F1.n2, F1.uz, F0.uz, &umax);
  ck_assert_msg(umax > 0 && du < 1e-9 * umax, "increment form: max |u1 - u0| = %g of max |u| %g", du, umax);
  /* and the full form (no u_old) does change it */
  F1.P.capstab.u_old_z = F1.P.capstab.u_old_rho = NULL;
  ck_assert_int_eq(stokes_assemble(F1.S, &F1.P, phi), PF_OK);
  ck_assert_int_eq(stokes_solve(F1.S, F1.uz, F1.ur, F1.p), PF_OK);
  du = max_abs_diff(F1.n2, F1.uz, F0.uz, &umax);
  ck_assert_msg(du > 1e-4 * umax, "full form: max |u1 - u0| = %g of max |u| %g: the term did nothing", du, umax);
  free(phi), free(c);
  flow_teardown(&F0);
  flow_teardown(&F1);
}
END_TEST

Suite *suite_stokes(void)
{
  Suite *s = suite_create("stokes");
  TCase *tc = tcase_create("smoke");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_stokes_sizes);
  tcase_add_test(tc, test_stokes_poiseuille);
  tcase_add_test(tc, test_stokes_reuse);
  tcase_add_test(tc, test_stokes_energy);
  tcase_add_test(tc, test_stokes_block);
  tcase_add_test(tc, test_stokes_capstab);
  suite_add_tcase(s, tc);
  return s;
}
