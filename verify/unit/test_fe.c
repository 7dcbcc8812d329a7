/* fe: P1/P2 bases on the reference triangle, the affine element map, nodal interpolation, the
 * axisymmetric (rho) weight, and the dof maps. */
#include <math.h>
#include <stdlib.h>

#include "fe.h"
#include "unit.h"

static const double p2_nodes[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0.5}, {0, 0.5}, {0.5, 0}};

/* Sample points: a lattice on the closed reference triangle plus two points outside it
 * (polynomial identities hold everywhere). */
static int sample_points(double (*p)[2])
{
  int n = 0;
  for (int i = 0; i <= 7; i++)
    for (int j = 0; i + j <= 7; j++) p[n][0] = i / 7.0, p[n++][1] = j / 7.0;
  p[n][0] = 1.3, p[n++][1] = -0.2;
  p[n][0] = -0.4, p[n++][1] = 0.9;
  return n;
}

START_TEST(test_partition_of_unity)
{
  double pts[40][2], v[6], g[6][2];
  int np = sample_points(pts);
  for (int k = 1; k <= 2; k++) {
    fe_order o = (fe_order)k;
    int nl = fe_ndof_local(o);
    ck_assert_int_eq(nl, k == 1 ? 3 : 6);
    for (int q = 0; q < np; q++) {
      fe_basis(o, pts[q][0], pts[q][1], v);
      fe_basis_grad(o, pts[q][0], pts[q][1], g);
      double s = 0, gx = 0, gy = 0;
      for (int i = 0; i < nl; i++) s += v[i], gx += g[i][0], gy += g[i][1];
      ck_assert_msg(fabs(s - 1) < 1e-14, "P%d at (%g, %g): sum of basis = %.17g", k, pts[q][0], pts[q][1], s);
      ck_assert_msg(fabs(gx) < 1e-13 && fabs(gy) < 1e-13, "P%d at (%g, %g): sum of gradients = (%g, %g)", k,
                    pts[q][0], pts[q][1], gx, gy);
    }
  }
}
END_TEST

/* Basis i is 1 at node i and 0 at the other nodes. */
START_TEST(test_nodal)
{
  double v[6];
  for (int k = 1; k <= 2; k++) {
    int nl = fe_ndof_local((fe_order)k);
    for (int j = 0; j < nl; j++) {
      fe_basis((fe_order)k, p2_nodes[j][0], p2_nodes[j][1], v);
      for (int i = 0; i < nl; i++)
        ck_assert_msg(fabs(v[i] - (i == j)) < 1e-15, "P%d: basis %d at node %d = %g", k, i, j, v[i]);
    }
  }
}
END_TEST

/* P2 reproduces every quadratic from its nodal values: sum_i f(node_i) phi_i(x) = f(x). */
START_TEST(test_p2_reproduces_quadratics)
{
  double pts[40][2], v[6];
  int np = sample_points(pts);
  for (int mono = 0; mono < 6; mono++) {
    static const int ex[6][2] = {{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}};
    for (int q = 0; q < np; q++) {
      double x = pts[q][0], y = pts[q][1], s = 0;
      fe_basis(FE_P2, x, y, v);
      for (int i = 0; i < 6; i++) s += v[i] * pow(p2_nodes[i][0], ex[mono][0]) * pow(p2_nodes[i][1], ex[mono][1]);
      double f = pow(x, ex[mono][0]) * pow(y, ex[mono][1]);
      ck_assert_msg(fabs(s - f) < 1e-14, "x^%d y^%d at (%g, %g): %g vs %g", ex[mono][0], ex[mono][1], x, y, s, f);
    }
  }
}
END_TEST

