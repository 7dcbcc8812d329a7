/* extension_probe: the problem of verify/extension.c (sphere or cigar, u, tanh phi) with each
 * suspect of the eps = 0.01 levelling switchable, one row per run; the diagnostic behind
 * notes/2026-12-19-extension-order.md (not a test).  It assembles its own copy of ext_solve's
 * weak form (solver/physics/extension.c) so that the quadrature, the source of n and a hoop term of
 * delta_d on v_rho can be varied:
 *   extension_probe sphere|cigar EPS [key=value ...]
 *     hfac=4 (h_int = eps/hfac)  margin=2 (adapt)  floor=0.1  gcut=1e-4  dm=1e-4  dd=1e-4
 *     qdeg=6 (quadrature degree)  hoop=0 (1: + dd v w / rho^2 in the v_rho equation)
 *     grad=0: n and |grad phi| from phi_h (as the solver); 1: both from the analytic phi;
 *       2: analytic n, |grad phi_h|; 3: n of phi_h, analytic |grad phi|; 4: analytic n only
 *       where |grad phi_h| < floor; 5: only where >= floor; 6: n from grad psi_h, psi_h the P2
 *       field of nodal atanh(2 phi - 1) (uses phi_h only)
 * Row: shape eps ndof  mid exact z rho  pred rem z rho  dn_h dn  seconds, where mid and exact
 * are max |v - u| over the contour's segment midpoints and over exact interface points (at
 * (z, rho)), pred = eps^2 max |v_2| and rem = max |v - u - eps^2 v_2| (verify/extension.c), and
 * dn_h, dn the RMS of n . grad v over the band with n = grad phi_h / |grad phi_h| and the exact n. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adapt.h"
#include "asm.h"
#include "contour.h"
#include "fe.h"
#include "lin.h"
#include "locate.h"
#include "pf_util.h"
#include "extension_exact.h"
#include "vcommon.h"

typedef struct { int cigar; double eps; } shape;
typedef struct { double floor, gcut, dm, dd; int qdeg, grad, hoop; } knobs;

/* signed distance r (positive inside) and n = grad r */
static double dist_n(const shape *s, const double *x, double *n)
{
  double a = s->cigar ? 0.5 : 0.6, c = s->cigar ? 0.4 : 0.0;
  double dz = fabs(x[0]) > c ? (fabs(x[0]) - c) * (x[0] > 0 ? 1 : -1) : 0.0, l = hypot(dz, x[1]);
  n[0] = -dz / l, n[1] = -x[1] / l;
  return a - l;
}
static double phi_fn(const double *x, void *ctx)
{
  double n[2];
  const shape *s = ctx;
  return 0.5 * (1 + tanh(dist_n(s, x, n) / (sqrt(2.0) * s->eps)));
}

/* grad phi at a quadrature point: g from phi_h on entry, gpsi = grad psi_h (knob grad = 6) */
static void grad_choice(const knobs *P, const shape *s, const double *x, const double *gpsi, double *g)
{
  double n[2], r = dist_n(s, x, n), th = tanh(r / (sqrt(2.0) * s->eps));
  double ga = (1 - th * th) / (2 * sqrt(2.0) * s->eps), gh = hypot(g[0], g[1]), lp = hypot(gpsi[0], gpsi[1]);
  int exact_n = P->grad == 2 || (P->grad == 4 && gh < P->floor) || (P->grad == 5 && gh >= P->floor);
  if (P->grad == 1) g[0] = ga * n[0], g[1] = ga * n[1];
  if (exact_n) g[0] = gh * n[0], g[1] = gh * n[1];
  if (P->grad == 3 && gh > 0) g[0] *= ga / gh, g[1] *= ga / gh;
  if (P->grad == 6 && lp > 0) g[0] = gh * gpsi[0] / lp, g[1] = gh * gpsi[1] / lp;
}

/* The extension system of component comp (0: v_z, 1: v_rho) into sys and b (ext_solve's form). */
static void assemble(const mesh *m, const knobs *P, const shape *s, const double *phi, const double *psi,
                     const double *u, int comp, asm_system *sys, double *b)
{
  const fe_quad *q = fe_quad_degree(P->qdeg);
  double K[36], F[6], pl[6], ul[6], sl[6];
  int d[6];
  fe_elem E;
  asm_zero(sys);
  memset(b, 0, sizeof(double) * (size_t)sys->n);
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]], ul[i] = u[d[i]], sl[i] = psi[d[i]];
    memset(K, 0, sizeof K);
    memset(F, 0, sizeof F);
    for (int k = 0; k < E.nq; k++) {
      double g[2], gp[2], w = E.w[k];
      fe_eval_grad(&E, FE_P2, pl, k, g);
      fe_eval_grad(&E, FE_P2, sl, k, gp);
      grad_choice(P, s, E.x[k], gp, g);
      double ng = hypot(g[0], g[1]), gs = ng > P->gcut ? ng : 0.0;
      double nz = gs > 0 ? g[0] / ng : 0, nr = gs > 0 ? g[1] / ng : 0, D = fmax(gs, P->floor);
      double uq = fe_eval(&E, FE_P2, ul, k), hoop = comp == 1 && P->hoop ? P->dd / (E.x[k][1] * E.x[k][1]) : 0;
      for (int i = 0; i < 6; i++) {
        const double *gi = E.dp2[k][i];
        double vi = E.p2[k][i], dni = nz * gi[0] + nr * gi[1];
        for (int j = 0; j < 6; j++) {
          const double *gj = E.dp2[k][j];
          double dnj = nz * gj[0] + nr * gj[1];
          K[i * 6 + j] += w * ((gs + P->dm + hoop) * vi * E.p2[k][j] + D * dni * dnj +
                               P->dd * (gi[0] * gj[0] + gi[1] * gj[1]));
        }
        F[i] += w * gs * uq * vi;
      }
    }
    asm_add(sys, t, K);
    for (int i = 0; i < 6; i++) b[d[i]] += F[i];
  }
}

