/* Wall friction (paper, frictiotaxis): f = -chi_wall k(z) u_z e_z, chi_wall = 1 within the
 * layer of thickness d = 0.05 at the wall, k linear in z.  solver/physics/stokes.c integrates the layer
 * exactly (friction_matrix: each triangle clipped by the layer's inner boundary, sub-triangles).
 *
 * 1. Force (friction_force.dat).  The axial force of a known velocity, F_h = sum_ij K_ij u_j over
 *    the u_z block of the element matrices (eta = 0, so that block is the friction alone; the
 *    sum over i is the test function w_z = 1), against F = int chi k(z) u_z rho dA (2 pi
 *    omitted as in the weak forms), for u_z = 1 and a quadratic u_z(z, rho) (its P2 interpolant is
 *    itself), k from 10 to 1000, straight, perturbed and slanted channels (slanted ones are not
 *    perturbed: vc_perturb_structured moves wall vertices along z, off a sloped wall).  F is the
 *    closed form (int k dz) (R^2 - (R - d)^2) / 2 for u_z = 1 in a straight channel, otherwise
 *    tensor Gauss on the strip R(z) - d / cos(slant) < rho < R(z), exact for these polynomials.
 *    Expected: equal to round-off, and no friction entry in the u_rho rows or columns.
 * 2. Layer fraction (friction_layer.dat).  The force of u_z = 1, k = 1, captured by the rule that
 *    the assembly used before (commit 83e0bda: chi k sampled at the points of the degree-8 rule),
 *    and by the exact integration, as fractions of F, on the uniform macro meshes of the default
 *    channel (z in [-6, 6], R = 1): h = 0.25 is the mesh at the wall away from the cell.
 * 3. Flow (friction.dat).  Pressure-driven flow in a tube of radius R = 1, eta = 1, pressure
 *    gradient G = -dp/dz (ends PARALLEL: u_rho = 0, normal stress -p), k constant, a = R - d.
 *    u = u_z(rho) e_z, p = p_left - G (z - z0) and div u = 0, so the axial momentum equation is
 *        eta (1/rho) (rho u')' - chi k u = -G.
 *    Core 0 <= rho < a:  u = A - G rho^2 / (4 eta)   (regular on the axis).
 *    Layer a < rho < R:  u = G/k + B I0(s rho) + C K0(s rho),  s = sqrt(k / eta).
 *    u(R) = 0 and u, u' continuous at a (u'' jumps by k u(a) / eta).  With the scaled Bessel
 *    functions I0(x) = e^x I0^(x), K0(x) = e^-x K0^(x) (GSL's *_scaled; s R = 316 at k = 1e5) and
 *    B = b e^{-s R}, C = c e^{s a}, the layer profile is
 *        u = G/k + b e^{-s (R - rho)} I0^(s rho) + c e^{-s (rho - a)} K0^(s rho),
 *    and (A, b, c) solve
 *        b I0^(sR) + c e^{-sd} K0^(sR)                       = -G/k,
 *        A - b e^{-sd} I0^(sa) - c K0^(sa)                   = G/k + G a^2 / (4 eta),
 *        b e^{-sd} I1^(sa) - c K1^(sa)                       = -G a / (2 eta s)
 *    (I0' = I1, K0' = -K1).  Flux Q = 2 pi int u rho drho = 2 pi [A a^2/2 - G a^4 / (16 eta)
 *    + G (R^2 - a^2) / (2k) + b (R I1^(sR) - a e^{-sd} I1^(sa)) / s + c (a K1^(sa) - R e^{-sd} K1^(sR)) / s]
 *    (int x I0 = x I1, int x K0 = -x K1).  The program checks this solution itself: the ODE by
 *    central differences, Q against Gauss quadrature of the profile.
 *    Meshes: tube z in [0, 0.125] (u does not depend on z), nz = 2 2^l, nr = 16 2^l ("cut": the
 *    layer boundary rho = 0.95 crosses the triangles) or 20 2^l ("aligned": it is a mesh line);
 *    h = 1 / nr.  Errors: the relative rho-weighted L2 error of u_z, integrated on sub-triangles
 *    split at rho = a, and the relative error of the flux through the inlet z = 0 (the flux
 *    through the outlet and the mean over the tube agree with it to 3 digits; through the middle
 *    section it differs slightly: Taylor-Hood is divergence free only weakly).
 *    Expected: with exact integration the discrete problem is plain Galerkin, so the errors are
 *    approximation errors.  Aligned: the P2 order 3 in L2, 4 for the flux.  Cut: u'' jumps inside
 *    triangles, so the interpolation error is h^2 in a strip of width h: L2 order 2.5, H1 1.5
 *    and the flux 2 x 1.5 = 3; the position of the kink inside its triangles repeats every four
 *    levels, so the cut orders are measured over four levels.  k = 1e5: the boundary layer
 *    1/s = 0.0032 is resolved only at the last levels (flow_assert says what is asserted).
 * --quick: five levels per series (make test, nr up to 256 and 320); otherwise six (make verify,
 * up to 512 and 640; nr = 1024 exhausts UMFPACK's memory). */
