/* ends: the channel ends, the exterior viscosity gradient and the sloped wall as a scene sets
 * them, end to end: the text of a scene file -> scene_load -> run_scene (what `pfcell run` runs)
 * -> fields.h5, measured on the last step's mesh and fields as io_h5 reads them back.
 *
 * Sections.  Along the line z = Z: Q(Z) = 2 pi int_0^R(Z) u_z rho drho and the area mean
 * p(Z) = 2 pi int p rho drho / (pi R(Z)^2), integrated exactly on the discrete fields: the line
 * is cut at the triangle edges and each piece gets a 4-point Gauss rule with P2 (P1) evaluation in
 * its triangle (rho u_z is cubic there).  The end sections are the end edges.  Z avoids the
 * dyadic mesh lines; the pieces must cover [0, R(Z)] once.
 *
 * 1. Inflow (boundary.ends = inflow): u_z = 2 u_in (1 - (rho/R(z0))^2) at z0, so Q = u_in pi R(z0)^2
 *    through every section.  No cell (cell.count = 0), straight: Poiseuille flow lies in P2/P1, so
 *    Q is exact to round-off, the open right end has mean p 0 and the left one 8 eta u_in L / R^2.
 *    With a passive droplet (model.surface = passive, sigma = 1): Q stays u_in pi R^2 along z,
 *    across the droplet too, to the discretisation error of div u.
 * 2. Pressure ends (p_left, p_right; each end: normal stress -p, u_rho = 0).  No cell:
 *    Q = pi R^4 (p_left - p_right) / (8 eta L) and the mean end pressures are p_left, p_right, to
 *    round-off.  With the droplet: Q constant along z, and the mean end pressures equal the set ones
 *    up to 2 eta mean(d_z u_z) = 2 eta (dQ/dz) / (pi R^2), zero in the continuum.  The same on the
 *    5 degree wall without a cell, where the mean end pressure converges at first order in h
 *    (left end -8.0e-2, -4.2e-2, -2.3e-2, -1.2e-2 off 10 at h_bulk 0.25 to 0.03125: the corner of the
 *    end and the sloped wall, whose no-slip node is not a test function of the traction).  End to
 *    end, the set drop exceeds lubrication's at the measured Q by 1.008e-2, 9.96e-3, 9.93e-3,
 *    9.92e-3 at those h_bulk (ends_drop.dat, not asserted), the cone's k(s) accounting for 2.55e-3:
 *    the rest is the parallel-flow ends (u_rho = 0 where the cone's flow is radial).
 * 3. Viscosity (eta_out_left, eta_out_right): eta_0(z) linear between the channel ends and
 *    eta = (1 - phi) eta_0 + phi eta_in.  (a) stokes_viscosity (the assembly's function) on
 *    params_stokes of the loaded scene at every P2 node of the droplet run, with the run's phi,
 *    against that formula built from the numbers of the scene text.  (b) No cell, pressure ends:
 *    u_z = A (1 - rho^2/R^2), p = P(z) + eta_0'(z) u_z with P' = -4 A eta_0(z) / R^2 is exact
 *    (eta_0 linear), so between sections a, b away from the ends the mean pressure drops by
 *    8 Q / (pi R^4) int_a^b eta_0 dz; discretisation error only (p is quadratic, P1 is not).
 * 4. Sloped wall (domain.slant_deg = s): R(z) = R + tan(s) z.  Lubrication: p(a) - p(b) =
 *    8 eta Q / pi int_a^b R^-4 dz.  In a cone the fully developed Stokes flow is radial,
 *    u_r = C (cos^2 theta - cos^2 s) / r^2, p = (2/3) C eta (2 z^2 - rho^2) / r^5 about the apex,
 *    Q = (2/3) pi C (1 - cos s)^2 (1 + 2 cos s), and its mean over a plane section at distance Z is
 *    (4/3) C eta cos^3 s / Z^3.  So for every pair of sections the exact drop is the lubrication
 *    one times k(s) = 3 cos^3 s tan^4 s / (4 (1 - cos s)^2 (1 + 2 cos s)) = 1 + s^2/3 + 7 s^4/48
 *    + ... (verify/ends_cone.py derives it with sympy): the relative error is s^2/3 to leading order, 1.0155e-4 at 1 deg and 2.5470e-3 at
 *    5 deg (ratio 25.08).  The pressures are slab averages (slab_pressure), which keep that
 *    factor; the slabs at z = -0.43 and 2.63 lie 3 local radii or more from the droplet and 2 from
 *    the right end: the disturbances of the droplet and of the parallel-flow ends decay
 *    exponentially along the tube (with the first slab at -1.43 instead, the droplet moved the
 *    1 deg error by 1.3e-6 at eps 0.02; at -0.43 by 1e-8).  The runs take inflow ends, so Q = u_in pi R(z0)^2 on the sloped wall is checked
 *    too.  The droplet refines the mesh (at 5 deg up to the wall); the run remeshes after step 2
 *    of 3 (adapt_interval 2), and on the mesh of step 3, on which that step's Stokes problem was
 *    solved, the wall nodes lie on R(z) and u = 0, phi = 0 there to round-off.
 * Quick (default): eps 0.04, h_int 0.04, h_bulk 0.25; --full: eps 0.02, h_int 0.02, h_bulk 0.0625.
 * Tables in --out: ends_flux.dat, ends_pressure.dat, ends_drop.dat, ends_slope.dat,
 * ends_viscosity.dat, ends_wall.dat. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapt.h"
#include "fe.h"
#include "io_h5.h"
#include "params.h"
#include "pf_util.h"
#include "run.h"
#include "scene.h"
#include "stokes.h"
#include "vcommon.h"

#define NSEC 10
static const double ZSEC[NSEC] = {-5.93, -4.71, -3.37, -1.13, -0.43, 0.37, 1.21, 2.63, 4.07, 5.93};

/* Exact in P2/P1: round-off. */
#define TOL_ROUND 1e-11

