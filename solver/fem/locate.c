#include "locate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

struct locator {
  const mesh *m;
  double x0, y0, dx, dy;
  int nx, ny;
  int *start; /* [nx ny + 1] CSR of bucket -> triangles */
  int *tri;
};

static void bucket_of(const locator *L, double x, double y, int *i, int *j)
{
  *i = (int)floor((x - L->x0) / L->dx);
  *j = (int)floor((y - L->y0) / L->dy);
  if (*i < 0) *i = 0;
  if (*i >= L->nx) *i = L->nx - 1;
  if (*j < 0) *j = 0;
  if (*j >= L->ny) *j = L->ny - 1;
}

static void tri_bbox(const mesh *m, int t, double *b)
{
  b[0] = b[2] = INFINITY;
  b[1] = b[3] = -INFINITY;
  for (int k = 0; k < 3; k++) {
    const double *p = m->x + 2 * m->tv[3 * t + k];
    if (p[0] < b[0]) b[0] = p[0];
    if (p[0] > b[1]) b[1] = p[0];
    if (p[1] < b[2]) b[2] = p[1];
    if (p[1] > b[3]) b[3] = p[1];
  }
}

int locate_create(const mesh *m, locator **out)
{
  int st = PF_OK;
  locator *L = NULL;
  int *fill = NULL;
  *out = NULL;
  PF_CALLOC(L, 1);
  L->m = m;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int v = 0; v < m->nv; v++) {
    double x = m->x[2 * v], y = m->x[2 * v + 1];
    xmin = fmin(xmin, x); xmax = fmax(xmax, x);
    ymin = fmin(ymin, y); ymax = fmax(ymax, y);
  }
  /* about two triangles per bucket on average */
  double area = (xmax - xmin) * (ymax - ymin), s = sqrt(2.0 * area / m->nt);
  L->nx = (int)ceil((xmax - xmin) / s);
  L->ny = (int)ceil((ymax - ymin) / s);
  if (L->nx < 1) L->nx = 1;
  if (L->ny < 1) L->ny = 1;
  L->x0 = xmin;
  L->y0 = ymin;
  L->dx = (xmax - xmin) / L->nx * (1 + 1e-12);
  L->dy = (ymax - ymin) / L->ny * (1 + 1e-12);
  int nb = L->nx * L->ny;
  PF_CALLOC(L->start, nb + 1);
  for (int pass = 0; pass < 2; pass++) {
    for (int t = 0; t < m->nt; t++) {
      double b[4];
      int i0, j0, i1, j1;
      tri_bbox(m, t, b);
      bucket_of(L, b[0], b[2], &i0, &j0);
      bucket_of(L, b[1], b[3], &i1, &j1);
      for (int i = i0; i <= i1; i++)
        for (int j = j0; j <= j1; j++) {
          int k = i * L->ny + j;
          if (pass == 0) L->start[k + 1]++;
          else L->tri[fill[k]++] = t;
        }
    }
    if (pass == 0) {
      for (int k = 0; k < nb; k++) L->start[k + 1] += L->start[k];
      PF_ALLOC(L->tri, L->start[nb]);
      PF_ALLOC(fill, nb);
      memcpy(fill, L->start, sizeof(int) * (size_t)nb);
    }
  }
  *out = L;
  L = NULL;
done:
  free(fill);
  locate_destroy(&L);
  return st;
}

void locate_destroy(locator **L)
{
  if (!L || !*L) return;
  free((*L)->start);
  free((*L)->tri);
  free(*L);
  *L = NULL;
}

