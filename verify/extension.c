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
 * the comment at the assertions).
 *
 * Wall study (table extension_wall.dat): the Fig. 2 cell (cap radius 0.92, cylinder half length
 * 0.70) in the channel of radius 1, so that a film of d = 0.08 separates the interface from
 * the wall, u = (1 - rho^2, 0) (no slip on the wall).  On the cylindrical part of the
 * interface, |z| < 0.7, the extension should still give v = u.  With v = 0 on the wall
 * (EXT_WALL_NOSLIP) it cannot: across the film the operator is
 * |grad phi| (v - u) = (|grad phi| v')', whose tail solution v = A + B exp(k s), k = sqrt 2/eps,
 * drains a flux (2/eps^2) exp(-sqrt 2 d/eps) A out of the interface.  Where |grad phi| falls below
 * the diffusion floor d_f = 0.1, that is beyond s_f = (eps/sqrt 2) ln(sqrt 2/(d_f eps)), the
 * normal diffusion is d_f and v is linear out to the wall, a further flux d_f A/(d - s_f) if
 * s_f < d.  So on the interface
 *   v/u = 1/(1 + F),  F = (2/eps^2) exp(-sqrt 2 d/eps) + [s_f < d] d_f/(d - s_f)
 * (F = 74, 17.5 and 3.7 at eps = 0.04, 0.02 and 0.01; s_f = 0.17, 0.093, 0.051).  Asserted: with
 * the natural wall condition (EXT_WALL_FREE) and with v_rho = 0 only (EXT_WALL_NORMAL),
 * |v_z/u_z - 1| < 0.05 on the cylinder; with v = 0, v_z/u_z within a factor 1.5 of 1/(1 + F),
 * which is the defect this study documents (docs/decisions.md, 2). */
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

typedef struct { int cigar; double eps; } shape; /* cigar 2: the Fig. 2 cell of the wall study */

static double dist(const shape *s, const double *x)
{
  if (!s->cigar) return 0.6 - hypot(x[0], x[1]);
  if (s->cigar == 2) {
    double dz = fabs(x[0]) > 0.7 ? fabs(x[0]) - 0.7 : 0.0;
    return 0.92 - hypot(dz, x[1]);
  }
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

typedef struct { double eps, h; int ndof, npts; double ev, edn; } row;

static double uzw_fn(const double *x, void *ctx) { (void)ctx; return 1 - x[1] * x[1]; }
static double zero_fn(const double *x, void *ctx) { (void)x; (void)ctx; return 0; }

/* One extension problem: the adaptive mesh of the shape in the channel z in [-zh, zh], u
 * interpolated from (fz, fr), v solved with the wall condition `wall`, the phi = 1/2 contour and
 * a point locator. */
typedef struct {
  mesh *macro, *m;
  int n2;
  double *phi, *uz, *ur, *vz, *vr;
  ext *e;
  contour *c;
  locator *L;
} prob;

typedef double (*field_fn)(const double *x, void *ctx);

static void prob_setup(const shape *s, double zh, field_fn fz, field_fn fr, ext_wall wall, prob *p)
{
  mesh_channel geo = {-zh, zh, 1, 0};
  adapt_params ap;
  adapt_params_default(&ap);
  ap.eps = s->eps;
  ap.h_int = s->eps / 4;
  p->macro = p->m = NULL;
  vc_die_on(adapt_macro(&geo, 0.25, &p->macro), "macro");
  adapt_interface itf = {NULL, phi_fn, (void *)s};
  vc_die_on(adapt_build(p->macro, &itf, &ap, &p->m), "adapt");
  int n2 = p->n2 = fe_ndof(p->m, FE_P2);
  p->phi = malloc(sizeof(double) * n2), p->uz = malloc(sizeof(double) * n2), p->ur = malloc(sizeof(double) * n2);
  p->vz = malloc(sizeof(double) * n2), p->vr = malloc(sizeof(double) * n2);
  fe_interpolate(p->m, FE_P2, phi_fn, (void *)s, p->phi);
  fe_interpolate(p->m, FE_P2, fz, NULL, p->uz);
  fe_interpolate(p->m, FE_P2, fr, NULL, p->ur);
  ext_params P;
  ext_params_default(&P);
  P.wall = wall;
  p->e = NULL;
  vc_die_on(ext_create(p->m, &p->e), "ext_create");
  vc_die_on(ext_solve(p->e, &P, p->phi, p->uz, p->ur, p->vz, p->vr), "ext_solve");
  p->c = NULL;
  p->L = NULL;
  vc_die_on(contour_create(p->m, p->phi, 0.5, &p->c), "contour");
  vc_die_on(locate_create(p->m, &p->L), "locate");
}

static void prob_free(prob *p)
{
  ext_destroy(&p->e);
  contour_destroy(&p->c);
  locate_destroy(&p->L);
  mesh_destroy(&p->m);
  mesh_destroy(&p->macro);
  free(p->phi); free(p->uz); free(p->ur); free(p->vz); free(p->vr);
}

/* Wall study: min and max of v_z/u_z over the *npts midpoints of the phi = 1/2 contour where
 * |z| < 0.7 (the cylinder). */
static void solve_wall(double eps, ext_wall wall, double *rmin, double *rmax, int *ndof, int *npts)
{
  shape s = {2, eps};
  prob p;
  prob_setup(&s, 3, uzw_fn, zero_fn, wall, &p);
  *rmin = INFINITY;
  *rmax = -INFINITY;
  *npts = 0;
  for (int i = 0; i < p.c->n; i++) {
    const double *sg = p.c->seg + 4 * i;
    double x[2] = {0.5 * (sg[0] + sg[2]), 0.5 * (sg[1] + sg[3])}, a;
    if (fabs(x[0]) >= 0.7) continue;
    ++*npts;
    locate_eval(p.L, FE_P2, p.vz, x, &a);
    double r = a / uzw_fn(x, NULL);
    *rmin = fmin(*rmin, r);
    *rmax = fmax(*rmax, r);
  }
  *ndof = p.n2;
  prob_free(&p);
}

static void solve(const shape *s, row *r)
{
  prob p;
  prob_setup(s, 2, uz_fn, ur_fn, EXT_WALL_FREE, &p);
  const mesh *m = p.m;
  const double *phi = p.phi, *vz = p.vz, *vr = p.vr;
  contour *c = p.c;
  locator *L = p.L;
  /* |v - u| on the contour */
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
  r->h = s->eps / 4;
  r->ndof = p.n2;
  r->npts = c->n;
  r->ev = ev;
  r->edn = sqrt(s2 / vol);
  prob_free(&p);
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
      /* max |v - u| over no points would be 0: at least one per 2 h_int of the sphere's arc 0.6 pi
       * (the cigar's is longer) */
      int npmin = (int)(0.6 * 3.14159 / (2 * r[k].h));
      vc_expect(r[k].npts >= npmin, "%s eps=%.2f: %d contour points, expected at least %d", name, r[k].eps, r[k].npts,
                npmin);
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

  /* wall study */
  if (vc_table_open(&t, o.out, "extension_wall.dat") != 0) return 2;
  fprintf(t.f, "# extension next to a no-slip wall (verify/extension.c): Fig. 2 cell, film d = 0.08, u_z = 1 - rho^2;\n"
               "# v_z/u_z on the cylindrical part of the interface; predicted for wall = noslip: 1/(1 + F),\n"
               "# F = (2/eps^2) exp(-sqrt(2) d/eps) + [s_f < d] d_f/(d - s_f), d_f = 0.1 the diffusion floor; h_int = eps/4\n");
  fprintf(t.f, "# wall eps ndof_p2 vz_over_uz_min vz_over_uz_max predicted_noslip\n");
  static const char *const wname[] = {"noslip", "normal", "free"};
  double weps[] = {0.04, 0.02, 0.01};
  int nwe = (o.flags & 1) ? 2 : 3;
  for (int w = 0; w < 3; w++) {
    for (int k = 0; k < nwe; k++) {
      ext_params P0;
      ext_params_default(&P0);
      const double d = 0.08, df = P0.d_floor; /* the diffusion floor the solves use */
      double sf = weps[k] / sqrt(2.0) * log(sqrt(2.0) / (df * weps[k]));
      double F = 2 / (weps[k] * weps[k]) * exp(-sqrt(2.0) * d / weps[k]) + (sf < d ? df / (d - sf) : 0);
      double rmin, rmax, pred = 1 / (1 + F);
      int nd, np;
      solve_wall(weps[k], (ext_wall)w, &rmin, &rmax, &nd, &np);
      fprintf(t.f, "%s %.3f %d %.4e %.4e %.4e\n", wname[w], weps[k], nd, rmin, rmax, pred);
      printf("wall=%-6s eps=%.3f ndof=%7d  v_z/u_z at %d points of the cylinder in [%.4f, %.4f]  (noslip theory %.4f)\n",
             wname[w], weps[k], nd, np, rmin, rmax, pred);
      fflush(stdout);
      /* the bounds below hold vacuously without points: at least one per 2 h_int of the side's
       * length 1.4 (segments of the P2 contour are at most about h_int long) */
      int npmin = (int)(1.4 / (2 * weps[k] / 4));
      vc_expect(np >= npmin, "%s eps=%.2f: %d contour points on the cylinder, expected at least %d", wname[w], weps[k], np,
                npmin);
      if (w == EXT_WALL_NOSLIP)
        vc_expect(rmin > pred / 1.5 && rmax < pred * 1.5,
                  "noslip eps=%.2f: v_z/u_z in [%.4f, %.4f] on the cylinder, expected within a factor 1.5 of 1/(1+F) = %.4f",
                  weps[k], rmin, rmax, pred);
      else
        vc_expect(fabs(rmin - 1) < 0.05 && fabs(rmax - 1) < 0.05,
                  "%s eps=%.2f: v_z/u_z in [%.4f, %.4f] on the cylinder, expected within 0.05 of 1", wname[w], weps[k],
                  rmin, rmax);
    }
    fprintf(t.f, "\n\n");
  }
  if (vc_table_close(&t) != 0) return 2;
  return vc_finish("extension");
}
