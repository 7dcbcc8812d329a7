#include "mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

double mesh_wall_radius(const mesh_channel *geo, double z)
{
  return geo->R + tan(geo->slant_deg * PF_PI / 180.0) * (z - 0.5 * (geo->z0 + geo->z1));
}

void mesh_destroy(mesh **m)
{
  if (!m || !*m) return;
  free((*m)->x);
  free((*m)->tv);
  free((*m)->te);
  free((*m)->ev);
  free((*m)->elabel);
  free(*m);
  *m = NULL;
}

typedef struct { long long key; int slot; } edge_key;

static int cmp_edge_key(const void *a, const void *b)
{
  const edge_key *p = a, *q = b;
  if (p->key != q->key) return p->key < q->key ? -1 : 1;
  return p->slot - q->slot;
}

/* Label a boundary edge from the positions of its end points. */
static int classify_edge(const mesh *m, int a, int b)
{
  const double *xa = m->x + 2 * a, *xb = m->x + 2 * b;
  double L = m->geo.z1 - m->geo.z0, tol = 1e-10 * (L > 1 ? L : 1);
  if (fabs(xa[1]) < tol && fabs(xb[1]) < tol) return MESH_AXIS;
  if (fabs(xa[0] - m->geo.z0) < tol && fabs(xb[0] - m->geo.z0) < tol) return MESH_LEFT;
  if (fabs(xa[0] - m->geo.z1) < tol && fabs(xb[0] - m->geo.z1) < tol) return MESH_RIGHT;
  return MESH_WALL;
}

/* Build te, ev and elabel from tv: sort the 3 nt half edges by their vertex pair. */
static int mesh_build_edges(mesh *m)
{
  int st = PF_OK, nh = 3 * m->nt, ne = 0;
  edge_key *h = NULL;
  int *count = NULL;
  PF_ALLOC(h, nh);
  for (int t = 0; t < m->nt; t++)
    for (int k = 0; k < 3; k++) {
      int a = m->tv[3 * t + (k + 1) % 3], b = m->tv[3 * t + (k + 2) % 3];
      if (a > b) { int s = a; a = b; b = s; }
      h[3 * t + k].key = (long long)a * m->nv + b;
      h[3 * t + k].slot = 3 * t + k;
    }
  qsort(h, (size_t)nh, sizeof *h, cmp_edge_key);
  for (int i = 0; i < nh; i++) ne += (i == 0 || h[i].key != h[i - 1].key);
  m->ne = ne;
  PF_ALLOC(m->te, nh);
  PF_ALLOC(m->ev, 2 * ne);
  PF_ALLOC(m->elabel, ne);
  PF_CALLOC(count, ne);
  for (int i = 0, e = -1; i < nh; i++) {
    if (i == 0 || h[i].key != h[i - 1].key) {
      e++;
      m->ev[2 * e] = (int)(h[i].key / m->nv);
      m->ev[2 * e + 1] = (int)(h[i].key % m->nv);
    }
    m->te[h[i].slot] = e;
    count[e]++;
  }
  for (int e = 0; e < ne; e++)
    m->elabel[e] = count[e] == 1 ? classify_edge(m, m->ev[2 * e], m->ev[2 * e + 1]) : MESH_INTERIOR;
done:
  free(h);
  free(count);
  return st;
}

int mesh_create(int nv, const double *x, int nt, const int *tv, const mesh_channel *geo, mesh **out)
{
  int st = PF_OK;
  mesh *m = NULL;
  *out = NULL;
  PF_CHECK(nv >= 3 && nt >= 1 && x && tv && geo, PF_ERR_ARG, "mesh_create: empty mesh");
  PF_CALLOC(m, 1);
  m->nv = nv;
  m->nt = nt;
  m->geo = *geo;
  PF_ALLOC(m->x, 2 * nv);
  PF_ALLOC(m->tv, 3 * nt);
  memcpy(m->x, x, sizeof(double) * 2 * (size_t)nv);
  memcpy(m->tv, tv, sizeof(int) * 3 * (size_t)nt);
  PF_TRY(mesh_build_edges(m));
  *out = m;
  m = NULL;
done:
  mesh_destroy(&m);
  return st;
}

