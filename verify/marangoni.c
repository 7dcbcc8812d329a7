/* Marangoni flow of a fixed sphere: the diffuse Stokes problem against the sharp-interface
 * solution (derivation: docs/marangoni_exact.md).
 *
 * Sphere r < a (a = 0.5) with c = c0 + b P_m(cos theta) (c0 = 1, b = 0.05, m = 1 or 2), eta = 1 on
 * both sides, Boussinesq-Scriven surface viscosity (dilatational 1, shear nu), surface force
 * Pe (sigma H n + grad_Gamma sigma), sigma(c) = 2 c^2 / (c^2 + 1), Pe = 1.  Expand
 * sigma(c(x)) = sum_l s_l P_l(x) (64-point Gauss-Legendre, l <= LMAX = 20: s_l falls like b^l) and
 * write the flow of mode l >= 1 with its surface values u_r = Q P_l, u_theta = W dP_l/dtheta at
 * r = a (L = l (l + 1), s = r / a, t = a / r):
 *   inside   u_r = [al s^(l-1) + be s^(l+1)] P_l,  u_th = [(l+1) al s^(l-1) + (l+3) be s^(l+1)] / L dP_l,
 *            p = 2 (2l+3) be / (l a) s^l P_l,     al = ((l+3) Q - L W) / 2,  be = (L W - (l+1) Q) / 2,
 *   outside  u_r = [ga t^(l+2) + de t^l] P_l,      u_th = [-l ga t^(l+2) + (2-l) de t^l] / L dP_l,
 *            p = 2 (2l-1) de / ((l+1) a) t^(l+1) P_l,  ga = ((2-l) Q - L W) / 2,  de = (L W + l Q) / 2,
 * and (Q, W) from the normal and tangential stress balance (mode_qw, S = Pe s_l):
 *   [-(2l+1)(2L+3)/L - 4/a] Q + [3 (2l+1) + 2 L/a] W = 2 S,
 *   [3 (2l+1)/L + 2/a] Q + [-2 (2l+1) - (L + nu (L - 2))/a] W = -S
 * (the 1/a terms are the surface viscosity).  Mode 0 is the Laplace pressure jump 2 Pe s_0 / a (no
 * flow).  The drop translates with
 *   U = Q_1 = -2 a Pe s_1 / (3 (5 a + 2))   (independent of nu; -2 Pe s_1 / 15 without surface viscosity).
 * check_exact verifies these formulas by finite differences (div u, Stokes residual, continuity and
 * the stress balance at r = a with the force computed from sigma(c(theta)) directly).  Then one
 * Stokes solve of the diffuse problem (sim.h, frozen interface) in the box z in [-2, 2],
 * rho in [0, 2] with the exact velocity on the box boundary (so the bounded and the unbounded
 * problem share the solution), eps = 0.08, 0.04, 0.02, 0.01 (quick: 0.08, 0.04), h_int = eps / 4.
 * Errors: relative L2 (rho weight) of u outside the band |r - a| > 3 eps and everywhere, and
 * u_cell = int phi u_z / V against U.  Series: mode 1 with nu = 1 and 0.5 (nu enters only through the
 * O(b^2) mode 2, so the two agree to 1e-6); mode 2 with nu = 1 and 0.5, where the shear viscosity
 * matters; mode 1 without surface viscosity (stokes_params.grad_cut = inf removes it; a check of
 * where the error comes from).  Asserted, over the last two eps: with surface viscosity order 0.8
 * to 1.5 outside the band (u_cell: 0.7 to 1.3), errors at eps = 0.01 below 5% (mode 1) and 15%
 * (mode 2), four times that in the quick run; without it order >= 1.3 and error < 5e-3.  Also: at
 * eps = 0.04, h_int = 0.005 gives the same error to 2% (the error is the eps error), and the
 * control b = 0 (uniform tension) has a flow below 1e-3 of the b = 0.05 flow (spurious currents).
 * Table reports/verify/marangoni.dat. */
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_legendre.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "pf_util.h"
#include "scene.h"
#include "params.h"
#include "sim.h"
#include "surface_force.h"
#include "vcommon.h"

#define LMAX 20

