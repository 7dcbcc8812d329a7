#include "adapt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "locate.h"
#include "pf_util.h"

/* Sizes within 1% of the target meet it: the paper's h_int = 5.52e-3 is 0.25 2^{-5.5} = 5.5243e-3
 * rounded, i.e. 11 bisections, not 12. */
#define ADAPT_TOL 0.01

void adapt_params_default(adapt_params *p)
{
  p->h_int = 5.52e-3;
  p->h_bulk = 0.25;
  p->eps = 0.02;
  p->margin = 2.0;
  p->grade = sqrt(2.0) / 3.0;
  p->max_sweeps = 40;
}

double adapt_tri_h(const mesh *m, int t) { return sqrt(2.0 * fabs(mesh_tri_area(m, t))); }

double adapt_target_h(const adapt_params *p, double d)
{
  double w = sqrt(2.0) * p->eps * atanh(0.9) + p->margin * p->eps;
  if (d <= w) return p->h_int;
  double h = p->h_int * exp(p->grade * (d - w) / p->eps);
  return h < p->h_bulk ? h : p->h_bulk;
}

int adapt_macro(const mesh_channel *geo, double h_bulk, mesh **out)
{
  int st = PF_OK;
  PF_CHECK(h_bulk > 0, PF_ERR_ARG, "adapt_macro: h_bulk = %g must be positive", h_bulk);
  int nz = (int)ceil((geo->z1 - geo->z0) / h_bulk - 1e-9);
  int nr = (int)ceil(fmax(mesh_wall_radius(geo, geo->z0), mesh_wall_radius(geo, geo->z1)) / h_bulk - 1e-9);
  PF_TRY(mesh_create_channel(geo, nz, nr, out));
done:
  return st;
}

typedef struct {
  double *x;
  int nv, capv;
  int *tv;
  int nt, capt;
} builder;

/* The output never outgrows capt (see adapt_bisect), so a full builder is a broken invariant. */
static int push_tri(builder *b, int v0, int v1, int v2)
{
  if (b->nt == b->capt) return PF_ERR_ARG;
  int *p = b->tv + 3 * b->nt++;
  p[0] = v0; p[1] = v1; p[2] = v2;
  return PF_OK;
}

/* Emit triangle (v0, v1, v2) whose edges opposite v0, v1, v2 are old edges e0, e1, e2 (-1 for
 * new ones), bisecting recursively across marked refinement edges. */
static int emit(builder *b, const char *emark, const int *mid, int v0, int v1, int v2, int e0, int e1, int e2)
{
  if (e0 < 0 || !emark[e0]) return push_tri(b, v0, v1, v2);
  int m = mid[e0], st;
  if ((st = emit(b, emark, mid, m, v0, v1, e2, -1, -1)) != PF_OK) return st;
  return emit(b, emark, mid, m, v2, v0, e1, -1, -1);
}

int adapt_bisect(const mesh *m, const char *mark, mesh **out)
{
  int st = PF_OK, nmark = 0;
  char *emark = NULL;
  int *mid = NULL;
  builder b = {0};
  *out = NULL;
  PF_CALLOC(emark, m->ne);
  PF_ALLOC(mid, m->ne);
  for (int t = 0; t < m->nt; t++)
    if (mark[t]) emark[m->te[3 * t]] = 1;
  for (int changed = 1; changed;) { /* closure */
    changed = 0;
    for (int t = 0; t < m->nt; t++) {
      const int *e = m->te + 3 * t;
      if (!emark[e[0]] && (emark[e[1]] || emark[e[2]])) emark[e[0]] = changed = 1;
    }
  }
  for (int e = 0; e < m->ne; e++) nmark += emark[e];
  b.capv = m->nv + nmark;
  /* each bisected edge splits each of its (at most two) triangles once more: nt + 2 nmark bounds
   * the output */
  b.capt = m->nt + 2 * nmark;
  PF_ALLOC(b.x, 2 * b.capv);
  PF_ALLOC(b.tv, 3 * b.capt);
  memcpy(b.x, m->x, sizeof(double) * 2 * (size_t)m->nv);
  b.nv = m->nv;
  for (int e = 0; e < m->ne; e++) {
    if (!emark[e]) continue;
    const double *p = m->x + 2 * m->ev[2 * e], *q = m->x + 2 * m->ev[2 * e + 1];
    b.x[2 * b.nv] = 0.5 * (p[0] + q[0]);
    b.x[2 * b.nv + 1] = 0.5 * (p[1] + q[1]);
    mid[e] = b.nv++;
  }
  for (int t = 0; t < m->nt; t++) {
    const int *v = m->tv + 3 * t, *e = m->te + 3 * t;
    PF_CHECK(emit(&b, emark, mid, v[0], v[1], v[2], e[0], e[1], e[2]) == PF_OK, PF_ERR_ARG,
             "adapt_bisect: more than %d triangles (nt + 2 x marked edges)", b.capt);
  }
  PF_TRY(mesh_create(b.nv, b.x, b.nt, b.tv, &m->geo, out));
done:
  free(emark);
  free(mid);
  free(b.x);
  free(b.tv);
  return st;
}

