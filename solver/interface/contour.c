#include "contour.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

static const int SUB[4][3] = {{0, 5, 4}, {5, 1, 3}, {4, 3, 2}, {3, 4, 5}};

/* The six P2 node coordinates and values of triangle t. */
static void p2_nodes(const mesh *m, const double *phi, int t, double (*x)[2], double *v)
{
  int d[6];
  fe_dofs(m, FE_P2, t, d);
  for (int i = 0; i < 6; i++) {
    fe_dof_coord(m, FE_P2, d[i], x[i]);
    v[i] = phi[d[i]];
  }
}

/* Segment of {f = level} in the linear triangle (x, f); returns 1 if there is one. */
static int tri_segment(double (*x)[2], const double *f, double level, double *s)
{
  int np = 0;
  for (int k = 0; k < 3 && np < 2; k++) {
    int a = k, b = (k + 1) % 3;
    double fa = f[a] - level, fb = f[b] - level;
    if ((fa < 0) != (fb < 0)) {
      double t = fa / (fa - fb);
      s[2 * np] = x[a][0] + t * (x[b][0] - x[a][0]);
      s[2 * np + 1] = x[a][1] + t * (x[b][1] - x[a][1]);
      np++;
    }
  }
  return np == 2;
}

static void contour_buckets(contour *c)
{
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY, len = 0;
  for (int i = 0; i < c->n; i++) {
    const double *s = c->seg + 4 * i;
    xmin = fmin(xmin, fmin(s[0], s[2])); xmax = fmax(xmax, fmax(s[0], s[2]));
    ymin = fmin(ymin, fmin(s[1], s[3])); ymax = fmax(ymax, fmax(s[1], s[3]));
    len += hypot(s[2] - s[0], s[3] - s[1]);
  }
  c->h = fmax(4 * len / c->n, 1e-3 * fmax(xmax - xmin, ymax - ymin) + 1e-12);
  c->x0 = xmin - c->h;
  c->y0 = ymin - c->h;
  c->nx = (int)((xmax - c->x0) / c->h) + 2;
  c->ny = (int)((ymax - c->y0) / c->h) + 2;
}

static void seg_bucket_range(const contour *c, const double *s, int *r)
{
  r[0] = (int)((fmin(s[0], s[2]) - c->x0) / c->h);
  r[1] = (int)((fmax(s[0], s[2]) - c->x0) / c->h);
  r[2] = (int)((fmin(s[1], s[3]) - c->y0) / c->h);
  r[3] = (int)((fmax(s[1], s[3]) - c->y0) / c->h);
}

/* Room for segment c->n: the capacity *cap doubles when full (pf_malloc, so the allocation
 * sweep reaches it). */
static int grow_segments(contour *c, int *cap)
{
  int st = PF_OK;
  double *grown = NULL;
  if (c->n < *cap) return PF_OK;
  PF_ALLOC(grown, 8 * (size_t)*cap);
  memcpy(grown, c->seg, sizeof(double) * 4 * (size_t)c->n);
  free(c->seg);
  c->seg = grown;
  *cap *= 2;
done:
  return st;
}

int contour_create(const mesh *m, const double *phi, double level, contour **out)
{
  int st = PF_OK, cap = 64, *fill = NULL;
  contour *c = NULL;
  *out = NULL;
  PF_CALLOC(c, 1);
  PF_ALLOC(c->seg, 4 * cap);
  for (int t = 0; t < m->nt; t++) {
    double x[6][2], v[6];
    p2_nodes(m, phi, t, x, v);
    double lo = v[0], hi = v[0];
    for (int i = 1; i < 6; i++) lo = fmin(lo, v[i]), hi = fmax(hi, v[i]);
    if (lo >= level || hi < level) continue;
    for (int k = 0; k < 4; k++) {
      double xs[3][2], fs[3], s[4];
      for (int i = 0; i < 3; i++) {
        xs[i][0] = x[SUB[k][i]][0];
        xs[i][1] = x[SUB[k][i]][1];
        fs[i] = v[SUB[k][i]];
      }
      if (!tri_segment(xs, fs, level, s)) continue;
      PF_TRY(grow_segments(c, &cap));
      memcpy(c->seg + 4 * c->n++, s, sizeof s);
    }
  }
  if (c->n > 0) {
    contour_buckets(c);
    int nb = c->nx * c->ny;
    PF_CALLOC(c->start, nb + 1);
    for (int pass = 0; pass < 2; pass++) {
      for (int i = 0; i < c->n; i++) {
        int r[4];
        seg_bucket_range(c, c->seg + 4 * i, r);
        for (int a = r[0]; a <= r[1]; a++)
          for (int b = r[2]; b <= r[3]; b++) {
            int k = a * c->ny + b;
            if (pass == 0) c->start[k + 1]++;
            else c->idx[fill[k]++] = i;
          }
      }
      if (pass == 0) {
        for (int k = 0; k < nb; k++) c->start[k + 1] += c->start[k];
        PF_ALLOC(c->idx, c->start[nb]);
        PF_ALLOC(fill, nb);
        memcpy(fill, c->start, sizeof(int) * (size_t)nb);
      }
    }
  }
  *out = c;
  c = NULL;
done:
  free(fill);
  contour_destroy(&c);
  return st;
}

