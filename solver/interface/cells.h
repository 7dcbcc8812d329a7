/* cells: the cells of a state, the connected components of {phi > 1/2}, and the region of the
 * channel that belongs to each.
 *
 * A cell is a set of P2 nodes with phi > 1/2, two of them joined when they belong to one
 * triangle (union-find): a neck thinner than one triangle separates two cells.  Cells are
 * numbered 0, 1, ... from left to right by their leftmost node (smallest z, then smallest rho),
 * so the ids of cells side by side on the axis stay put while their number does not change.  A
 * cell touches the axis when it holds a node of an axis edge.  The topology guards (guard.h) and
 * the per-cell outputs and volume correction (sim.h, step.c) all count cells here.
 *
 * Regions: every triangle belongs to one cell, the cell of its nodes with phi > 1/2 (a triangle's
 * such nodes are always in one cell), else the nearest cell in triangle hops across shared
 * edges (breadth-first from the cells' triangles, in triangle order, so ties go to the cell
 * reached first).  The regions partition the channel: with one cell every triangle is its own,
 * and the per-cell sharp volumes add up to contour_volume. */
#ifndef PF_CELLS_H
#define PF_CELLS_H

#include "mesh.h"

typedef struct {
  int n;     /* cells */
  int noff;  /* cells holding no node of an axis edge */
  int *tri;  /* [nt] cell of triangle t's region; -1 for every triangle when n = 0 */
  int *edge; /* [ne] cell of the region of a triangle holding edge e (for a boundary edge: its triangle) */
  int *axis; /* [n] 1 if cell k holds a node of an axis edge */
} cells;

/* The cells of the P2 phase field phi on m, and their regions. */
int cells_find(const mesh *m, const double *phi, cells **out);
void cells_destroy(cells **c);
/* The number of cells and of those off the axis, without the regions (the guards). */
int cells_count(const mesh *m, const double *phi, int *n, int *noff);

#endif