#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_sf_bessel.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapt.h"
#include "fe.h"
#include "mesh.h"
#include "pf_util.h"
#include "stokes.h"
#include "vcommon.h"

#define NL 15 /* stokes_element's local unknowns: u_z 0..5, u_rho 6..11, p 12..14 */

static const double LAYER = 0.05; /* d, the paper's friction layer */

/* ---- 1. force of a known velocity ---- */

typedef struct { double c[6]; } quad_u; /* c0 + c1 z + c2 rho + c3 z^2 + c4 z rho + c5 rho^2 */

static double quad_u_eval(const double *x, void *ctx)
{
  const double *c = ((const quad_u *)ctx)->c, z = x[0], r = x[1];
  return c[0] + c[1] * z + c[2] * r + c[3] * z * z + c[4] * z * r + c[5] * r * r;
}

static double k_lin(const mesh *m, double kl, double kr, double z)
{
  return kl + (z - m->geo.z0) / (m->geo.z1 - m->geo.z0) * (kr - kl);
}

/* int k(z) u rho over R(z) - d / cos(slant) < rho < R(z): 6 x 6 Gauss points (degrees <= 5, 3) */
static double force_exact(const mesh *m, double d, double kl, double kr, const quad_u *u)
{
  double s[6], w[6], F = 0, dr = d / cos(m->geo.slant_deg * PF_PI / 180.0), L = m->geo.z1 - m->geo.z0;
  fe_gauss_line(6, s, w);
  for (int i = 0; i < 6; i++) {
    double z = m->geo.z0 + L * s[i], R = mesh_wall_radius(&m->geo, z), inner = 0;
    for (int j = 0; j < 6; j++) {
      double x[2] = {z, R - dr + dr * s[j]};
      inner += w[j] * dr * quad_u_eval(x, (void *)u) * x[1];
    }
    F += w[i] * L * k_lin(m, kl, kr, z) * inner;
  }
  return F;
}

/* F_h = sum over triangles of 1^T K_zz u_loc with eta = 0; *leak = the largest friction entry
 * in a u_rho row or column. */
static double force_discrete(const mesh *m, double d, double kl, double kr, int sampled, const double *u,
                             double *leak)
{
  stokes_params P;
  stokes_params_default(&P);
  P.eta_in = P.eta_out_left = P.eta_out_right = 0;
  P.fric_left = kl, P.fric_right = kr, P.fric_layer = d;
  P.fric_sampled = sampled;
  const fe_quad *q = fe_quad_degree(8);
  fe_elem E;
  double K[NL * NL], Fl[NL], F = 0;
  int dof[6];
  *leak = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    stokes_element(&P, m, &E, NULL, K, Fl);
    fe_dofs(m, FE_P2, t, dof);
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) {
        F += K[i * NL + j] * u[dof[j]];
        double l = fmax(fabs(K[(6 + i) * NL + 6 + j]), fmax(fabs(K[i * NL + 6 + j]), fabs(K[(6 + i) * NL + j])));
        *leak = fmax(*leak, l);
      }
  }
  return F;
}

typedef struct { const char *name; mesh_channel geo; int nz, nr, perturb; quad_u u; } force_case;

