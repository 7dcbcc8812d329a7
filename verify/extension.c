/* Velocity-extension asymptotics (solver/extension.h, paper Appendix "Asymptotic Analysis"):
 * for a prescribed smooth u and a tanh phase field of width eps, the extension v should satisfy
 * v = u on the interface and n . grad v = 0 across it as eps -> 0.
 *   u = (sin z + 0.5 rho^2, 0.5 rho cos z)  (u_rho odd in rho),
 *   phi = (1 + tanh(r / (sqrt 2 eps))) / 2, r the signed distance to a sphere (radius 0.6) or to a
 *   cigar (cap radius 0.5, cylinder half length 0.4), channel z in [-2, 2], R = 1;
 *   adaptive mesh with h_int = eps / 4, eps = 0.08, 0.04, 0.02, 0.01.
 * err_v_minus_u: max over the phi = 1/2 contour (segment midpoints) of |v - u|;
 * err_normal_derivative: the rho-weighted RMS of |n . grad v| over the band 0.05 < phi < 0.95,
 * both relative to max |u| (= about 1).  Table reports/verify/extension.dat.
 * Orders are asserted between eps = 0.04 and 0.02; at eps = 0.01 both errors level off (see
 * the comment at the assertions). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "adapt.h"
#include "contour.h"
#include "extension.h"
#include "fe.h"
#include "locate.h"
#include "pf_util.h"
#include "vcommon.h"

typedef struct { int cigar; double eps; } shape;

static double dist(const shape *s, const double *x)
{
  if (!s->cigar) return 0.6 - hypot(x[0], x[1]);
  double dz = fabs(x[0]) > 0.4 ? fabs(x[0]) - 0.4 : 0.0;
  return 0.5 - hypot(dz, x[1]);
}

static double phi_fn(const double *x, void *ctx)
{
  const shape *s = ctx;
  return 0.5 * (1 + tanh(dist(s, x) / (sqrt(2.0) * s->eps)));
}
static double uz_fn(const double *x, void *ctx) { (void)ctx; return sin(x[0]) + 0.5 * x[1] * x[1]; }
static double ur_fn(const double *x, void *ctx) { (void)ctx; return 0.5 * x[1] * cos(x[0]); }

typedef struct { double eps, h; int ndof; double ev, edn; } row;

static void solve(const shape *s, row *r)
{
  mesh_channel geo = {-2, 2, 1, 0};
  adapt_params ap;
  adapt_params_default(&ap);
  ap.eps = s->eps;
  ap.h_int = s->eps / 4;
  mesh *macro = NULL, *m = NULL;
  vc_die_on(adapt_macro(&geo, 0.25, &macro), "macro");
  adapt_interface itf = {NULL, phi_fn, (void *)s};
  vc_die_on(adapt_build(macro, &itf, &ap, &m), "adapt");
  int n2 = fe_ndof(m, FE_P2);
  double *phi = malloc(sizeof(double) * n2), *uz = malloc(sizeof(double) * n2), *ur = malloc(sizeof(double) * n2);
  double *vz = malloc(sizeof(double) * n2), *vr = malloc(sizeof(double) * n2);
  fe_interpolate(m, FE_P2, phi_fn, (void *)s, phi);
  fe_interpolate(m, FE_P2, uz_fn, NULL, uz);
  fe_interpolate(m, FE_P2, ur_fn, NULL, ur);
  ext *e = NULL;
  ext_params P;
  ext_params_default(&P);
  vc_die_on(ext_create(m, &e), "ext_create");
  vc_die_on(ext_solve(e, &P, phi, uz, ur, vz, vr), "ext_solve");
  /* |v - u| on the contour */
  contour *c = NULL;
  locator *L = NULL;
  vc_die_on(contour_create(m, phi, 0.5, &c), "contour");
  vc_die_on(locate_create(m, &L), "locate");
  double ev = 0;
  for (int i = 0; i < c->n; i++) {
    double x[2] = {0.5 * (c->seg[4 * i] + c->seg[4 * i + 2]), 0.5 * (c->seg[4 * i + 1] + c->seg[4 * i + 3])}, a, b;
    locate_eval(L, FE_P2, vz, x, &a);
    locate_eval(L, FE_P2, vr, x, &b);
    ev = fmax(ev, hypot(a - uz_fn(x, NULL), b - ur_fn(x, NULL)));
  }
  /* RMS of n . grad v over the band */
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  int d[6];
  double pl[6], zl[6], rl[6], s2 = 0, vol = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]], zl[i] = vz[d[i]], rl[i] = vr[d[i]];
    for (int k = 0; k < E.nq; k++) {
      double p = fe_eval(&E, FE_P2, pl, k);
      if (p <= 0.05 || p >= 0.95) continue;
      double g[2], gz[2], gr[2];
      fe_eval_grad(&E, FE_P2, pl, k, g);
      fe_eval_grad(&E, FE_P2, zl, k, gz);
      fe_eval_grad(&E, FE_P2, rl, k, gr);
      double ng = hypot(g[0], g[1]), n0 = g[0] / ng, n1 = g[1] / ng;
      double dz = n0 * gz[0] + n1 * gz[1], dr = n0 * gr[0] + n1 * gr[1];
      s2 += E.w[k] * (dz * dz + dr * dr);
      vol += E.w[k];
    }
  }
  r->eps = s->eps;
  r->h = ap.h_int;
  r->ndof = n2;
  r->ev = ev;
  r->edn = sqrt(s2 / vol);
  ext_destroy(&e);
  contour_destroy(&c);
  locate_destroy(&L);
  mesh_destroy(&m);
  mesh_destroy(&macro);
  free(phi); free(uz); free(ur); free(vz); free(vr);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  double eps[] = {0.08, 0.04, 0.02, 0.01};
  int ne = (o.flags & 1) ? 3 : 4;
  vc_table t;
  if (vc_table_open(&t, o.out, "extension.dat") != 0) return 2;
  fprintf(t.f, "# velocity extension asymptotics (verify/extension.c); h_int = eps/4\n");
  fprintf(t.f, "# shape eps h_int err_v_minus_u err_normal_derivative rate_v rate_dn ndof_p2\n");
  for (int cg = 0; cg < 2; cg++) {
    row r[4];
    const char *name = cg ? "cigar" : "sphere";
    for (int k = 0; k < ne; k++) {
      shape s = {cg, eps[k]};
      solve(&s, &r[k]);
      double rv = k ? vc_rate(r[k - 1].ev, r[k].ev, r[k - 1].eps, r[k].eps) : NAN;
      double rd = k ? vc_rate(r[k - 1].edn, r[k].edn, r[k - 1].eps, r[k].eps) : NAN;
      fprintf(t.f, "%s %.4f %.5f %.4e %.4e %.3f %.3f %d\n", name, r[k].eps, r[k].h, r[k].ev, r[k].edn, rv, rd,
              r[k].ndof);
      printf("%-6s eps=%.3f h_int=%.4f ndof=%7d  max|v-u| on Gamma=%.3e (%.2f)  rms|n.grad v|=%.3e (%.2f)\n", name,
             r[k].eps, r[k].h, r[k].ndof, r[k].ev, rv, r[k].edn, rd);
      fflush(stdout);
    }
    fprintf(t.f, "\n\n");
    /* asserted from eps = 0.04 to 0.02; below, at fixed h_int / eps = 1/4, both errors level off
     * near 2e-3 and 6e-4 (reported in the table, a known limitation: they fall further with a
     * smaller diffusion floor or a finer h_int / eps, so they are not the eps error) */
    double rv = vc_rate(r[1].ev, r[2].ev, r[1].eps, r[2].eps), rd = vc_rate(r[1].edn, r[2].edn, r[1].eps, r[2].eps);
    vc_expect(rv >= 0.8, "%s: |v - u| on the interface falls with order %.2f in eps (0.04 to 0.02), expected >= 0.8", name, rv);
    vc_expect(rd >= 0.8, "%s: |n . grad v| in the band falls with order %.2f in eps (0.04 to 0.02), expected >= 0.8", name, rd);
    vc_expect(r[2].ev < 5e-3, "%s: |v - u| = %.2e on the interface at eps = 0.02, expected < 5e-3", name, r[2].ev);
  }
  if (vc_table_close(&t) != 0) return 2;
  return vc_finish("extension");
}
