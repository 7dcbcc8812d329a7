/* contour: the level set {phi = level} of a P2 field as line segments, the sharp volume of
 * {phi > level}, and distances to the level set.
 *
 * Each P2 triangle is split into four linear sub-triangles through its vertices and edge
 * midpoints (0,5,4), (5,1,3), (4,3,2), (3,4,5) in fe.h's local numbering; on each the level set
 * of the linear interpolant is a segment.  This is the second-order reconstruction used for
 * the cell outline, the sharp volume V = 2 pi int_{phi > 1/2} rho dA, the cell-end positions
 * and the adaptive-mesh criterion (distance to the interface). */
#ifndef PF_CONTOUR_H
#define PF_CONTOUR_H

#include "fe.h"

typedef struct {
  int n;        /* segments */
  double *seg;  /* [4 n] z0 rho0 z1 rho1 */
  /* bucket grid for distance queries */
  double x0, y0, h;
  int nx, ny, *start, *idx;
} contour;

int contour_create(const mesh *m, const double *phi, double level, contour **out);
void contour_destroy(contour **c);
/* Distance from x to the nearest segment, or dmax if none is closer than dmax. */
double contour_distance(const contour *c, const double *x, double dmax);
/* 1 if some segment is closer than r to x (stops at the first one found). */
int contour_near(const contour *c, const double *x, double r);
/* The segments joined into polylines: segments whose ends coincide (within tol) are neighbours.
 * Chain k has the points pts[2 j], pts[2 j + 1] (z, rho) for first[k] <= j < first[k + 1]; an
 * open chain (axis to axis, or to the domain boundary) runs from its end of smaller z, a closed
 * one starts and ends at the same point; chains are ordered by their smallest z.  Segments
 * shorter than tol are dropped.  *first has nchain + 1 entries; the caller frees first and pts. */
int contour_polylines(const contour *c, double tol, int *nchain, int **first, double **pts);
/* 3D volume 2 pi int rho dA of the region where the piecewise-linear (sub-triangle)
 * interpolant of phi exceeds level. */
double contour_volume(const mesh *m, const double *phi, double level);
/* The same volume split by regions: V[k] over the triangles t with tri[t] = k (0 <= k < n;
 * other labels are left out); tri NULL: all in V[0].  With every triangle in one region, V[0]
 * is contour_volume to the bit (the same sums in the same order). */
void contour_volume_split(const mesh *m, const double *phi, double level, const int *tri, int n, double *V);

#endif
