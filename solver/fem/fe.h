/* fe: Lagrange P1 and P2 elements on triangles, quadrature, and the axisymmetric measure.
 *
 * Axisymmetry lives here, once: every integral over the meridian half plane is taken with the
 * weight rho, so that  int_Omega3D f dV = 2 pi int f rho dz drho  and the factor 2 pi cancels
 * in every weak form.  fe_elem_eval stores w[q] = (quadrature weight) * |det J| * rho_q; the
 * planar weight (without rho) is kept separately in wp[q] for the few planar operators
 * (docs/model.md: the planar div(M grad mu) option).  Quadrature points are interior to triangles,
 * so rho_q > 0 and the hoop terms u_rho / rho are evaluated without division by zero.
 *
 * Reference triangle (0,0), (1,0), (0,1); barycentrics l0 = 1 - x - y, l1 = x, l2 = y.
 * P2 local nodes: 0, 1, 2 the vertices, 3, 4, 5 the midpoints of local edges 0, 1, 2
 * (edge k opposite vertex k).  P2 global dofs: vertices 0..nv-1, edge midpoints nv + e.
 */
#ifndef PF_FE_H
#define PF_FE_H

#include "mesh.h"

#define FE_MAXQ 64

typedef enum { FE_P1 = 1, FE_P2 = 2 } fe_order;

/* A quadrature rule on the reference triangle (weights sum to 1/2). */
typedef struct {
  int n;       /* number of points */
  int degree;  /* polynomials of total degree <= degree are integrated exactly */
  double xi[FE_MAXQ], eta[FE_MAXQ], w[FE_MAXQ];
} fe_quad;

/* Collapsed (Duffy) Gauss-Legendre rule with m points per direction (GSL's nodes): exact to
 * degree 2m - 2; m in [1, 8].  Returns a pointer to a rule built on first use. */
const fe_quad *fe_quad_collapsed(int m);
/* The symmetric rule (Dunavant's) of the smallest degree >= `degree` among 2, 4, 6 and 8: 3, 6,
 * 12 or 16 points; NULL above 8. */
const fe_quad *fe_quad_symmetric(int degree);
/* Which rules fe_quad_degree gives, for the whole process (scene numerics.quadrature, set by
 * sim_create): collapsed (the default) or symmetric up to degree 8 (collapsed above). */
typedef enum { FE_QUAD_COLLAPSED, FE_QUAD_SYMMETRIC } fe_quad_family;
void fe_quad_set_family(fe_quad_family f);
fe_quad_family fe_quad_get_family(void);
/* The rule the assemblies use, exact to the given degree (<= 14): the smallest collapsed one, or
 * with fe_quad_set_family(FE_QUAD_SYMMETRIC) the smallest symmetric one up to degree 8. */
const fe_quad *fe_quad_degree(int degree);
/* Gauss-Legendre rule on [0, 1] with m points (m in [1, 8]) for edge integrals. */
void fe_gauss_line(int m, double *s, double *w);

int fe_ndof_local(fe_order k);           /* 3 or 6 */
int fe_ndof(const mesh *m, fe_order k);  /* nv or nv + ne */
/* Global dofs of triangle t. */
void fe_dofs(const mesh *m, fe_order k, int t, int *dofs);
/* P2 dofs of edge e: its end vertices ev[2e], ev[2e+1] and its midpoint node nv + e, in the
 * order of the edge's P2 basis N = ((1-s)(1-2s), s(2s-1), 4s(1-s)), s from the first end. */
void fe_edge_dofs(const mesh *m, int e, int dofs[3]);
/* Coordinates of global dof i. */
void fe_dof_coord(const mesh *m, fe_order k, int i, double *x);

/* Reference basis values and gradients at (xi, eta). */
void fe_basis(fe_order k, double xi, double eta, double *val);
void fe_basis_grad(fe_order k, double xi, double eta, double (*grad)[2]);

/* Element data at the quadrature points of one triangle. */
typedef struct {
  int t, nq;
  double x[FE_MAXQ][2];      /* physical points (z, rho) */
  double w[FE_MAXQ];         /* axisymmetric weight: w_q |det J| rho_q */
  double wp[FE_MAXQ];        /* planar weight: w_q |det J| */
  double p1[FE_MAXQ][3];     /* P1 values */
  double p2[FE_MAXQ][6];     /* P2 values */
  double dp1[FE_MAXQ][3][2]; /* P1 gradients (d/dz, d/drho) */
  double dp2[FE_MAXQ][6][2]; /* P2 gradients */
  double area;
} fe_elem;

void fe_elem_eval(const mesh *m, int t, const fe_quad *q, fe_elem *E);
/* The same on a part of triangle t: the rule q mapped onto the sub-triangle sub (three points
 * in reference coordinates), weights w_q |det S| |det J| (rho_q), basis values and gradients of
 * triangle t.  Sub-triangles that tile a region integrate over that region. */
void fe_elem_eval_sub(const mesh *m, int t, const fe_quad *q, const double sub[3][2], fe_elem *E);
/* The part {g >= 0} of the reference triangle, g affine with values g[i] at vertex i: a convex
 * polygon of n <= 4 vertices (reference coordinates, counter-clockwise; n = 0 when empty),
 * returned as n.  A fan from poly[0] splits it into n - 2 sub-triangles (some may be flat when
 * g vanishes at a vertex: they have zero weight). */
int fe_clip_reference(const double g[3], double poly[4][2]);

/* Value and gradient at quadrature point q of a field u with local coefficients ul. */
double fe_eval(const fe_elem *E, fe_order k, const double *ul, int q);
void fe_eval_grad(const fe_elem *E, fe_order k, const double *ul, int q, double *g);

/* Nodal interpolant of f(z, rho) into the P1 or P2 space. */
void fe_interpolate(const mesh *m, fe_order k, double (*f)(const double *x, void *ctx), void *ctx, double *u);

/* Axisymmetric L2 norm of u_h - f and H1 seminorm of the difference (gradient only) by a
 * degree-deg rule; the exact gradient may be NULL to skip the H1 part. */
void fe_error_norms(const mesh *m, fe_order k, const double *u, double (*f)(const double *x, void *ctx),
                    void (*grad)(const double *x, double *g, void *ctx), void *ctx, int deg, double *l2,
                    double *h1);

/* Surface mass 2 pi int |grad phi|* c rho dA of a P2 concentration c on the diffuse interface
 * of the P2 phase field phi (|grad phi|* = 0 where |grad phi| <= grad_cut), c == 1 when NULL:
 * then it is the diffuse surface area. */
double fe_surface_mass(const mesh *m, const double *phi, const double *c, double grad_cut);
/* 2 pi int u rho dA of a P2 field. */
double fe_integral(const mesh *m, const double *u);

#endif
