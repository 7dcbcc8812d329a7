/* Manufactured axisymmetric Stokes solutions with variable viscosity, optionally with the
 * Boussinesq-Scriven surface viscous stress of a frozen tanh phase field (sphere or cigar).
 *
 * Domain z in [-1, 1], rho in [0, 1]; u = 0 data on the wall (rho = 1) and left end, axis
 * symmetry (u_rho = 0), manufactured traction on the right end.  The exact velocity comes
 * from the Stokes stream function psi = rho^2 F(z, rho^2), so div u = 0 and u is a smooth 3D
 * field: u_z = 2 F + 2 s F_s is even in rho, u_rho = -rho F_z is odd and vanishes like rho
 * on the axis (s = rho^2):
 *     F(z, s) = sin(1.5 z + 0.5) cos(0.8 s) + 0.3,     p = cos(3 z) exp(-2 s).
 * Plain case: eta = 1 + 0.4 s + 0.3 sin z (a smooth 3D field, 0.7 <= eta <= 1.7), no interface.
 * Surface case: eta = (1 - phi) (1 + 0.25 z) + 2 phi (the solver's phase-field viscosity with
 * a linear outer gradient), nu = 0.6, phi = (1 + tanh(r / (sqrt 2 eps))) / 2 with eps = 0.1
 * (0.2 with --thick, the fast check),
 * r the signed distance to a sphere of radius 0.5 or to a cigar (cap radius 0.5, cylinder half
 * length 0.25; the mesh has lines at z = +-0.25 where its curvature jumps).  The cutoff of
 * |grad phi|* is switched off (grad_cut = 0) so the discrete operator is the smooth one the
 * forcing was derived from.
 * Meshes: nz x nr = (8 x 4) 2^level squares, two triangles each, interior vertices moved by
 * a fixed alternating pattern (perturb_mesh).
 * Forcing: f = -div(2 eta D(u) + |grad phi| S_visc(u)) + grad p with the axisymmetric
 * divergence (div T)_z = d_z T_zz + d_r T_rz + T_rz / r,
 *            (div T)_r = d_z T_zr + d_r T_rr + (T_rr - T_phiphi) / r,
 * evaluated exactly at each quadrature point by Taylor arithmetic (taylor.h).
 * Expected orders (Taylor-Hood P2/P1): velocity L2 3, velocity H1 2, pressure L2 2.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "mesh.h"
#include "pf_util.h"
#include "stokes.h"
#include "taylor.h"
#include "vcommon.h"


typedef enum { CASE_PLAIN, CASE_SPHERE, CASE_CIGAR } mms_case;

typedef struct {
  mms_case kind;
  double eps, nu;
} mms;

static void exact_u(double z0, double r0, taylor *uz, taylor *ur, taylor *p)
{
  taylor z = taylor_var_z(z0), r = taylor_var_r(r0), s = taylor_mul(r, r);
  taylor arg = taylor_add(taylor_scale(z, 1.5), taylor_const(0.5));
  taylor A = taylor_sin(arg), dA = taylor_scale(taylor_cos(arg), 1.5);
  taylor B = taylor_cos(taylor_scale(s, 0.8)), dB = taylor_scale(taylor_sin(taylor_scale(s, 0.8)), -0.8);
  taylor F = taylor_add(taylor_mul(A, B), taylor_const(0.3));
  taylor Fs = taylor_mul(A, dB), Fz = taylor_mul(dA, B);
  *uz = taylor_add(taylor_scale(F, 2), taylor_scale(taylor_mul(s, Fs), 2));
  *ur = taylor_scale(taylor_mul(r, Fz), -1);
  *p = taylor_mul(taylor_cos(taylor_scale(z, 3)), taylor_exp(taylor_scale(s, -2)));
}

/* signed distance, positive inside */
static taylor exact_dist(const mms *c, double z0, double r0)
{
  taylor z = taylor_var_z(z0), r = taylor_var_r(r0);
  double b = c->kind == CASE_CIGAR ? 0.25 : 0.0;
  if (c->kind == CASE_CIGAR && fabs(z0) <= b) return taylor_sub(taylor_const(0.5), r);
  taylor zz = taylor_sub(z, taylor_const(z0 > 0 ? b : -b));
  return taylor_sub(taylor_const(0.5), taylor_sqrt(taylor_add(taylor_mul(zz, zz), taylor_mul(r, r))));
}

static taylor exact_phi(const mms *c, double z0, double r0)
{
  taylor d = exact_dist(c, z0, r0);
  return taylor_scale(taylor_add(taylor_const(1), taylor_tanh(taylor_scale(d, 1 / (sqrt(2.0) * c->eps)))), 0.5);
}