typedef struct {
  double a, Pe, nu, c0, b;
  int mode;  /* c = c0 + b P_mode(cos theta) on the surface */
  double ks; /* surface viscosity scale: 1 in the model, 0 for the check without it */
  double s[LMAX + 1], Q[LMAX + 1], W[LMAX + 1];
} exact;

static double sigma_on_surface(const exact *ex, double ct)
{
  return sforce_sigma(ex->c0 + ex->b * gsl_sf_legendre_Pl(ex->mode, ct));
}

/* P_l(x) and P_l'(x), l = 0..LMAX, by the three-term recurrences (no division by 1 - x^2). */
static void legendre(double x, double *P, double *dP)
{
  P[0] = 1, P[1] = x, dP[0] = 0, dP[1] = 1;
  for (int n = 1; n < LMAX; n++) {
    P[n + 1] = ((2 * n + 1) * x * P[n] - n * P[n - 1]) / (n + 1);
    dP[n + 1] = dP[n - 1] + (2 * n + 1) * P[n];
  }
}

/* Surface values (Q, W) of mode l for the force amplitude S = Pe s_l. */
static void mode_qw(int l, double a, double nu, double ks, double S, double *Q, double *W)
{
  double L = l * (l + 1.0), k = 2 * l + 1.0, g = ks / a;
  double m11 = -k * (2 * L + 3) / L - 4 * g, m12 = 3 * k + 2 * L * g;
  double m21 = 3 * k / L + 2 * g, m22 = -2 * k - (L + nu * (L - 2)) * g;
  double det = m11 * m22 - m12 * m21;
  *Q = (2 * S * m22 + S * m12) / det;
  *W = (-S * m11 - 2 * S * m21) / det;
}

static void exact_init(exact *ex, double a, double Pe, double nu, double ks, double c0, double b, int mode)
{
  *ex = (exact){a, Pe, nu, c0, b, mode, ks, {0}, {0}, {0}};
  gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(64);
  double P[LMAX + 1], dP[LMAX + 1];
  for (size_t i = 0; i < gl->n; i++) {
    double x, w;
    gsl_integration_glfixed_point(-1, 1, i, &x, &w, gl);
    legendre(x, P, dP);
    for (int l = 0; l <= LMAX; l++) ex->s[l] += 0.5 * (2 * l + 1) * w * sigma_on_surface(ex, x) * P[l];
  }
  gsl_integration_glfixed_table_free(gl);
  for (int l = 1; l <= LMAX; l++) mode_qw(l, a, nu, ks, Pe * ex->s[l], &ex->Q[l], &ex->W[l]);
}

static double exact_U(const exact *ex) { return ex->Q[1]; }

/* Velocity (z, rho) and pressure at x; side 0 = interior formulas, 1 = exterior, -1 = by r. */
static void exact_eval(const exact *ex, const double *x, int side, double *u, double *p)
{
  double a = ex->a, r = hypot(x[0], x[1]), ct = r > 0 ? x[0] / r : 1, st = r > 0 ? x[1] / r : 0;
  int in = side < 0 ? r < a : side == 0;
  double P[LMAX + 1], dP[LMAX + 1], ur = 0, ut = 0, pp = in ? 2 * ex->Pe * ex->s[0] / a : 0;
  legendre(ct, P, dP);
  for (int l = 1; l <= LMAX; l++) {
    double L = l * (l + 1.0), Q = ex->Q[l], W = ex->W[l], f, g, dth = -st * dP[l];
    if (in) {
      double s = r / a, al = 0.5 * ((l + 3) * Q - L * W), be = 0.5 * (L * W - (l + 1) * Q);
      double s0 = pow(s, l - 1), s2 = s0 * s * s;
      f = al * s0 + be * s2;
      g = ((l + 1) * al * s0 + (l + 3) * be * s2) / L;
      pp += 2 * (2 * l + 3) * be / (l * a) * s0 * s * P[l];
    } else {
      double t = a / r, ga = 0.5 * ((2 - l) * Q - L * W), de = 0.5 * (L * W + l * Q);
      double t0 = pow(t, l), t2 = t0 * t * t;
      f = ga * t2 + de * t0;
      g = (-l * ga * t2 + (2 - l) * de * t0) / L;
      pp += 2 * (2 * l - 1) * de / ((l + 1) * a) * t0 * t * P[l];
    }
    ur += f * P[l];
    ut += g * dth;
  }
  u[0] = ur * ct - ut * st;
  u[1] = ur * st + ut * ct;
  if (p) *p = pp;
}

