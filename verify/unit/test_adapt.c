/* Adaptive meshes (solver/interface/adapt.h) and field transfer (solver/fem/locate.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "adapt.h"
#include "contour.h"
#include "fe.h"
#include "fields.h"
#include "locate.h"
#include "pf_util.h"
#include "unit.h"

typedef struct { double a, b, eps, shift; } cigar;

static double phi_cigar(const double *x, void *ctx)
{
  const cigar *c = ctx;
  double z = x[0] - c->shift, dz = fabs(z) > c->b ? fabs(z) - c->b : 0.0;
  return 0.5 * (1 + tanh((c->a - hypot(dz, x[1])) / (sqrt(2.0) * c->eps)));
}

static double min_angle_deg(const mesh *m)
{
  double amin = 180;
  for (int t = 0; t < m->nt; t++)
    for (int k = 0; k < 3; k++) {
      const double *a = m->x + 2 * m->tv[3 * t + k], *b = m->x + 2 * m->tv[3 * t + (k + 1) % 3],
                   *c = m->x + 2 * m->tv[3 * t + (k + 2) % 3];
      double u[2] = {b[0] - a[0], b[1] - a[1]}, v[2] = {c[0] - a[0], c[1] - a[1]};
      double ang = acos((u[0] * v[0] + u[1] * v[1]) / (hypot(u[0], u[1]) * hypot(v[0], v[1]))) * 180 / PF_PI;
      if (ang < amin) amin = ang;
    }
  return amin;
}

/* Random bisection sweeps (fixed seed) keep the mesh conforming, oriented and shape regular. */
START_TEST(test_bisect_random)
{
  mesh_channel geo = {-1, 1, 1, _i ? 1.0 : 0.0};
  mesh *m = NULL, *n = NULL;
  ck_assert_int_eq(mesh_create_channel(&geo, 4, 2, &m), PF_OK);
  double a0 = min_angle_deg(m);
  unsigned s = 12345;
  for (int sweep = 0; sweep < 12; sweep++) {
    char *mark = calloc((size_t)m->nt, 1);
    for (int t = 0; t < m->nt; t++) {
      s = s * 1103515245u + 12345u;
      mark[t] = (s >> 16) % 3 == 0;
    }
    ck_assert_int_eq(adapt_bisect(m, mark, &n), PF_OK);
    free(mark);
    ck_assert_int_eq(mesh_check(n), PF_OK);
    ck_assert_int_ge(n->nt, m->nt);
    mesh_destroy(&m);
    m = n;
    n = NULL;
  }
  ck_assert_int_gt(m->nt, 200);
  /* NVB produces finitely many similarity classes: the angles stay bounded below. */
  ck_assert_double_ge(min_angle_deg(m), 0.5 * a0);
  if (_i == 0) ck_assert_double_ge(min_angle_deg(m), 45 - 1e-9); /* right isosceles stay right isosceles */
  mesh_destroy(&m);
}
END_TEST

START_TEST(test_bisect_uniform_count)
{
  mesh_channel geo = {0, 2, 1, 0};
  mesh *m = NULL, *n = NULL;
  ck_assert_int_eq(mesh_create_channel(&geo, 2, 1, &m), PF_OK);
  int nt0 = m->nt;
  for (int k = 1; k <= 6; k++) {
    char *mark = malloc((size_t)m->nt);
    memset(mark, 1, (size_t)m->nt);
    ck_assert_int_eq(adapt_bisect(m, mark, &n), PF_OK);
    free(mark);
    mesh_destroy(&m);
    m = n;
    ck_assert_int_eq(m->nt, nt0 << k);
    ck_assert_int_eq(mesh_check(m), PF_OK);
  }
  /* after an even number of sweeps every triangle has h = h_macro / 2^(k/2) */
  for (int t = 0; t < m->nt; t++) ck_assert_double_eq_tol(adapt_tri_h(m, t), 1.0 / 8, 1e-12);
  mesh_destroy(&m);
}
END_TEST