void contour_destroy(contour **c)
{
  if (!c || !*c) return;
  free((*c)->seg);
  free((*c)->start);
  free((*c)->idx);
  free(*c);
  *c = NULL;
}

static double seg_dist2(const double *s, const double *x)
{
  double dx = s[2] - s[0], dy = s[3] - s[1], l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((x[0] - s[0]) * dx + (x[1] - s[1]) * dy) / l2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  double ex = x[0] - s[0] - t * dx, ey = x[1] - s[1] - t * dy;
  return ex * ex + ey * ey;
}

/* Bucket range of the square of half width r about x. */
static void query_range(const contour *c, const double *x, double r, int *q)
{
  q[0] = (int)floor((x[0] - r - c->x0) / c->h);
  q[1] = (int)floor((x[0] + r - c->x0) / c->h);
  q[2] = (int)floor((x[1] - r - c->y0) / c->h);
  q[3] = (int)floor((x[1] + r - c->y0) / c->h);
  if (q[0] < 0) q[0] = 0;
  if (q[2] < 0) q[2] = 0;
  if (q[1] >= c->nx) q[1] = c->nx - 1;
  if (q[3] >= c->ny) q[3] = c->ny - 1;
}

int contour_near(const contour *c, const double *x, double r)
{
  if (!c || c->n == 0) return 0;
  int q[4];
  query_range(c, x, r, q);
  for (int a = q[0]; a <= q[1]; a++)
    for (int b = q[2]; b <= q[3]; b++) {
      int k = a * c->ny + b;
      for (int p = c->start[k]; p < c->start[k + 1]; p++)
        if (seg_dist2(c->seg + 4 * c->idx[p], x) < r * r) return 1;
    }
  return 0;
}

double contour_distance(const contour *c, const double *x, double dmax)
{
  if (!c || c->n == 0) return dmax;
  double best = dmax * dmax;
  int q[4];
  query_range(c, x, dmax, q);
  for (int a = q[0]; a <= q[1]; a++)
    for (int b = q[2]; b <= q[3]; b++) {
      int k = a * c->ny + b;
      for (int p = c->start[k]; p < c->start[k + 1]; p++) {
        double d = seg_dist2(c->seg + 4 * c->idx[p], x);
        if (d < best) best = d;
      }
    }
  return sqrt(best);
}

/* int rho dA over the triangle (x0, x1, x2): area times mean rho. */
typedef struct { double z, r; int e; } cend;

static int cmp_cend(const void *a, const void *b)
{
  const cend *p = a, *q = b;
  if (p->z != q->z) return (p->z > q->z) - (p->z < q->z);
  return (p->r > q->r) - (p->r < q->r);
}

typedef struct { int start, n; double zmin; } cchain;

static int cmp_cchain(const void *a, const void *b)
{
  double d = ((const cchain *)a)->zmin - ((const cchain *)b)->zmin;
  return (d > 0) - (d < 0);
}

/* Segment ends e = 2 s + j (j = 0, 1) are matched to the coinciding end of another segment by a
 * sweep in z; a walk then follows segment, partner end, segment ... from each unmatched end (open
 * chains), and from the leftover segments (closed chains). */
