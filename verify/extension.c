/* Velocity-extension asymptotics (solver/physics/extension.h, paper Appendix "Asymptotic Analysis"):
 * for a prescribed smooth u and a tanh phase field of width eps, the extension v should satisfy
 * v = u on the interface and n . grad v = 0 across it as eps -> 0.
 *   u = (sin z + 0.5 rho^2, 0.5 rho cos z)  (u_rho odd in rho),
 *   phi = (1 + tanh(r / (sqrt 2 eps))) / 2, r the signed distance (positive inside) to a sphere
 *   (radius 0.6) or to a cigar (cap radius 0.5, cylinder half length 0.4), channel z in [-2, 2],
 *   R = 1; adaptive mesh with h_int = eps / 4, eps = 0.08, 0.04, 0.02, 0.01 (--quick: to 0.02).
 *
 * The next term of v - u.  The operator differentiates along n = grad r only, so v solves one
 * ODE per normal line x = s + r n: with r = eps z, |grad phi| = G(z) / eps,
 * G = sech^2(z / sqrt 2) / (2 sqrt 2) (int G dz = 1) and the area factor J = 1 + r Delta r + ...
 * (Delta r = div n on Gamma: -2/a on a sphere or cap of radius a, -1/a on the cylinder),
 *   (J G v_z)_z = eps^2 J G (v - u),   u = u_0 + eps z u_n + eps^2 z^2 u_nn / 2 + ...
 * Order by order: v_0 = u_0, v_1 = 0 (int z G dz = 0), and the eps^2 equation integrated over z
 * (int z^2 G dz = pi^2 / 6) gives on Gamma, per component (n has no azimuthal part, so the
 * Cartesian components' operator is the scalar one in the meridian plane for u_rho too),
 *   v - u = eps^2 v_2 + O(eps^3),   v_2 = (pi^2 / 6) (u_nn / 2 + Delta r u_n).
 * The floor d_f only alters the exponentially small flux beyond s_f (below): with the exact n
 * and delta_m = delta_d = 1e-8 the sphere's remainder is 7.5e-7 at eps = 0.01
 * (notes/2026-12-19-extension-order.md).
 * Columns: err_v_minus_u, max over exact interface points (r = 0, spacing h_int / 4) of |v - u|
 * (the phi_h = 1/2 contour's segment midpoints give the same to 1.2e-5);
 * err_predicted, the max of eps^2 |v_2|; err_remainder, the max of |v - u - eps^2 v_2|;
 * err_normal_derivative, the rho-weighted RMS of |n . grad v| over the band 0.05 < phi < 0.95
 * with the exact n (with grad phi_h / |grad phi_h| it also measured that direction's error,
 * O((h/eps)^2), which does not fall at fixed h / eps: 6.3e-4 instead of 2.7e-4 at eps = 0.01);
 * all relative to max |u| (about 1).  Table reports/verify/extension.dat.
 *
 * Two settings differ from the solver's defaults; with either alone |v - u| at eps = 0.01 stays
 * at 1.1e-3 to 2.3e-3, with neither at 1.9e-3 (order 0.4 and 0.3 from 0.02; the note):
 *  - adapt margin 6: the fine band is 2.08 eps + margin eps = 8.08 eps wide, not 4.08 eps.
 *    Where |grad phi| < d_f = 0.1, beyond
 *    s_f = (eps / sqrt 2) ln(sqrt 2 / (d_f eps)) = 4.15, 4.64, 5.13 eps at eps = 0.04, 0.02, 0.01,
 *    the normal diffusion is d_f n n with n the direction of grad phi_h, poorly resolved where the
 *    mesh coarsens; s_f / eps grows as eps falls, so it moves off the default fine band.
 *  - delta_d = 0.  The solver's isotropic regularisation 1e-4 leaves an eps-independent
 *    remainder of 1.6e-3 to 2.5e-3, in v_rho at the poles (block sphere_dd: delta_d = 1e-4).
 *    delta_m alone keeps the matrix positive definite.
 * Asserted: order of err_v_minus_u >= 1.8 from 0.04 to 0.02 and from 0.02 to 0.01 (order 2);
 * at the finest eps err_v_minus_u within 5% of err_predicted and err_remainder < 0.1
 * err_predicted (sphere) or 0.3 (cigar: Delta r jumps at the cap junctions z = +-0.4, which the
 * discrete v smooths over a few h); err_normal_derivative of order >= 1.5 from 0.04 to 0.02 and
 * >= 0.8 from 0.02 to 0.01 (the extension follows grad phi_h, whose direction error does not
 * fall at fixed h / eps: 1.4e-4 of the 2.7e-4 at eps = 0.01; with the exact n in the operator
 * the order is 2.00, with h = eps/8 1.87, the note).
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
#include "extension_exact.h"
#include "vcommon.h"

typedef struct { int cigar; double eps; } shape; /* cigar 2: the Fig. 2 cell of the wall study */