START_TEST(test_adapt_tanh)
{
  mesh_channel geo = {-3, 3, 1, 0};
  cigar c = {0.6, 0.4, 0.04, 0};
  adapt_params p;
  adapt_params_default(&p);
  p.eps = c.eps;
  mesh *macro = NULL, *m1 = NULL, *m2 = NULL;
  ck_assert_int_eq(adapt_macro(&geo, p.h_bulk, &macro), PF_OK);
  adapt_interface itf = {NULL, phi_cigar, &c};
  int nt[3];
  for (int k = 0; k < 3; k++) {
    p.h_int = 0.25 * pow(2.0, -0.5 * (6 + 2 * k));
    ck_assert_int_eq(adapt_build(macro, &itf, &p, &m1), PF_OK);
    ck_assert_int_eq(mesh_check(m1), PF_OK);
    nt[k] = m1->nt;
    /* every triangle meets the size bound: h <= h_int inside the band 0.05 < phi < 0.95 */
    int d[6];
    double *phi = malloc(sizeof(double) * fe_ndof(m1, FE_P2));
    fe_interpolate(m1, FE_P2, phi_cigar, &c, phi);
    for (int t = 0; t < m1->nt; t++) {
      fe_dofs(m1, FE_P2, t, d);
      int band = 0;
      for (int i = 0; i < 6; i++) band |= phi[d[i]] > 0.05 && phi[d[i]] < 0.95;
      if (band) ck_assert_double_le(adapt_tri_h(m1, t), p.h_int * 1.01);
      ck_assert_double_le(adapt_tri_h(m1, t), p.h_bulk * 1.01);
    }
    ck_assert_int_eq(adapt_needed(m1, phi, &p), 0);
    free(phi);
    /* determinism: the same input gives the same mesh */
    ck_assert_int_eq(adapt_build(macro, &itf, &p, &m2), PF_OK);
    ck_assert_int_eq(m1->nt, m2->nt);
    ck_assert_int_eq(m1->nv, m2->nv);
    ck_assert_int_eq(memcmp(m1->tv, m2->tv, sizeof(int) * 3 * (size_t)m1->nt), 0);
    ck_assert_int_eq(memcmp(m1->x, m2->x, sizeof(double) * 2 * (size_t)m1->nv), 0);
    mesh_destroy(&m1);
    mesh_destroy(&m2);
  }
  /* halving h_int (two bisections) multiplies the count by about 4 (band and grading scale) */
  for (int k = 1; k < 3; k++) {
    double r = (double)nt[k] / nt[k - 1];
    ck_assert_msg(r > 2.8 && r < 4.4, "triangle count ratio %g for halved h_int", r);
  }
  mesh_destroy(&macro);
}
END_TEST

static double quad_poly(const double *x, void *ctx)
{
  (void)ctx;
  return 0.3 + 1.1 * x[0] - 0.7 * x[1] + 0.25 * x[0] * x[0] - 0.4 * x[0] * x[1] + 0.9 * x[1] * x[1];
}

/* Transfer between two different adaptive meshes is exact for P2 (and P1) polynomials, and
 * adapt_needed fires once the interface has moved past the margin. */
