/* sim: the initial state.  Lattice noise (init.noise_length > 0) is a function of position and
 * seed only: two meshes give the same c at the points they share, and the values stay in
 * [c0 - width/2, c0 + width/2); a longer channel gives the same field.  Per-node noise (noise_length = 0) does not have that property. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "guard.h"
#include "scene.h"
#include "sim.h"
#include "step.h"
#include "unit.h"

static sim *make_l(double h_int, double ell, int seed, double length)
{
  scene sc;
  ck_assert_int_eq(scene_defaults(&sc), PF_OK);
  sc.model.eps = 0.08;
  sc.numerics.h_int = h_int;
  sc.domain.length = length;
  sc.init.noise_length = ell;
  sc.init.seed = seed;
  sim *S = NULL;
  ck_assert_int_eq(sim_create(&sc, &S), PF_OK);
  return S;
}

static sim *make(double h_int, double ell, int seed) { return make_l(h_int, ell, seed, 6); }

/* Largest |c_A - c_B| over the vertices of A that are also vertices of B (a few thousand
 * shared at these sizes), and how many were shared. */
static double shared_diff(const sim *A, const sim *B, int *nshared)
{
  double d = 0;
  *nshared = 0;
  for (int i = 0; i < A->F->m->nv; i++)
    for (int j = 0; j < B->F->m->nv; j++)
      if (A->F->m->x[2 * i] == B->F->m->x[2 * j] && A->F->m->x[2 * i + 1] == B->F->m->x[2 * j + 1]) {
        d = fmax(d, fabs(A->F->f[FIELD_C][i] - B->F->f[FIELD_C][j]));
        (*nshared)++;
        break;
      }
  return d;
}

START_TEST(test_lattice_noise_mesh_independent)
{
  sim *A = make(0.04, 0.05, 3), *B = make(0.02, 0.05, 3), *C = make(0.04, 0.05, 4);
  int n = 0;
  ck_assert_double_eq_tol(shared_diff(A, B, &n), 0, 1e-14);
  ck_assert_int_gt(n, 100);
  int n2 = fe_ndof(B->F->m, FE_P2);
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n2; i++) lo = fmin(lo, B->F->f[FIELD_C][i]), hi = fmax(hi, B->F->f[FIELD_C][i]);
  ck_assert(lo >= 0.95 && hi < 1.05 && hi - lo > 0.05); /* width 0.1 about c0 = 1 */
  ck_assert(shared_diff(A, C, &n) > 1e-3);           /* another seed, another field */
  sim_destroy(&A);
  sim_destroy(&B);
  sim_destroy(&C);
}
END_TEST

/* a longer channel (same radius) sees the same lattice field */
START_TEST(test_lattice_noise_channel_length)
{
  sim *A = make_l(0.04, 0.05, 3, 6), *B = make_l(0.04, 0.05, 3, 8);
  int n = 0;
  ck_assert_double_eq_tol(shared_diff(A, B, &n), 0, 1e-14);
  ck_assert_int_gt(n, 100);
  sim_destroy(&A);
  sim_destroy(&B);
}
END_TEST

START_TEST(test_node_noise_mesh_dependent)
{
  sim *A = make(0.04, 0, 3), *B = make(0.02, 0, 3), *A2 = make(0.04, 0, 3);
  int n = 0;
  ck_assert(shared_diff(A, B, &n) > 1e-3);
  ck_assert(shared_diff(A, A2, &n) == 0); /* but deterministic */
  sim_destroy(&A);
  sim_destroy(&B);
  sim_destroy(&A2);
}
END_TEST

/* Every output field of A and B equal bit for bit at the n2 P2 nodes. */
static void assert_fields_equal(const sim *A, const sim *B, int n2)
{
  for (int f = 0; f < FIELD_NOUT; f++)
    for (int i = 0; i < n2; i++)
      ck_assert_msg(A->F->f[f][i] == B->F->f[f][i], "field %s differs at node %d: %.17g against %.17g", fields_name(f),
                    i, A->F->f[f][i], B->F->f[f][i]);
}