static void force_check(const force_case *c, vc_table *t)
{
  mesh *m = NULL;
  double kl = 10, kr = 1000, leak;
  vc_die_on(mesh_create_channel(&c->geo, c->nz, c->nr, &m), "mesh");
  if (c->perturb) vc_perturb_structured(m, c->nr, (c->geo.z1 - c->geo.z0) / c->nz, 0);
  vc_die_on(mesh_check(m), "mesh_check");
  int n2 = fe_ndof(m, FE_P2);
  double *u = malloc(sizeof(double) * n2);
  fe_interpolate(m, FE_P2, quad_u_eval, (void *)&c->u, u);
  double Fh = force_discrete(m, LAYER, kl, kr, 0, u, &leak), F = force_exact(m, LAYER, kl, kr, &c->u);
  int unit_straight = c->geo.slant_deg == 0 && c->u.c[0] == 1 && c->u.c[1] == 0 && c->u.c[2] == 0 && c->u.c[3] == 0 &&
                      c->u.c[4] == 0 && c->u.c[5] == 0;
  if (unit_straight) { /* the closed form of the brief */
    double R = c->geo.R, a = R - LAYER, L = c->geo.z1 - c->geo.z0;
    F = 0.5 * (kl + kr) * L * 0.5 * (R * R - a * a);
  }
  double rel = fabs(Fh - F) / fabs(F);
  fprintf(t->f, "%s %.12e %.3e %.1e\n", c->name, 2 * PF_PI * F, rel, leak);
  printf("force %-16s 2 pi F = %.12e  |F_h - F| / F = %.2e  friction in u_rho rows/columns: %.1e\n", c->name,
         2 * PF_PI * F, rel, leak);
  vc_expect(rel < 1e-13, "force %s: |F_h - F| / F = %.2e, expected round-off (< 1e-13)", c->name, rel);
  vc_expect(leak == 0, "force %s: friction entry %.2e in a u_rho row or column, expected none", c->name, leak);
  free(u);
  mesh_destroy(&m);
}

/* ---- 2. the layer fraction of the point sampling (model.friction_rule = sampled) ---- */

static void layer_fraction(double h, vc_table *t, double *frac_old)
{
  mesh_channel geo = {-6.0, 6.0, 1.0, 0.0};
  mesh *m = NULL;
  vc_die_on(adapt_macro(&geo, h, &m), "adapt_macro");
  quad_u one = {{1, 0, 0, 0, 0, 0}};
  int n2 = fe_ndof(m, FE_P2);
  double *u = malloc(sizeof(double) * n2), leak;
  fe_interpolate(m, FE_P2, quad_u_eval, &one, u);
  double a = geo.R - LAYER, F = (geo.z1 - geo.z0) * 0.5 * (geo.R * geo.R - a * a);
  /* the sampled rule (model.friction_rule = sampled, the assembly's before exact integration:
   * chi k at the points of the degree-8 rule, commit 83e0bda) and the exact one */
  double fs = force_discrete(m, LAYER, 1, 1, 1, u, &leak) / F, fx = force_discrete(m, LAYER, 1, 1, 0, u, &leak) / F;
  fprintf(t->f, "%.6e %d %.6f %.15f\n", h, m->nt, fs, fx);
  printf("layer h = %.5f (%6d triangles): sampled %.4f of the layer's force, exact %.15f\n", h, m->nt, fs, fx);
  /* a sum over up to 24,576 triangles: round-off 1e-12 */
  vc_expect(fabs(fx - 1) < 1e-12, "layer h = %g: exact integration captures %.15f of the force, expected 1", h, fx);
  *frac_old = fs;
  free(u);
  mesh_destroy(&m);
}

/* ---- 3. flow in a tube with a friction layer ---- */

typedef struct { double R, d, eta, G, k, a, s, A, b, c; } tube;

