/* locate: point location in a triangle mesh and evaluation of P1/P2 fields at arbitrary points,
 * with a uniform bucket grid over the bounding box (each bucket lists the triangles whose
 * bounding boxes overlap it).  Used to transfer fields between meshes and to sample outputs. */
#ifndef PF_LOCATE_H
#define PF_LOCATE_H

#include "fe.h"

typedef struct locator locator;

int locate_create(const mesh *m, locator **out);
void locate_destroy(locator **L);
/* Triangle containing x and the barycentric coordinates of x in it (l0 = 1 - xi - eta, xi, eta).
 * Points slightly outside the mesh (round-off at the boundary) go to the nearest triangle with
 * clamped coordinates.  Returns -1 only when x is farther than one bucket from every triangle. */
int locate_find(const locator *L, const double *x, double *lam);
/* Value of the field u (fe order k, global coefficients) at x; returns 0 when located. */
int locate_eval(const locator *L, fe_order k, const double *u, const double *x, double *val);
/* Nodal interpolation onto mesh mnew of the field u given on L's mesh: exact when u is a
 * polynomial of degree <= k.  Returns PF_ERR_ARG if a node of mnew lies outside the old mesh. */
int locate_transfer(const locator *L, fe_order k, const double *u, const mesh *mnew, double *unew);

/* Where the P2 nodes of a new mesh lie in the old one: located once, applied to every field
 * (a P1 field uses the first nv entries, the vertices). */
typedef struct {
  int n;       /* P2 nodes of the new mesh */
  int nv;      /* its vertices (the first nv nodes) */
  int *tri;    /* [n] triangle of the old mesh */
  double *lam; /* [3 n] barycentric coordinates in it */
} locate_map;

int locate_map_create(const locator *L, const mesh *mnew, locate_map **out);
void locate_map_destroy(locate_map **mp);
/* unew = nodal interpolant on the new mesh of the old field u (order k). */
void locate_map_apply(const locate_map *mp, const mesh *mold, fe_order k, const double *u, double *unew);

#endif