/* The small polarised cell of the step tests: eps = h_int = 0.16 in a channel 6 long, the mode
 * start of the given amplitude. */
static void small_cell(scene *sc, double amplitude)
{
  ck_assert_int_eq(scene_defaults(sc), PF_OK);
  sc->model.eps = 0.16;
  sc->numerics.h_int = 0.16;
  sc->domain.length = 6;
  sc->init.concentration = SCENE_INIT_MODE;
  sc->init.amplitude = amplitude;
}

/* The start-up (numerics.start_time, start_substeps) takes each early step as sub-steps: on a
 * fixed mesh, 3 steps of dt 0.02 split in 2 are the 6 steps of dt 0.01, bit for bit (every
 * field), and after start_time the steps are whole again (the 4th step differs from 2 more
 * steps of dt 0.01). */
START_TEST(test_start_substeps)
{
  scene sc;
  small_cell(&sc, 0.5);
  scene sub = sc;
  sc.numerics.dt = 0.01;
  sub.numerics.dt = 0.02;
  sub.numerics.start_time = 0.05; /* steps starting at 0, 0.02, 0.04 */
  sub.numerics.start_substeps = 2;
  sim *A = NULL, *B = NULL;
  ck_assert_int_eq(sim_create(&sc, &A), PF_OK);
  ck_assert_int_eq(sim_create(&sub, &B), PF_OK);
  A->fixed_mesh = B->fixed_mesh = 1;
  for (int k = 0; k < 6; k++) ck_assert_int_eq(step_advance(A), PF_OK);
  for (int k = 0; k < 3; k++) ck_assert_int_eq(step_advance(B), PF_OK);
  ck_assert(A->t == B->t && B->step == 3);
  int n2 = fe_ndof(A->F->m, FE_P2);
  assert_fields_equal(A, B, n2);
  ck_assert_int_eq(step_advance(A), PF_OK);
  ck_assert_int_eq(step_advance(A), PF_OK);
  ck_assert_int_eq(step_advance(B), PF_OK);
  double d = 0;
  for (int i = 0; i < n2; i++) d = fmax(d, fabs(A->F->f[FIELD_PHI][i] - B->F->f[FIELD_PHI][i]));
  ck_assert_msg(d > 0, "after start_time a step of 0.02 equals two of 0.01: still sub-stepped");
  sim_destroy(&A);
  sim_destroy(&B);
}
END_TEST

/* Adaptive sub-steps (numerics.substep_courant, max_substeps): a step that begins with a zero
 * velocity is whole; with a bound far below the flow's Courant number every later step is
 * max_substeps sub-steps, and 3 steps of dt 0.2 split in 4 (the first by the start-up) are the
 * 12 steps of dt 0.05 bit for bit, remeshing included (adapt_interval out of reach, so both
 * remesh exactly where the interface nears its band's edge); with a moderate bound the count is
 * the fewest that keep the starting velocity's Courant number at or below it. */