int mesh_create_channel(const mesh_channel *geo, int nz, int nr, mesh **out)
{
  int st = PF_OK, nv = (nz + 1) * (nr + 1), nt = 2 * nz * nr;
  double *x = NULL;
  int *tv = NULL;
  *out = NULL;
  PF_CHECK(nz >= 1 && nr >= 1, PF_ERR_ARG, "mesh_create_channel: nz = %d, nr = %d must be >= 1", nz, nr);
  PF_CHECK(geo->z1 > geo->z0, PF_ERR_ARG, "mesh_create_channel: z1 = %g must exceed z0 = %g", geo->z1, geo->z0);
  PF_CHECK(mesh_wall_radius(geo, geo->z0) > 0 && mesh_wall_radius(geo, geo->z1) > 0, PF_ERR_ARG,
           "mesh_create_channel: wall radius must stay positive (R = %g, slant = %g deg)", geo->R, geo->slant_deg);
  PF_ALLOC(x, 2 * nv);
  PF_ALLOC(tv, 3 * nt);
  for (int i = 0; i <= nz; i++) {
    double z = geo->z0 + (geo->z1 - geo->z0) * i / nz, Rz = mesh_wall_radius(geo, z);
    for (int j = 0; j <= nr; j++) {
      x[2 * (i * (nr + 1) + j)] = z;
      x[2 * (i * (nr + 1) + j) + 1] = Rz * j / nr;
    }
  }
  /* Cell (i, j) with corners a=(i,j), b=(i+1,j), c=(i+1,j+1), d=(i,j+1), split along b-d:
   * triangles (a, b, d) and (c, d, b), right angles at a and c, both counter-clockwise. */
  for (int i = 0, t = 0; i < nz; i++)
    for (int j = 0; j < nr; j++, t += 2) {
      int a = i * (nr + 1) + j, b = a + nr + 1, c = b + 1, d = a + 1;
      int *p = tv + 3 * t;
      p[0] = a; p[1] = b; p[2] = d;
      p[3] = c; p[4] = d; p[5] = b;
    }
  PF_TRY(mesh_create(nv, x, nt, tv, geo, out));
done:
  free(x);
  free(tv);
  return st;
}

double mesh_tri_area(const mesh *m, int t)
{
  const double *a = m->x + 2 * m->tv[3 * t], *b = m->x + 2 * m->tv[3 * t + 1], *c = m->x + 2 * m->tv[3 * t + 2];
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
}

double mesh_tri_diameter(const mesh *m, int t)
{
  double h = 0;
  for (int k = 0; k < 3; k++) {
    const double *a = m->x + 2 * m->tv[3 * t + k], *b = m->x + 2 * m->tv[3 * t + (k + 1) % 3];
    double l = hypot(b[0] - a[0], b[1] - a[1]);
    if (l > h) h = l;
  }
  return h;
}

int mesh_check(const mesh *m)
{
  int st = PF_OK;
  int *count = NULL;
  PF_CHECK(m && m->nt > 0, PF_ERR_ARG, "mesh_check: empty mesh");
  PF_CALLOC(count, m->ne);
  for (int t = 0; t < m->nt; t++) {
    PF_CHECK(mesh_tri_area(m, t) > 0, PF_ERR_ARG, "mesh_check: triangle %d is not counter-clockwise", t);
    for (int k = 0; k < 3; k++) {
      int e = m->te[3 * t + k], a = m->tv[3 * t + (k + 1) % 3], b = m->tv[3 * t + (k + 2) % 3];
      if (a > b) { int s = a; a = b; b = s; }
      PF_CHECK(e >= 0 && e < m->ne && m->ev[2 * e] == a && m->ev[2 * e + 1] == b, PF_ERR_ARG,
               "mesh_check: local edge %d of triangle %d does not join its opposite vertices", k, t);
      count[e]++;
    }
  }
  for (int e = 0; e < m->ne; e++) {
    PF_CHECK(count[e] == 1 || count[e] == 2, PF_ERR_ARG, "mesh_check: edge %d lies in %d triangles", e, count[e]);
    PF_CHECK((count[e] == 1) == (m->elabel[e] != MESH_INTERIOR), PF_ERR_ARG,
             "mesh_check: edge %d: %s edge labelled %d (hanging node or wrong label)", e,
             count[e] == 1 ? "boundary" : "interior", m->elabel[e]);
  }
  /* Euler's formula for a simply connected triangulation: nv - ne + nt = 1. */
  PF_CHECK(m->nv - m->ne + m->nt == 1, PF_ERR_ARG, "mesh_check: nv - ne + nt = %d, expected 1 (non-conforming mesh?)",
           m->nv - m->ne + m->nt);
done:
  free(count);
  return st;
}