/* Gradients against central differences (exact for quadratics up to round-off / h). */
START_TEST(test_grad_fd)
{
  const double h = 1e-5;
  double pts[40][2], g[6][2], vp[6], vm[6];
  int np = sample_points(pts);
  for (int k = 1; k <= 2; k++) {
    fe_order o = (fe_order)k;
    int nl = fe_ndof_local(o);
    for (int q = 0; q < np; q++) {
      double x = pts[q][0], y = pts[q][1];
      fe_basis_grad(o, x, y, g);
      for (int d = 0; d < 2; d++) {
        fe_basis(o, x + h * (d == 0), y + h * (d == 1), vp);
        fe_basis(o, x - h * (d == 0), y - h * (d == 1), vm);
        for (int i = 0; i < nl; i++) {
          double fd = (vp[i] - vm[i]) / (2 * h);
          ck_assert_msg(fabs(fd - g[i][d]) < 1e-8, "P%d basis %d d/dx%d at (%g, %g): %g vs difference %g", k, i,
                        d, x, y, g[i][d], fd);
        }
      }
    }
  }
}
END_TEST

/* f = 1 + 2z - 3rho + z^2/2 - 3/2 z rho + 2 rho^2 (in P2) and its gradient; lin = the linear part. */
static double quad_f(const double *x, void *ctx)
{
  (void)ctx;
  double z = x[0], r = x[1];
  return 1 + 2 * z - 3 * r + 0.5 * z * z - 1.5 * z * r + 2 * r * r;
}
static void quad_grad(const double *x, double *g)
{
  g[0] = 2 + x[0] - 1.5 * x[1];
  g[1] = -3 - 1.5 * x[0] + 4 * x[1];
}
static double lin_f(const double *x, void *ctx)
{
  (void)ctx;
  return 1 + 2 * x[0] - 3 * x[1];
}

/* A rule holding the three reference vertices and random interior points (weights unused). */
static void arbitrary_points(fe_quad *q)
{
  unsigned long long seed = 12345;
  q->n = 13;
  q->degree = 0;
  for (int i = 0; i < 3; i++) q->xi[i] = p2_nodes[i][0], q->eta[i] = p2_nodes[i][1], q->w[i] = 0.1;
  for (int i = 3; i < q->n; i++) {
    double a = 0.5 * (1 + unit_rand(&seed)), b = 0.5 * (1 + unit_rand(&seed));
    if (a + b > 1) a = 1 - a, b = 1 - b;
    q->xi[i] = a, q->eta[i] = b, q->w[i] = 0.1;
  }
}

/* Slanted channel with perturbed interior vertices: non-diagonal Jacobians. */
static mesh *distorted_mesh(void)
{
  int nz = 4, nr = 3;
  mesh *m = unit_channel(-0.5, 1.5, 0.6, 5.0, nz, nr);
  unit_perturb_interior(m, 2.0 / nz, 0.6 / nr, 0.2);
  ck_assert_int_eq(mesh_check(m), PF_OK);
  return m;
}

/* The element map sends the reference vertices to the triangle's vertices; weights, area and
 * basis tables are consistent; P2 (P1) interpolation reproduces quadratics (linears) and their
 * gradients at arbitrary points; P1 interpolation of the quadratic does not (negative control). */
