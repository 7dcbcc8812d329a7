/* mesh: the invariants of mesh.h on straight and slanted channel meshes, mesh_check's
 * rejections, argument errors and determinism. */
#include <math.h>
#include <string.h>

#include "mesh.h"
#include "unit.h"

enum { NZ = 5, NR = 3, NV = (NZ + 1) * (NR + 1), NE = NV + 2 * NZ * NR - 1 };

/* Loop index: 0 straight, 1 slanted by 1 degree. */
static mesh *channel(int slanted) { return unit_channel(-0.5, 2.0, 0.7, slanted ? 1.0 : 0.0, NZ, NR); }

static double edge_len(const mesh *m, int a, int b)
{
  return hypot(m->x[2 * b] - m->x[2 * a], m->x[2 * b + 1] - m->x[2 * a + 1]);
}

START_TEST(test_channel_counts)
{
  mesh *m = channel(_i);
  ck_assert_int_eq(mesh_check(m), PF_OK);
  ck_assert_int_eq(m->nv, (NZ + 1) * (NR + 1));
  ck_assert_int_eq(m->nt, 2 * NZ * NR);
  ck_assert_int_eq(m->nv - m->ne + m->nt, 1);
  for (int t = 0; t < m->nt; t++) ck_assert_msg(mesh_tri_area(m, t) > 0, "triangle %d is not counter-clockwise", t);
  mesh_destroy(&m);
}
END_TEST

/* Boundary labels: nz axis and wall edges, nr left and right edges, each on its curve. */
START_TEST(test_channel_labels)
{
  mesh *m = channel(_i);
  int count[MESH_NLABEL] = {0}, used[NV] = {0};
  ck_assert_int_eq(m->nv, NV);
  for (int e = 0; e < m->ne; e++) {
    int lab = m->elabel[e], a = m->ev[2 * e], b = m->ev[2 * e + 1];
    ck_assert_msg(a < b && a >= 0 && b < m->nv, "edge %d = (%d, %d)", e, a, b);
    ck_assert_msg(lab >= 0 && lab < MESH_NLABEL, "edge %d label %d", e, lab);
    count[lab]++;
    for (int k = 0; k < 2; k++) {
      const double *x = m->x + 2 * (k ? b : a);
      double Rz = mesh_wall_radius(&m->geo, x[0]);
      if (lab == MESH_AXIS) ck_assert_msg(x[1] == 0, "axis edge %d: rho = %g", e, x[1]);
      if (lab == MESH_LEFT) ck_assert_msg(x[0] == m->geo.z0, "left edge %d: z = %g", e, x[0]);
      if (lab == MESH_RIGHT) ck_assert_msg(x[0] == m->geo.z1, "right edge %d: z = %g", e, x[0]);
      if (lab == MESH_WALL)
        ck_assert_msg(fabs(x[1] - Rz) <= 1e-14 * Rz, "wall edge %d: rho = %.17g, R(z) = %.17g", e, x[1], Rz);
    }
  }
  ck_assert_int_eq(count[MESH_AXIS], NZ);
  ck_assert_int_eq(count[MESH_WALL], NZ);
  ck_assert_int_eq(count[MESH_LEFT], NR);
  ck_assert_int_eq(count[MESH_RIGHT], NR);
  ck_assert_int_eq(count[MESH_INTERIOR], m->ne - 2 * (NZ + NR));
  /* every vertex on the wall curve lies on a wall edge, and vice versa */
  for (int e = 0; e < m->ne; e++)
    if (m->elabel[e] == MESH_WALL) used[m->ev[2 * e]] = used[m->ev[2 * e + 1]] = 1;
  for (int v = 0; v < m->nv; v++) {
    double Rz = mesh_wall_radius(&m->geo, m->x[2 * v]);
    int on_wall = fabs(m->x[2 * v + 1] - Rz) <= 1e-14 * Rz;
    ck_assert_msg(on_wall == used[v], "vertex %d (%g, %g): on wall %d, on a wall edge %d", v, m->x[2 * v],
                  m->x[2 * v + 1], on_wall, used[v]);
  }
  mesh_destroy(&m);
}
END_TEST

/* Local edge k joins the two vertices other than k; each edge lies in 1 (boundary) or 2 triangles;
 * edge 0 is the strictly longest (the hypotenuse) and, straight, the right angle is at v0. */