/* A tier: the droplet's eps and h_int, the bulk size, and the tolerances of the checks that
 * measure a discretisation error (measured, quick / full: flux 1.9e-3 / 2.4e-5, pend 1.0e-11 /
 * 4.2e-13, pend_slope 8.0e-3 / 2.3e-3, visc 3.2e-6 / 9.0e-9, slope 1.1e-5 / 7e-7, ratio 4.1% /
 * 0.15%):
 * flux: |Q / Q_ref - 1| where the flow is not in P2/P1 (droplet, viscosity gradient, slope);
 * pend: mean end pressure with the droplet, relative to the drop; pend_slope: the same at the
 * ends of the 5 degree channel (O(h): the wall corner); visc: the drop with the
 * viscosity gradient; slope: |dp / dp_lub - 1 - (k(s) - 1)|; ratio: of the two slopes' errors
 * against the cone's, relative. */
typedef struct {
  double eps, h_int, h_bulk;
  double flux, pend, pend_slope, visc, slope, ratio;
} level;

typedef struct {
  scene sc;
  mesh *m; /* the last step's mesh */
  double *uz, *ur, *p, *phi;
  int nt0, nsteps;
  double nremesh, last_adapt, seconds;
} result;

static double wall_R(const scene *sc, double z) { return sc->domain.radius + tan(sc->domain.slant_deg * PF_PI / 180) * z; }

/* ---- sections ---- */

typedef struct { double Q, P, cover; } section; /* flux, int p dA, length of rho covered */

static void section_add(const mesh *m, int t, const double *uz, const double *p, double Z, double r0, double r1,
                        section *s)
{
  double g[4], w[4], v2[6], v1[3];
  int d[6];
  const double *a = m->x + 2 * m->tv[3 * t], *b = m->x + 2 * m->tv[3 * t + 1], *c = m->x + 2 * m->tv[3 * t + 2];
  double J[2][2] = {{b[0] - a[0], c[0] - a[0]}, {b[1] - a[1], c[1] - a[1]}};
  double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  fe_gauss_line(4, g, w);
  fe_dofs(m, FE_P2, t, d);
  for (int q = 0; q < 4; q++) {
    double rho = r0 + g[q] * (r1 - r0), dz = Z - a[0], dr = rho - a[1];
    double xi = (J[1][1] * dz - J[0][1] * dr) / det, eta = (-J[1][0] * dz + J[0][0] * dr) / det;
    fe_basis(FE_P2, xi, eta, v2);
    fe_basis(FE_P1, xi, eta, v1);
    double u = 0, pr = 0;
    for (int i = 0; i < 6; i++) u += v2[i] * uz[d[i]];
    for (int i = 0; i < 3; i++) pr += v1[i] * p[d[i]];
    double wq = w[q] * (r1 - r0) * 2 * PF_PI * rho;
    s->Q += wq * u;
    s->P += wq * pr;
  }
  s->cover += r1 - r0;
}