START_TEST(test_substep_courant)
{
  scene sc;
  small_cell(&sc, 0.9);
  sc.numerics.adapt_interval = 1000000;
  sc.numerics.adapt_margin = 0;
  sc.numerics.h_bulk = 0.64;
  scene sub = sc, whole = sc;
  sc.numerics.dt = 0.05;
  sub.numerics.dt = 0.2;
  sub.numerics.substep_courant = 1e-9;
  sub.numerics.max_substeps = 4;
  sub.numerics.start_time = 0.01; /* the first step (v = 0) by the start-up */
  sub.numerics.start_substeps = 4;
  whole.numerics.dt = 0.2;
  whole.numerics.substep_courant = 1e-9;
  whole.numerics.max_substeps = 4;
  sim *A = NULL, *B = NULL, *W = NULL;
  ck_assert_int_eq(sim_create(&sc, &A), PF_OK);
  ck_assert_int_eq(sim_create(&sub, &B), PF_OK);
  ck_assert_int_eq(sim_create(&whole, &W), PF_OK);
  ck_assert_int_eq(step_advance(W), PF_OK);
  ck_assert_int_eq(W->nsub, 1); /* v = 0 at the start */
  for (int k = 0; k < 12; k++) ck_assert_int_eq(step_advance(A), PF_OK);
  for (int k = 0; k < 3; k++) {
    ck_assert_int_eq(step_advance(B), PF_OK);
    ck_assert_int_eq(B->nsub, 4);
  }
  ck_assert(fabs(A->t - B->t) < 1e-15 && B->step == 3);
  ck_assert_int_eq(A->nremesh, B->nremesh);
  ck_assert_msg(A->nremesh > 0, "no remesh in 12 steps: the test does not reach the remesh between sub-steps");
  int n2 = fe_ndof(A->F->m, FE_P2);
  ck_assert_int_eq(n2, fe_ndof(B->F->m, FE_P2));
  assert_fields_equal(A, B, n2);
  /* a moderate bound: the count follows the starting velocity */
  B->sc.numerics.substep_courant = 0.05;
  B->sc.numerics.max_substeps = 64;
  int seen_more = 0;
  for (int k = 0; k < 3; k++) {
    double C = guard_band_speed(B) * B->sc.numerics.dt / B->sc.numerics.h_int;
    ck_assert_int_eq(step_advance(B), PF_OK);
    ck_assert_msg(C / B->nsub <= 0.05 * (1 + 1e-12) && (B->nsub == 1 || C / (B->nsub - 1) > 0.05),
                  "Courant %g at dt: %d sub-steps", C, B->nsub);
    seen_more |= B->nsub > 1;
  }
  ck_assert_msg(seen_more, "the flow is too slow for the bound: every step was whole");
  sim_destroy(&A);
  sim_destroy(&B);
  sim_destroy(&W);
}
END_TEST

/* Sub-steps under bdf2 (the start-up or substep_courant): a split step is backward Euler
 * sub-steps, bit for bit those of the euler scheme, and the next whole step starts the two-step
 * history anew (F->hist 0 after the split step, 1 after the whole one, 2 after the next). */
START_TEST(test_bdf2_substeps)
{
  scene sc;
  small_cell(&sc, 0.5);
  scene b = sc;
  sc.numerics.dt = 0.01;
  b.numerics.time_scheme = SCENE_TIME_BDF2;
  b.numerics.dt = 0.02;
  b.numerics.start_time = 0.01; /* the first step only */
  b.numerics.start_substeps = 2;
  sim *A = NULL, *B = NULL;
  ck_assert_int_eq(sim_create(&sc, &A), PF_OK);
  ck_assert_int_eq(sim_create(&b, &B), PF_OK);
  A->fixed_mesh = B->fixed_mesh = 1;
  for (int k = 0; k < 2; k++) ck_assert_int_eq(step_advance(A), PF_OK);
  ck_assert_int_eq(step_advance(B), PF_OK);
  ck_assert_int_eq(B->F->hist, 0);
  int n2 = fe_ndof(A->F->m, FE_P2);
  assert_fields_equal(A, B, n2);
  ck_assert_int_eq(step_advance(B), PF_OK);
  ck_assert_int_eq(B->F->hist, 1);
  ck_assert_int_eq(step_advance(B), PF_OK);
  ck_assert_int_eq(B->F->hist, 2);
  sim_destroy(&A);
  sim_destroy(&B);
}
END_TEST

/* init.relax_time: the pre-phase is the passive droplet's steps, bit for bit (every field after 3
 * steps of dt 0.01 equals a passive scene's with c = c0, on the same adapted mesh); then the clock
 * reads t = 0, step 0, c is the mode start on the relaxed shape, m0 its surface mass, V0 the
 * initial shape's; the next step is active (c moves). */