START_TEST(test_elem_interpolation)
{
  mesh *m = distorted_mesh();
  fe_quad q;
  fe_elem E;
  arbitrary_points(&q);
  int n2 = fe_ndof(m, FE_P2), n1 = fe_ndof(m, FE_P1), d[6];
  double *u2 = malloc(sizeof(double) * n2), *u1 = malloc(sizeof(double) * n1), *uq1 = malloc(sizeof(double) * n1);
  ck_assert(u2 && u1 && uq1);
  fe_interpolate(m, FE_P2, quad_f, NULL, u2);
  fe_interpolate(m, FE_P1, lin_f, NULL, u1);
  fe_interpolate(m, FE_P1, quad_f, NULL, uq1);
  double p1err = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, &q, &E);
    ck_assert_int_eq(E.t, t);
    ck_assert_int_eq(E.nq, q.n);
    ck_assert_msg(unit_relerr(E.area, mesh_tri_area(m, t)) < 1e-14, "t = %d: area %g vs %g", t, E.area,
                  mesh_tri_area(m, t));
    for (int i = 0; i < 3; i++) {
      const double *v = m->x + 2 * m->tv[3 * t + i];
      ck_assert_msg(fabs(E.x[i][0] - v[0]) < 1e-14 && fabs(E.x[i][1] - v[1]) < 1e-14,
                    "t = %d: reference vertex %d maps to (%g, %g), not (%g, %g)", t, i, E.x[i][0], E.x[i][1], v[0],
                    v[1]);
    }
    double ul2[6], ul1[3], ulq[3], val[6];
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) ul2[i] = u2[d[i]];
    for (int i = 0; i < 3; i++) ul1[i] = u1[d[i]], ulq[i] = uq1[d[i]];
    for (int k = 0; k < E.nq; k++) {
      double g[2], ge[2], f = quad_f(E.x[k], NULL);
      ck_assert(unit_relerr(E.wp[k], q.w[k] * 2 * E.area) < 1e-14);
      ck_assert(unit_relerr(E.w[k], E.wp[k] * E.x[k][1]) < 1e-14);
      fe_basis(FE_P2, q.xi[k], q.eta[k], val);
      for (int i = 0; i < 6; i++) ck_assert(fabs(E.p2[k][i] - val[i]) < 1e-15);
      fe_basis(FE_P1, q.xi[k], q.eta[k], val);
      for (int i = 0; i < 3; i++) ck_assert(fabs(E.p1[k][i] - val[i]) < 1e-15);

      double v2 = fe_eval(&E, FE_P2, ul2, k);
      ck_assert_msg(fabs(v2 - f) < 1e-12, "t = %d, point %d: P2 interpolant %.17g, exact %.17g", t, k, v2, f);
      fe_eval_grad(&E, FE_P2, ul2, k, g);
      quad_grad(E.x[k], ge);
      ck_assert_msg(fabs(g[0] - ge[0]) < 1e-11 && fabs(g[1] - ge[1]) < 1e-11,
                    "t = %d, point %d: P2 gradient (%.15g, %.15g), exact (%.15g, %.15g)", t, k, g[0], g[1], ge[0],
                    ge[1]);
      double v1 = fe_eval(&E, FE_P1, ul1, k);
      ck_assert_msg(fabs(v1 - lin_f(E.x[k], NULL)) < 1e-12, "t = %d, point %d: P1 value %g", t, k, v1);
      fe_eval_grad(&E, FE_P1, ul1, k, g);
      ck_assert_msg(fabs(g[0] - 2) < 1e-11 && fabs(g[1] + 3) < 1e-11, "t = %d: P1 gradient (%g, %g)", t, g[0], g[1]);
      p1err = fmax(p1err, fabs(fe_eval(&E, FE_P1, ulq, k) - f));
    }
  }
  ck_assert_msg(p1err > 1e-4, "P1 interpolation of a quadratic is exact (%.2e): the check cannot discriminate", p1err);
  free(u2);
  free(u1);
  free(uq1);
  mesh_destroy(&m);
}
END_TEST

/* sum_t sum_q E.w = int rho dz drho and sum E.wp = area: for the straight channel L R^2 / 2 and
 * L R; for a slanted wall R(z) = R + s (z - zc):  (R^2 L + s^2 L^3 / 12) / 2  and  R L. */
START_TEST(test_rho_weight)
{
  const double z0 = 0.5, L = 3.0, R = 1.0;
  for (int slanted = 0; slanted <= 1; slanted++) {
    double deg = slanted ? 10.0 : 0.0, s = tan(deg * 3.14159265358979323846 / 180);
    mesh *m = unit_channel(z0, z0 + L, R, deg, 3, 2);
    for (int rule = 0; rule < 2; rule++) {
      const fe_quad *q = fe_quad_degree(rule ? 8 : 2);
      fe_elem E;
      double sw = 0, swp = 0;
      for (int t = 0; t < m->nt; t++) {
        fe_elem_eval(m, t, q, &E);
        for (int k = 0; k < E.nq; k++) {
          ck_assert_msg(E.x[k][1] > 0, "quadrature point on or below the axis: rho = %g", E.x[k][1]);
          sw += E.w[k];
          swp += E.wp[k];
        }
      }
      double ew = 0.5 * (R * R * L + s * s * L * L * L / 12), ewp = R * L;
      ck_assert_msg(unit_relerr(sw, ew) < 1e-13, "slant %g: sum w = %.17g, expected %.17g", deg, sw, ew);
      ck_assert_msg(unit_relerr(swp, ewp) < 1e-13, "slant %g: sum wp = %.17g, expected %.17g", deg, swp, ewp);
    }
    mesh_destroy(&m);
  }
}
END_TEST