/* cap radius and cylinder half length */
static void shape_dims(const shape *s, double *a, double *c)
{
  *a = s->cigar == 2 ? 0.92 : s->cigar ? 0.5 : 0.6;
  *c = s->cigar == 2 ? 0.7 : s->cigar ? 0.4 : 0.0;
}

/* signed distance r (positive inside) and, if n != NULL, n = grad r */
static double dist_n(const shape *s, const double *x, double *n)
{
  double a, c;
  shape_dims(s, &a, &c);
  double dz = fabs(x[0]) > c ? (fabs(x[0]) - c) * (x[0] > 0 ? 1 : -1) : 0.0, l = hypot(dz, x[1]);
  if (n) n[0] = -dz / l, n[1] = -x[1] / l;
  return a - l;
}
static double dist(const shape *s, const double *x) { return dist_n(s, x, NULL); }

/* Point x of the interface at arc length t in [0, L] from (z, rho) = (c + a, 0), its normal
 * n = grad r and Delta r there; returns the arc length L of the meridian. */
static double gamma_at(const shape *s, double t, double *x, double *n, double *lap)
{
  double a, c;
  shape_dims(s, &a, &c);
  double lc = 0.5 * PF_PI * a, L = 2 * lc + 2 * c, th;
  if (t < lc || c == 0) {
    th = t / a;
    x[0] = c + a * cos(th);
  } else if (t < lc + 2 * c) {
    th = 0.5 * PF_PI;
    x[0] = c - (t - lc);
  } else {
    th = 0.5 * PF_PI + (t - lc - 2 * c) / a;
    x[0] = -c + a * cos(th);
  }
  x[1] = fmax(a * sin(th), 0.0);
  n[0] = t < lc || t >= lc + 2 * c || c == 0 ? -cos(th) : 0.0;
  n[1] = -sin(th);
  *lap = (t < lc || t >= lc + 2 * c || c == 0 ? -2 : -1) / a;
  return L;
}

static double phi_fn(const double *x, void *ctx)
{
  const shape *s = ctx;
  return 0.5 * (1 + tanh(dist(s, x) / (sqrt(2.0) * s->eps)));
}


typedef struct { double eps, h; int ndof; double ev, epred, erem, edn; } row;

static double uzw_fn(const double *x, void *ctx) { (void)ctx; return 1 - x[1] * x[1]; }
static double zero_fn(const double *x, void *ctx) { (void)x; (void)ctx; return 0; }

/* One extension problem: the adaptive mesh of the shape in the channel z in [-zh, zh] (fine band
 * margin `margin` eps), u interpolated from (fz, fr), v solved with the parameters P, the
 * phi = 1/2 contour and a point locator. */
typedef struct {
  mesh *macro, *m;
  int n2;
  double *phi, *uz, *ur, *vz, *vr;
  ext *e;
  contour *c;
  locator *L;
} prob;

typedef double (*field_fn)(const double *x, void *ctx);