/* Barycentric coordinates of x in triangle t. */
static void barycentric(const mesh *m, int t, const double *x, double *lam)
{
  const double *a = m->x + 2 * m->tv[3 * t], *b = m->x + 2 * m->tv[3 * t + 1], *c = m->x + 2 * m->tv[3 * t + 2];
  double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
  double l1 = ((x[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (x[1] - a[1])) / det;
  double l2 = ((b[0] - a[0]) * (x[1] - a[1]) - (x[0] - a[0]) * (b[1] - a[1])) / det;
  lam[0] = 1 - l1 - l2;
  lam[1] = l1;
  lam[2] = l2;
}

int locate_find(const locator *L, const double *x, double *lam)
{
  int i, j, best = -1;
  double best_neg = -INFINITY, l[3];
  bucket_of(L, x[0], x[1], &i, &j);
  /* the bucket itself first; neighbours only for points just outside the mesh */
  for (int ring = 0; ring <= 1 && best < 0; ring++)
    for (int bi = i - ring; bi <= i + ring; bi++)
      for (int bj = j - ring; bj <= j + ring; bj++) {
        if (bi < 0 || bj < 0 || bi >= L->nx || bj >= L->ny) continue;
        if (ring == 1 && bi != i - 1 && bi != i + 1 && bj != j - 1 && bj != j + 1) continue;
        int k = bi * L->ny + bj;
        for (int p = L->start[k]; p < L->start[k + 1]; p++) {
          int t = L->tri[p];
          barycentric(L->m, t, x, l);
          double neg = fmin(l[0], fmin(l[1], l[2]));
          if (neg >= -1e-12) {
            memcpy(lam, l, sizeof l);
            return t;
          }
          if (neg > best_neg) { best_neg = neg; best = t; }
        }
      }
  if (best < 0 || best_neg < -1e-6) return -1;
  barycentric(L->m, best, x, l);
  double s = 0;
  for (int k = 0; k < 3; k++) { l[k] = fmax(l[k], 0.0); s += l[k]; }
  for (int k = 0; k < 3; k++) lam[k] = l[k] / s;
  return best;
}

int locate_eval(const locator *L, fe_order k, const double *u, const double *x, double *val)
{
  double lam[3], b[6];
  int d[6];
  int t = locate_find(L, x, lam);
  if (t < 0) return -1;
  fe_basis(k, lam[1], lam[2], b);
  fe_dofs(L->m, k, t, d);
  double s = 0;
  for (int i = 0; i < fe_ndof_local(k); i++) s += b[i] * u[d[i]];
  *val = s;
  return 0;
}

int locate_transfer(const locator *L, fe_order k, const double *u, const mesh *mnew, double *unew)
{
  int st = PF_OK, n = fe_ndof(mnew, k);
  for (int i = 0; i < n; i++) {
    double x[2];
    fe_dof_coord(mnew, k, i, x);
    PF_CHECK(locate_eval(L, k, u, x, &unew[i]) == 0, PF_ERR_ARG,
             "locate_transfer: node %d at (%g, %g) lies outside the old mesh", i, x[0], x[1]);
  }
done:
  return st;
}

int locate_map_create(const locator *L, const mesh *mnew, locate_map **out)
{
  int st = PF_OK, n = fe_ndof(mnew, FE_P2);
  locate_map *mp = NULL;
  *out = NULL;
  PF_CALLOC(mp, 1);
  mp->n = n;
  mp->nv = mnew->nv;
  PF_ALLOC(mp->tri, n);
  PF_ALLOC(mp->lam, 3 * n);
  for (int i = 0; i < n; i++) {
    double x[2];
    fe_dof_coord(mnew, FE_P2, i, x);
    mp->tri[i] = locate_find(L, x, mp->lam + 3 * i);
    PF_CHECK(mp->tri[i] >= 0, PF_ERR_ARG, "locate_map_create: node %d at (%g, %g) lies outside the old mesh", i,
             x[0], x[1]);
  }
  *out = mp;
  mp = NULL;
done:
  locate_map_destroy(&mp);
  return st;
}

void locate_map_destroy(locate_map **mp)
{
  if (!mp || !*mp) return;
  free((*mp)->tri);
  free((*mp)->lam);
  free(*mp);
  *mp = NULL;
}

void locate_map_apply(const locate_map *mp, const mesh *mold, fe_order k, const double *u, double *unew)
{
  int n = k == FE_P1 ? mp->nv : mp->n, nl = fe_ndof_local(k), d[6];
  double b[6];
  for (int i = 0; i < n; i++) {
    const double *l = mp->lam + 3 * i;
    fe_basis(k, l[1], l[2], b);
    fe_dofs(mold, k, mp->tri[i], d);
    double s = 0;
    for (int j = 0; j < nl; j++) s += b[j] * u[d[j]];
    unew[i] = s;
  }
}