static int tube_init(tube *T, double k, double d)
{
  double G = T->G, eta = T->eta, R = T->R, a = R - d, s = sqrt(k / eta), e = exp(-s * d);
  T->k = k, T->d = d, T->a = a, T->s = s;
  double M[9] = {0, gsl_sf_bessel_I0_scaled(s * R), e * gsl_sf_bessel_K0_scaled(s * R),
                 1, -e * gsl_sf_bessel_I0_scaled(s * a), -gsl_sf_bessel_K0_scaled(s * a),
                 0, e * gsl_sf_bessel_I1_scaled(s * a), -gsl_sf_bessel_K1_scaled(s * a)};
  double r[3] = {-G / k, G / k + G * a * a / (4 * eta), -G * a / (2 * eta * s)}, x[3];
  gsl_matrix_view Mv = gsl_matrix_view_array(M, 3, 3);
  gsl_vector_view rv = gsl_vector_view_array(r, 3), xv = gsl_vector_view_array(x, 3);
  gsl_permutation *p = gsl_permutation_alloc(3);
  int sg, st = gsl_linalg_LU_decomp(&Mv.matrix, p, &sg) || gsl_linalg_LU_solve(&Mv.matrix, p, &rv.vector, &xv.vector);
  gsl_permutation_free(p);
  T->A = x[0], T->b = x[1], T->c = x[2];
  return st;
}

static double tube_u(const tube *T, double rho)
{
  if (rho < T->a) return T->A - T->G * rho * rho / (4 * T->eta);
  double s = T->s;
  return T->G / T->k + T->b * exp(-s * (T->R - rho)) * gsl_sf_bessel_I0_scaled(s * rho) +
         T->c * exp(-s * (rho - T->a)) * gsl_sf_bessel_K0_scaled(s * rho);
}


static double tube_flux(const tube *T)
{
  double R = T->R, a = T->a, s = T->s, e = exp(-s * T->d), G = T->G, eta = T->eta, k = T->k;
  double core = T->A * a * a / 2 - G * a * a * a * a / (16 * eta);
  double layer = G * (R * R - a * a) / (2 * k) +
                 T->b * (R * gsl_sf_bessel_I1_scaled(s * R) - a * e * gsl_sf_bessel_I1_scaled(s * a)) / s +
                 T->c * (a * gsl_sf_bessel_K1_scaled(s * a) - R * e * gsl_sf_bessel_K1_scaled(s * R)) / s;
  return 2 * PF_PI * (core + layer);
}

/* Self-check of the exact solution: the ODE residual by central differences (relative to the
 * larger of G and k |u|) at
 * points on both sides of a, u(R) = 0, and Q against 400-point Gauss quadrature of the profile. */
static void tube_selfcheck(const tube *T)
{
  double res = 0, pts[4] = {0.3, T->a - 0.01, T->a + 0.5 / T->s, 0.5 * (T->a + T->R)};
  for (int i = 0; i < 4; i++) {
    double r = pts[i], h = 1e-3 * fmin(0.01, 1 / T->s);
    double u0 = tube_u(T, r), up = tube_u(T, r + h), um = tube_u(T, r - h);
    double lap = (up - 2 * u0 + um) / (h * h) + (up - um) / (2 * h * r), kk = r > T->a ? T->k : 0;
    res = fmax(res, fabs(T->eta * lap - kk * u0 + T->G) / fmax(T->G, kk * fabs(u0)));
  }
  gsl_integration_glfixed_table *g = gsl_integration_glfixed_table_alloc(400);
  double Q = 0, x, w, ends[3] = {0, T->a, T->R};
  for (int p = 0; p < 2; p++)
    for (size_t i = 0; i < 400; i++) {
      gsl_integration_glfixed_point(ends[p], ends[p + 1], i, &x, &w, g);
      Q += 2 * PF_PI * w * tube_u(T, x) * x;
    }
  gsl_integration_glfixed_table_free(g);
  double qrel = fabs(Q - tube_flux(T)) / tube_flux(T), uR = fabs(tube_u(T, T->R)) / tube_u(T, 0);
  printf("exact k = %g: ODE residual / G %.1e, u(R) / u(0) %.1e, closed-form flux against quadrature %.1e\n", T->k, res,
         uR, qrel);
  vc_expect(res < 1e-4 && uR < 1e-12 && qrel < 1e-10,
            "exact solution k = %g: residual %.1e, u(R) %.1e, flux %.1e (expected < 1e-4, 1e-12, 1e-10)", T->k, res, uR,
            qrel);
}

/* Relative rho-weighted L2 error of u_h against the exact profile, each triangle split at rho = a
 * (u is smooth on each side), degree-14 rule on every sub-triangle. */