START_TEST(test_relax)
{
  scene sc;
  small_cell(&sc, 0.5);
  sc.numerics.adapt_interval = 2;
  scene pas = sc;
  sc.init.relax_time = 0.03;
  pas.model.surface = SCENE_SURFACE_PASSIVE;
  pas.init.concentration = SCENE_INIT_UNIFORM;
  sim *A = NULL, *B = NULL;
  ck_assert_int_eq(sim_create(&sc, &A), PF_OK);
  ck_assert_int_eq(sim_create(&pas, &B), PF_OK);
  int n0 = fe_ndof(A->F->m, FE_P2);
  double *phi0 = malloc(sizeof(double) * (size_t)n0);
  for (int i = 0; i < n0; i++) phi0[i] = A->F->f[FIELD_PHI][i];
  int nv0 = A->F->m->nv;
  int rs = 1;
  ck_assert_int_eq(sim_relax(A, NULL, &rs), PF_OK);
  ck_assert(rs == 0);
  for (int k = 0; k < 3; k++) ck_assert_int_eq(step_advance(B), PF_OK);
  ck_assert(A->t == 0 && A->step == 0 && A->sc.model.surface == SCENE_SURFACE_ACTIVE);
  ck_assert_msg(A->nremesh == B->nremesh && A->nremesh > 0, "remeshes: %d and %d", A->nremesh, B->nremesh);
  ck_assert_int_eq(A->F->m->nv, B->F->m->nv);
  int n2 = fe_ndof(A->F->m, FE_P2);
  for (int f = 0; f < FIELD_NOUT; f++) {
    if (f == FIELD_C) continue;
    for (int i = 0; i < n2; i++)
      ck_assert_msg(A->F->f[f][i] == B->F->f[f][i], "field %s differs at node %d: %.17g against %.17g",
                    fields_name(f), i, A->F->f[f][i], B->F->f[f][i]);
  }
  double cerr = 0;
  for (int i = 0; i < n2; i++) {
    double x[2];
    fe_dof_coord(A->F->m, FE_P2, i, x);
    double r = hypot(x[0], x[1]), ct = r > 0 ? x[0] / r : 1.0;
    cerr = fmax(cerr, fabs(A->F->f[FIELD_C][i] - (1 + 0.5 * ct)));
  }
  ck_assert_msg(cerr < 1e-14, "c after the relaxation: |c - (1 + 0.5 cos theta)| = %g", cerr);
  ck_assert(A->m0 == fe_surface_mass(A->F->m, A->F->f[FIELD_PHI], A->F->f[FIELD_C], sc.model.grad_cut));
  ck_assert(A->V0 == B->V0);
  if (nv0 == A->F->m->nv) { /* the shape moved (on a new mesh it certainly did) */
    double d = 0;
    for (int i = 0; i < n0; i++) d = fmax(d, fabs(phi0[i] - A->F->f[FIELD_PHI][i]));
    ck_assert_msg(d > 1e-6, "phi unchanged by the relaxation (%g)", d);
  }
  double *c1 = malloc(sizeof(double) * (size_t)n2);
  for (int i = 0; i < n2; i++) c1[i] = A->F->f[FIELD_C][i];
  ck_assert_int_eq(step_advance(A), PF_OK);
  double dc = 0;
  for (int i = 0; i < fe_ndof(A->F->m, FE_P2) && i < n2; i++) dc = fmax(dc, fabs(c1[i] - A->F->f[FIELD_C][i]));
  ck_assert_msg(A->step == 1 && dc > 1e-8, "the first step after the relaxation is not active: |dc| = %g", dc);
  free(phi0);
  free(c1);
  sim_destroy(&A);
  sim_destroy(&B);
  /* a channel that would move the droplet during the relaxation is refused, with the key named */
  scene bad = sc;
  bad.domain.slant_deg = 1;
  ck_assert_int_eq(sim_create(&bad, &A), PF_ERR_INPUT);
  ck_assert_msg(strstr(pf_error_message(), "init.relax_time") != NULL, "%s", pf_error_message());
  bad = sc;
  bad.boundary.ends = SCENE_ENDS_INFLOW;
  bad.boundary.u_in = 0.1;
  ck_assert_int_eq(sim_create(&bad, &A), PF_ERR_INPUT);
  ck_assert(A == NULL);
}
END_TEST