/* The section z = Z (no vertex on it). */
static section section_at(const mesh *m, const double *uz, const double *p, double Z)
{
  section s = {0, 0, 0};
  for (int v = 0; v < m->nv; v++)
    if (fabs(m->x[2 * v] - Z) < 1e-12) {
      fprintf(stderr, "ends: section z = %g runs through vertex %d\n", Z, v);
      exit(2);
    }
  for (int t = 0; t < m->nt; t++) {
    double r[2];
    int n = 0;
    for (int k = 0; k < 3; k++) {
      const double *a = m->x + 2 * m->tv[3 * t + k], *b = m->x + 2 * m->tv[3 * t + (k + 1) % 3];
      if ((a[0] - Z) * (b[0] - Z) < 0 && n < 2) r[n++] = a[1] + (Z - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    }
    if (n == 2) section_add(m, t, uz, p, Z, fmin(r[0], r[1]), fmax(r[0], r[1]), &s);
  }
  return s;
}

/* The end section of label lab (MESH_LEFT or MESH_RIGHT): its edges. */
static section section_end(const mesh *m, int lab, const double *uz, const double *p)
{
  section s = {0, 0, 0};
  double g[4], w[4];
  fe_gauss_line(4, g, w);
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != lab) continue;
    int d[3];
    fe_edge_dofs(m, e, d);
    const double *xa = m->x + 2 * d[0], *xb = m->x + 2 * d[1];
    double len = fabs(xb[1] - xa[1]);
    for (int q = 0; q < 4; q++) {
      double t = g[q], rho = xa[1] + t * (xb[1] - xa[1]);
      double N[3] = {(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)};
      double u = N[0] * uz[d[0]] + N[1] * uz[d[1]] + N[2] * uz[d[2]], pr = (1 - t) * p[d[0]] + t * p[d[1]];
      double wq = w[q] * len * 2 * PF_PI * rho;
      s.Q += wq * u;
      s.P += wq * pr;
    }
    s.cover += len;
  }
  return s;
}

/* ---- runs ---- */

static void die_on(int st, const char *name, const char *what)
{
  if (st == PF_OK) return;
  fprintf(stderr, "ends: %s: %s: %s: %s\n", name, what, pf_status_name(st), pf_error_message());
  exit(2);
}

/* Scene text of a case: the level's eps and sizes, passive surface, three steps of dt 0.01 with a
 * remesh after the second, every step in fields.h5; cell, model and boundary lines given. */
static void scene_text(const level *L, double slant, const char *cell, const char *model, const char *ends, char *buf,
                       size_t n)
{
  snprintf(buf, n,
           "; verify/ends.c\n[domain]\nslant_deg = %g\n[cell]\n%s\n[model]\nsurface = passive\neps = %g\n%s\n"
           "[boundary]\n%s\n[numerics]\ndt = 0.01\nt_end = 0.03\nadapt_interval = 2\nh_int = %g\nh_bulk = %g\n"
           "[output]\ntable_interval = 0.01\nfield_interval = 0.01\ncheckpoint_interval = 1\n",
           slant, cell, L->eps, model, ends, L->h_int, L->h_bulk);
}

static double *read_field(const char *h5, int step, const char *name, const mesh *m, fe_order k, const char *cname)
{
  double *u = malloc(sizeof(double) * (size_t)fe_ndof(m, k));
  die_on(io_h5_read_field(h5, step, name, m, k, u), cname, name);
  return u;
}

/* Write OUT/NAME.ini, load it as `pfcell run` does, run it into OUT/NAME and read back the last
 * step, the first step's mesh size and the checkpoint's remesh history. */
static void run_case(const char *out, const char *name, const char *text, result *r)
{
  char ini[1200], dir[1200], h5[1300], ck[1300];
  snprintf(ini, sizeof ini, "%s/%s.ini", out, name);
  snprintf(dir, sizeof dir, "%s/%s", out, name);
  FILE *f = fopen(ini, "w");
  if (!f || fputs(text, f) < 0 || fclose(f) != 0) { fprintf(stderr, "ends: cannot write %s\n", ini); exit(2); }
  memset(r, 0, sizeof *r);
  die_on(scene_load(ini, &r->sc), name, "scene_load");
  die_on(scene_validate(&r->sc), name, "scene_validate");
  int stopped = -1;
  run_options opt = {.out = dir};
  double t0 = pf_time();
  die_on(run_scene(&r->sc, &opt, &stopped), name, "run_scene");
  r->seconds = pf_time() - t0;
  vc_expect(stopped == RUN_FINISHED, "%s: the run did not finish (%d)", name, stopped);
  snprintf(h5, sizeof h5, "%s/fields.h5", dir);
  double time;
  mesh *m0 = NULL;
  die_on(io_h5_nsteps(h5, &r->nsteps), name, "io_h5_nsteps");
  die_on(io_h5_read_mesh(h5, 0, &time, &m0), name, "read mesh 0");
  r->nt0 = m0->nt;
  mesh_destroy(&m0);
  int last = r->nsteps - 1;
  die_on(io_h5_read_mesh(h5, last, &time, &r->m), name, "read last mesh");
  r->uz = read_field(h5, last, "u_z", r->m, FE_P2, name);
  r->ur = read_field(h5, last, "u_rho", r->m, FE_P2, name);
  r->phi = read_field(h5, last, "phi", r->m, FE_P2, name);
  r->p = read_field(h5, last, "p", r->m, FE_P1, name);
  snprintf(ck, sizeof ck, "%s/checkpoint.h5", dir);
  int rows, cols;
  double *state = NULL;
  die_on(io_h5_read_array(ck, "state", &rows, &cols, &state), name, "checkpoint state");
  r->last_adapt = state[4];
  r->nremesh = state[5];
  free(state);
  printf("%-18s %d steps, %d triangles at step 0, %d at the last; %.1f s\n", name, r->nsteps - 1, r->nt0, r->m->nt,
         r->seconds);
}