static taylor exact_eta(const mms *c, double z0, double r0)
{
  taylor z = taylor_var_z(z0), r = taylor_var_r(r0);
  if (c->kind == CASE_PLAIN)
    return taylor_add(taylor_const(1), taylor_add(taylor_scale(taylor_mul(r, r), 0.4), taylor_scale(taylor_sin(z), 0.3)));
  taylor ph = exact_phi(c, z0, r0), eta0 = taylor_add(taylor_const(1), taylor_scale(z, 0.25));
  return taylor_add(taylor_mul(taylor_sub(taylor_const(1), ph), eta0), taylor_scale(ph, 2));
}

/* Total deviatoric stress T = 2 eta D(u) + |grad phi| S_visc(u): entries zz, zr, rr, phiphi. */
static void exact_stress(const mms *c, double z0, double r0, taylor T[4], taylor *p)
{
  taylor uz, ur, r = taylor_var_r(r0);
  exact_u(z0, r0, &uz, &ur, p);
  taylor D[4] = {taylor_dz(uz), taylor_scale(taylor_add(taylor_dr(uz), taylor_dz(ur)), 0.5), taylor_dr(ur),
                 taylor_div(ur, r)};
  taylor eta2 = taylor_scale(exact_eta(c, z0, r0), 2);
  for (int k = 0; k < 4; k++) T[k] = taylor_mul(eta2, D[k]);
  if (c->kind == CASE_PLAIN) return;
  taylor ph = exact_phi(c, z0, r0), gz = taylor_dz(ph), gr = taylor_dr(ph);
  taylor ng = taylor_sqrt(taylor_add(taylor_mul(gz, gz), taylor_mul(gr, gr)));
  taylor nz = taylor_div(gz, ng), nr = taylor_div(gr, ng), one = taylor_const(1);
  taylor Pzz = taylor_sub(one, taylor_mul(nz, nz)), Pzr = taylor_scale(taylor_mul(nz, nr), -1),
         Prr = taylor_sub(one, taylor_mul(nr, nr));
  /* P:D and P D P (in-plane block, hoop entry D_phiphi) */
  taylor trP = taylor_add(taylor_add(taylor_mul(Pzz, D[0]), taylor_scale(taylor_mul(Pzr, D[1]), 2)),
                          taylor_add(taylor_mul(Prr, D[2]), D[3]));
  taylor PD[2][2] = {{taylor_add(taylor_mul(Pzz, D[0]), taylor_mul(Pzr, D[1])),
                      taylor_add(taylor_mul(Pzz, D[1]), taylor_mul(Pzr, D[2]))},
                     {taylor_add(taylor_mul(Pzr, D[0]), taylor_mul(Prr, D[1])),
                      taylor_add(taylor_mul(Pzr, D[1]), taylor_mul(Prr, D[2]))}};
  taylor PDP_zz = taylor_add(taylor_mul(PD[0][0], Pzz), taylor_mul(PD[0][1], Pzr));
  taylor PDP_zr = taylor_add(taylor_mul(PD[0][0], Pzr), taylor_mul(PD[0][1], Prr));
  taylor PDP_rr = taylor_add(taylor_mul(PD[1][0], Pzr), taylor_mul(PD[1][1], Prr));
  taylor a = taylor_mul(ng, taylor_scale(trP, 1 - c->nu)), b = taylor_scale(ng, 2 * c->nu);
  T[0] = taylor_add(T[0], taylor_add(taylor_mul(a, Pzz), taylor_mul(b, PDP_zz)));
  T[1] = taylor_add(T[1], taylor_add(taylor_mul(a, Pzr), taylor_mul(b, PDP_zr)));
  T[2] = taylor_add(T[2], taylor_add(taylor_mul(a, Prr), taylor_mul(b, PDP_rr)));
  T[3] = taylor_add(T[3], taylor_add(a, taylor_mul(b, D[3])));
}

static void force(const fe_elem *E, int q, double *f, void *ctx)
{
  const mms *c = ctx;
  double z0 = E->x[q][0], r0 = E->x[q][1];
  taylor T[4], p;
  exact_stress(c, z0, r0, T, &p);
  double divz = taylor_val(taylor_dz(T[0])) + taylor_val(taylor_dr(T[1])) + taylor_val(T[1]) / r0;
  double divr = taylor_val(taylor_dz(T[1])) + taylor_val(taylor_dr(T[2])) + (taylor_val(T[2]) - taylor_val(T[3])) / r0;
  f[0] = -divz + taylor_val(taylor_dz(p));
  f[1] = -divr + taylor_val(taylor_dr(p));
}