/* fe_error_norms: zero for an exact P2 interpolant; a constant offset c gives
 * ||c||_{L2, rho} = |c| sqrt(L R^2 / 2) and zero gradient error. */
static void quad_grad_ctx(const double *x, double *g, void *ctx)
{
  (void)ctx;
  quad_grad(x, g);
}
START_TEST(test_error_norms)
{
  const double L = 2.0, R = 0.8, c = 0.3;
  mesh *m = unit_channel(0, L, R, 0, 3, 2);
  int n2 = fe_ndof(m, FE_P2);
  double *u = malloc(sizeof(double) * n2), l2, h1;
  ck_assert_ptr_nonnull(u);
  fe_interpolate(m, FE_P2, quad_f, NULL, u);
  fe_error_norms(m, FE_P2, u, quad_f, quad_grad_ctx, NULL, 6, &l2, &h1);
  ck_assert_msg(l2 < 1e-13 && h1 < 1e-12, "exact interpolant: l2 = %g, h1 = %g", l2, h1);
  for (int i = 0; i < n2; i++) u[i] += c;
  fe_error_norms(m, FE_P2, u, quad_f, quad_grad_ctx, NULL, 6, &l2, &h1);
  ck_assert_msg(unit_relerr(l2, c * sqrt(L * R * R / 2)) < 1e-12, "offset: l2 = %.15g, expected %.15g", l2,
                c * sqrt(L * R * R / 2));
  ck_assert_msg(h1 < 1e-12, "offset: h1 = %g", h1);
  free(u);
  mesh_destroy(&m);
}
END_TEST

/* fe_clip_reference: the part g >= 0 of the reference triangle for an affine g; with
 * fe_elem_eval_sub on its fan, the parts g >= 0 and -g >= 0 of every triangle add up to the
 * triangle (rho-weighted), for lines through vertices too. */
static double part_weight(const mesh *m, int t, const double g[3])
{
  double poly[4][2], sw = 0;
  fe_elem E;
  int n = fe_clip_reference(g, poly);
  for (int s = 1; s + 1 < n; s++) {
    const double sub[3][2] = {{poly[0][0], poly[0][1]}, {poly[s][0], poly[s][1]}, {poly[s + 1][0], poly[s + 1][1]}};
    fe_elem_eval_sub(m, t, fe_quad_degree(4), sub, &E);
    for (int k = 0; k < E.nq; k++) sw += E.w[k];
  }
  return sw;
}
START_TEST(test_clip)
{
  double poly[4][2];
  const double g1[3] = {1, -1, -1}, g2[3] = {1, 1, -1}, g3[3] = {-1, -2, -3};
  ck_assert_int_eq(fe_clip_reference(g1, poly), 3);
  ck_assert(poly[0][0] == 0 && poly[0][1] == 0 && poly[1][0] == 0.5 && poly[1][1] == 0 && poly[2][0] == 0 &&
            poly[2][1] == 0.5);
  ck_assert_int_eq(fe_clip_reference(g2, poly), 4);
  ck_assert_int_eq(fe_clip_reference(g3, poly), 0);
  mesh *m = unit_channel(0, 1.5, 0.5, 10.0, 3, 2);
  const double lines[3][3] = {{0.3, 0.7, -0.2}, {1, 0, -0.75}, {0, 1, -0.25}}; /* a z + b rho + c; two through vertices */
  fe_elem E;
  for (int t = 0; t < m->nt; t++) {
    double whole = 0;
    fe_elem_eval(m, t, fe_quad_degree(4), &E);
    for (int k = 0; k < E.nq; k++) whole += E.w[k];
    for (int l = 0; l < 3; l++) {
      double g[3], ng[3];
      for (int i = 0; i < 3; i++) {
        const double *x = m->x + 2 * m->tv[3 * t + i];
        g[i] = lines[l][0] * x[0] + lines[l][1] * x[1] + lines[l][2];
        ng[i] = -g[i];
      }
      double sum = part_weight(m, t, g) + part_weight(m, t, ng);
      ck_assert_msg(unit_relerr(sum, whole) < 1e-13, "triangle %d, line %d: parts %.17g, whole %.17g", t, l, sum, whole);
    }
  }
  mesh_destroy(&m);
}
END_TEST