static void result_free(result *r)
{
  mesh_destroy(&r->m);
  free(r->uz);
  free(r->ur);
  free(r->p);
  free(r->phi);
}

/* ---- checks ---- */

/* Q at every section against Q_ref (NAN: their mean), rows of ends_flux.dat; the largest
 * |Q / Q_ref - 1|. */
static double flux_rows(FILE *t, const char *name, const result *r, double Q_ref)
{
  section s[NSEC];
  double mean = 0, worst = 0;
  for (int k = 0; k < NSEC; k++) {
    s[k] = section_at(r->m, r->uz, r->p, ZSEC[k]);
    mean += s[k].Q / NSEC;
    double R = wall_R(&r->sc, ZSEC[k]);
    vc_expect(fabs(s[k].cover - R) < 1e-12 * R, "%s: section z = %g covers %.15g of R = %.15g", name, ZSEC[k], s[k].cover, R);
  }
  if (isnan(Q_ref)) Q_ref = mean;
  for (int k = 0; k < NSEC; k++) {
    double dev = s[k].Q / Q_ref - 1;
    worst = fmax(worst, fabs(dev));
    fprintf(t, "%s %g %.4f %.6f %.10e %.10e %.3e\n", name, r->sc.domain.slant_deg, ZSEC[k], wall_R(&r->sc, ZSEC[k]),
            s[k].Q, Q_ref, dev);
  }
  printf("%-18s flux: max |Q/Q_ref - 1| = %.2e over %d sections (Q_ref %.8g)\n", name, worst, NSEC, Q_ref);
  return worst;
}

/* Mean pressure of each end against the set values, rows of ends_pressure.dat; the largest
 * |p_mean - p_set| / scale. */
static double end_rows(FILE *t, const char *name, const result *r, double p_left, double p_right, double scale)
{
  double worst = 0;
  for (int k = 0; k < 2; k++) {
    int lab = k ? MESH_RIGHT : MESH_LEFT;
    double z = (k ? 0.5 : -0.5) * r->sc.domain.length, R = wall_R(&r->sc, z), set = k ? p_right : p_left;
    section s = section_end(r->m, lab, r->uz, r->p);
    vc_expect(fabs(s.cover - R) < 1e-12 * R, "%s: end %s covers %.15g of R = %.15g", name, k ? "right" : "left", s.cover, R);
    double pm = s.P / (PF_PI * R * R);
    worst = fmax(worst, fabs(pm - set) / scale);
    fprintf(t, "%s %g %s %.10e %.10e %.3e\n", name, r->sc.domain.slant_deg, k ? "right" : "left", pm, set, pm - set);
    printf("%-18s %s end: mean p %.12g, set %g (difference %.2e)\n", name, k ? "right" : "left", pm, set, pm - set);
  }
  return worst;
}

/* Lubrication pressure (up to a constant) at flux Q: P(z) = -(8 Q / pi) int_0^z eta_0 R^-4 dz,
 * eta_0 and R(z) the scene's (composite 8-point Gauss, 64 pieces: smooth, to round-off). */
static double lub_pressure(const scene *sc, double Q, double z)
{
  double g[8], w[8], s = 0, len = sc->domain.length;
  double el = sc->model.eta_out_left, er = sc->model.eta_out_right;
  fe_gauss_line(8, g, w);
  for (int i = 0; i < 64; i++)
    for (int q = 0; q < 8; q++) {
      double x = z * (i + g[q]) / 64, R = wall_R(sc, x), eta0 = el + (er - el) * (x + 0.5 * len) / len;
      s += w[q] * z / 64 * eta0 / (R * R * R * R);
    }
  return -8 * Q / PF_PI * s;
}

/* Slab average of the section mean pressure (measured, and lubrication's at flux Q) over
 * z in [c - w/2, c + w/2], w = h_bulk: the midpoints of 16 pieces.  A plane section's mean p has
 * a mesh error that depends on where the plane cuts the triangles (P1 against the radial
 * variation of p); a slab of one bulk cell averages it, and since the cone's exact mean p is k(s)
 * times lubrication's at every z (up to a constant), so are their slab averages. */
