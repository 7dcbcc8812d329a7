#include "cells.h"

#include <math.h>
#include <stdlib.h>

#include "fe.h"
#include "pf_util.h"

static int uf_root(int *up, int i)
{
  while (up[i] != i) i = up[i] = up[up[i]];
  return i;
}

/* A cell's leftmost node (z, rho), its union-find root and whether it holds an axis node. */
typedef struct { double z, r; int root, axis; } ckey;

static int cmp_ckey(const void *a, const void *b)
{
  const ckey *p = a, *q = b;
  if (p->z != q->z) return (p->z > q->z) - (p->z < q->z);
  if (p->r != q->r) return (p->r > q->r) - (p->r < q->r);
  return (p->root > q->root) - (p->root < q->root);
}

/* The nodes with phi > 1/2 joined within triangles: up[] their union-find forest. */
static void join_nodes(const mesh *m, const double *phi, int *up)
{
  int n2 = fe_ndof(m, FE_P2), d[6];
  for (int i = 0; i < n2; i++) up[i] = i;
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    int first = -1;
    for (int k = 0; k < 6; k++) {
      if (!(phi[d[k]] > 0.5)) continue;
      if (first < 0) first = uf_root(up, d[k]);
      else up[uf_root(up, d[k])] = first;
    }
  }
}

/* comp[i] = the cell of P2 node i (numbered left to right), -1 where phi <= 1/2; *n cells,
 * *noff of them holding no node of an axis edge; *on_axis (if not NULL) receives an array of
 * *n flags, 1 for a cell with an axis node (the caller frees it). */
static int components(const mesh *m, const double *phi, int *comp, int *n, int *noff, int **on_axis)
{
  int st = PF_OK, n2 = fe_ndof(m, FE_P2), nc = 0, d[3];
  int *up = NULL;
  char *axis = NULL;
  ckey *key = NULL;
  PF_ALLOC(up, n2);
  PF_CALLOC(axis, n2);
  join_nodes(m, phi, up);
  for (int e = 0; e < m->ne; e++)
    if (m->elabel[e] == MESH_AXIS) {
      fe_edge_dofs(m, e, d);
      for (int k = 0; k < 3; k++) axis[d[k]] = 1;
    }
  for (int i = 0; i < n2; i++) nc += phi[i] > 0.5 && uf_root(up, i) == i;
  PF_ALLOC(key, nc + 1);
  nc = 0;
  for (int i = 0; i < n2; i++)
    if (phi[i] > 0.5 && uf_root(up, i) == i) comp[i] = nc, key[nc++] = (ckey){INFINITY, INFINITY, i, 0};
  for (int i = 0; i < n2; i++) {
    if (!(phi[i] > 0.5)) continue;
    ckey *k = &key[comp[uf_root(up, i)]];
    double x[2];
    fe_dof_coord(m, FE_P2, i, x);
    if (x[0] < k->z || (x[0] == k->z && x[1] < k->r)) k->z = x[0], k->r = x[1];
    k->axis |= axis[i];
  }
  qsort(key, (size_t)nc, sizeof *key, cmp_ckey);
  *noff = 0;
  if (on_axis) PF_ALLOC(*on_axis, nc + 1);
  for (int j = 0; j < nc; j++) {
    comp[key[j].root] = j, *noff += !key[j].axis;
    if (on_axis) (*on_axis)[j] = key[j].axis;
  }
  for (int i = 0; i < n2; i++) comp[i] = phi[i] > 0.5 ? comp[uf_root(up, i)] : -1;
  *n = nc;
done:
  free(key);
  free(up);
  free(axis);
  return st;
}

int cells_count(const mesh *m, const double *phi, int *n, int *noff)
{
  int st = PF_OK, *comp = NULL;
  *n = *noff = 0;
  PF_ALLOC(comp, fe_ndof(m, FE_P2));
  PF_TRY(components(m, phi, comp, n, noff, NULL));
done:
  free(comp);
  return st;
}

/* tri[t] for the triangles holding a node of a cell; the others by breadth-first search across
 * shared edges (e2t: the two triangles of each edge, -1 on the boundary). */
static void regions(const mesh *m, const int *comp, const int *e2t, int *queue, int *tri)
{
  int nq = 0, d[6];
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    tri[t] = -1;
    for (int k = 0; k < 6 && tri[t] < 0; k++) tri[t] = comp[d[k]];
    if (tri[t] >= 0) queue[nq++] = t;
  }
  for (int h = 0; h < nq; h++) {
    int t = queue[h];
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 2; j++) {
        int s = e2t[2 * m->te[3 * t + k] + j];
        if (s >= 0 && tri[s] < 0) tri[s] = tri[t], queue[nq++] = s;
      }
  }
}

int cells_find(const mesh *m, const double *phi, cells **out)
{
  int st = PF_OK, *comp = NULL, *e2t = NULL, *queue = NULL;
  cells *c = NULL;
  *out = NULL;
  PF_CALLOC(c, 1);
  PF_ALLOC(c->tri, m->nt);
  PF_ALLOC(c->edge, m->ne);
  PF_ALLOC(comp, fe_ndof(m, FE_P2));
  PF_ALLOC(e2t, 2 * m->ne);
  PF_ALLOC(queue, m->nt);
  PF_TRY(components(m, phi, comp, &c->n, &c->noff, &c->axis));
  for (int e = 0; e < 2 * m->ne; e++) e2t[e] = -1;
  for (int t = 0; t < m->nt; t++)
    for (int k = 0; k < 3; k++) {
      int e = m->te[3 * t + k];
      e2t[2 * e + (e2t[2 * e] >= 0)] = t;
    }
  regions(m, comp, e2t, queue, c->tri);
  for (int e = 0; e < m->ne; e++) c->edge[e] = e2t[2 * e] >= 0 ? c->tri[e2t[2 * e]] : -1;
  *out = c;
  c = NULL;
done:
  free(comp);
  free(e2t);
  free(queue);
  cells_destroy(&c);
  return st;
}

void cells_destroy(cells **c)
{
  if (!c || !*c) return;
  free((*c)->tri);
  free((*c)->edge);
  free((*c)->axis);
  free(*c);
  *c = NULL;
}