/* traction sigma n on the right end, n = e_z: (T_zz - p, T_rz) */
static void traction(const double *x, double *t, void *ctx)
{
  taylor T[4], p;
  exact_stress(ctx, x[0], x[1] > 1e-12 ? x[1] : 1e-12, T, &p);
  t[0] = taylor_val(T[0]) - taylor_val(p);
  t[1] = taylor_val(T[1]);
}

static void velocity(const double *x, double *u, void *ctx)
{
  (void)ctx;
  taylor uz, ur, p;
  exact_u(x[0], x[1], &uz, &ur, &p);
  u[0] = taylor_val(uz);
  u[1] = taylor_val(ur);
}

static double f_uz(const double *x, void *ctx) { double u[2]; velocity(x, u, ctx); return u[0]; }
static double f_ur(const double *x, void *ctx) { double u[2]; velocity(x, u, ctx); return u[1]; }
static double f_p(const double *x, void *ctx)
{
  (void)ctx;
  taylor uz, ur, p;
  exact_u(x[0], x[1], &uz, &ur, &p);
  return taylor_val(p);
}
static void g_uz(const double *x, double *g, void *ctx)
{
  (void)ctx;
  taylor uz, ur, p;
  exact_u(x[0], x[1], &uz, &ur, &p);
  g[0] = uz.c[1];
  g[1] = uz.c[2];
}
static void g_ur(const double *x, double *g, void *ctx)
{
  (void)ctx;
  taylor uz, ur, p;
  exact_u(x[0], x[1], &uz, &ur, &p);
  g[0] = ur.c[1];
  g[1] = ur.c[2];
}
static double f_phi(const double *x, void *ctx) { return taylor_val(exact_phi(ctx, x[0], x[1])); }
static double eta_plain(const double *x, double phi, void *ctx)
{
  (void)phi;
  return taylor_val(exact_eta(ctx, x[0], x[1]));
}

typedef struct { double h; int ndof; double eu, eh1, ep, div, grad; } level_result;

static void solve_level(const mms *c, int level, level_result *res)
{
  mesh_channel geo = {-1.0, 1.0, 1.0, 0.0};
  mesh *m = NULL;
  stokes *S = NULL;
  stokes_params P;
  int nz = 8 << level, nr = 4 << level;
  vc_die_on(mesh_create_channel(&geo, nz, nr, &m), "mesh");
  vc_perturb_structured(m, nr, 2.0 / nz, 0.25);
  vc_die_on(mesh_check(m), "mesh_check");
  int n2 = fe_ndof(m, FE_P2);
  double *uz = malloc(sizeof(double) * n2), *ur = malloc(sizeof(double) * n2), *p = malloc(sizeof(double) * m->nv);
  double *phi = NULL;
  stokes_params_default(&P);
  P.force = force;
  P.force_ctx = (void *)c;
  P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_VELOCITY, 0, velocity, (void *)c};
  P.bc[MESH_WALL] = (stokes_bc){STOKES_BC_VELOCITY, 0, velocity, (void *)c};
  P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_TRACTION, 0, traction, (void *)c};
  if (c->kind == CASE_PLAIN) {
    P.eta_fn = eta_plain;
    P.eta_ctx = (void *)c;
  } else {
    P.eta_in = 2.0;
    P.eta_out_left = 0.75; /* 1 + 0.25 z at z = -1 and z = 1 */
    P.eta_out_right = 1.25;
    P.nu = c->nu;
    P.grad_cut = 0.0;
    phi = malloc(sizeof(double) * n2);
    fe_interpolate(m, FE_P2, f_phi, (void *)c, phi);
  }
  vc_die_on(stokes_create(m, LIN_ORDER_DEFAULT, &S), "stokes_create");
  vc_die_on(stokes_assemble(S, &P, phi), "stokes_assemble");
  vc_die_on(stokes_solve(S, uz, ur, p), "stokes_solve");
  double ez, ezh, er, erh, eph;
  fe_error_norms(m, FE_P2, uz, f_uz, g_uz, (void *)c, 10, &ez, &ezh);
  fe_error_norms(m, FE_P2, ur, f_ur, g_ur, (void *)c, 10, &er, &erh);
  fe_error_norms(m, FE_P1, p, f_p, NULL, (void *)c, 10, &eph, NULL);
  res->h = 2.0 / nz;
  res->ndof = stokes_ndof(S);
  res->eu = hypot(ez, er);
  res->eh1 = hypot(ezh, erh);
  res->ep = eph;
  stokes_div_norm(m, uz, ur, &res->div, &res->grad);
  stokes_destroy(&S);
  mesh_destroy(&m);
  free(uz);
  free(ur);
  free(p);
  free(phi);
}

