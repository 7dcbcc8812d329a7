/* Adaptive resolution of the tanh profile of the paper's cigar cell (length 3.24, height 1.84:
 * cap radius a = 0.92, cylinder half length b = 0.70) at eps = 0.02 in the channel z in
 * [-6, 6], R = 1, h_bulk = 0.25:
 *     phi = (1 + tanh(r / (sqrt 2 eps))) / 2,  r = a - dist(x, segment [-b, b] on the axis).
 * The mesh is built by repeated interpolate, mark, refine (adapt.h) for h_int = 0.25 2^{-k/2},
 * k = 6 .. 11 (0.03125 down to the paper's 5.52e-3), and the P2 interpolant is compared with
 * phi: the grading scales with h_int, so the errors should fall like h_int^3 (L2) and h_int^2
 * (H1 seminorm), rho-weighted.  Table: reports/verify/mesh_tanh.dat. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "adapt.h"
#include "fe.h"
#include "pf_util.h"
#include "vcommon.h"

typedef struct { double a, b, eps; } cigar;

static double dist_in(const cigar *c, const double *x, double *g)
{
  double dz = fabs(x[0]) > c->b ? fabs(x[0]) - c->b : 0.0, s = x[0] >= 0 ? 1 : -1;
  double q = hypot(dz, x[1]);
  if (g) {
    g[0] = q > 0 ? -s * dz / q : 0;
    g[1] = q > 0 ? -x[1] / q : -1;
  }
  return c->a - q;
}

static double phi_exact(const double *x, void *ctx)
{
  const cigar *c = ctx;
  return 0.5 * (1 + tanh(dist_in(c, x, NULL) / (sqrt(2.0) * c->eps)));
}

static void phi_grad(const double *x, double *g, void *ctx)
{
  const cigar *c = ctx;
  double gr[2], r = dist_in(c, x, gr), th = tanh(r / (sqrt(2.0) * c->eps));
  double f = 0.5 * (1 - th * th) / (sqrt(2.0) * c->eps);
  g[0] = f * gr[0];
  g[1] = f * gr[1];
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  int kmax = (o.flags & 1) ? 9 : 11;
  mesh_channel geo = {-6.0, 6.0, 1.0, 0.0};
  cigar cell = {0.92, 0.70, 0.02};
  adapt_params ap;
  adapt_params_default(&ap);
  ap.eps = cell.eps;
  mesh *macro = NULL;
  vc_die_on(adapt_macro(&geo, ap.h_bulk, &macro), "adapt_macro");
  vc_table t;
  if (vc_table_open(&t, o.out, "mesh_tanh.dat") != 0) { fprintf(stderr, "cannot write %s\n", o.out); return 2; }
  fprintf(t.f, "# P2 interpolation of the cigar's tanh profile on adaptive NVB meshes, eps = 0.02 (verify/mesh_tanh.c)\n");
  fprintf(t.f, "# h_int ntri ndof_p2 err_phi_L2 err_phi_H1 rate_L2 rate_H1 build_s\n");
  double h[16], e0[16], e1[16];
  int n = 0;
  for (int k = 6; k <= kmax; k++, n++) {
    ap.h_int = 0.25 * pow(2.0, -0.5 * k);
    mesh *m = NULL;
    adapt_interface itf = {NULL, phi_exact, &cell};
    double t0 = pf_time();
    vc_die_on(adapt_build(macro, &itf, &ap, &m), "adapt_build");
    double tb = pf_time() - t0;
    vc_die_on(mesh_check(m), "mesh_check");
    int n2 = fe_ndof(m, FE_P2);
    double *phi = malloc(sizeof(double) * n2);
    fe_interpolate(m, FE_P2, phi_exact, &cell, phi);
    fe_error_norms(m, FE_P2, phi, phi_exact, phi_grad, &cell, 8, &e0[n], &e1[n]);
    h[n] = ap.h_int;
    double r0 = n ? vc_rate(e0[n - 1], e0[n], h[n - 1], h[n]) : NAN, r1 = n ? vc_rate(e1[n - 1], e1[n], h[n - 1], h[n]) : NAN;
    fprintf(t.f, "%.5e %d %d %.4e %.4e %.3f %.3f %.3f\n", h[n], m->nt, n2, e0[n], e1[n], r0, r1, tb);
    printf("h_int=%.5f ntri=%7d ndof_p2=%7d  L2=%.3e (%.2f)  H1=%.3e (%.2f)  build %.2f s\n", h[n], m->nt, n2, e0[n],
           r0, e1[n], r1, tb);
    fflush(stdout);
    free(phi);
    mesh_destroy(&m);
  }
  if (vc_table_close(&t) != 0) return 2;
  /* Two bisections halve h: rates over pairs of levels smooth the odd/even alternation. */
  double r0 = vc_rate(e0[n - 3], e0[n - 1], h[n - 3], h[n - 1]), r1 = vc_rate(e1[n - 3], e1[n - 1], h[n - 3], h[n - 1]);
  vc_expect(fabs(r0 - 3) <= 0.3, "L2 order %.3f over the last two halvings of h_int, expected 3 +- 0.3", r0);
  vc_expect(fabs(r1 - 2) <= 0.2, "H1 order %.3f over the last two halvings of h_int, expected 2 +- 0.2", r1);
  mesh_destroy(&macro);
  return vc_finish("mesh_tanh");
}