static void exact_velocity(const double *x, double *u, void *ctx) { exact_eval(ctx, x, -1, u, NULL); }

/* ---- finite-difference checks of the exact solution ---- */

/* Velocity gradient G[i][j] = d u_i / d x_j (i, j: z, rho) of one branch, central differences. */
static void fd_grad(const exact *ex, const double *x, int side, double h, double G[2][2])
{
  for (int j = 0; j < 2; j++) {
    double xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]}, up[2], um[2];
    xp[j] += h, xm[j] -= h;
    exact_eval(ex, xp, side, up, NULL);
    exact_eval(ex, xm, side, um, NULL);
    for (int i = 0; i < 2; i++) G[i][j] = (up[i] - um[i]) / (2 * h);
  }
}

/* Residuals of div u = 0 and -Lap u + grad p = 0 (axisymmetric, hoop terms) at x. */
static void fd_stokes(const exact *ex, const double *x, double *div, double *mom)
{
  double h = 1e-3, u0[2], p0, G[2][2], lap[2] = {0, 0}, gp[2];
  int side = hypot(x[0], x[1]) < ex->a ? 0 : 1;
  exact_eval(ex, x, side, u0, &p0);
  fd_grad(ex, x, side, 1e-5, G);
  *div = G[0][0] + G[1][1] + u0[1] / x[1];
  fd_grad(ex, x, side, h, G);
  for (int j = 0; j < 2; j++) {
    double xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]}, up[2], um[2], pp, pm;
    xp[j] += h, xm[j] -= h;
    exact_eval(ex, xp, side, up, &pp);
    exact_eval(ex, xm, side, um, &pm);
    for (int i = 0; i < 2; i++) lap[i] += (up[i] - 2 * u0[i] + um[i]) / (h * h);
    gp[j] = (pp - pm) / (2 * h);
  }
  for (int i = 0; i < 2; i++) lap[i] += G[i][1] / x[1];
  lap[1] -= u0[1] / (x[1] * x[1]);
  *mom = hypot(-lap[0] + gp[0], -lap[1] + gp[1]);
}

/* Traction sigma e_r (components along e_r, e_theta) of one branch at r = a, angle th. */
static void fd_traction(const exact *ex, double th, int side, double *tr, double *tt)
{
  double n[2] = {cos(th), sin(th)}, x[2] = {ex->a * n[0], ex->a * n[1]}, u[2], p, G[2][2], t[2];
  exact_eval(ex, x, side, u, &p);
  fd_grad(ex, x, side, 1e-5, G);
  for (int i = 0; i < 2; i++) t[i] = -p * n[i] + (G[i][0] + G[0][i]) * n[0] + (G[i][1] + G[1][i]) * n[1];
  *tr = t[0] * n[0] + t[1] * n[1];
  *tt = -t[0] * n[1] + t[1] * n[0];
}

/* Spherical components (u_r, u_theta) on r = a. */
static void surface_u(const exact *ex, double th, double *ur, double *ut)
{
  double x[2] = {ex->a * cos(th), ex->a * sin(th)}, u[2];
  exact_eval(ex, x, 0, u, NULL);
  *ur = u[0] * cos(th) + u[1] * sin(th);
  *ut = -u[0] * sin(th) + u[1] * cos(th);
}

/* Surface stress sigma_thth, sigma_phph = (1 - nu) div_s u + 2 nu D, D_thth = (d_th u_th + u_r)/a,
 * D_phph = (cot th u_th + u_r)/a. */
static void surface_stress(const exact *ex, double th, double *stt, double *spp)
{
  double h = 1e-4, ur, ut, urp, utp, urm, utm, a = ex->a;
  surface_u(ex, th, &ur, &ut);
  surface_u(ex, th + h, &urp, &utp);
  surface_u(ex, th - h, &urm, &utm);
  double dtt = ((utp - utm) / (2 * h) + ur) / a, dpp = (ut / tan(th) + ur) / a;
  *stt = ex->ks * ((1 - ex->nu) * (dtt + dpp) + 2 * ex->nu * dtt);
  *spp = ex->ks * ((1 - ex->nu) * (dtt + dpp) + 2 * ex->nu * dpp);
}