START_TEST(test_transfer_exact)
{
  mesh_channel geo = {-3, 3, 1, 0};
  cigar c = {0.6, 0.4, 0.04, 0};
  adapt_params p;
  adapt_params_default(&p);
  p.eps = c.eps;
  p.h_int = 0.25 * pow(2.0, -3.5);
  mesh *macro = NULL, *ma = NULL, *mb = NULL;
  ck_assert_int_eq(adapt_macro(&geo, p.h_bulk, &macro), PF_OK);
  adapt_interface itf = {NULL, phi_cigar, &c};
  ck_assert_int_eq(adapt_build(macro, &itf, &p, &ma), PF_OK);
  c.shift = 0.37;
  ck_assert_int_eq(adapt_build(macro, &itf, &p, &mb), PF_OK);
  int na = fe_ndof(ma, FE_P2), nb = fe_ndof(mb, FE_P2);
  double *ua = malloc(sizeof(double) * na), *ub = malloc(sizeof(double) * nb), *ue = malloc(sizeof(double) * nb);
  fe_interpolate(ma, FE_P2, quad_poly, NULL, ua);
  fe_interpolate(mb, FE_P2, quad_poly, NULL, ue);
  locator *L = NULL;
  locate_map *map = NULL;
  ck_assert_int_eq(locate_create(ma, &L), PF_OK);
  ck_assert_int_eq(locate_transfer(L, FE_P2, ua, mb, ub), PF_OK);
  for (int i = 0; i < nb; i++) ck_assert_double_eq_tol(ub[i], ue[i], 1e-12);
  ck_assert_int_eq(locate_map_create(L, mb, &map), PF_OK);
  memset(ub, 0, sizeof(double) * nb);
  locate_map_apply(map, ma, FE_P2, ua, ub);
  for (int i = 0; i < nb; i++) ck_assert_double_eq_tol(ub[i], ue[i], 1e-12);
  /* P1: a linear function */
  for (int i = 0; i < ma->nv; i++) ua[i] = 2 - ma->x[2 * i] + 3 * ma->x[2 * i + 1];
  locate_map_apply(map, ma, FE_P1, ua, ub);
  for (int i = 0; i < mb->nv; i++) ck_assert_double_eq_tol(ub[i], 2 - mb->x[2 * i] + 3 * mb->x[2 * i + 1], 1e-12);
  /* the shifted interface leaves mesh a's fine band */
  double *phib = malloc(sizeof(double) * na);
  fe_interpolate(ma, FE_P2, phi_cigar, &c, phib);
  ck_assert_int_eq(adapt_needed(ma, phib, &p), 1);
  free(phib);
  free(ua);
  free(ub);
  free(ue);
  locate_map_destroy(&map);
  locate_destroy(&L);
  mesh_destroy(&ma);
  mesh_destroy(&mb);
  mesh_destroy(&macro);
}
END_TEST

/* fields_transfer moves every field to the rebuilt mesh and reports volume and surface-mass
 * changes that are small when the interface is resolved; a P1 field linear in z stays exact. */
START_TEST(test_remesh_report)
{
  mesh_channel geo = {-3, 3, 1, 0};
  cigar c = {0.6, 0.4, 0.04, 0};
  adapt_params p;
  adapt_params_default(&p);
  p.eps = c.eps;
  p.h_int = 0.25 * pow(2.0, -4.0);
  mesh *macro = NULL, *m = NULL;
  fields *F = NULL;
  ck_assert_int_eq(adapt_macro(&geo, p.h_bulk, &macro), PF_OK);
  adapt_interface itf = {NULL, phi_cigar, &c};
  ck_assert_int_eq(adapt_build(macro, &itf, &p, &m), PF_OK);
  ck_assert_int_eq(fields_create(m, &F), PF_OK);
  int n2 = fe_ndof(m, FE_P2);
  fe_interpolate(m, FE_P2, phi_cigar, &c, F->f[FIELD_PHI]);
  for (int i = 0; i < n2; i++) F->f[FIELD_C][i] = 1.0;
  for (int i = 0; i < m->nv; i++) F->p[i] = m->x[2 * i];
  p.h_int *= sqrt(0.5); /* a different (finer) target forces a different mesh */
  fields_report rep;
  ck_assert_int_eq(fields_transfer(F, macro, &p, 1e-4, &rep), PF_OK);
  ck_assert_int_eq(mesh_check(F->m), PF_OK);
  ck_assert_int_gt(rep.nt_new, rep.nt_old);
  ck_assert_int_eq(rep.nt_new, F->m->nt);
  ck_assert_double_lt(fabs(rep.V_new / rep.V_old - 1), 1e-4);
  ck_assert_double_lt(fabs(rep.m_new / rep.m_old - 1), 1e-3);
  for (int i = 0; i < F->m->nv; i++) ck_assert_double_eq_tol(F->p[i], F->m->x[2 * i], 1e-12);
  for (int i = 0; i < fe_ndof(F->m, FE_P2); i++) ck_assert_double_eq_tol(F->f[FIELD_C][i], 1.0, 1e-12);
  fields_destroy(&F);
  mesh_destroy(&macro);
}
END_TEST