int contour_polylines(const contour *c, double tol, int *nchain, int **first, double **pts)
{
  int st = PF_OK, n = c->n, np = 0, nc = 0, *partner = NULL, *keep = NULL;
  char *used = NULL;
  cend *ends = NULL;
  cchain *ch = NULL;
  double *p = NULL, *q = NULL;
  *nchain = 0, *first = NULL, *pts = NULL;
  PF_ALLOC(ends, 2 * n + 1);
  PF_ALLOC(partner, 2 * n + 1);
  PF_CALLOC(keep, n + 1);
  PF_CALLOC(used, n + 1);
  PF_ALLOC(ch, n + 1);
  PF_ALLOC(p, 4 * n + 2);
  int ne = 0;
  for (int s = 0; s < n; s++) {
    const double *g = c->seg + 4 * s;
    if (hypot(g[2] - g[0], g[3] - g[1]) < tol) continue;
    keep[s] = 1;
    for (int j = 0; j < 2; j++) ends[ne++] = (cend){g[2 * j], g[2 * j + 1], 2 * s + j};
  }
  for (int i = 0; i < 2 * n; i++) partner[i] = -1;
  qsort(ends, (size_t)ne, sizeof *ends, cmp_cend);
  for (int i = 0; i < ne; i++) {
    if (partner[ends[i].e] >= 0) continue;
    for (int j = i + 1; j < ne && ends[j].z - ends[i].z <= tol; j++)
      if (partner[ends[j].e] < 0 && ends[j].e / 2 != ends[i].e / 2 && fabs(ends[j].r - ends[i].r) <= tol) {
        partner[ends[i].e] = ends[j].e, partner[ends[j].e] = ends[i].e;
        break;
      }
  }
  /* pass 0: open chains from unmatched ends; pass 1: closed chains from leftover segments */
  for (int pass = 0; pass < 2; pass++)
    for (int e0 = 0; e0 < 2 * n; e0++) {
      int s = e0 / 2;
      if (!keep[s] || used[s] || (pass == 0 && partner[e0] >= 0)) continue;
      ch[nc].start = np;
      int e = e0;
      p[2 * np] = c->seg[4 * s + 2 * (e % 2)], p[2 * np + 1] = c->seg[4 * s + 2 * (e % 2) + 1], np++;
      while (!used[e / 2]) {
        int o = e ^ 1;
        used[e / 2] = 1;
        p[2 * np] = c->seg[4 * (o / 2) + 2 * (o % 2)], p[2 * np + 1] = c->seg[4 * (o / 2) + 2 * (o % 2) + 1], np++;
        if (partner[o] < 0) break;
        e = partner[o];
      }
      ch[nc].n = np - ch[nc].start;
      double zmin = INFINITY;
      for (int j = ch[nc].start; j < np; j++) zmin = fmin(zmin, p[2 * j]);
      ch[nc].zmin = zmin;
      /* an open chain runs from its end of smaller z */
      int a = ch[nc].start, b = np - 1;
      if (pass == 0 && p[2 * b] < p[2 * a])
        for (; a < b; a++, b--) {
          double tz = p[2 * a], tr = p[2 * a + 1];
          p[2 * a] = p[2 * b], p[2 * a + 1] = p[2 * b + 1], p[2 * b] = tz, p[2 * b + 1] = tr;
        }
      nc++;
    }
  qsort(ch, (size_t)nc, sizeof *ch, cmp_cchain);
  PF_ALLOC(*first, nc + 1);
  PF_ALLOC(q, 2 * np + 1);
  int k = 0;
  for (int i = 0; i < nc; i++) {
    (*first)[i] = k;
    memcpy(q + 2 * k, p + 2 * ch[i].start, sizeof(double) * 2 * (size_t)ch[i].n);
    k += ch[i].n;
  }
  (*first)[nc] = k;
  *pts = q, q = NULL;
  *nchain = nc;
done:
  if (st != PF_OK) free(*first), *first = NULL;
  free(q);
  free(p);
  free(ch);
  free(used);
  free(keep);
  free(partner);
  free(ends);
  return st;
}

static double tri_rho_area(const double *a, const double *b, const double *c)
{
  double area = 0.5 * fabs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
  return area * (a[1] + b[1] + c[1]) / 3.0;
}

/* int rho over {f > level} in the linear triangle. */
static double tri_volume_above(double (*x)[2], const double *f, double level)
{
  int above[3], na = 0;
  for (int i = 0; i < 3; i++) na += above[i] = f[i] > level;
  if (na == 0) return 0;
  if (na == 3) return tri_rho_area(x[0], x[1], x[2]);
  /* the lone vertex (above if na == 1, below if na == 2) cuts off a small triangle */
  int lone = 0;
  for (int i = 0; i < 3; i++)
    if (above[i] == (na == 1)) lone = i;
  int a = (lone + 1) % 3, b = (lone + 2) % 3;
  double ta = (f[lone] - level) / (f[lone] - f[a]), tb = (f[lone] - level) / (f[lone] - f[b]);
  double pa[2] = {x[lone][0] + ta * (x[a][0] - x[lone][0]), x[lone][1] + ta * (x[a][1] - x[lone][1])};
  double pb[2] = {x[lone][0] + tb * (x[b][0] - x[lone][0]), x[lone][1] + tb * (x[b][1] - x[lone][1])};
  double small = tri_rho_area(x[lone], pa, pb);
  return na == 1 ? small : tri_rho_area(x[0], x[1], x[2]) - small;
}

void contour_volume_split(const mesh *m, const double *phi, double level, const int *tri, int n, double *V)
{
  for (int k = 0; k < n; k++) V[k] = 0;
  for (int t = 0; t < m->nt; t++) {
    int k = tri ? tri[t] : 0;
    if (k < 0 || k >= n) continue;
    double x[6][2], v[6];
    p2_nodes(m, phi, t, x, v);
    for (int j = 0; j < 4; j++) {
      double xs[3][2], fs[3];
      for (int i = 0; i < 3; i++) {
        xs[i][0] = x[SUB[j][i]][0];
        xs[i][1] = x[SUB[j][i]][1];
        fs[i] = v[SUB[j][i]];
      }
      V[k] += tri_volume_above(xs, fs, level);
    }
  }
  for (int k = 0; k < n; k++) V[k] *= 2 * PF_PI;
}

double contour_volume(const mesh *m, const double *phi, double level)
{
  double V;
  contour_volume_split(m, phi, level, NULL, 1, &V);
  return V;
}