static void slab_pressure(const result *r, double c, double Q, double *p_h, double *p_lub)
{
  const int n = 16;
  double w = r->sc.numerics.h_bulk;
  *p_h = *p_lub = 0;
  for (int j = 0; j < n; j++) {
    double z = c - 0.5 * w + (j + 0.5) * w / n, R = wall_R(&r->sc, z);
    *p_h += section_at(r->m, r->uz, r->p, z).P / (PF_PI * R * R) / n;
    *p_lub += lub_pressure(&r->sc, Q, z) / n;
  }
}

/* Mean-pressure drop from slab a to slab b against lubrication's at flux Q (the mean of the
 * sections at a and b), a row of ends_drop.dat; returns dp / dp_lub - 1. */
static double drop_row(FILE *t, const char *name, const result *r, double a, double b, double theory)
{
  double Q = 0.5 * (section_at(r->m, r->uz, r->p, a).Q + section_at(r->m, r->uz, r->p, b).Q);
  double pa, pb, la, lb;
  slab_pressure(r, a, Q, &pa, &la);
  slab_pressure(r, b, Q, &pb, &lb);
  double dp = pa - pb, dp_lub = la - lb, err = dp / dp_lub - 1;
  fprintf(t, "%s %g %.2f %.2f %.10e %.10e %.10e %.4e %.4e\n", name, r->sc.domain.slant_deg, a, b, Q, dp, dp_lub, err,
          theory);
  printf("%-18s drop p(%g) - p(%g) = %.10g, lubrication %.10g: rel. error %.4e (expected %.4e)\n", name, a, b, dp,
         dp_lub, err, theory);
  return err;
}

/* Wall nodes of the last mesh: distance from R(z), |u| and |phi| there; a row of ends_wall.dat. */
static void wall_row(FILE *t, const char *name, const result *r, int nt_macro)
{
  const mesh *m = r->m;
  double geo = 0, umax = 0, phimax = 0;
  int nodes = 0;
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != MESH_WALL) continue;
    int d[3];
    fe_edge_dofs(m, e, d);
    for (int k = 0; k < 3; k++) {
      double x[2];
      fe_dof_coord(m, FE_P2, d[k], x);
      geo = fmax(geo, fabs(x[1] - wall_R(&r->sc, x[0])));
      umax = fmax(umax, hypot(r->uz[d[k]], r->ur[d[k]]));
      phimax = fmax(phimax, fabs(r->phi[d[k]]));
    }
    nodes += 2; /* the wall is one line: n edges have n + 1 vertices and n midpoints */
  }
  nodes += 1;
  fprintf(t, "%s %g %d %d %d %.0f %.0f %d %.3e %.3e %.3e\n", name, r->sc.domain.slant_deg, nt_macro, r->nt0, m->nt,
          r->nremesh, r->last_adapt, nodes, geo, umax, phimax);
  printf("%-18s wall: %d nodes, max |rho - R(z)| %.2e, max |u| %.2e, max |phi| %.2e; %.0f remeshes, last at step %.0f; "
         "%d triangles (macro %d)\n", name, nodes, geo, umax, phimax, r->nremesh, r->last_adapt, m->nt, nt_macro);
  vc_expect(geo < 1e-13, "%s: wall nodes %.2e off R(z)", name, geo);
  vc_expect(umax < 1e-14, "%s: |u| = %.2e on the wall (no slip)", name, umax);
  vc_expect(phimax < 1e-14, "%s: |phi| = %.2e on the wall (phi = 0)", name, phimax);
  vc_expect(r->nremesh >= 1 && r->last_adapt == 2, "%s: expected a remesh after step 2 (remeshes %g, last at %g)", name,
            r->nremesh, r->last_adapt);
  vc_expect(m->nt > nt_macro, "%s: the last mesh (%d triangles) is not refined from the macro mesh (%d)", name, m->nt,
            nt_macro);
}

static int macro_triangles(const scene *sc)
{
  mesh_channel geo = {-0.5 * sc->domain.length, 0.5 * sc->domain.length, sc->domain.radius, sc->domain.slant_deg};
  mesh *m = NULL;
  die_on(adapt_macro(&geo, sc->numerics.h_bulk, &m), "macro", "adapt_macro");
  int nt = m->nt;
  mesh_destroy(&m);
  return nt;
}

/* k(s) - 1 of the cone (top). */
static double cone_excess(double deg)
{
  double s = deg * PF_PI / 180, c = cos(s), t = tan(s);
  return 3 * c * c * c * t * t * t * t / (4 * (1 - c) * (1 - c) * (1 + 2 * c)) - 1;
}

