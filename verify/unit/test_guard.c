/* guard: each guard measured on a hand-made state of a coarse sim (eps 0.08, channel length 6):
 * the initial cell trips none; a ring, two blobs, a NaN, a fast band, a lost volume and a
 * negative c each trip their own guard; warnings come once, stops every time; topology auto
 * stops with one cell and warns with two.  The opening guard: its value is the distance of the
 * axis crossings from the channel ends, it trips below its threshold, and a run it ends (action
 * end, a passive droplet carried by an inflow) stops at the first table row within the distance,
 * with the status "ended" and that row as its last. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "guard.h"
#include "run.h"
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

/* The opening guard on the initial cigar (length 3.24, centre 0, channel length 6): 1.38 from
 * both ends, the sim's own axis crossings; trips when the threshold is above that. */
START_TEST(test_guard_opening_value)
{
  sim *S = make(1);
  sim_obs o;
  ck_assert_int_eq(sim_observe(S, &o), PF_OK);
  guard_values g = measure(S);
  ck_assert_double_eq(g.value[GUARD_OPENING], fmin(o.z_left + 3, 3 - o.z_right));
  ck_assert_double_eq_tol(g.value[GUARD_OPENING], 3 - 1.62, 0.02);
  ck_assert_int_eq(g.action[GUARD_OPENING], SCENE_GUARD_END); /* the default */
  ck_assert_double_eq(g.threshold[GUARD_OPENING], 1);
  ck_assert(!guard_trips(GUARD_OPENING, g.value[GUARD_OPENING], 1));
  S->sc.guards.opening = 1.5;
  guard_state gs = {{0}};
  guard_event ev[GUARD_N];
  int nev = 0;
  for (int k = 0; k < 2; k++) { /* an end is reported every time, as a stop */
    ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
    ck_assert_int_eq(nev, 1);
    ck_assert_int_eq(ev[0].kind, GUARD_OPENING);
    ck_assert_int_eq(ev[0].action, SCENE_GUARD_END);
  }
  S->sc.guards.opening_action = SCENE_OPENING_WARN;
  ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
  ck_assert_int_eq(nev, 1);
  ck_assert_int_eq(ev[0].action, SCENE_GUARD_WARN);
  ck_assert_int_eq(guard_check(S, &gs, ev, &nev, NULL), PF_OK);
  ck_assert_int_eq(nev, 0); /* warned once */
  S->sc.guards.opening_action = SCENE_OPENING_OFF;
  ck_assert_int_eq(fresh_events(S), 0);
  sim_destroy(&S);
}
END_TEST

/* No cell: nothing to measure, the guard does not apply. */
START_TEST(test_guard_opening_no_cell)
{
  sim *S = make(0);
  S->sc.guards.opening = 100;
  guard_values g = measure(S);
  ck_assert(!g.applies[GUARD_OPENING]);
  ck_assert_int_eq(fresh_events(S), 0);
  sim_destroy(&S);
}
END_TEST

/* The rows of RUN/timeseries.dat: step, t, z_left (column 6) and z_right (7). */
static int read_ends(const char *dir, long *step, double *zl, double *zr, int max)
{
  char path[256], line[2048];
  snprintf(path, sizeof path, "%s/timeseries.dat", dir);
  FILE *f = fopen(path, "r");
  ck_assert_ptr_nonnull(f);
  int n = 0;
  while (n < max && fgets(line, sizeof line, f)) {
    double t, v, m, u;
    if (line[0] == '#') continue;
    ck_assert_int_eq(sscanf(line, "%ld %lf %lf %lf %lf %lf %lf", &step[n], &t, &v, &m, &u, &zl[n], &zr[n]), 7);
    n++;
  }
  fclose(f);
  return n;
}

/* A passive droplet in an inflow of mean 1 (centre speed 2) crosses to 1.3 from the right end
 * within a few steps: the run ends at the first table row (every 3 steps) inside 1.3, before
 * t_end, as ended, with a checkpoint of that step. */
START_TEST(test_guard_opening_run_ends)
{
  scene sc;
  ck_assert_int_eq(scene_defaults(&sc), PF_OK);
  sc.domain.length = 6;
  sc.model.surface = SCENE_SURFACE_PASSIVE;
  sc.model.extension = SCENE_OFF;
  sc.model.eps = 0.08;
  sc.numerics.h_int = 0.04;
  sc.numerics.dt = 0.01;
  sc.numerics.t_end = 1;
  sc.output.table_interval = 0.03;
  sc.boundary.ends = SCENE_ENDS_INFLOW;
  sc.boundary.u_in = 1;
  sc.guards.opening = 1.3;
  char dir[] = "/tmp/pfcell_opening_XXXXXX", cmd[64], path[128], status[512] = "";
  ck_assert_ptr_nonnull(mkdtemp(dir));
  run_options o = {.out = dir};
  int stopped = -1;
  ck_assert_int_eq(run_scene(&sc, &o, &stopped), PF_OK);
  ck_assert_int_eq(stopped, RUN_ENDED);
  snprintf(path, sizeof path, "%s/run_status.txt", dir);
  FILE *f = fopen(path, "r");
  ck_assert_ptr_nonnull(f);
  ck_assert_ptr_nonnull(fgets(status, sizeof status, f));
  fclose(f);
  ck_assert_msg(strncmp(status, "ended guard=opening step=", 25) == 0, "status: %s", status);
  long step[200];
  double zl[200], zr[200];
  int n = read_ends(dir, step, zl, zr, 200);
  ck_assert_int_ge(n, 3);
  long last = step[n - 1];
  ck_assert_int_eq(last % 3, 0);
  ck_assert_int_lt(last, 100);
  char want[64];
  snprintf(want, sizeof want, " step=%ld ", last);
  ck_assert_msg(strstr(status, want) != NULL, "status %s names another step than the last row %ld", status, last);
  ck_assert_double_lt(3 - zr[n - 1], 1.3);
  ck_assert_double_ge(3 - zr[n - 2], 1.3);
  snprintf(path, sizeof path, "%s/checkpoint.h5", dir);
  ck_assert_ptr_nonnull(f = fopen(path, "r"));
  fclose(f);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  ck_assert_int_eq(system(cmd), 0);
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
  tcase_add_test(tc, test_guard_opening_value);
  tcase_add_test(tc, test_guard_opening_no_cell);
  tcase_add_test(tc, test_guard_opening_run_ends);
  suite_add_tcase(s, tc);
  return s;
}