static void run_case(const mms *c, int levels, const char *out, const char *file)
{
  level_result r[12];
  vc_table t;
  static const char *names[] = {"plain", "sphere", "cigar"};
  if (vc_table_open(&t, out, file) != 0) { fprintf(stderr, "cannot write %s/%s\n", out, file); exit(2); }
  fprintf(t.f, "# axisymmetric Stokes MMS (%s), Taylor-Hood P2/P1, verify/stokes_mms.c\n", names[c->kind]);
  fprintf(t.f, "# h ndof err_u_L2 err_u_H1 err_p_L2 rate_u_L2 rate_u_H1 rate_p_L2 div_L2_over_grad_L2\n");
  for (int l = 0; l < levels; l++) {
    solve_level(c, l, &r[l]);
    double ru = NAN, rh = NAN, rp = NAN;
    if (l > 0) {
      ru = vc_rate(r[l - 1].eu, r[l].eu, r[l - 1].h, r[l].h);
      rh = vc_rate(r[l - 1].eh1, r[l].eh1, r[l - 1].h, r[l].h);
      rp = vc_rate(r[l - 1].ep, r[l].ep, r[l - 1].h, r[l].h);
    }
    fprintf(t.f, "%.6e %d %.6e %.6e %.6e %.3f %.3f %.3f %.3e\n", r[l].h, r[l].ndof, r[l].eu, r[l].eh1, r[l].ep, ru,
            rh, rp, r[l].div / r[l].grad);
    printf("%-6s h=%.5f ndof=%7d  |u|L2=%.3e (%.2f)  |u|H1=%.3e (%.2f)  |p|L2=%.3e (%.2f)  |div u|/|grad u|=%.2e\n",
           names[c->kind], r[l].h, r[l].ndof, r[l].eu, ru, r[l].eh1, rh, r[l].ep, rp, r[l].div / r[l].grad);
    fflush(stdout);
  }
  if (vc_table_close(&t) != 0) { fprintf(stderr, "cannot write %s/%s\n", out, file); exit(2); }
  int L = levels - 1;
  double ru = vc_rate(r[L - 1].eu, r[L].eu, r[L - 1].h, r[L].h), rh = vc_rate(r[L - 1].eh1, r[L].eh1, r[L - 1].h, r[L].h),
         rp = vc_rate(r[L - 1].ep, r[L].ep, r[L - 1].h, r[L].h);
  double rd = vc_rate(r[L - 1].div / r[L - 1].grad, r[L].div / r[L].grad, r[L - 1].h, r[L].h);
  vc_expect(fabs(ru - 3) <= 0.15, "%s: velocity L2 order %.3f, expected 3 +- 0.15", names[c->kind], ru);
  vc_expect(fabs(rh - 2) <= 0.15, "%s: velocity H1 order %.3f, expected 2 +- 0.15", names[c->kind], rh);
  vc_expect(fabs(rp - 2) <= 0.15, "%s: pressure L2 order %.3f, expected 2 +- 0.15", names[c->kind], rp);
  /* Taylor-Hood is not pointwise divergence free; its divergence is a consistency error of the
   * velocity gradient and must fall at the H1 rate. */
  vc_expect(rd >= 1.85, "%s: |div u_h| / |grad u_h| falls with order %.3f, expected >= 1.85", names[c->kind], rd);
  vc_expect(r[L].div / r[L].grad < 1e-3, "%s: |div u_h| / |grad u_h| = %.2e on the finest mesh, expected < 1e-3",
            names[c->kind], r[L].div / r[L].grad);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--surface", "--thick", NULL};
  vc_opts o = {"reports/verify", 5, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--surface [--thick]] [--levels N] [--out DIR]");
  if (o.flags & 1) {
    /* --thick: eps = 0.2 reaches the asymptotic range on coarser meshes (fast check) */
    double eps = (o.flags & 2) ? 0.2 : 0.1;
    mms sphere = {CASE_SPHERE, eps, 0.6}, cigar = {CASE_CIGAR, eps, 0.6};
    run_case(&sphere, o.levels, o.out, "stokes_surface_mms_sphere.dat");
    run_case(&cigar, o.levels, o.out, "stokes_surface_mms.dat");
  } else {
    mms plain = {CASE_PLAIN, 0, 0};
    run_case(&plain, o.levels, o.out, "stokes_mms.dat");
  }
  return vc_finish(o.flags & 1 ? "stokes_surface_mms" : "stokes_mms");
}