/* v_z (natural conditions) and v_rho (v_rho = 0 on the axis); the walls are free (natural). */
static int solve_ext(const mesh *m, const knobs *P, const shape *s, const double *phi, const double *uz,
                     const double *ur, double *vz, double *vr)
{
  int st = PF_OK, nd = 0, *idx = NULL;
  asm_system *sys = NULL;
  lin_chol *ch = NULL;
  double *b = NULL, *psi = NULL, *val = NULL;
  const fe_order order[1] = {FE_P2};
  PF_TRY(asm_create(m, 1, order, NULL, &sys));
  int n = sys->n;
  PF_ALLOC(b, n);
  PF_ALLOC(psi, n);
  PF_ALLOC(idx, n);
  PF_CALLOC(val, n);
  for (int i = 0; i < n; i++) psi[i] = atanh(fmin(fmax(2 * phi[i] - 1, -1 + 1e-15), 1 - 1e-15));
  for (int k = 0; k < m->ne; k++)
    if (m->elabel[k] == MESH_AXIS) {
      int a[3];
      fe_edge_dofs(m, k, a);
      for (int j = 0; j < 3; j++) idx[nd++] = a[j]; /* repeats are harmless */
    }
  for (int comp = 0; comp < 2; comp++) {
    assemble(m, P, s, phi, psi, comp ? ur : uz, comp, sys, b);
    PF_TRY(asm_dirichlet(sys, comp ? nd : 0, idx, val, b));
    lin_chol_destroy(&ch);
    PF_TRY(lin_chol_create(&ch));
    PF_TRY(lin_chol_factor(ch, sys->A));
    PF_TRY(lin_chol_solve(ch, 1, b, comp ? vr : vz));
  }
done:
  lin_chol_destroy(&ch);
  asm_destroy(&sys);
  free(b);
  free(psi);
  free(idx);
  free(val);
  return st;
}

/* interface point at t in [0, 1] of the meridian, its n = grad r; returns Delta r */
static double gamma_at(const shape *s, double t, double *x, double *n)
{
  double a = s->cigar ? 0.5 : 0.6, c = s->cigar ? 0.4 : 0.0, lc = 0.5 * PF_PI * a, l = t * (2 * lc + 2 * c);
  int side = l >= lc && l < lc + 2 * c;
  double th = l < lc ? l / a : side ? 0.5 * PF_PI : 0.5 * PF_PI + (l - lc - 2 * c) / a;
  x[0] = side ? c - (l - lc) : (l < lc ? c : -c) + a * cos(th);
  x[1] = fmax(a * sin(th), 0.0);
  n[0] = side ? 0.0 : -cos(th), n[1] = -sin(th);
  return (side ? -1 : -2) / a;
}


static int parse(int argc, char **argv, knobs *P, adapt_params *ap, double *hfac)
{
  for (int i = 3; i < argc; i++) {
    char k[32];
    double v;
    if (sscanf(argv[i], "%31[^=]=%lf", k, &v) != 2) return fprintf(stderr, "bad argument %s\n", argv[i]), 0;
    if (!strcmp(k, "hfac")) *hfac = v;
    else if (!strcmp(k, "margin")) ap->margin = v;
    else if (!strcmp(k, "floor")) P->floor = v;
    else if (!strcmp(k, "gcut")) P->gcut = v;
    else if (!strcmp(k, "dm")) P->dm = v;
    else if (!strcmp(k, "dd")) P->dd = v;
    else if (!strcmp(k, "qdeg")) P->qdeg = (int)v;
    else if (!strcmp(k, "grad")) P->grad = (int)v;
    else if (!strcmp(k, "hoop")) P->hoop = (int)v;
    else return fprintf(stderr, "unknown key %s\n", k), 0;
  }
  return 1;
}

