/* mesh: conforming triangle meshes of the axisymmetric half plane (z, rho), rho >= 0.
 *
 * Invariants (checked by mesh_check):
 *  - x[2*i] = z, x[2*i+1] = rho of vertex i.
 *  - Triangle t has vertices tv[3t..3t+2], counter-clockwise in the (z, rho) plane
 *    (z as abscissa), so the affine map from the reference triangle has det J > 0.
 *  - Local edge k of a triangle is the edge opposite local vertex k: edge 0 = (v1, v2),
 *    edge 1 = (v2, v0), edge 2 = (v0, v1).  te[3t+k] is its global number.
 *  - Edge 0 is the refinement edge for newest-vertex bisection; v0 is the newest vertex.
 *    The channel macro meshes put the right angle at v0, so edge 0 is the hypotenuse and
 *    the two triangles of each macro square share their refinement edge.
 *  - ev[2e] < ev[2e+1]; elabel[e] is the boundary label of edge e (MESH_INTERIOR inside).
 *  - P2 degrees of freedom: vertex i is dof i, the midpoint of edge e is dof nv + e.
 */
#ifndef PF_MESH_H
#define PF_MESH_H

enum { MESH_INTERIOR = 0, MESH_AXIS = 1, MESH_WALL = 2, MESH_LEFT = 3, MESH_RIGHT = 4, MESH_NLABEL = 5 };

/* Channel geometry: z in [z0, z1], wall radius R(z) = R + tan(slant) * (z - (z0 + z1) / 2). */
typedef struct {
  double z0, z1;
  double R;          /* wall radius at the channel centre */
  double slant_deg;  /* opening angle of the wall in degrees (0: straight channel) */
} mesh_channel;

typedef struct {
  int nv, nt, ne;
  double *x;   /* [2 nv] (z, rho) */
  int *tv;     /* [3 nt] vertices, counter-clockwise */
  int *te;     /* [3 nt] edges, local edge k opposite local vertex k */
  int *ev;     /* [2 ne] edge end points, ev[2e] < ev[2e+1] */
  int *elabel; /* [ne] boundary label */
  mesh_channel geo;
} mesh;

double mesh_wall_radius(const mesh_channel *geo, double z);
/* Structured macro mesh: nz x nr cells in (z, rho / R(z)), each split into two right triangles. */
int mesh_create_channel(const mesh_channel *geo, int nz, int nr, mesh **out);
/* Mesh from vertices and counter-clockwise triangles (copied); builds edges and labels the
 * boundary edges from the channel geometry. */
int mesh_create(int nv, const double *x, int nt, const int *tv, const mesh_channel *geo, mesh **out);
void mesh_destroy(mesh **m);
/* Orientation, edge consistency and conformity (every interior edge in exactly two triangles,
 * boundary edges labelled). */
int mesh_check(const mesh *m);
/* Signed area of triangle t (positive for counter-clockwise). */
double mesh_tri_area(const mesh *m, int t);
/* Longest edge length of triangle t. */
double mesh_tri_diameter(const mesh *m, int t);

#endif