static double tube_l2_error(const mesh *m, const tube *T, const double *uz)
{
  const fe_quad *q = fe_quad_degree(14);
  fe_elem E;
  double se = 0, su = 0;
  for (int t = 0; t < m->nt; t++) {
    double g[3], ul[6], poly[4][2];
    int dof[6];
    fe_dofs(m, FE_P2, t, dof);
    for (int i = 0; i < 6; i++) ul[i] = uz[dof[i]];
    for (int side = 0; side < 2; side++) {
      for (int i = 0; i < 3; i++) g[i] = (side ? 1 : -1) * (m->x[2 * m->tv[3 * t + i] + 1] - T->a);
      int n = fe_clip_reference(g, poly);
      for (int s = 1; s + 1 < n; s++) {
        const double sub[3][2] = {{poly[0][0], poly[0][1]}, {poly[s][0], poly[s][1]}, {poly[s + 1][0], poly[s + 1][1]}};
        fe_elem_eval_sub(m, t, q, sub, &E);
        for (int k = 0; k < E.nq; k++) {
          double ue = tube_u(T, E.x[k][1]), d = fe_eval(&E, FE_P2, ul, k) - ue;
          se += E.w[k] * d * d;
          su += E.w[k] * ue * ue;
        }
      }
    }
  }
  return sqrt(se / su);
}

/* 2 pi int u_h rho drho over the mesh edges on the line z = zc */
static double flux_section(const mesh *m, const double *uz, double zc)
{
  double s[4], w[4], Q = 0;
  fe_gauss_line(4, s, w);
  for (int e = 0; e < m->ne; e++) {
    const double *xa = m->x + 2 * m->ev[2 * e], *xb = m->x + 2 * m->ev[2 * e + 1];
    if (fabs(xa[0] - zc) > 1e-12 || fabs(xb[0] - zc) > 1e-12) continue;
    int dof[3];
    fe_edge_dofs(m, e, dof);
    for (int k = 0; k < 4; k++) {
      double t = s[k], rho = xa[1] + t * (xb[1] - xa[1]);
      double N[3] = {(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)};
      Q += 2 * PF_PI * w[k] * fabs(xb[1] - xa[1]) * rho * (N[0] * uz[dof[0]] + N[1] * uz[dof[1]] + N[2] * uz[dof[2]]);
    }
  }
  return Q;
}

typedef struct { double h, el2, eq, rl2, rq, rl2_4, rq_4; int ndof; } flow_result;

static void flow_level(const tube *T, double d_solver, int nz, int nr, flow_result *r)
{
  mesh_channel geo = {0.0, 0.125, T->R, 0.0};
  mesh *m = NULL;
  stokes *S = NULL;
  stokes_params P;
  vc_die_on(mesh_create_channel(&geo, nz, nr, &m), "mesh");
  stokes_params_default(&P);
  P.eta_in = P.eta_out_left = P.eta_out_right = T->eta;
  P.fric_left = P.fric_right = T->k;
  P.fric_layer = d_solver;
  P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_PARALLEL, T->G * (geo.z1 - geo.z0), NULL, NULL};
  P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0.0, NULL, NULL};
  int n2 = fe_ndof(m, FE_P2);
  double *uz = malloc(sizeof(double) * n2), *ur = malloc(sizeof(double) * n2), *p = malloc(sizeof(double) * m->nv);
  vc_die_on(stokes_create(m, LIN_ORDER_DEFAULT, &S), "stokes_create");
  vc_die_on(stokes_assemble(S, &P, NULL), "stokes_assemble");
  vc_die_on(stokes_solve(S, uz, ur, p), "stokes_solve");
  r->h = 1.0 / nr;
  r->ndof = stokes_ndof(S);
  r->el2 = tube_l2_error(m, T, uz);
  r->eq = fabs(flux_section(m, uz, geo.z0) - tube_flux(T)) / tube_flux(T);
  stokes_destroy(&S);
  mesh_destroy(&m);
  free(uz);
  free(ur);
  free(p);
}

/* One series of levels, a block of the table.  rate4: over four levels, the period of the cut
 * position (0.95 nr mod 1 = 0.2, 0.4, 0.8, 0.6, 0.2, ... for nr = 16 2^l), where the per-level
 * rates of the cut series swing with the position of the kink inside its triangles. */