/* Residual of [sigma e_r] + F + div_s(sigma_s) = 0 at angle th, F = Pe (-2 sigma/a e_r + d_th sigma/a e_th). */
static double fd_balance(const exact *ex, double th)
{
  double h = 1e-4, a = ex->a, tri, tti, tro, tto, stt, spp, sttp, sppp, sttm, sppm;
  fd_traction(ex, th, 0, &tri, &tti);
  fd_traction(ex, th, 1, &tro, &tto);
  surface_stress(ex, th, &stt, &spp);
  surface_stress(ex, th + h, &sttp, &sppp);
  surface_stress(ex, th - h, &sttm, &sppm);
  double fvr = -(stt + spp) / a;
  double fvt = ((sin(th + h) * sttp - sin(th - h) * sttm) / (2 * h) / sin(th) - spp / tan(th)) / a;
  double sg = sigma_on_surface(ex, cos(th));
  double dsg = (sigma_on_surface(ex, cos(th + h)) - sigma_on_surface(ex, cos(th - h))) / (2 * h);
  double Fr = -2 * ex->Pe * sg / a, Ft = ex->Pe * dsg / a;
  return hypot(tro - tri + Fr + fvr, tto - tti + Ft + fvt);
}

/* Mean interior u_z over the ball (midpoint rule in r^3 and cos theta). */
static double interior_mean_uz(const exact *ex)
{
  int n = 200;
  double s = 0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double r = ex->a * cbrt((i + 0.5) / n), ct = -1 + 2 * (j + 0.5) / n, x[2] = {r * ct, r * sqrt(1 - ct * ct)}, u[2];
      exact_eval(ex, x, 0, u, NULL);
      s += u[0];
    }
  return s / (n * n);
}

/* Velocity scale: max |u| on r = a. */
static double surface_umax(const exact *ex)
{
  double m = 0;
  for (int k = 0; k <= 40; k++) {
    double th = PF_PI * k / 40, x[2] = {ex->a * cos(th), ex->a * sin(th)}, u[2];
    exact_eval(ex, x, 0, u, NULL);
    m = fmax(m, hypot(u[0], u[1]));
  }
  return m;
}

static void check_exact(const exact *ex, const char *tag)
{
  double a = ex->a, us = surface_umax(ex), fs = ex->Pe * ex->b / a, U = exact_U(ex);
  double dmax = 0, mmax = 0, cmax = 0, bmax = 0;
  double pts[][2] = {{0.1, 0.2}, {-0.2, 0.3}, {0.3, 0.05}, {0.6, 0.4}, {-0.3, 0.7}, {1.5, 1.9}, {-1.9, 0.2}};
  for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
    double d, mo;
    fd_stokes(ex, pts[k], &d, &mo);
    dmax = fmax(dmax, fabs(d));
    mmax = fmax(mmax, mo);
  }
  for (int k = 1; k < 40; k++) {
    double th = PF_PI * k / 40, x[2] = {a * cos(th), a * sin(th)}, ui[2], uo[2];
    exact_eval(ex, x, 0, ui, NULL);
    exact_eval(ex, x, 1, uo, NULL);
    cmax = fmax(cmax, hypot(ui[0] - uo[0], ui[1] - uo[1]));
    bmax = fmax(bmax, fd_balance(ex, th));
  }
  double um = interior_mean_uz(ex);
  printf("exact %s: U = %.8e, s_0..3 = %.6e %.6e %.6e %.6e; |div u| %.1e, |Stokes res| %.1e, |[u]| %.1e, "
         "|stress balance| %.1e (force scale %.1e), mean interior u_z %.8e\n",
         tag, U, ex->s[0], ex->s[1], ex->s[2], ex->s[3], dmax, mmax, cmax, bmax, fs, um);
  vc_expect(dmax < 1e-6 * us / a, "%s: exact flow has |div u| = %.2e", tag, dmax);
  vc_expect(mmax < 1e-4 * us / (a * a), "%s: exact flow has Stokes residual %.2e", tag, mmax);
  vc_expect(cmax < 1e-12 * us, "%s: exact velocity jumps by %.2e across r = a", tag, cmax);
  vc_expect(bmax < 1e-6 * fs, "%s: stress balance at r = a violated by %.2e (force scale %.2e)", tag, bmax, fs);
  vc_expect(fabs(um - U) < 1e-4 * us, "%s: mean interior velocity %.6e differs from U = %.6e", tag, um, U);
}

