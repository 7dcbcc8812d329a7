/* cells: components of phi > 1/2 on hand-made states of a coarse sim (eps 0.08): numbered left
 * to right, off-axis ones counted, every triangle in one region, the regions' volumes adding up
 * to contour_volume; one cell's per-cell observables are sim_observe's to the bit; every failing
 * allocation of cells_find returns PF_ERR_MEM and no object. */
#include <math.h>
#include <stdlib.h>

#include "cells.h"
#include "contour.h"
#include "fe.h"
#include "scene.h"
#include "sim.h"
#include "unit.h"

static sim *make(int count) { return unit_sim(count, 10); }

/* three blobs on the axis at z = 1.6, -1.6 and 0; a ring off the axis at z = 3 */
static int three(double z, double r) { return r < 0.5 && (fabs(z - 1.6) < 0.4 || fabs(z + 1.6) < 0.4 || fabs(z) < 0.4); }
static int with_ring(double z, double r) { return (fabs(z + 2) < 0.5 && r < 0.5) || (fabs(z - 3) < 0.4 && r > 0.3 && r < 0.7); }

static double centroid_z(const mesh *m, int t)
{
  return (m->x[2 * m->tv[3 * t]] + m->x[2 * m->tv[3 * t + 1]] + m->x[2 * m->tv[3 * t + 2]]) / 3;
}

START_TEST(test_cells_left_to_right)
{
  sim *S = make(2);
  const mesh *m = S->F->m;
  unit_paint(S, three);
  cells *C = NULL;
  ck_assert_int_eq(cells_find(m, S->F->f[FIELD_PHI], &C), PF_OK);
  ck_assert_int_eq(C->n, 3);
  ck_assert_int_eq(C->noff, 0);
  double V[3], lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int t = 0; t < m->nt; t++) {
    int k = C->tri[t];
    ck_assert(k >= 0 && k < 3);
    lo[k] = fmin(lo[k], centroid_z(m, t)), hi[k] = fmax(hi[k], centroid_z(m, t));
  }
  /* the regions are slabs in order: 0 holds the left end of the channel, 2 the right */
  ck_assert(lo[0] < -4.5 && hi[0] < lo[1] + 0.5 && hi[1] < lo[2] + 0.5 && hi[2] > 4.5);
  ck_assert(hi[0] < -0.4 && lo[2] > 0.4);
  contour_volume_split(m, S->F->f[FIELD_PHI], 0.5, C->tri, C->n, V);
  double total = contour_volume(m, S->F->f[FIELD_PHI], 0.5);
  ck_assert_double_eq_tol(V[0] + V[1] + V[2], total, 1e-13 * total);
  for (int k = 0; k < 3; k++) ck_assert(V[k] > 0.2 * total && C->axis[k] == 1);
  int n = 0, noff = -1;
  ck_assert_int_eq(cells_count(m, S->F->f[FIELD_PHI], &n, &noff), PF_OK);
  ck_assert(n == 3 && noff == 0);
  cells_destroy(&C);
  ck_assert_ptr_null(C);
  cells_destroy(NULL);
  sim_destroy(&S);
}
END_TEST

START_TEST(test_cells_ring_off_axis)
{
  sim *S = make(2);
  unit_paint(S, with_ring);
  cells *C = NULL;
  ck_assert_int_eq(cells_find(S->F->m, S->F->f[FIELD_PHI], &C), PF_OK);
  ck_assert_int_eq(C->n, 2);
  ck_assert_int_eq(C->noff, 1);
  ck_assert(C->axis[0] == 1 && C->axis[1] == 0); /* the blob at -2 first, the ring at 3 second */
  sim_cell_obs o[2];
  ck_assert_int_eq(sim_observe_cells(S, C, o), PF_OK);
  ck_assert(o[0].z_left < -2.4 && o[0].z_right > -1.6 && o[0].z_right < -1.4);
  ck_assert(isnan(o[1].z_left) && isnan(o[1].z_right)); /* the ring has no end on the axis */
  cells_destroy(&C);
  sim_destroy(&S);
}
END_TEST

static double uz_field(const double *x, void *ctx) { (void)ctx; return 0.3 * x[0] + x[1] * x[1] - 0.1; }

/* One cell: the region is the whole channel and the per-cell numbers are sim_observe's. */
START_TEST(test_cells_one_is_the_whole)
{
  sim *S = make(1);
  const mesh *m = S->F->m;
  fe_interpolate(m, FE_P2, uz_field, NULL, S->F->f[FIELD_UZ]);
  cells *C = NULL;
  ck_assert_int_eq(cells_find(m, S->F->f[FIELD_PHI], &C), PF_OK);
  ck_assert_int_eq(C->n, 1);
  for (int t = 0; t < m->nt; t++) ck_assert_int_eq(C->tri[t], 0);
  sim_obs a;
  sim_cell_obs b;
  ck_assert_int_eq(sim_observe(S, &a), PF_OK);
  ck_assert_int_eq(sim_observe_cells(S, C, &b), PF_OK);
  ck_assert(b.V == a.V && b.V_rel == a.V_rel && b.u_cell == a.u_cell && b.u_cell != 0);
  ck_assert(b.z_left == a.z_left && b.z_right == a.z_right && b.u_left == a.u_left && b.u_right == a.u_right);
  ck_assert(b.c_left == a.c_left && b.c_right == a.c_right && b.axis == 1);
  ck_assert(S->V0_cell[0] == S->V0);
  cells_destroy(&C);
  sim_destroy(&S);
}
END_TEST

/* Two initial cells: their volumes are the targets of the per-cell correction. */
START_TEST(test_cells_initial_volumes)
{
  sim *S = make(2);
  ck_assert_double_eq_tol(S->V0_cell[0] + S->V0_cell[1], S->V0, 1e-13 * S->V0);
  ck_assert_double_eq_tol(S->V0_cell[0], S->V0_cell[1], 1e-6 * S->V0);
  sim_destroy(&S);
}
END_TEST

START_TEST(test_cells_alloc)
{
  sim *S = make(2);
  int k;
  for (k = 1; k < 1000; k++) {
    cells *C = (cells *)S; /* not NULL: the failure must clear it */
    pf_alloc_fail_after(k);
    int st = cells_find(S->F->m, S->F->f[FIELD_PHI], &C);
    pf_alloc_fail_after(0);
    if (st == PF_OK) {
      ck_assert_int_eq(C->n, 2);
      cells_destroy(&C);
      break;
    }
    ck_assert_int_eq(st, PF_ERR_MEM);
    ck_assert_ptr_null(C);
  }
  ck_assert_int_gt(k, 5);
  sim_destroy(&S);
}
END_TEST

Suite *suite_cells(void)
{
  Suite *s = suite_create("cells");
  TCase *tc = tcase_create("cells");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_cells_left_to_right);
  tcase_add_test(tc, test_cells_ring_off_axis);
  tcase_add_test(tc, test_cells_one_is_the_whole);
  tcase_add_test(tc, test_cells_initial_volumes);
  tcase_add_test(tc, test_cells_alloc);
  suite_add_tcase(s, tc);
  return s;
}