/* The sharp volume of a P2 field is second-order accurate: a sphere of radius 0.5. */
START_TEST(test_contour_volume)
{
  mesh_channel geo = {-1, 1, 1, 0};
  double err[2];
  for (int k = 0; k < 2; k++) {
    mesh *m = NULL;
    ck_assert_int_eq(mesh_create_channel(&geo, 32 << k, 16 << k, &m), PF_OK);
    int n2 = fe_ndof(m, FE_P2);
    double *phi = malloc(sizeof(double) * n2);
    for (int i = 0; i < n2; i++) {
      double x[2];
      fe_dof_coord(m, FE_P2, i, x);
      phi[i] = 0.5 + 0.25 - hypot(x[0], x[1]) * 0.5; /* = 1/2 on the sphere of radius 0.5 */
    }
    err[k] = fabs(contour_volume(m, phi, 0.5) - 4.0 / 3.0 * PF_PI * 0.125);
    free(phi);
    mesh_destroy(&m);
  }
  ck_assert_double_lt(err[1], 1e-3);
  ck_assert_double_gt(log(err[0] / err[1]) / log(2.0), 1.8);
}
END_TEST

/* Signed distances (negative inside) of the two test shapes of contour_polylines. */
static double sd_box(double z, double r, double hz, double hr)
{
  double qz = fabs(z) - hz, qr = fabs(r) - hr;
  return hypot(fmax(qz, 0), fmax(qr, 0)) + fmin(fmax(qz, qr), 0);
}

/* k = 0: a dumbbell, lobes of radius 0.4 at z = -/+0.5 joined by a neck rho < 0.1, which is not
 * star-shaped about its centre; k = 1: a sphere of radius 0.3 on the axis and a ring (closed
 * loop) of radius 0.15 about (0, 0.7). */
static double sd_shape(int k, const double *x)
{
  if (k == 0)
    return fmin(fmin(hypot(x[0] + 0.5, x[1]) - 0.4, hypot(x[0] - 0.5, x[1]) - 0.4), sd_box(x[0], x[1], 0.5, 0.1));
  return fmin(hypot(x[0], x[1]) - 0.3, hypot(x[0], x[1] - 0.7) - 0.15);
}

/* The contour joined into polylines: one chain from the left end to the right end through the
 * neck of a dumbbell (no chord: consecutive points are mesh-close), its arc length against the
 * exact one; an open and a closed chain, ordered by smallest z. */