typedef struct { FILE *flux, *pend, *drop, *slope, *visc, *wall; } tables;

/* 1. inflow ends, no cell and a passive droplet. */
static void check_inflow(const char *out, const level *L, tables *T)
{
  const double u_in = 0.25, R = 1, len = 12;
  char text[2048];
  result r;
  scene_text(L, 0, "count = 0", "", "ends = inflow\nu_in = 0.25", text, sizeof text);
  run_case(out, "inflow_nocell", text, &r);
  double e = flux_rows(T->flux, "inflow_nocell", &r, u_in * PF_PI * R * R);
  vc_expect(e < TOL_ROUND, "inflow, no cell: Q off u_in pi R^2 by %.2e (round-off expected)", e);
  e = end_rows(T->pend, "inflow_nocell", &r, 8 * u_in * len / (R * R), 0, 8 * u_in * len / (R * R));
  vc_expect(e < TOL_ROUND, "inflow, no cell: mean end pressures off Poiseuille by %.2e of the drop", e);
  result_free(&r);

  scene_text(L, 0, "count = 1", "", "ends = inflow\nu_in = 0.25", text, sizeof text);
  run_case(out, "inflow_droplet", text, &r);
  e = flux_rows(T->flux, "inflow_droplet", &r, u_in * PF_PI * R * R);
  vc_expect(e < L->flux, "inflow, droplet: Q off u_in pi R^2 by %.2e > %g", e, L->flux);
  result_free(&r);
}

/* 2. pressure ends, no cell and a passive droplet. */
static void check_pressure(const char *out, const level *L, tables *T)
{
  const double pl = 10, pr = 0, R = 1, len = 12;
  char text[2048];
  result r;
  scene_text(L, 0, "count = 0", "", "ends = pressure\np_left = 10\np_right = 0", text, sizeof text);
  run_case(out, "pressure_nocell", text, &r);
  double e = flux_rows(T->flux, "pressure_nocell", &r, PF_PI * pow(R, 4) * (pl - pr) / (8 * len));
  vc_expect(e < TOL_ROUND, "pressure, no cell: Q off pi R^4 dp / (8 eta L) by %.2e (round-off expected)", e);
  e = end_rows(T->pend, "pressure_nocell", &r, pl, pr, pl - pr);
  vc_expect(e < TOL_ROUND, "pressure, no cell: mean end pressures off by %.2e of the drop", e);
  e = drop_row(T->drop, "pressure_nocell", &r, -4.71, 4.07, 0);
  vc_expect(fabs(e) < TOL_ROUND, "pressure, no cell: interior drop off Poiseuille by %.2e", e);
  result_free(&r);

  scene_text(L, 5, "count = 0", "", "ends = pressure\np_left = 10\np_right = 0", text, sizeof text);
  run_case(out, "pressure_slope5", text, &r);
  e = flux_rows(T->flux, "pressure_slope5", &r, NAN);
  vc_expect(e < L->flux, "pressure, 5 deg, no cell: Q varies by %.2e > %g along z", e, L->flux);
  e = end_rows(T->pend, "pressure_slope5", &r, pl, pr, pl - pr);
  vc_expect(e < L->pend_slope, "pressure, 5 deg, no cell: mean end pressures off by %.2e > %g of the drop", e,
            L->pend_slope);
  /* the whole channel, end to end, at the set pressures (not asserted): lubrication times k, and
   * the end effect */
  double Q = section_at(r.m, r.uz, r.p, 0.37).Q;
  double dp_lub = lub_pressure(&r.sc, Q, -0.5 * len) - lub_pressure(&r.sc, Q, 0.5 * len);
  fprintf(T->drop, "%s %g %.2f %.2f %.10e %.10e %.10e %.4e %.4e\n", "pressure_slope5_ends", 5.0, -0.5 * len, 0.5 * len, Q,
          pl - pr, dp_lub, (pl - pr) / dp_lub - 1, cone_excess(5));
  printf("%-18s end to end: set drop %g, lubrication at Q %.10g: rel. error %.4e (the cone's %.4e; the rest: the ends)\n",
         "pressure_slope5", pl - pr, dp_lub, (pl - pr) / dp_lub - 1, cone_excess(5));
  result_free(&r);

  scene_text(L, 0, "count = 1", "", "ends = pressure\np_left = 10\np_right = 0", text, sizeof text);
  run_case(out, "pressure_droplet", text, &r);
  e = flux_rows(T->flux, "pressure_droplet", &r, NAN);
  vc_expect(e < L->flux, "pressure, droplet: Q varies by %.2e > %g along z", e, L->flux);
  e = end_rows(T->pend, "pressure_droplet", &r, pl, pr, pl - pr);
  vc_expect(e < L->pend, "pressure, droplet: mean end pressures off by %.2e > %g of the drop", e, L->pend);
  result_free(&r);
}