static void flow_series(const tube *T, int aligned, int levels, vc_table *t, flow_result *r)
{
  const char *name = aligned ? "aligned" : "cut";
  fprintf(t->f, "# block k = %g, %s\n# k mesh nr h ndof err_L2 rate_L2 rate4_L2 err_flux rate_flux rate4_flux\n", T->k, name);
  for (int l = 0; l < levels; l++) {
    int nr = (aligned ? 20 : 16) << l, nz = 2 << l;
    flow_level(T, LAYER, nz, nr, &r[l]);
    double a = NAN, b = NAN, a4 = NAN, b4 = NAN;
    if (l > 0) a = vc_rate(r[l - 1].el2, r[l].el2, r[l - 1].h, r[l].h), b = vc_rate(r[l - 1].eq, r[l].eq, r[l - 1].h, r[l].h);
    if (l > 3) a4 = vc_rate(r[l - 4].el2, r[l].el2, r[l - 4].h, r[l].h), b4 = vc_rate(r[l - 4].eq, r[l].eq, r[l - 4].h, r[l].h);
    r[l].rl2 = a, r[l].rq = b, r[l].rl2_4 = a4, r[l].rq_4 = b4;
    fprintf(t->f, "%g %s %d %.6e %d %.6e %.3f %.3f %.6e %.3f %.3f\n", T->k, name, nr, r[l].h, r[l].ndof, r[l].el2, a, a4,
            r[l].eq, b, b4);
    printf("flow k = %-6g %-7s nr = %3d h = %.5f ndof = %6d  L2 %.3e (%.2f, 4 levels %.2f)  flux %.3e (%.2f, %.2f)\n", T->k,
           name, nr, r[l].h, r[l].ndof, r[l].el2, a, a4, r[l].eq, b, b4);
    fflush(stdout);
  }
  fprintf(t->f, "\n\n");
}

/* The orders asserted (measured values in reports/verify/friction.dat).  k = 10, 1000
 * (1/s = 0.32, 0.032, resolved from the coarse levels on): aligned L2 3 +- 0.1 and flux 4 +- 0.2
 * (the superconvergence of a smooth functional, 2 x 2), the flux at the finest level whose error
 * is above the solve's round-off (1e-10); cut L2 2.5 +- 0.2 and flux 3 +- 0.2 over four levels.
 * k = 1e5 (1/s = 0.0032, resolved only at the last one or two levels, h s = 1.0 and 0.5): the
 * aligned L2 error falls at every level and at order >= 2.85 at the finest, cut >= 2 over four
 * levels, and the finest errors below 2e-5 (measured up to 1.5e-5 in the cut series). */
