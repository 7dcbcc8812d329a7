/* guard: each guard measured on a hand-made state of a coarse sim (eps 0.08, channel length 6):
 * the initial cell trips none; a ring, two blobs, a NaN, a fast band, a lost volume and a
 * negative c each trip their own guard; warnings come once, stops every time; topology auto
 * stops with one cell and warns with two. */
#include <math.h>
#include <stdlib.h>

#include "fe.h"
#include "guard.h"
#include "scene.h"
#include "sim.h"
#include "unit.h"

static sim *make(int count) { return unit_sim(count, count == 2 ? 10 : 6); }

static int ring(double z, double r) { return fabs(z) < 1 && r > 0.3 && r < 0.8; }
static int two_blobs(double z, double r) { return fabs(fabs(z) - 1.2) < 0.6 && r < 0.6; }
static int small_blob(double z, double r) { return fabs(z) < 0.5 && r < 0.5; }

static guard_values measure(const sim *S)
{
  guard_values g;
  ck_assert_int_eq(guard_measure(S, &g), PF_OK);
  return g;
}

/* The number of guard events a fresh run would report on S. */
static int fresh_events(sim *S)
{
  guard_state gs = {{0}};
  guard_event ev[GUARD_N];
  int nev = -1;
  ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
  return nev;
}

START_TEST(test_guard_initial_clean)
{
  sim *S = make(1);
  guard_values g = measure(S);
  ck_assert_double_eq(g.value[GUARD_FINITE], 0);
  ck_assert_double_lt(g.value[GUARD_VOLUME], 1e-14);
  ck_assert_double_eq(g.value[GUARD_COURANT], 0);
  ck_assert_double_eq(g.value[GUARD_CELLS], 1);
  ck_assert_double_eq(g.value[GUARD_AXIS], 0);
  ck_assert_double_eq(g.value[GUARD_C_NEGATIVE], 0);
  ck_assert_int_eq(fresh_events(S), 0);
  sim_destroy(&S);
}
END_TEST

START_TEST(test_guard_topology)
{
  sim *S = make(1);
  unit_paint(S, ring);
  guard_values g = measure(S);
  ck_assert_double_eq(g.value[GUARD_CELLS], 1);
  ck_assert_double_eq(g.value[GUARD_AXIS], 1);
  ck_assert_int_eq(g.action[GUARD_AXIS], SCENE_GUARD_STOP); /* auto, one cell */
  unit_paint(S, two_blobs);
  g = measure(S);
  ck_assert_double_eq(g.value[GUARD_CELLS], 2);
  ck_assert_double_eq(g.value[GUARD_AXIS], 0);
  ck_assert(guard_trips(GUARD_CELLS, g.value[GUARD_CELLS], g.threshold[GUARD_CELLS]));
  sim_destroy(&S);
}
END_TEST

/* Two cells: the two blobs are what the scene has; one merged blob trips cells, as a warning. */
START_TEST(test_guard_two_cells_warn)
{
  sim *S = make(2);
  guard_values g = measure(S);
  ck_assert_double_eq(g.value[GUARD_CELLS], 2);
  ck_assert_int_eq(g.action[GUARD_CELLS], SCENE_GUARD_WARN);
  unit_paint(S, small_blob);
  S->sc.guards.mass_action = SCENE_GUARD_OFF;
  guard_state gs = {{0}};
  guard_event ev[GUARD_N];
  int nev = 0;
  ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
  ck_assert_int_eq(nev, 2); /* cells (1, not 2) and volume, which stops: first */
  ck_assert_int_eq(ev[0].kind, GUARD_VOLUME);
  ck_assert_int_eq(ev[0].action, SCENE_GUARD_STOP);
  ck_assert_int_eq(ev[1].kind, GUARD_CELLS);
  ck_assert_int_eq(ev[1].action, SCENE_GUARD_WARN);
  ck_assert_double_eq(ev[1].value, 1);
  ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
  ck_assert_int_eq(nev, 1); /* the warning once, the stop again */
  ck_assert_int_eq(ev[0].kind, GUARD_VOLUME);
  sim_destroy(&S);
}
END_TEST

START_TEST(test_guard_values)
{
  sim *S = make(1);
  int n2 = fe_ndof(S->F->m, FE_P2), band = -1;
  for (int i = 0; i < n2 && band < 0; i++)
    if (S->F->f[FIELD_PHI][i] > 0.3 && S->F->f[FIELD_PHI][i] < 0.7) band = i;
  ck_assert_int_ge(band, 0);
  S->F->f[FIELD_VZ][band] = 3, S->F->f[FIELD_VR][band] = 4; /* |v| = 5 */
  S->F->f[FIELD_C][band] = -0.5;
  guard_values g = measure(S);
  ck_assert_double_eq_tol(g.value[GUARD_COURANT], 5 * S->sc.numerics.dt / S->sc.numerics.h_int, 1e-12);
  ck_assert_double_eq(g.value[GUARD_C_NEGATIVE], 0.5);
  S->F->p[3] = NAN;
  S->F->f[FIELD_MU][7] = INFINITY;
  g = measure(S);
  ck_assert_double_eq(g.value[GUARD_FINITE], 2);
  guard_state gs = {{0}};
  guard_event ev[GUARD_N];
  int nev = 0;
  ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
  ck_assert_int_ge(nev, 2);
  ck_assert_int_eq(ev[0].kind, GUARD_FINITE); /* the first stop reported is the NaN */
  sim_destroy(&S);
}
END_TEST

/* The volume guard at its threshold: just under does not trip, just over does. */
START_TEST(test_guard_volume_threshold)
{
  sim *S = make(1);
  S->sc.guards.volume = 0.05;
  double V0 = S->V0;
  S->V0 = V0 / 1.049;
  ck_assert(!guard_trips(GUARD_VOLUME, measure(S).value[GUARD_VOLUME], 0.05));
  S->V0 = V0 / 1.051;
  ck_assert(guard_trips(GUARD_VOLUME, measure(S).value[GUARD_VOLUME], 0.05));
  S->sc.guards.volume_action = SCENE_GUARD_OFF;
  ck_assert_int_eq(fresh_events(S), 0);
  sim_destroy(&S);
}
END_TEST

Suite *suite_guard(void)
{
  Suite *s = suite_create("guard");
  TCase *tc = tcase_create("guard");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_guard_initial_clean);
  tcase_add_test(tc, test_guard_topology);
  tcase_add_test(tc, test_guard_two_cells_warn);
  tcase_add_test(tc, test_guard_values);
  tcase_add_test(tc, test_guard_volume_threshold);
  suite_add_tcase(s, tc);
  return s;
}
