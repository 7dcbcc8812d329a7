/* Manufactured solutions of the Cahn-Hilliard step (solver/physics/cahn_hilliard.h) on fixed meshes.
 *
 * Domain z in [-1, 1], rho in [0, 1]; natural boundary conditions everywhere (the exact
 * fields have zero normal derivatives on z = +-1 and rho = 1; on the axis by symmetry):
 *   phi = 0.88 + 0.08 cos(pi z) cos(pi s) g(t),  mu = 0.3 sin(pi z / 2) cos(pi s) (1 + t),  s = rho^2,
 * (phi stays in [0.8, 0.96], outside the spinodal interval where W'' < 0: a steady state there
 * would be dynamically unstable and the fixed-point iteration below would not settle),
 * advected by v = (0.4 cos(z) , 0.3 rho), eps = 0.2, M = 0.1, beta = 0.
 * Sources (strong form; L = d_zz + d_rr for the planar div(M grad mu), Lap_axi otherwise):
 *   f_phi = phi_t + v . grad phi - M L mu,
 *   f_mu  = mu + eps Lap_axi phi - W'(phi) / eps,
 * derived by Taylor arithmetic (taylor.h).
 * Space: g = 1 (stationary); with dt = 1e8 the time term vanishes and each step is a Newton
 * step of the stationary problem (W' is linearised about the previous iterate), repeated from
 * the interpolant until the change is below 1e-12; 5 levels of perturbed structured meshes; expected L2 orders 3 (phi and mu).
 * Time: g = cos(3 t) (not linear in t, which backward Euler would integrate exactly), fixed mesh, dt = 0.1 / 2^k to t = 0.4; backward Euler with the linearised
 * double well: order 1 (level 3 mesh); BDF2 with the extrapolated linearisation, started by one
 * backward Euler step: order 2 (level 4 mesh, so the spatial error stays below the temporal one).
 * Tables reports/verify/ch_mms.dat (space), ch_mms_time.dat and ch_mms_time_bdf2.dat. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cahn_hilliard.h"
#include "fe.h"
#include "mesh.h"
#include "pf_util.h"
#include "taylor.h"
#include "vcommon.h"

typedef struct {
  int planar, timedep, bdf2;
  double t, eps, M;
} chm;

static taylor g_of(const chm *c, double t) { return taylor_const(c->timedep ? cos(3 * t) : 1.0); }

static void exact(const chm *c, double z0, double r0, double t, taylor *phi, taylor *mu)
{
  taylor z = taylor_var_z(z0), r = taylor_var_r(r0), s = taylor_mul(r, r);
  taylor cs = taylor_cos(taylor_scale(s, PF_PI));
  *phi = taylor_add(taylor_const(0.88), taylor_scale(taylor_mul(taylor_mul(taylor_cos(taylor_scale(z, PF_PI)), cs), g_of(c, t)), 0.08));
  *mu = taylor_scale(taylor_mul(taylor_sin(taylor_scale(z, PF_PI / 2)), cs), 0.3 * (1 + t));
}

static void velocity(const double *x, double *v)
{
  v[0] = 0.4 * cos(x[0]);
  v[1] = 0.3 * x[1];
}

static void source(const double *x, double *f, void *ctx)
{
  const chm *c = ctx;
  double r0 = x[1];
  taylor phi, mu;
  exact(c, x[0], r0, c->t, &phi, &mu);
  double v[2];
  velocity(x, v);
  double lap_axi_phi = taylor_val(taylor_dz(taylor_dz(phi))) + taylor_val(taylor_dr(taylor_dr(phi))) + taylor_val(taylor_dr(phi)) / r0;
  double L_mu = taylor_val(taylor_dz(taylor_dz(mu))) + taylor_val(taylor_dr(taylor_dr(mu)));
  if (!c->planar) L_mu += taylor_val(taylor_dr(mu)) / r0;
  double phi_t = c->timedep ? -0.24 * sin(3 * c->t) * cos(PF_PI * x[0]) * cos(PF_PI * r0 * r0) : 0.0;
  double p = taylor_val(phi);
  f[0] = phi_t + v[0] * phi.c[1] + v[1] * phi.c[2] - c->M * L_mu;
  f[1] = taylor_val(mu) + c->eps * lap_axi_phi - ch_dW(p) / c->eps;
}

static double f_phi(const double *x, void *ctx)
{
  const chm *c = ctx;
  taylor phi, mu;
  exact(c, x[0], x[1], c->t, &phi, &mu);
  return taylor_val(phi);
}

static double f_mu(const double *x, void *ctx)
{
  const chm *c = ctx;
  taylor phi, mu;
  exact(c, x[0], x[1], c->t, &phi, &mu);
  return taylor_val(mu);
}

static double fv_z(const double *x, void *ctx) { (void)ctx; double v[2]; velocity(x, v); return v[0]; }
static double fv_r(const double *x, void *ctx) { (void)ctx; double v[2]; velocity(x, v); return v[1]; }

typedef struct { double h, dt; int ndof; double ephi, emu; } result;

/* Run to t_end with steps dt (stationary: until the steady state) on level l. */
static void run(chm *c, int level, double dt, double t_end, result *res)
{
  mesh_channel geo = {-1.0, 1.0, 1.0, 0.0};
  mesh *m = NULL;
  ch *S = NULL;
  int nz = 8 << level, nr = 4 << level;
  vc_die_on(mesh_create_channel(&geo, nz, nr, &m), "mesh");
  vc_perturb_structured(m, nr, 2.0 / nz, 0);
  int n2 = fe_ndof(m, FE_P2);
  double *phi = malloc(sizeof(double) * n2), *po = malloc(sizeof(double) * n2), *mu = malloc(sizeof(double) * n2);
  double *vz = malloc(sizeof(double) * n2), *vr = malloc(sizeof(double) * n2), *po2 = malloc(sizeof(double) * n2);
  fe_interpolate(m, FE_P2, fv_z, NULL, vz);
  fe_interpolate(m, FE_P2, fv_r, NULL, vr);
  c->t = 0;
  fe_interpolate(m, FE_P2, f_phi, c, po);
  ch_params P;
  ch_params_default(&P);
  P.M = c->M;
  P.eps = c->eps;
  P.beta = 0;
  P.dt = dt;
  P.planar_mu = c->planar;
  P.wall = CH_WALL_NATURAL;
  P.source = source;
  P.source_ctx = c;
  vc_die_on(ch_create(m, LIN_ORDER_DEFAULT, &S), "ch_create");
  int nsteps = c->timedep ? (int)lround(t_end / dt) : 30;
  for (int k = 1; k <= nsteps; k++) {
    if (c->timedep) c->t = k * dt;
    /* BDF2 from the second step on (the first is backward Euler) */
    vc_die_on(ch_step(S, &P, po, c->bdf2 && k > 1 ? po2 : NULL, vz, vr, phi, mu), "ch_step");
    double dmax = 0;
    for (int i = 0; i < n2; i++) dmax = fmax(dmax, fabs(phi[i] - po[i]));
    memcpy(po2, po, sizeof(double) * n2);
    memcpy(po, phi, sizeof(double) * n2);
    if (!c->timedep && dmax < 1e-12) break;
    if (!c->timedep && k == nsteps) fprintf(stderr, "ch_mms: level %d: no steady state after %d steps (last change %.2e)\n", level, k, dmax);
  }
  fe_error_norms(m, FE_P2, phi, f_phi, NULL, c, 10, &res->ephi, NULL);
  fe_error_norms(m, FE_P2, mu, f_mu, NULL, c, 10, &res->emu, NULL);
  res->h = 2.0 / nz;
  res->dt = dt;
  res->ndof = 2 * n2;
  ch_destroy(&S);
  mesh_destroy(&m);
  free(phi); free(po); free(po2); free(mu); free(vz); free(vr);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--axisymmetric", NULL};
  vc_opts o = {"reports/verify", 5, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--axisymmetric] [--levels N] [--out DIR]");
  chm c = {!(o.flags & 1), 0, 0, 0, 0.2, 0.1};
  const char *op = c.planar ? "planar" : "axisymmetric";
  result r[12];
  vc_table t;
  char name[64];
  snprintf(name, sizeof name, "ch_mms%s.dat", c.planar ? "" : "_axi");
  if (vc_table_open(&t, o.out, name) != 0) return 2;
  fprintf(t.f, "# Cahn-Hilliard MMS in space (%s div(M grad mu)), verify/ch_mms.c\n# h ndof err_phi_L2 err_mu_L2 rate_phi rate_mu\n", op);
  for (int l = 0; l < o.levels; l++) {
    run(&c, l, 1e8, 0, &r[l]);
    double rp = l ? vc_rate(r[l - 1].ephi, r[l].ephi, r[l - 1].h, r[l].h) : NAN;
    double rm = l ? vc_rate(r[l - 1].emu, r[l].emu, r[l - 1].h, r[l].h) : NAN;
    fprintf(t.f, "%.5e %d %.4e %.4e %.3f %.3f\n", r[l].h, r[l].ndof, r[l].ephi, r[l].emu, rp, rm);
    printf("space %s h=%.5f ndof=%6d  |phi|L2=%.3e (%.2f)  |mu|L2=%.3e (%.2f)\n", op, r[l].h, r[l].ndof, r[l].ephi, rp, r[l].emu, rm);
    fflush(stdout);
  }
  if (vc_table_close(&t) != 0) return 2;
  int L = o.levels - 1;
  double rp = vc_rate(r[L - 1].ephi, r[L].ephi, r[L - 1].h, r[L].h), rm = vc_rate(r[L - 1].emu, r[L].emu, r[L - 1].h, r[L].h);
  vc_expect(fabs(rp - 3) <= 0.2, "%s: phi L2 order %.3f, expected 3 +- 0.2", op, rp);
  vc_expect(fabs(rm - 3) <= 0.2, "%s: mu L2 order %.3f, expected 3 +- 0.2", op, rm);

  /* time: backward Euler (order 1), then BDF2 (order 2; numerics.time_scheme = bdf2) */
  c.timedep = 1;
  for (c.bdf2 = 0; c.bdf2 <= 1; c.bdf2++) {
    const char *sch = c.bdf2 ? "BDF2" : "backward Euler";
    snprintf(name, sizeof name, "ch_mms_time%s%s.dat", c.bdf2 ? "_bdf2" : "", c.planar ? "" : "_axi");
    if (vc_table_open(&t, o.out, name) != 0) return 2;
    fprintf(t.f, "# Cahn-Hilliard MMS in time (%s, %s), level %d mesh, t_end = 0.4\n# dt err_phi_L2 err_mu_L2 rate_phi rate_mu\n",
            op, sch, c.bdf2 ? 4 : 3);
    result rt[5];
    for (int k = 0; k < 4; k++) {
      run(&c, c.bdf2 ? 4 : 3, 0.1 / (1 << k), 0.4, &rt[k]);
      double a = k ? vc_rate(rt[k - 1].ephi, rt[k].ephi, rt[k - 1].dt, rt[k].dt) : NAN;
      double b = k ? vc_rate(rt[k - 1].emu, rt[k].emu, rt[k - 1].dt, rt[k].dt) : NAN;
      fprintf(t.f, "%.5e %.4e %.4e %.3f %.3f\n", rt[k].dt, rt[k].ephi, rt[k].emu, a, b);
      printf("time  %s %s dt=%.5f  |phi|L2=%.3e (%.2f)  |mu|L2=%.3e (%.2f)\n", op, sch, rt[k].dt, rt[k].ephi, a, rt[k].emu, b);
    }
    if (vc_table_close(&t) != 0) return 2;
    double rtp = vc_rate(rt[2].ephi, rt[3].ephi, rt[2].dt, rt[3].dt), want = c.bdf2 ? 2 : 1;
    vc_expect(fabs(rtp - want) <= 0.15, "%s, %s: phi order in dt %.3f, expected %g +- 0.15", op, sch, rtp, want);
  }
  return vc_finish("ch_mms");
}