/* ---- dof maps ---- */

/* P2 dofs of a triangle are its vertices then nv + its edges; every dof is used. */
START_TEST(test_dofs)
{
  mesh *m = unit_channel(0, 1.5, 0.5, 1.0, 3, 2);
  int d[6], n2 = fe_ndof(m, FE_P2);
  ck_assert_int_eq(fe_ndof(m, FE_P1), m->nv);
  ck_assert_int_eq(n2, m->nv + m->ne);
  char *used = calloc((size_t)n2, 1);
  ck_assert_ptr_nonnull(used);
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P1, t, d);
    for (int i = 0; i < 3; i++) ck_assert_int_eq(d[i], m->tv[3 * t + i]);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 3; i++) ck_assert_int_eq(d[i], m->tv[3 * t + i]);
    for (int k = 0; k < 3; k++) ck_assert_int_eq(d[3 + k], m->nv + m->te[3 * t + k]);
    for (int i = 0; i < 6; i++) {
      ck_assert(d[i] >= 0 && d[i] < n2);
      used[d[i]] = 1;
    }
  }
  for (int i = 0; i < n2; i++) ck_assert_msg(used[i], "P2 dof %d lies in no triangle", i);
  free(used);
  mesh_destroy(&m);
}
END_TEST

/* Coordinates: vertex dofs at the vertices, edge dofs at the midpoint of the two local vertices
 * other than k (computed from tv, independently of ev). */
START_TEST(test_dof_coord)
{
  mesh *m = unit_channel(0, 1.5, 0.5, 1.0, 3, 2);
  unit_perturb_interior(m, 0.5, 0.25, 0.2);
  int d[6];
  double x[2];
  for (int v = 0; v < m->nv; v++) {
    fe_dof_coord(m, FE_P1, v, x);
    ck_assert(x[0] == m->x[2 * v] && x[1] == m->x[2 * v + 1]);
    fe_dof_coord(m, FE_P2, v, x);
    ck_assert(x[0] == m->x[2 * v] && x[1] == m->x[2 * v + 1]);
  }
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int k = 0; k < 3; k++) {
      const double *a = m->x + 2 * m->tv[3 * t + (k + 1) % 3], *b = m->x + 2 * m->tv[3 * t + (k + 2) % 3];
      fe_dof_coord(m, FE_P2, d[3 + k], x);
      ck_assert_msg(fabs(x[0] - 0.5 * (a[0] + b[0])) < 1e-15 && fabs(x[1] - 0.5 * (a[1] + b[1])) < 1e-15,
                    "t = %d, edge %d: dof at (%g, %g), midpoint (%g, %g)", t, k, x[0], x[1], 0.5 * (a[0] + b[0]),
                    0.5 * (a[1] + b[1]));
    }
  }
  mesh_destroy(&m);
}
END_TEST

/* Two triangles sharing two vertices (found from tv alone) give the shared edge one P2 dof. */
START_TEST(test_shared_edge_dofs)
{
  mesh *m = unit_channel(0, 1.5, 0.5, 1.0, 3, 2);
  int da[6], db[6], shared = 0;
  for (int s = 0; s < m->nt; s++)
    for (int t = s + 1; t < m->nt; t++) {
      int ka = -1, kb = -1, common = 0;
      for (int i = 0; i < 3; i++) {
        int in_t = 0, in_s = 0;
        for (int j = 0; j < 3; j++) in_t |= m->tv[3 * s + i] == m->tv[3 * t + j], in_s |= m->tv[3 * t + i] == m->tv[3 * s + j];
        common += in_t;
        if (!in_t) ka = i; /* vertex of s opposite the shared edge */
        if (!in_s) kb = i;
      }
      if (common != 2) continue;
      shared++;
      fe_dofs(m, FE_P2, s, da);
      fe_dofs(m, FE_P2, t, db);
      ck_assert_msg(da[3 + ka] == db[3 + kb], "triangles %d, %d: shared edge has dofs %d and %d", s, t, da[3 + ka],
                    db[3 + kb]);
    }
  ck_assert_int_eq(shared, m->ne - 2 * (3 + 2)); /* every interior edge */
  mesh_destroy(&m);
}
END_TEST