static void flow_assert(const tube *T, const flow_result *cut, const flow_result *al, int levels)
{
  int L = levels - 1, Lq = L;
  while (Lq > 1 && al[Lq].eq < 1e-10) Lq--;
  double k = T->k;
  if (k <= 1000) {
    vc_expect(fabs(al[L].rl2 - 3) <= 0.1, "k = %g aligned: L2 order %.3f, expected 3 +- 0.1", k, al[L].rl2);
    vc_expect(fabs(al[Lq].rq - 4) <= 0.2, "k = %g aligned: flux order %.3f (nr = %d), expected 4 +- 0.2", k, al[Lq].rq,
              20 << Lq);
    vc_expect(fabs(cut[L].rl2_4 - 2.5) <= 0.2, "k = %g cut: L2 order %.3f over 4 levels, expected 2.5 +- 0.2", k,
              cut[L].rl2_4);
    vc_expect(fabs(cut[L].rq_4 - 3) <= 0.2, "k = %g cut: flux order %.3f over 4 levels, expected 3 +- 0.2", k, cut[L].rq_4);
  } else {
    for (int l = 1; l <= L; l++)
      vc_expect(al[l].el2 < al[l - 1].el2, "k = %g aligned: L2 error %.3e at nr = %d does not fall", k, al[l].el2, 20 << l);
    vc_expect(al[L].rl2 >= 2.85, "k = %g aligned: L2 order %.3f at the finest level, expected >= 2.85", k, al[L].rl2);
    vc_expect(cut[L].rl2_4 >= 2.0, "k = %g cut: L2 order %.3f over 4 levels, expected >= 2", k, cut[L].rl2_4);
    vc_expect(fmax(al[L].el2, cut[L].el2) < 2e-5, "k = %g: finest L2 errors %.2e (aligned), %.2e (cut), expected < 2e-5", k,
              al[L].el2, cut[L].el2);
  }
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  vc_table tf, tl, tw;
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  /* 6 levels at most: nr = 1024 (1.2 million unknowns) exhausts UMFPACK's memory */
  int quick = o.flags & 1, levels = o.levels ? (o.levels < 6 ? o.levels : 6) : quick ? 5 : 6;
  double t0 = pf_time();

  if (vc_table_open(&tf, o.out, "friction_force.dat") != 0) { fprintf(stderr, "cannot write %s\n", o.out); return 2; }
  fprintf(tf.f, "# axial friction force of a known P2 velocity, k linear 10 to 1000, d = 0.05 (verify/friction.c)\n");
  fprintf(tf.f, "# case force_exact err_rel max_u_rho_entry\n");
  const force_case cases[] = {
    {"straight_one", {-1, 1, 1, 0}, 8, 4, 0, {{1, 0, 0, 0, 0, 0}}},
    {"straight_quad", {-1, 1, 1, 0}, 8, 4, 0, {{1, 0.3, -0.4, 0.2, -0.5, 0.7}}},
    {"perturbed_quad", {-1, 1, 1, 0}, 8, 5, 1, {{1, 0.3, -0.4, 0.2, -0.5, 0.7}}},
    {"slanted1_one", {-6, 6, 1, 1}, 48, 4, 0, {{1, 0, 0, 0, 0, 0}}},
    {"slanted5_quad", {-2, 2, 1, 5}, 12, 6, 0, {{1, 0.3, -0.4, 0.2, -0.5, 0.7}}},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) force_check(&cases[i], &tf);
  if (vc_table_close(&tf) != 0) return 2;

  if (vc_table_open(&tl, o.out, "friction_layer.dat") != 0) { fprintf(stderr, "cannot write %s\n", o.out); return 2; }
  fprintf(tl.f, "# force of u_z = 1 in the layer d = 0.05, as a fraction of the exact one, on uniform channel meshes\n");
  fprintf(tl.f, "# z in [-6, 6], R = 1: point sampling at the degree-8 rule (before) and exact integration (now)\n");
  fprintf(tl.f, "# h ntri fraction_sampled fraction_exact\n");
  double hs[] = {0.25, 0.125, 0.0625, 0.03125}, fr[4];
  for (int i = 0; i < 4; i++) layer_fraction(hs[i], &tl, &fr[i]);
  if (vc_table_close(&tl) != 0) return 2;
  /* the defect being fixed: at h_bulk the sampling misses a good part of the layer */
  vc_expect(fabs(fr[0] - 1) > 0.1, "layer: point sampling at h = 0.25 captures %.3f, expected far from 1", fr[0]);

  if (vc_table_open(&tw, o.out, "friction.dat") != 0) { fprintf(stderr, "cannot write %s\n", o.out); return 2; }
  fprintf(tw.f, "# tube R = 1, eta = 1, G = 4, friction layer d = 0.05 with constant k (verify/friction.c)\n");
  fprintf(tw.f, "# relative L2 error of u_z (rho-weighted) and of the flux through z = 0; h = 1 / nr\n\n");
  const double ks[3] = {10, 1000, 1e5};
  for (int i = 0; i < 3; i++) {
    tube T = {1.0, LAYER, 1.0, 4.0, 0, 0, 0, 0, 0, 0};
    vc_die_on(tube_init(&T, ks[i], LAYER) ? PF_ERR_NUMERIC : PF_OK, "tube_init");
    tube_selfcheck(&T);
    flow_result cut[6], al[6];
    flow_series(&T, 0, levels, &tw, cut);
    flow_series(&T, 1, levels, &tw, al);
    flow_assert(&T, cut, al, levels);
  }
  if (vc_table_close(&tw) != 0) return 2;
  printf("friction: %.1f s\n", pf_time() - t0);
  return vc_finish(quick ? "friction --quick" : "friction");
}