START_TEST(test_channel_edges)
{
  mesh *m = channel(_i);
  int cnt[NE] = {0};
  ck_assert_int_eq(m->ne, NE);
  for (int t = 0; t < m->nt; t++) {
    const int *v = m->tv + 3 * t;
    double len[3];
    for (int k = 0; k < 3; k++) {
      int e = m->te[3 * t + k], a = v[(k + 1) % 3], b = v[(k + 2) % 3];
      ck_assert(e >= 0 && e < m->ne);
      int lo = a < b ? a : b, hi = a < b ? b : a;
      ck_assert_msg(m->ev[2 * e] == lo && m->ev[2 * e + 1] == hi, "t = %d: local edge %d = (%d, %d), vertices %d, %d",
                    t, k, m->ev[2 * e], m->ev[2 * e + 1], a, b);
      len[k] = edge_len(m, a, b);
      cnt[e]++;
    }
    ck_assert_msg(len[0] > len[1] && len[0] > len[2], "t = %d: edge 0 (%g) not the longest (%g, %g)", t, len[0],
                  len[1], len[2]);
    ck_assert(unit_relerr(mesh_tri_diameter(m, t), len[0]) < 1e-15);
    if (!_i) {
      const double *a = m->x + 2 * v[0], *b = m->x + 2 * v[1], *c = m->x + 2 * v[2];
      double dot = (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1]);
      ck_assert_msg(fabs(dot) < 1e-14, "t = %d: angle at v0 is not right (dot %g)", t, dot);
    }
  }
  for (int e = 0; e < m->ne; e++)
    ck_assert_msg(cnt[e] == (m->elabel[e] == MESH_INTERIOR ? 2 : 1), "edge %d (label %d) in %d triangles", e,
                  m->elabel[e], cnt[e]);
  mesh_destroy(&m);
}
END_TEST

START_TEST(test_channel_deterministic)
{
  mesh *a = channel(_i), *b = channel(_i);
  ck_assert(a->nv == b->nv && a->nt == b->nt && a->ne == b->ne);
  ck_assert(memcmp(a->x, b->x, sizeof(double) * 2 * (size_t)a->nv) == 0);
  ck_assert(memcmp(a->tv, b->tv, sizeof(int) * 3 * (size_t)a->nt) == 0);
  ck_assert(memcmp(a->te, b->te, sizeof(int) * 3 * (size_t)a->nt) == 0);
  ck_assert(memcmp(a->ev, b->ev, sizeof(int) * 2 * (size_t)a->ne) == 0);
  ck_assert(memcmp(a->elabel, b->elabel, sizeof(int) * (size_t)a->ne) == 0);
  mesh_destroy(&a);
  mesh_destroy(&b);
}
END_TEST

/* R(z) = R + tan(slant) (z - (z0 + z1) / 2): the wall opens towards z1 for slant > 0. */
START_TEST(test_wall_radius)
{
  const mesh_channel geo = {-1, 3, 0.8, 30};
  const double t = 0.57735026918962576; /* tan 30 deg */
  ck_assert(unit_relerr(mesh_wall_radius(&geo, 1), 0.8) < 1e-15);
  ck_assert(unit_relerr(mesh_wall_radius(&geo, 3), 0.8 + 2 * t) < 1e-15);
  ck_assert(unit_relerr(mesh_wall_radius(&geo, -1), 0.8 - 2 * t) < 1e-15);
  mesh *m = channel(1);
  double tz1 = tan(3.14159265358979323846 / 180), Rz1 = 0.7 + tz1 * 1.25;
  int found = 0;
  for (int v = 0; v < m->nv; v++)
    if (m->x[2 * v] == 2.0 && m->x[2 * v + 1] > 0.99 * Rz1) {
      ck_assert_msg(unit_relerr(m->x[2 * v + 1], Rz1) < 1e-14, "wall at z1: rho = %.17g, expected %.17g",
                    m->x[2 * v + 1], Rz1);
      found++;
    }
  ck_assert_int_eq(found, 1);
  mesh_destroy(&m);
}
END_TEST

START_TEST(test_area_diameter)
{
  const double x[6] = {1, 0, 4, 0, 1, 4};
  const int tv[3] = {0, 1, 2};
  const mesh_channel geo = {0, 5, 5, 0};
  mesh *m = NULL;
  ck_assert_int_eq(mesh_create(3, x, 1, tv, &geo, &m), PF_OK);
  ck_assert_double_eq_tol(mesh_tri_area(m, 0), 6.0, 1e-15);
  ck_assert_double_eq_tol(mesh_tri_diameter(m, 0), 5.0, 1e-15);
  ck_assert_int_eq(m->ne, 3);
  mesh_destroy(&m);
}
END_TEST

/* Build by hand; mesh_create may refuse (PF_ERR_ARG), otherwise mesh_check must; *msg_part is
 * looked for in the message. */
