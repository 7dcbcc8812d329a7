/* adapt: interface-resolving meshes by conforming newest-vertex bisection (NVB).
 *
 * Mesh size of a triangle: h(t) = sqrt(2 |t|), the leg of the right isosceles triangles that
 * NVB produces from the channel macro mesh (mesh.h), so one bisection divides h by sqrt 2 and
 * h_int = 0.25 * 2^{-5.5} = 5.52e-3 (the paper's value) is 11 bisections of the h_bulk = 0.25
 * macro mesh.
 *
 * Target size at distance d from the interface {phi = 1/2}:
 *   h*(d) = h_int                                            for d <= w,
 *   h*(d) = min(h_bulk, h_int exp(grade (d - w) / eps))       beyond,
 *   w = sqrt 2 eps atanh(0.9) + margin eps,
 * where sqrt 2 eps atanh(0.9) is the half width of the band 0.05 < phi < 0.95 of the tanh
 * profile and margin widens it so the interface stays in the fine band for many steps.  The
 * default grade = sqrt(2)/3 equidistributes the P2 interpolation error of the tanh tails
 * (|phi'''| ~ exp(-sqrt 2 d / eps), error ~ h^3 |phi'''|).
 * A triangle is bisected while h(t) > h*(max(0, dist(centroid) - diam(t))), which is
 * conservative.  Meshes are always rebuilt from the macro mesh, so coarsening behind a moving
 * interface is automatic and results do not depend on the adaptation history.
 *
 * NVB (mesh.h invariants): triangle (v0, v1, v2) has refinement edge (v1, v2); bisecting at
 * its midpoint m gives (m, v0, v1) and (m, v2, v0), both counter-clockwise with newest vertex
 * m.  Marked edges are closed under "a triangle with a marked edge has its refinement edge
 * marked", which makes every sweep conforming. */
#ifndef PF_ADAPT_H
#define PF_ADAPT_H

#include "contour.h"
#include "mesh.h"

typedef struct {
  double h_int, h_bulk, eps;
  double margin; /* in units of eps */
  double grade;  /* growth rate of h away from the band, per eps */
  int max_sweeps;
} adapt_params;

void adapt_params_default(adapt_params *p);
double adapt_tri_h(const mesh *m, int t);
double adapt_target_h(const adapt_params *p, double d);
/* Bisect the marked triangles (mark[t] != 0) with conforming closure; *out is a new mesh. */
int adapt_bisect(const mesh *m, const char *mark, mesh **out);
/* Macro mesh of the channel with cells of size h_bulk. */
int adapt_macro(const mesh_channel *geo, double h_bulk, mesh **out);

/* The interface as seen by the adaptation: either a fixed contour or a function giving phi on
 * any mesh (initial tanh profile: repeated interpolate, mark, refine). */
typedef struct {
  const contour *c;                                     /* used when set */
  double (*phi)(const double *x, void *ctx);            /* otherwise interpolated each sweep */
  void *ctx;
} adapt_interface;

/* Refine the macro mesh until every triangle meets the target size. */
int adapt_build(const mesh *macro, const adapt_interface *itf, const adapt_params *p, mesh **out);
/* Cheap per-step check: 1 if some triangle coarser than h_int has a P2 node with
 * 0.05 < phi < 0.95, i.e. the band has reached the edge of the fine region. */
int adapt_needed(const mesh *m, const double *phi, const adapt_params *p);

/* A new mesh refined from the macro mesh around the phi = 1/2 contour of the P2 field phi on m
 * (the fields move to it with fields_transfer, fields.h). */
int adapt_rebuild(const mesh *macro, const mesh *m, const double *phi, const adapt_params *p, mesh **out);

#endif