/* The symmetric rules (fe_quad_symmetric) integrate every monomial xi^i eta^j of total degree up
 * to theirs exactly over the reference triangle (i! j! / (i + j + 2)!), with 3, 6, 12 and 16
 * points inside it and positive weights, and miss a monomial one degree higher (negative control:
 * no rule here is exact beyond its degree). fe_quad_degree follows the family. */
START_TEST(test_quad_symmetric_exact)
{
  const int npts[4] = {3, 6, 12, 16};
  for (int k = 0; k < 4; k++) {
    int deg = 2 * (k + 1);
    const fe_quad *q = fe_quad_symmetric(deg);
    ck_assert_ptr_nonnull(q);
    ck_assert_int_eq(q->n, npts[k]);
    ck_assert_int_eq(q->degree, deg);
    for (int l = 0; l < q->n; l++) {
      ck_assert_double_gt(q->w[l], 0);
      ck_assert_double_gt(q->xi[l], 0);
      ck_assert_double_gt(q->eta[l], 0);
      ck_assert_double_lt(q->xi[l] + q->eta[l], 1);
    }
    double worst_above = 0;
    for (int d = 0; d <= deg + 1; d++)
      for (int i = 0; i <= d; i++) {
        int j = d - i;
        double exact = tgamma(i + 1) * tgamma(j + 1) / tgamma(d + 3), sum = 0;
        for (int l = 0; l < q->n; l++) sum += q->w[l] * pow(q->xi[l], i) * pow(q->eta[l], j);
        if (d <= deg) ck_assert_double_lt(fabs(sum - exact), 1e-14);
        else worst_above = fmax(worst_above, fabs(sum - exact) / exact);
      }
    ck_assert_double_gt(worst_above, 1e-6);
  }
  ck_assert_ptr_eq(fe_quad_symmetric(5), fe_quad_symmetric(6));
  ck_assert_ptr_null(fe_quad_symmetric(9));
  ck_assert_int_eq(fe_quad_get_family(), FE_QUAD_COLLAPSED);
  ck_assert_int_eq(fe_quad_degree(6)->n, 16);
  fe_quad_set_family(FE_QUAD_SYMMETRIC);
  ck_assert_int_eq(fe_quad_degree(6)->n, 12);
  ck_assert_int_eq(fe_quad_degree(8)->n, 16);
  ck_assert_int_eq(fe_quad_degree(10)->n, 36); /* above 8: the collapsed rule */
  fe_quad_set_family(FE_QUAD_COLLAPSED);
}
END_TEST

Suite *suite_fe(void)
{
  Suite *s = suite_create("fe");
  TCase *tb = tcase_create("basis"), *te = tcase_create("elem"), *td = tcase_create("dof");
  tcase_set_timeout(tb, UNIT_TIMEOUT);
  tcase_set_timeout(te, UNIT_TIMEOUT);
  tcase_set_timeout(td, UNIT_TIMEOUT);
  tcase_add_test(tb, test_partition_of_unity);
  tcase_add_test(tb, test_quad_symmetric_exact);
  tcase_add_test(tb, test_nodal);
  tcase_add_test(tb, test_p2_reproduces_quadratics);
  tcase_add_test(tb, test_grad_fd);
  tcase_add_test(te, test_elem_interpolation);
  tcase_add_test(te, test_rho_weight);
  tcase_add_test(te, test_error_norms);
  tcase_add_test(te, test_clip);
  tcase_add_test(td, test_dofs);
  tcase_add_test(td, test_dof_coord);
  tcase_add_test(td, test_shared_edge_dofs);
  suite_add_tcase(s, tb);
  suite_add_tcase(s, te);
  suite_add_tcase(s, td);
  return s;
}