/* ---- the diffuse problem ---- */

typedef struct {
  double eps, h, err_out, err_all, ucell, ucell_err, umax, secs;
  int ndof;
} row;

/* Relative L2 errors (rho weight) outside the band |r - a| > band and everywhere; ref = exact
 * field in the norm (the b = 0.05 one for the control, where the exact field vanishes). */
static void errors(const mesh *m, const double *uz, const double *ur, const exact *ex, const exact *ref, double band,
                   double *e_out, double *e_all)
{
  const fe_quad *q = fe_quad_degree(8);
  fe_elem E;
  int d[6];
  double zl[6], rl[6], s[4] = {0, 0, 0, 0};
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) zl[i] = uz[d[i]], rl[i] = ur[d[i]];
    for (int k = 0; k < E.nq; k++) {
      double ue[2], uf[2];
      exact_eval(ex, E.x[k], -1, ue, NULL);
      exact_eval(ref, E.x[k], -1, uf, NULL);
      double dz = fe_eval(&E, FE_P2, zl, k) - ue[0], dr = fe_eval(&E, FE_P2, rl, k) - ue[1];
      double e2 = E.w[k] * (dz * dz + dr * dr), r2 = E.w[k] * (uf[0] * uf[0] + uf[1] * uf[1]);
      s[0] += e2, s[1] += r2;
      if (fabs(hypot(E.x[k][0], E.x[k][1]) - ex->a) > band) s[2] += e2, s[3] += r2;
    }
  }
  *e_all = sqrt(s[0] / s[1]);
  *e_out = sqrt(s[2] / s[3]);
}

/* One Stokes solve of the diffuse problem (step 2 of step_split) with the exact velocity on the box. */
static void solve(const exact *ex, const exact *ref, double eps, double h_int, row *r)
{
  double t0 = pf_time();
  scene sc;
  scene_defaults(&sc);
  sc.domain.length = 4;
  sc.domain.radius = 2;
  sc.cell.shape = SCENE_SPHERE;
  sc.cell.radius = ex->a;
  sc.cell.center = 0;
  sc.model.interface = SCENE_INTERFACE_FROZEN;
  sc.model.flow = SCENE_FLOW_STOKES;
  sc.model.surface = SCENE_SURFACE_ACTIVE;
  sc.model.extension = SCENE_OFF;
  sc.model.Pe = ex->Pe;
  sc.model.nu = ex->nu;
  sc.model.eps = eps;
  sc.init.concentration = SCENE_INIT_MODE;
  sc.init.mode = ex->mode;
  sc.init.amplitude = ex->b;
  sc.init.c0 = ex->c0;
  sc.numerics.h_int = h_int;
  sim *S = NULL;
  vc_die_on(sim_create(&sc, &S), "sim_create");
  stokes_params P;
  params_stokes(&sc, &P);
  stokes_bc vel = {STOKES_BC_VELOCITY, 0, exact_velocity, (void *)ex};
  P.bc[MESH_WALL] = P.bc[MESH_LEFT] = P.bc[MESH_RIGHT] = vel;
  sforce_ctx fc = sforce_context(S->F->m, S->F->f[FIELD_PHI], S->F->f[FIELD_MU], S->F->f[FIELD_C], sc.model.Pe,
                                 sc.model.grad_cut, sc.model.surface == SCENE_SURFACE_ACTIVE, 1);
  P.force = sforce_eval;
  P.force_ctx = &fc;
  if (ex->ks == 0) P.grad_cut = INFINITY; /* no surface viscosity; the force keeps its own cut-off */
  vc_die_on(stokes_assemble(S->st, &P, S->F->f[FIELD_PHI]), "stokes_assemble");
  vc_die_on(stokes_solve(S->st, S->F->f[FIELD_UZ], S->F->f[FIELD_UR], S->F->p), "stokes_solve");
  sim_obs o;
  sim_observe(S, &o);
  int n2 = fe_ndof(S->F->m, FE_P2);
  r->umax = 0;
  for (int i = 0; i < n2; i++) r->umax = fmax(r->umax, hypot(S->F->f[FIELD_UZ][i], S->F->f[FIELD_UR][i]));
  errors(S->F->m, S->F->f[FIELD_UZ], S->F->f[FIELD_UR], ex, ref, 3 * eps, &r->err_out, &r->err_all);
  r->eps = eps;
  r->h = h_int;
  r->ucell = o.u_cell;
  r->ucell_err = fabs(o.u_cell - exact_U(ex)) / (ref->mode == 1 ? fabs(exact_U(ref)) : surface_umax(ref));
  r->ndof = o.ndof;
  sim_destroy(&S);
  r->secs = pf_time() - t0;
}