int main(int argc, char **argv)
{
  if (argc < 3) return fprintf(stderr, "usage: extension_probe sphere|cigar EPS [key=value ...]\n"), 2;
  shape s = {strcmp(argv[1], "cigar") == 0, atof(argv[2])};
  knobs P = {0.1, 1e-4, 1e-4, 1e-4, 6, 0, 0};
  adapt_params ap;
  adapt_params_default(&ap);
  double hfac = 4;
  if (!parse(argc, argv, &P, &ap, &hfac)) return 2;
  clock_t t0 = clock();
  mesh_channel geo = {-2, 2, 1, 0};
  ap.eps = s.eps, ap.h_int = s.eps / hfac;
  mesh *macro = NULL, *m = NULL;
  vc_die_on(adapt_macro(&geo, ap.h_bulk, &macro), "macro");
  adapt_interface itf = {NULL, phi_fn, &s};
  vc_die_on(adapt_build(macro, &itf, &ap, &m), "adapt");
  int n2 = fe_ndof(m, FE_P2);
  double *phi = malloc(sizeof(double) * n2), *uz = malloc(sizeof(double) * n2), *ur = malloc(sizeof(double) * n2);
  double *vz = malloc(sizeof(double) * n2), *vr = malloc(sizeof(double) * n2);
  fe_interpolate(m, FE_P2, phi_fn, &s, phi);
  fe_interpolate(m, FE_P2, ext_uz, NULL, uz);
  fe_interpolate(m, FE_P2, ext_ur, NULL, ur);
  vc_die_on(solve_ext(m, &P, &s, phi, uz, ur, vz, vr), "solve");
  contour *c = NULL;
  locator *L = NULL;
  vc_die_on(contour_create(m, phi, 0.5, &c), "contour");
  vc_die_on(locate_create(m, &L), "locate");
  double emid = 0;
  for (int i = 0; i < c->n; i++) {
    double x[2] = {0.5 * (c->seg[4 * i] + c->seg[4 * i + 2]), 0.5 * (c->seg[4 * i + 1] + c->seg[4 * i + 3])}, a, b;
    locate_eval(L, FE_P2, vz, x, &a);
    locate_eval(L, FE_P2, vr, x, &b);
    emid = fmax(emid, hypot(a - ext_uz(x, NULL), b - ext_ur(x, NULL)));
  }
  double eex = 0, xex[2] = {0, 0}, epred = 0, erem = 0, xrem[2] = {0, 0}, e2 = s.eps * s.eps;
  for (int i = 0, np = 20000; i <= np; i++) {
    double x[2], n[2], v2[2], a, b, lap = gamma_at(&s, (double)i / np, x, n);
    locate_eval(L, FE_P2, vz, x, &a);
    locate_eval(L, FE_P2, vr, x, &b);
    ext_v2(x, n, lap, v2);
    double ez = a - ext_uz(x, NULL), er = b - ext_ur(x, NULL), e = hypot(ez, er);
    double rm = hypot(ez - e2 * v2[0], er - e2 * v2[1]);
    epred = fmax(epred, e2 * hypot(v2[0], v2[1]));
    if (e > eex) eex = e, xex[0] = x[0], xex[1] = x[1];
    if (rm > erem) erem = rm, xrem[0] = x[0], xrem[1] = x[1];
  }
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  int d[6];
  double pl[6], zl[6], rl[6], s2h = 0, s2 = 0, vol = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]], zl[i] = vz[d[i]], rl[i] = vr[d[i]];
    for (int k = 0; k < E.nq; k++) {
      double ph = fe_eval(&E, FE_P2, pl, k);
      if (ph <= 0.05 || ph >= 0.95) continue;
      double g[2], gz[2], gr[2], n[2];
      fe_eval_grad(&E, FE_P2, pl, k, g);
      fe_eval_grad(&E, FE_P2, zl, k, gz);
      fe_eval_grad(&E, FE_P2, rl, k, gr);
      dist_n(&s, E.x[k], n);
      double ng = hypot(g[0], g[1]), hz = (g[0] * gz[0] + g[1] * gz[1]) / ng, hr = (g[0] * gr[0] + g[1] * gr[1]) / ng;
      double ez = n[0] * gz[0] + n[1] * gz[1], er = n[0] * gr[0] + n[1] * gr[1];
      s2h += E.w[k] * (hz * hz + hr * hr);
      s2 += E.w[k] * (ez * ez + er * er);
      vol += E.w[k];
    }
  }
  printf("%s %.4f %d  %.4e %.4e %.3f %.3f  %.4e %.4e %.3f %.3f  %.4e %.4e  %.1f\n", argv[1], s.eps, n2, emid, eex,
         xex[0], xex[1], epred, erem, xrem[0], xrem[1], sqrt(s2h / vol), sqrt(s2 / vol),
         (double)(clock() - t0) / CLOCKS_PER_SEC);
  locate_destroy(&L);
  contour_destroy(&c);
  mesh_destroy(&m);
  mesh_destroy(&macro);
  free(phi); free(uz); free(ur); free(vz); free(vr);
  return 0;
}