/* Distance from the interface beyond which size h is allowed: the inverse of adapt_target_h. */
static double allowed_distance(const adapt_params *p, double h)
{
  double w = sqrt(2.0) * p->eps * atanh(0.9) + p->margin * p->eps;
  return w + p->eps / p->grade * log(h / p->h_int);
}

/* Mark triangles coarser than the target; returns the count.  A triangle of size h > h_int
 * must be bisected when the interface is closer than allowed_distance(h) + diam to its
 * centroid, so each distance query only searches that radius. */
static int mark_coarse(const mesh *m, const contour *c, const adapt_params *p, char *mark)
{
  int n = 0;
  for (int t = 0; t < m->nt; t++) {
    double h = adapt_tri_h(m, t);
    mark[t] = 0;
    if (h <= p->h_int * (1 + ADAPT_TOL)) continue;
    if (h > p->h_bulk * (1 + ADAPT_TOL)) { mark[t] = 1; n++; continue; }
    const int *v = m->tv + 3 * t;
    double xc[2] = {(m->x[2 * v[0]] + m->x[2 * v[1]] + m->x[2 * v[2]]) / 3,
                    (m->x[2 * v[0] + 1] + m->x[2 * v[1] + 1] + m->x[2 * v[2] + 1]) / 3};
    double r = allowed_distance(p, h / (1 + ADAPT_TOL)) + mesh_tri_diameter(m, t);
    mark[t] = (char)contour_near(c, xc, r);
    n += mark[t];
  }
  return n;
}

int adapt_build(const mesh *macro, const adapt_interface *itf, const adapt_params *p, mesh **out)
{
  int st = PF_OK;
  mesh *m = NULL, *next = NULL;
  char *mark = NULL;
  double *phi = NULL;
  contour *c = NULL;
  *out = NULL;
  PF_CHECK(p->h_int > 0 && p->h_int <= p->h_bulk && p->eps > 0 && p->grade > 0, PF_ERR_ARG,
           "adapt_build: need 0 < h_int (%g) <= h_bulk (%g), eps (%g) > 0, grade (%g) > 0", p->h_int, p->h_bulk,
           p->eps, p->grade);
  PF_TRY(mesh_create(macro->nv, macro->x, macro->nt, macro->tv, &macro->geo, &m));
  for (int sweep = 0;; sweep++) {
    PF_CHECK(sweep < p->max_sweeps, PF_ERR_NUMERIC, "adapt_build: no conforming mesh after %d sweeps", sweep);
    const contour *cc = itf->c;
    if (!cc) {
      free(phi);
      PF_ALLOC(phi, fe_ndof(m, FE_P2));
      fe_interpolate(m, FE_P2, itf->phi, itf->ctx, phi);
      contour_destroy(&c);
      PF_TRY(contour_create(m, phi, 0.5, &c));
      cc = c;
    }
    free(mark);
    PF_ALLOC(mark, m->nt);
    if (mark_coarse(m, cc, p, mark) == 0) break;
    PF_TRY(adapt_bisect(m, mark, &next));
    mesh_destroy(&m);
    m = next;
    next = NULL;
  }
  *out = m;
  m = NULL;
done:
  mesh_destroy(&m);
  mesh_destroy(&next);
  free(mark);
  free(phi);
  contour_destroy(&c);
  return st;
}

int adapt_needed(const mesh *m, const double *phi, const adapt_params *p)
{
  int d[6];
  for (int t = 0; t < m->nt; t++) {
    if (adapt_tri_h(m, t) <= p->h_int * (1 + ADAPT_TOL)) continue;
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++)
      if (phi[d[i]] > 0.05 && phi[d[i]] < 0.95) return 1;
  }
  return 0;
}

int adapt_rebuild(const mesh *macro, const mesh *m, const double *phi, const adapt_params *p, mesh **out)
{
  int st = PF_OK;
  contour *c = NULL;
  *out = NULL;
  PF_TRY(contour_create(m, phi, 0.5, &c));
  adapt_interface itf = {c, NULL, NULL};
  PF_TRY(adapt_build(macro, &itf, p, out));
done:
  contour_destroy(&c);
  return st;
}