static void expect_rejected(int nv, const double *x, int nt, const int *tv, const mesh_channel *geo, const char *part)
{
  mesh *m = NULL;
  pf_error_clear();
  int st = mesh_create(nv, x, nt, tv, geo, &m);
  if (st == PF_OK) {
    st = mesh_check(m);
    mesh_destroy(&m);
  }
  ck_assert_int_eq(st, PF_ERR_ARG);
  ck_assert_msg(strstr(pf_error_message(), part), "message \"%s\" lacks \"%s\"", pf_error_message(), part);
}

static int accepted(int nv, const double *x, int nt, const int *tv, const mesh_channel *geo)
{
  mesh *m = NULL;
  int st = mesh_create(nv, x, nt, tv, geo, &m);
  if (st == PF_OK) st = mesh_check(m);
  mesh_destroy(&m);
  return st == PF_OK;
}

START_TEST(test_check_clockwise)
{
  const double x[8] = {0, 0, 1, 0, 1, 1, 0, 1};
  const int ccw[6] = {0, 1, 3, 2, 3, 1}, cw[6] = {0, 1, 3, 2, 1, 3};
  const mesh_channel geo = {0, 1, 1, 0};
  ck_assert(accepted(4, x, 2, ccw, &geo));
  expect_rejected(4, x, 2, cw, &geo, "counter-clockwise");
}
END_TEST

/* Square [0,2]^2: the lower-left half (0,1,3) is one triangle, the upper-right half is split at the
 * midpoint 4 of the diagonal, which hangs on edge (1,3).  The conforming version splits both. */
START_TEST(test_check_hanging_node)
{
  const double x[10] = {0, 0, 2, 0, 2, 2, 0, 2, 1, 1};
  const int hanging[9] = {0, 1, 3, 1, 2, 4, 2, 3, 4};
  const int conforming[12] = {0, 1, 4, 3, 0, 4, 1, 2, 4, 2, 3, 4};
  const mesh_channel geo = {0, 2, 2, 0};
  ck_assert(accepted(5, x, 4, conforming, &geo));
  expect_rejected(5, x, 3, hanging, &geo, "mesh_check");
}
END_TEST

/* A corrupted edge table (local edges of a triangle swapped) is caught. */
START_TEST(test_check_edge_table)
{
  mesh *m = channel(0);
  int s = m->te[0];
  m->te[0] = m->te[1];
  m->te[1] = s;
  ck_assert_int_eq(mesh_check(m), PF_ERR_ARG);
  mesh_destroy(&m);
}
END_TEST

/* Bad arguments: PF_ERR_ARG, a message, and *out = NULL. */
START_TEST(test_channel_bad_args)
{
  const mesh_channel ok = {0, 1, 1, 0};
  const struct { mesh_channel geo; int nz, nr; } bad[] = {
      {{0, 1, 1, 0}, 0, 2},  {{0, 1, 1, 0}, 2, 0},  {{0, 1, 1, 0}, -1, 2}, {{1, 0, 1, 0}, 2, 2},
      {{1, 1, 1, 0}, 2, 2},  {{0, 1, -1, 0}, 2, 2}, {{0, 1, 0, 0}, 2, 2},
      {{0, 2, 0.1, 45}, 2, 2}, /* wall radius negative at z0 */
  };
  mesh *m = NULL;
  ck_assert_int_eq(mesh_create_channel(&ok, 2, 2, &m), PF_OK);
  mesh_destroy(&m);
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    mesh dummy;
    m = &dummy;
    pf_error_clear();
    int st = mesh_create_channel(&bad[k].geo, bad[k].nz, bad[k].nr, &m);
    ck_assert_msg(st == PF_ERR_ARG, "case %zu: status %d", k, st);
    ck_assert_msg(m == NULL, "case %zu: *out not cleared", k);
    ck_assert_msg(strlen(pf_error_message()) > 0, "case %zu: no message", k);
  }
}
END_TEST

Suite *suite_mesh(void)
{
  Suite *s = suite_create("mesh");
  TCase *tc = tcase_create("channel"), *tk = tcase_create("check");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_set_timeout(tk, UNIT_TIMEOUT);
  tcase_add_loop_test(tc, test_channel_counts, 0, 2);
  tcase_add_loop_test(tc, test_channel_labels, 0, 2);
  tcase_add_loop_test(tc, test_channel_edges, 0, 2);
  tcase_add_loop_test(tc, test_channel_deterministic, 0, 2);
  tcase_add_test(tc, test_wall_radius);
  tcase_add_test(tc, test_area_diameter);
  tcase_add_test(tc, test_channel_bad_args);
  tcase_add_test(tk, test_check_clockwise);
  tcase_add_test(tk, test_check_hanging_node);
  tcase_add_test(tk, test_check_edge_table);
  suite_add_tcase(s, tc);
  suite_add_tcase(s, tk);
  return s;
}