/* 3. the exterior viscosity gradient: the assembly's eta on the run's nodes, and the flow. */
static void check_viscosity(const char *out, const level *L, tables *T)
{
  const double el = 0.25, er = 1.0, ein = 2.0, len = 12;
  char text[2048];
  result r;
  scene_text(L, 0, "count = 1", "eta_in = 2\neta_out_left = 0.25\neta_out_right = 1", "ends = open", text,
             sizeof text);
  run_case(out, "viscosity_droplet", text, &r);
  stokes_params P;
  params_stokes(&r.sc, &P);
  int n2 = fe_ndof(r.m, FE_P2), nout = 0, nin = 0;
  double err = 0, eta_l = 0, eta_r = 0;
  for (int i = 0; i < n2; i++) {
    double x[2], ph = r.phi[i];
    fe_dof_coord(r.m, FE_P2, i, x);
    double eta0 = el + (er - el) * (x[0] + 0.5 * len) / len, want = (1 - ph) * eta0 + ph * ein;
    double eta = stokes_viscosity(&P, r.m, x, ph);
    err = fmax(err, fabs(eta - want));
    nout += ph < 1e-6;
    nin += ph > 1 - 1e-6;
    if (x[0] == -0.5 * len && x[1] == 0) eta_l = eta;
    if (x[0] == 0.5 * len && x[1] == 0) eta_r = eta;
  }
  fprintf(T->visc, "%s %d %d %d %.3e %.10f %.10f\n", "viscosity_droplet", n2, nout, nin, err, eta_l, eta_r);
  printf("%-18s eta at %d nodes (%d outside, %d inside): max error %.2e; eta at the axis ends %.12g, %.12g\n",
         "viscosity_droplet", n2, nout, nin, err, eta_l, eta_r);
  vc_expect(err < 1e-14, "viscosity: the assembly's eta differs from (1 - phi) eta_0(z) + phi eta_in by %.2e", err);
  vc_expect(nout > 20 && nin > 20, "viscosity: too few nodes outside (%d) or inside (%d) the droplet", nout, nin);
  vc_expect(fabs(eta_l - el) < 1e-14 && fabs(eta_r - er) < 1e-14, "viscosity: eta at the ends %.15g, %.15g", eta_l,
            eta_r);
  result_free(&r);

  scene_text(L, 0, "count = 0", "eta_out_left = 0.25\neta_out_right = 1", "ends = pressure\np_left = 10\np_right = 0",
             text, sizeof text);
  run_case(out, "viscosity_nocell", text, &r);
  double e = flux_rows(T->flux, "viscosity_nocell", &r, NAN);
  vc_expect(e < L->flux, "viscosity, no cell: Q varies by %.2e > %g along z", e, L->flux);
  e = drop_row(T->drop, "viscosity_nocell", &r, -3.37, 2.63, 0);
  vc_expect(fabs(e) < L->visc, "viscosity, no cell: drop off 8 Q / (pi R^4) int eta_0 by %.2e > %g", e, L->visc);
  result_free(&r);
}

/* 4. the sloped wall at 1 and 5 degrees, inflow ends, a passive droplet near the narrow end. */
static void check_slope(const char *out, const level *L, tables *T)
{
  const double deg[2] = {1, 5}, u_in = 0.25, a = -0.43, b = 2.63;
  double err[2], ex[2];
  for (int k = 0; k < 2; k++) {
    char text[2048], name[32];
    result r;
    snprintf(name, sizeof name, "slope%g", deg[k]);
    scene_text(L, deg[k], "shape = sphere\nradius = 0.5\ncenter = -4", "", "ends = inflow\nu_in = 0.25", text,
               sizeof text);
    run_case(out, name, text, &r);
    double R0 = wall_R(&r.sc, -0.5 * r.sc.domain.length);
    double e = flux_rows(T->flux, name, &r, u_in * PF_PI * R0 * R0);
    vc_expect(e < L->flux, "%s: Q off u_in pi R(z0)^2 by %.2e > %g", name, e, L->flux);
    ex[k] = cone_excess(deg[k]);
    err[k] = drop_row(T->drop, name, &r, a, b, ex[k]);
    vc_expect(fabs(err[k] - ex[k]) < L->slope, "%s: drop / lubrication - 1 = %.4e, the cone's %.4e: off by %.2e > %g",
              name, err[k], ex[k], err[k] - ex[k], L->slope);
    wall_row(T->wall, name, &r, macro_triangles(&r.sc));
    result_free(&r);
  }
  double ratio = err[1] / err[0], want = ex[1] / ex[0];
  fprintf(T->slope, "%g %g %.4e %.4e %.4e %.4e %.4f %.4f\n", L->h_bulk, L->h_int, err[0], ex[0], err[1], ex[1], ratio,
          want);
  printf("slope: relative error %.4e at 1 deg, %.4e at 5 deg (cone %.4e, %.4e): ratio %.3f, cone %.3f\n", err[0],
         err[1], ex[0], ex[1], ratio, want);
  vc_expect(fabs(ratio / want - 1) < L->ratio, "slope: error ratio 5 deg / 1 deg = %.3f, expected %.3f within %g%%",
            ratio, want, 100 * L->ratio);
}