START_TEST(test_contour_polylines)
{
  mesh_channel geo = {-1, 1, 1, 0};
  mesh *m = NULL;
  contour *c = NULL;
  int nch = 0, *first = NULL;
  double *p = NULL;
  ck_assert_int_eq(mesh_create_channel(&geo, 128, 64, &m), PF_OK);
  int n2 = fe_ndof(m, FE_P2);
  double *phi = malloc(sizeof(double) * n2);
  for (int i = 0; i < n2; i++) {
    double x[2];
    fe_dof_coord(m, FE_P2, i, x);
    phi[i] = 0.5 - sd_shape(_i, x);
  }
  ck_assert_int_eq(contour_create(m, phi, 0.5, &c), PF_OK);
  ck_assert_int_eq(contour_polylines(c, 1e-9, &nch, &first, &p), PF_OK);
  ck_assert_int_eq(nch, _i == 0 ? 1 : 2);
  double len[2] = {0, 0}, jump = 0;
  for (int k = 0; k < nch; k++)
    for (int j = first[k] + 1; j < first[k + 1]; j++) {
      double d = hypot(p[2 * j] - p[2 * j - 2], p[2 * j + 1] - p[2 * j - 1]);
      len[k] += d, jump = fmax(jump, d);
    }
  ck_assert_double_lt(jump, 2.0 / 64); /* no chord: a step is at most a sub-triangle across */
  int a = first[0], b = first[1] - 1;
  if (_i == 0) {
    /* lobe arcs from the axis to the neck (sin alpha = 0.1/0.4) and the neck */
    double al = asin(0.25), exact = 2 * 0.4 * (PF_PI - al) + 2 * (0.5 - 0.4 * cos(al));
    ck_assert_double_lt(fabs(len[0] - exact) / exact, 2e-3);
    ck_assert_double_lt(fabs(p[2 * a] + 0.9) + fabs(p[2 * a + 1]), 1e-9);
    ck_assert_double_lt(fabs(p[2 * b] - 0.9) + fabs(p[2 * b + 1]), 1e-9);
  } else {
    ck_assert_double_lt(fabs(len[0] - PF_PI * 0.3) / (PF_PI * 0.3), 2e-3);
    ck_assert_double_lt(p[2 * a], p[2 * b]);
    ck_assert_double_lt(fabs(p[2 * a + 1]) + fabs(p[2 * b + 1]), 1e-9);
    int a1 = first[1], b1 = first[2] - 1; /* the ring: closed */
    ck_assert_double_lt(hypot(p[2 * a1] - p[2 * b1], p[2 * a1 + 1] - p[2 * b1 + 1]), 1e-9);
    ck_assert_double_lt(fabs(len[1] - 2 * PF_PI * 0.15) / (2 * PF_PI * 0.15), 2e-3);
  }
  free(first);
  free(p);
  free(phi);
  contour_destroy(&c);
  mesh_destroy(&m);
}
END_TEST

/* Every allocation of contour_create (the segment array grows from 64 past 128) fails in turn:
 * PF_ERR_MEM and no contour each time (no leak under ASan), then the full contour. */
START_TEST(test_contour_alloc_fail)
{
  mesh *m = unit_channel(-1, 1, 1, 0, 32, 16);
  int n2 = fe_ndof(m, FE_P2), st = PF_ERR_MEM;
  double *phi = malloc(sizeof(double) * n2);
  ck_assert_ptr_nonnull(phi);
  for (int i = 0; i < n2; i++) {
    double x[2];
    fe_dof_coord(m, FE_P2, i, x);
    phi[i] = 0.5 - sd_shape(0, x);
  }
  contour *c = NULL;
  long nfail = 0;
  for (long k = 1; k < 100 && st != PF_OK; k++) {
    pf_alloc_fail_after(k);
    st = contour_create(m, phi, 0.5, &c);
    pf_alloc_fail_after(0);
    ck_assert_msg(st == PF_OK || (st == PF_ERR_MEM && !c), "k = %ld: status %d", k, st);
    nfail += st == PF_ERR_MEM;
  }
  ck_assert_int_eq(st, PF_OK);
  /* the struct, the first 64 segments, two doublings, the bucket arrays start, idx, fill */
  ck_assert_msg(c->n > 128 && nfail >= 7, "%d segments, %ld allocations failed in turn", c->n, nfail);
  contour_destroy(&c);
  free(phi);
  mesh_destroy(&m);
}
END_TEST

Suite *suite_adapt(void)
{
  Suite *s = suite_create("adapt");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 60);
  tcase_add_loop_test(tc, test_bisect_random, 0, 2);
  tcase_add_test(tc, test_bisect_uniform_count);
  tcase_add_test(tc, test_adapt_tanh);
  tcase_add_test(tc, test_transfer_exact);
  tcase_add_test(tc, test_remesh_report);
  tcase_add_test(tc, test_contour_volume);
  tcase_add_loop_test(tc, test_contour_polylines, 0, 2);
  tcase_add_test(tc, test_contour_alloc_fail);
  suite_add_tcase(s, tc);
  return s;
}