typedef struct {
  int mode;
  double nu, ks;
  int quick; /* part of the --quick run */
  const char *what;
} series;

static void put(vc_table *t, const series *sr, const exact *ex, const row *r, double rate_out, double rate_u)
{
  double U = exact_U(ex);
  fprintf(t->f, "%d %g %g %g %.4f %.5f %.4e %.4e %.6e %.6e %.4e %.3f %.3f %.4e %d %.1f\n", sr->mode, sr->nu, sr->ks,
          ex->b, r->eps, r->h, r->err_out, r->err_all, r->ucell, U, r->ucell_err, rate_out, rate_u, r->umax, r->ndof,
          r->secs);
  fflush(t->f);
  printf("mode %d nu %g ks %g b %g eps %.3f h %.4f ndof %7d: L2 err out %.3e (%.2f) all %.3e; u_cell %.6e U %.6e "
         "err %.3e (%.2f); max|u| %.3e; %.1f s\n", sr->mode, sr->nu, sr->ks, ex->b, r->eps, r->h, r->ndof, r->err_out,
         rate_out, r->err_all, r->ucell, U, r->ucell_err, rate_u, r->umax, r->secs);
  fflush(stdout);
}

/* Assertions on one series: the observed orders over the last two eps and the errors there. */
static void expect_series(const series *sr, const row *r, int L, int quick)
{
  double ro = vc_rate(r[L - 1].err_out, r[L].err_out, r[L - 1].eps, r[L].eps);
  double ru = vc_rate(r[L - 1].ucell_err, r[L].ucell_err, r[L - 1].eps, r[L].eps);
  if (sr->ks == 0) { /* no surface viscosity: eps^2 far away, eps^1.5 in L2 next to the band edge */
    vc_expect(ro >= 1.3, "%s: error outside the band falls with order %.2f, expected >= 1.3", sr->what, ro);
    vc_expect(r[L].err_out < 0.005, "%s: error %.3e outside the band at eps = %g, expected < 5e-3", sr->what,
              r[L].err_out, r[L].eps);
    return;
  }
  /* with surface viscosity: first order (the diffuse surface stress averages a kinked velocity) */
  vc_expect(ro >= 0.8 && ro <= 1.5, "%s: error outside the band falls with order %.2f, expected 0.8 to 1.5",
            sr->what, ro);
  double bound = (sr->mode == 1 ? 0.05 : 0.15) * (quick ? 4 : 1);
  vc_expect(r[L].err_out < bound, "%s: error %.3e outside the band at eps = %g, expected < %g", sr->what,
            r[L].err_out, r[L].eps, bound);
  if (sr->mode != 1) return;
  vc_expect(ru >= 0.7 && ru <= 1.3, "%s: u_cell error falls with order %.2f, expected 0.7 to 1.3", sr->what, ru);
  vc_expect(r[L].ucell_err < bound, "%s: u_cell error %.3e at eps = %g, expected < %g", sr->what, r[L].ucell_err,
            r[L].eps, bound);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  int quick = o.flags & 1, ne = quick ? 2 : 4;
  double a = 0.5, Pe = 1, c0 = 1, b = 0.05, eps[] = {0.08, 0.04, 0.02, 0.01}, t0 = pf_time();
  const series all[] = {{1, 1, 1, 1, "mode 1, nu = 1"},
                        {1, 0.5, 1, 0, "mode 1, nu = 0.5"},
                        {2, 1, 1, 0, "mode 2, nu = 1"},
                        {2, 0.5, 1, 1, "mode 2, nu = 0.5"},
                        {1, 1, 0, 0, "mode 1, no surface viscosity"}};
  vc_table t;
  if (vc_table_open(&t, o.out, "marangoni.dat") != 0) return 2;
  fprintf(t.f, "# Marangoni flow of a fixed sphere a = %g, c = %g + b P_mode(cos theta), Pe = %g, box z in [-2, 2], "
               "rho in [0, 2] with the exact velocity on its boundary (verify/marangoni.c, docs/marangoni_exact.md)\n",
          a, c0, Pe);
  fprintf(t.f, "# ks: surface viscosity on (1) or off (0); err_out: relative L2 velocity error (rho weight) where "
               "|r - a| > 3 eps; err_all: everywhere; ucell_err = |u_cell - U| / |U| (mode 1), / max|u| on r = a (mode 2)\n");
  fprintf(t.f, "# blocks: one per series, h_int = eps / 4; then eps = 0.04 with h_int = 0.005 (full run); then the "
               "control b = 0 (exact u = 0; errors relative to the b = %g mode-1 flow)\n", b);
  fprintf(t.f, "# mode nu ks b eps h_int err_out err_all u_cell U ucell_err rate_out rate_ucell max_u ndof seconds\n");
  row r1[4] = {{0}};
  for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) {
    const series *sr = &all[k];
    if (quick && !sr->quick) continue;
    exact ex;
    exact_init(&ex, a, Pe, sr->nu, sr->ks, c0, b, sr->mode);
    check_exact(&ex, sr->what);
    row r[4];
    for (int i = 0; i < ne; i++) {
      solve(&ex, &ex, eps[i], eps[i] / 4, &r[i]);
      double ro = i ? vc_rate(r[i - 1].err_out, r[i].err_out, eps[i - 1], eps[i]) : NAN;
      double ru = i ? vc_rate(r[i - 1].ucell_err, r[i].ucell_err, eps[i - 1], eps[i]) : NAN;
      put(&t, sr, &ex, &r[i], ro, sr->mode == 1 ? ru : NAN);
    }
    fprintf(t.f, "\n\n");
    expect_series(sr, r, ne - 1, quick);
    if (k == 0) memcpy(r1, r, sizeof r);
  }
  exact ref;
  exact_init(&ref, a, Pe, 1, 1, c0, b, 1);
  /* the error is the diffuse-interface (eps) error, not the mesh error */
  if (!quick) {
    row rf;
    solve(&ref, &ref, eps[1], 0.005, &rf);
    put(&t, &all[0], &ref, &rf, NAN, NAN);
    fprintf(t.f, "\n\n");
    vc_expect(fabs(rf.err_out - r1[1].err_out) < 0.02 * r1[1].err_out && fabs(rf.ucell - r1[1].ucell) <
              0.02 * fabs(rf.ucell - exact_U(&ref)), "eps = 0.04: halving h_int changes the error by more "
              "than 2%% (%.4e vs %.4e, u_cell %.6e vs %.6e)", rf.err_out, r1[1].err_out, rf.ucell, r1[1].ucell);
  }
  /* control: uniform tension, the flow must vanish up to the spurious currents */
  exact ex0;
  exact_init(&ex0, a, Pe, 1, 1, c0, 0, 1);
  row rc;
  solve(&ex0, &ref, eps[1], eps[1] / 4, &rc);
  put(&t, &all[0], &ex0, &rc, NAN, NAN);
  vc_expect(rc.err_all < 1e-3 && rc.ucell_err < 1e-6, "b = 0: flow %.2e (u_cell %.2e) relative to the b = %g "
            "flow, expected < 1e-3 (1e-6)", rc.err_all, rc.ucell_err, b);
  if (vc_table_close(&t) != 0) return 2;
  printf("total %.0f s\n", pf_time() - t0);
  return vc_finish("marangoni");
}