static void prob_setup(const shape *s, double zh, field_fn fz, field_fn fr, const ext_params *P, double margin,
                       prob *p)
{
  mesh_channel geo = {-zh, zh, 1, 0};
  adapt_params ap;
  adapt_params_default(&ap);
  ap.eps = s->eps;
  ap.h_int = s->eps / 4;
  ap.margin = margin;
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
  p->e = NULL;
  vc_die_on(ext_create(p->m, &p->e), "ext_create");
  vc_die_on(ext_solve(p->e, P, p->phi, p->uz, p->ur, p->vz, p->vr), "ext_solve");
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
  ext_params P;
  adapt_params ap;
  ext_params_default(&P);
  adapt_params_default(&ap);
  P.wall = wall;
  prob_setup(&s, 3, uzw_fn, zero_fn, &P, ap.margin, &p);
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

/* Errors of one shape (header): |v - u| and its eps^2 prediction at exact interface points,
 * n . grad v with the exact n over the band. */
static void solve(const shape *s, const ext_params *P, double margin, row *r)
{
  prob p;
  prob_setup(s, 2, ext_uz, ext_ur, P, margin, &p);
  const mesh *m = p.m;
  const double *phi = p.phi, *vz = p.vz, *vr = p.vr;
  double x[2], n[2], lap, h = s->eps / 4, L = gamma_at(s, 0, x, n, &lap), e2 = s->eps * s->eps;
  int np = (int)ceil(L / (h / 4));
  r->ev = r->epred = r->erem = 0;
  for (int i = 0; i <= np; i++) {
    double a, b, v2[2];
    gamma_at(s, L * i / np, x, n, &lap);
    locate_eval(p.L, FE_P2, vz, x, &a);
    locate_eval(p.L, FE_P2, vr, x, &b);
    ext_v2(x, n, lap, v2);
    double ez = a - ext_uz(x, NULL), er = b - ext_ur(x, NULL);
    r->ev = fmax(r->ev, hypot(ez, er));
    r->epred = fmax(r->epred, e2 * hypot(v2[0], v2[1]));
    r->erem = fmax(r->erem, hypot(ez - e2 * v2[0], er - e2 * v2[1]));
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
      double ph = fe_eval(&E, FE_P2, pl, k);
      if (ph <= 0.05 || ph >= 0.95) continue;
      double gz[2], gr[2];
      dist_n(s, E.x[k], n);
      fe_eval_grad(&E, FE_P2, zl, k, gz);
      fe_eval_grad(&E, FE_P2, rl, k, gr);
      double dz = n[0] * gz[0] + n[1] * gz[1], dr = n[0] * gr[0] + n[1] * gr[1];
      s2 += E.w[k] * (dz * dz + dr * dr);
      vol += E.w[k];
    }
  }
  r->eps = s->eps;
  r->h = h;
  r->ndof = p.n2;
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
  fprintf(t.f, "# velocity extension asymptotics (verify/extension.c); h_int = eps/4, adapt margin 6, delta_d = 0\n"
               "# (sphere_dd: delta_d = 1e-4, the solver's default); err_predicted = eps^2 max |v_2|,\n"
               "# v_2 = (pi^2/6) (u_nn/2 + Delta r u_n); err_remainder = max |v - u - eps^2 v_2|\n");
  fprintf(t.f, "# shape eps h_int err_v_minus_u err_predicted err_remainder err_normal_derivative rate_v rate_dn ndof_p2\n");
  static const char *const bname[] = {"sphere", "cigar", "sphere_dd"};
  const double margin = 6.0; /* the fine band reaches beyond s_f (header) */
  for (int bl = 0; bl < 3; bl++) {
    row r[4];
    const char *name = bname[bl];
    ext_params P;
    ext_params_default(&P);
    if (bl < 2) P.delta_d = 0;
    int k0 = bl == 2; /* sphere_dd from eps = 0.04 */
    for (int k = k0; k < ne; k++) {
      shape s = {bl == 1, eps[k]};
      solve(&s, &P, margin, &r[k]);
      double rv = k > k0 ? vc_rate(r[k - 1].ev, r[k].ev, r[k - 1].eps, r[k].eps) : NAN;
      double rd = k > k0 ? vc_rate(r[k - 1].edn, r[k].edn, r[k - 1].eps, r[k].eps) : NAN;
      fprintf(t.f, "%s %.4f %.5f %.4e %.4e %.4e %.4e %.3f %.3f %d\n", name, r[k].eps, r[k].h, r[k].ev, r[k].epred,
              r[k].erem, r[k].edn, rv, rd, r[k].ndof);
      printf("%-9s eps=%.3f ndof=%7d  max|v-u| on Gamma=%.3e (%.2f), eps^2 v_2: %.3e, remainder %.3e  "
             "rms|n.grad v|=%.3e (%.2f)\n", name, r[k].eps, r[k].ndof, r[k].ev, rv, r[k].epred, r[k].erem, r[k].edn, rd);
      fflush(stdout);
    }
    fprintf(t.f, "\n\n");
    const row *f = &r[ne - 1]; /* the finest eps */
    if (bl == 2) {
      /* delta_d = 1e-4: an eps-independent 1e-3 to 2e-3 near the axis (header) */
      vc_expect(f->ev < 3e-3, "%s: |v - u| = %.2e on the interface at eps = %.2f, expected < 3e-3", name, f->ev, f->eps);
      continue;
    }
    for (int k = 2; k < ne; k++) {
      double rv = vc_rate(r[k - 1].ev, r[k].ev, r[k - 1].eps, r[k].eps);
      double rd = vc_rate(r[k - 1].edn, r[k].edn, r[k - 1].eps, r[k].eps), rdmin = k == 2 ? 1.5 : 0.8;
      vc_expect(rv >= 1.8, "%s: |v - u| on the interface falls with order %.2f in eps (%.2f to %.2f), expected >= 1.8",
                name, rv, r[k - 1].eps, r[k].eps);
      vc_expect(rd >= rdmin, "%s: |n . grad v| in the band falls with order %.2f in eps (%.2f to %.2f), expected >= %.1f",
                name, rd, r[k - 1].eps, r[k].eps, rdmin);
    }
    double remmax = bl ? 0.3 : 0.1;
    vc_expect(fabs(f->ev / f->epred - 1) < 0.05,
              "%s: |v - u| = %.3e on the interface at eps = %.2f, expected within 5%% of eps^2 max |v_2| = %.3e", name,
              f->ev, f->eps, f->epred);
    vc_expect(f->erem < remmax * f->epred,
              "%s: max |v - u - eps^2 v_2| = %.2e at eps = %.2f, expected < %.1f eps^2 max |v_2| = %.2e", name, f->erem,
              f->eps, remmax, remmax * f->epred);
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