static FILE *table(vc_table *t, const char *out, const char *name, const char *header)
{
  if (vc_table_open(t, out, name) != 0) { fprintf(stderr, "ends: cannot write %s/%s\n", out, name); exit(2); }
  fputs(header, t->f);
  return t->f;
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--full", NULL};
  vc_opts o = {"build/verify-fast", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--full] [--out DIR]");
  const level quick = {0.04, 0.04, 0.25, 5e-3, 1e-8, 1.2e-2, 2e-5, 2e-5, 0.1};
  const level full = {0.02, 0.02, 0.0625, 1e-4, 1e-8, 3.5e-3, 1e-6, 2e-6, 0.01};
  level L = o.flags & 1 ? full : quick;
  char runs[1100];
  snprintf(runs, sizeof runs, "%s/ends_runs", o.out);
  if (vc_mkdir_p(runs) != 0) { fprintf(stderr, "ends: cannot create %s\n", runs); return 2; }
  vc_table tf, tp, td, ts, tv, tw;
  char lev[200];
  snprintf(lev, sizeof lev, "# eps %g, h_int %g, h_bulk %g; three steps of dt 0.01, remesh after step 2\n", L.eps,
           L.h_int, L.h_bulk);
  tables T;
  T.flux = table(&tf, o.out, "ends_flux.dat", "# flux through sections z = const (verify/ends.c)\n");
  fprintf(T.flux, "%s# rel_dev = Q / Q_ref - 1; Q_ref = u_in pi R(z0)^2 (inflow), pi R^4 dp / (8 eta L) "
                  "(pressure_nocell), else the mean over the sections\n# case slant_deg z R Q Q_ref rel_dev\n", lev);
  T.pend = table(&tp, o.out, "ends_pressure.dat", "# mean pressure over the end sections (verify/ends.c)\n");
  fprintf(T.pend, "%s# case slant_deg end p_mean p_set diff\n", lev);
  T.drop = table(&td, o.out, "ends_drop.dat", "# mean-pressure drop between slabs about z = a < b (verify/ends.c)\n");
  fprintf(T.drop, "%s# dp_lub = 8 Q / pi int_a^b eta_0 R^-4 dz; rel_err = dp / dp_lub - 1; theory: the cone's "
                  "k(s) - 1 (0 when straight)\n# case slant_deg a b Q dp dp_lub rel_err theory\n", lev);
  T.slope = table(&ts, o.out, "ends_slope.dat", "# sloped wall: dp / dp_lub - 1 at 1 and 5 degrees (verify/ends.c)\n");
  fprintf(T.slope, "%s# h_bulk h_int err_1deg cone_1deg err_5deg cone_5deg ratio ratio_cone\n", lev);
  T.visc = table(&tv, o.out, "ends_viscosity.dat", "# the assembly's viscosity on the run's P2 nodes (verify/ends.c)\n");
  fprintf(T.visc, "%s# eta_0 0.25 (left end) to 1 (right end), eta_in 2; max_err = max |eta - ((1 - phi) eta_0(z) + "
                  "phi eta_in)|; eta_left, eta_right on the axis at the ends\n"
                  "# case nodes outside inside max_err eta_left eta_right\n", lev);
  T.wall = table(&tw, o.out, "ends_wall.dat", "# the sloped wall after remeshing (verify/ends.c)\n");
  fprintf(T.wall, "%s# case slant_deg nt_macro nt_step0 nt_last nremesh last_adapt wall_nodes max_geo max_u max_phi\n",
          lev);
  check_inflow(runs, &L, &T);
  check_pressure(runs, &L, &T);
  check_viscosity(runs, &L, &T);
  check_slope(runs, &L, &T);
  vc_table *all[] = {&tf, &tp, &td, &ts, &tv, &tw};
  for (int k = 0; k < 6; k++)
    if (vc_table_close(all[k]) != 0) return 2;
  return vc_finish("ends");
}