/* No cell (cell.count = 0; a cell far off the wall would still fit, so this skips the fitting
 * checks): phi = 0 everywhere, the mesh is the macro mesh, the observables that divide by V0 or
 * m0 are NaN without a floating-point exception (Debug builds trap them), the guards see nothing
 * to drift, and inflow gives Poiseuille flow, exact in P2. */
START_TEST(test_no_cell)
{
  scene sc;
  ck_assert_int_eq(scene_defaults(&sc), PF_OK);
  ck_assert_int_eq(scene_override(&sc, "cell.count=0"), PF_OK);
  ck_assert_int_eq(scene_override(&sc, "cell.center=100"), PF_OK); /* ignored: no cell to place */
  ck_assert_int_eq(scene_override(&sc, "boundary.ends=inflow"), PF_OK);
  ck_assert_int_eq(scene_override(&sc, "boundary.u_in=0.25"), PF_OK);
  sc.domain.length = 6;
  sc.model.eps = 0.08;
  sc.numerics.h_int = 0.04;
  ck_assert_msg(scene_validate(&sc) == PF_OK, "%s", pf_error_message());
  sim *S = NULL;
  ck_assert_int_eq(sim_create(&sc, &S), PF_OK);
  ck_assert(S->V0 == 0 && S->m0 == 0 && S->F->m->nt == S->macro->nt);
  for (int k = 0; k < 2; k++) ck_assert_int_eq(step_advance(S), PF_OK);
  int n2 = fe_ndof(S->F->m, FE_P2);
  double err = 0;
  for (int i = 0; i < n2; i++) {
    double x[2];
    fe_dof_coord(S->F->m, FE_P2, i, x);
    ck_assert(S->F->f[FIELD_PHI][i] == 0);
    err = fmax(err, fabs(S->F->f[FIELD_UZ][i] - 0.5 * (1 - x[1] * x[1])) + fabs(S->F->f[FIELD_UR][i]));
  }
  ck_assert_msg(err < 1e-12, "no cell, inflow: |u - Poiseuille| = %g", err);
  sim_obs o;
  ck_assert_int_eq(sim_observe(S, &o), PF_OK);
  ck_assert(isnan(o.V_rel) && isnan(o.m_rel) && isnan(o.u_cell) && isnan(o.z_left));
  guard_values g;
  ck_assert_int_eq(guard_measure(S, &g), PF_OK);
  for (int k = 0; k < GUARD_N; k++)
    ck_assert_msg(!g.applies[k] || !guard_trips(k, g.value[k], g.threshold[k]), "guard %s trips", guard_name(k));
  ck_assert(g.value[GUARD_CELLS] == 0 && g.value[GUARD_VOLUME] == 0 && g.value[GUARD_MASS] == 0);
  sim_destroy(&S);
}
END_TEST

Suite *suite_sim(void)
{
  Suite *s = suite_create("sim");
  TCase *tc = tcase_create("init");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_lattice_noise_mesh_independent);
  tcase_add_test(tc, test_lattice_noise_channel_length);
  tcase_add_test(tc, test_node_noise_mesh_dependent);
  suite_add_tcase(s, tc);
  TCase *ts = tcase_create("step");
  tcase_set_timeout(ts, 120);
  tcase_add_test(ts, test_start_substeps);
  tcase_add_test(ts, test_substep_courant);
  tcase_add_test(ts, test_bdf2_substeps);
  tcase_add_test(ts, test_no_cell);
  tcase_add_test(ts, test_relax);
  suite_add_tcase(s, ts);
  return s;
}
