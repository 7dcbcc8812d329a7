/* Surface-mass conservation of the concentration scheme (solver/physics/concentration.h).
 *
 * 1. Fixed mesh, alpha = 0, the full model (active surface, extension, Cahn-Hilliard, Stokes):
 *    m(t) = 2 pi int |grad phi|* c rho must stay at m(0) to round-off (test function 1), with
 *    backward Euler and with BDF2 (numerics.time_scheme = bdf2: m^n = (4 m^{n-1} - m^{n-2}) / 3).
 * 2. Adaptive remeshing, alpha = 0: each remesh changes m a little (nodal transfer); the drift
 *    accumulates.  Restoring correction, alpha = 0.25: the error is removed geometrically,
 *    m^n - m0 = (1 - alpha)(m^{n-1} - m0), so it stays of the order of one remesh's change.
 *    Asserted on every step without a remesh, to round-off: e_n = e_{n-1} (alpha = 0) and
 *    e_n = (1 - alpha) e_{n-1} (restoring), e = m/m0 - 1.
 *    The paper's printed correction, alpha = 0.25: m^n - m0 = (1 + alpha A)(m^{n-1} - m0) grows.
 *    numerics.remesh_mass = conserve, alpha = 0: the remeshes change m no more than round-off,
 *    with backward Euler and with BDF2 (whose history c_prev is rescaled as well).
 * 3. Stable range of alpha for the restoring form: an imposed 1% mass error on a fixed sphere
 *    (frozen interface, no flow) decays like |1 - alpha|^n for alpha = 0.5, 1, 1.5 and grows for
 *    alpha = 2.5.
 * Table reports/verify/mass.dat: case alpha step t m_rel_minus_1 (one row per step). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "pf_util.h"
#include "scene.h"
#include "sim.h"
#include "step.h"
#include "vcommon.h"

static void coarse(scene *sc)
{
  scene_defaults(sc);
  sc->domain.length = 6;
  sc->model.eps = 0.08;
  sc->numerics.h_int = 0.04;
  sc->numerics.adapt_interval = 5;
}

static double mrel(const sim *S)
{
  sim_obs o;
  sim_observe(S, &o);
  return o.m_rel - 1;
}

/* Run nsteps; rows into the table; returns the largest |m/m0 - 1| and the last value; *recur
 * (if not NULL): the largest |e_n - f e_{n-1}| over the *nkeep steps without a remesh (the rest,
 * nsteps - *nkeep, remeshed), e = m/m0 - 1, f = 1 - alpha for the restoring correction and 1
 * otherwise. */
static double run(const char *name, scene *sc, int fixed, int nsteps, double m0_scale, FILE *f, double *last,
                  double *recur, int *nkeep)
{
  double factor = 1 - (sc->model.mass_correction == SCENE_MASSCORR_RESTORING ? sc->model.alpha : 0), res = 0;
  sim *S = NULL;
  vc_die_on(sim_create(sc, &S), name);
  S->fixed_mesh = fixed;
  S->m0 *= m0_scale;
  double emax = 0, e = mrel(S);
  int keep = 0;
  fprintf(f, "%s %.3f 0 0 %.6e\n", name, sc->model.alpha, e);
  for (int k = 1; k <= nsteps; k++) {
    int nr = S->nremesh;
    double eprev = e;
    vc_die_on(step_advance(S), name);
    e = mrel(S);
    if (S->nremesh == nr) res = fmax(res, fabs(e - factor * eprev)), keep++;
    if (m0_scale == 1.0) emax = fmax(emax, fabs(e));
    fprintf(f, "%s %.3f %d %.4f %.6e\n", name, sc->model.alpha, k, S->t, e);
  }
  fprintf(f, "\n\n");
  printf("%-22s alpha=%.2f  steps=%d  remeshes=%d  max|m/m0-1|=%.3e  final=%.3e\n", name, sc->model.alpha, nsteps,
         S->nremesh, emax, e);
  fflush(stdout);
  *last = e;
  if (recur) *recur = res;
  if (nkeep) *nkeep = keep;
  sim_destroy(&S);
  return emax;
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  int quick = o.flags & 1, n_fixed = quick ? 20 : 200, n_adapt = quick ? 15 : 100;
  vc_table t;
  if (vc_table_open(&t, o.out, "mass.dat") != 0) return 2;
  fprintf(t.f, "# surface mass m/m0 - 1 per step (verify/mass.c); blocks per case\n# case alpha step t m_rel_minus_1\n");
  scene sc;
  double last;

  coarse(&sc);
  sc.model.alpha = 0;
  double e_fixed = run("fixed_full_alpha0", &sc, 1, n_fixed, 1.0, t.f, &last, NULL, NULL);
  vc_expect(e_fixed < 1e-11, "fixed mesh, alpha = 0: max |m/m0 - 1| = %.3e over %d steps, expected round-off (< 1e-11)",
            e_fixed, n_fixed);
  sc.numerics.time_scheme = SCENE_TIME_BDF2;
  e_fixed = run("fixed_full_alpha0_bdf2", &sc, 1, n_fixed, 1.0, t.f, &last, NULL, NULL);
  vc_expect(e_fixed < 1e-11, "fixed mesh, alpha = 0, bdf2: max |m/m0 - 1| = %.3e over %d steps, expected round-off "
            "(< 1e-11)", e_fixed, n_fixed);
  sc.numerics.time_scheme = SCENE_TIME_EULER;

  double d_none, d_rest, d_paper, l_none, l_rest, l_paper;
  /* Between remeshes the scheme conserves m exactly (alpha = 0) and the restoring form maps
   * e -> (1 - alpha) e: asserted step by step (a final-value comparison depends on where the
   * last remesh falls).  The paper's form amplifies. */
  double r_none, r_rest;
  int k_none, k_rest;
  coarse(&sc);
  sc.model.alpha = 0;
  d_none = run("adaptive_alpha0", &sc, 0, n_adapt, 1.0, t.f, &l_none, &r_none, &k_none);
  coarse(&sc);
  sc.model.alpha = 0.25;
  d_rest = run("adaptive_restoring", &sc, 0, n_adapt, 1.0, t.f, &l_rest, &r_rest, &k_rest);
  /* the recurrences below hold vacuously if every step remeshes, and say nothing about the
   * remesh if none does: with adapt_interval = 5 at most a fifth of the steps remesh */
  for (int c = 0; c < 2; c++) {
    int keep = c ? k_rest : k_none;
    vc_expect(keep >= n_adapt / 2 && keep < n_adapt, "%s: %d of %d steps without a remesh, expected at least %d and "
              "at least one remesh", c ? "restoring" : "alpha = 0", keep, n_adapt, n_adapt / 2);
  }
  vc_expect(r_none < 1e-12, "alpha = 0: |e_n - e_(n-1)| = %.3e on a step without remesh, expected round-off (< 1e-12)",
            r_none);
  vc_expect(r_rest < 1e-12, "restoring, alpha = 0.25: |e_n - 0.75 e_(n-1)| = %.3e on a step without remesh, expected "
            "round-off (< 1e-12)", r_rest);
  coarse(&sc);
  sc.model.alpha = 0.25;
  sc.model.mass_correction = SCENE_MASSCORR_PAPER;
  d_paper = run("adaptive_paper", &sc, 0, n_adapt, 1.0, t.f, &l_paper, NULL, NULL);
  vc_expect(fabs(l_paper) >= fabs(l_none), "paper's correction: final error %.3e below the uncorrected %.3e "
            "(it should amplify)", fabs(l_paper), fabs(l_none));
  /* conserve: with alpha = 0 nothing restores m, so any change a remesh makes stays; the
   * interpolating transfer's change must be well above round-off for this to test anything */
  coarse(&sc);
  sc.model.alpha = 0;
  sc.numerics.remesh_mass = SCENE_REMESH_CONSERVE;
  int k_cons;
  double d_cons = run("adaptive_alpha0_conserve", &sc, 0, n_adapt, 1.0, t.f, &last, NULL, &k_cons);
  vc_expect(k_cons < n_adapt, "conserve: no remesh in %d steps", n_adapt);
  vc_expect(d_none > 1e-10, "alpha = 0, interpolated transfer: max |m/m0 - 1| = %.3e, expected a remesh's change "
            "above 1e-10 (else the conserve case tests nothing)", d_none);
  vc_expect(d_cons < 1e-12, "alpha = 0, remesh_mass = conserve: max |m/m0 - 1| = %.3e over %d steps with remeshes, "
            "expected round-off (< 1e-12)", d_cons, n_adapt);
  /* the same under bdf2: its step conserves (3 m^n - 4 m^(n-1) + m^(n-2)) / 2, so the history's
   * mass (phi_prev, c_prev on the new mesh) must be restored too, or each remesh leaves a drift of
   * half the history's transfer error (decisions 22) */
  coarse(&sc);
  sc.model.alpha = 0;
  sc.numerics.remesh_mass = SCENE_REMESH_CONSERVE;
  sc.numerics.time_scheme = SCENE_TIME_BDF2;
  double d_cons2 = run("adaptive_alpha0_conserve_bdf2", &sc, 0, n_adapt, 1.0, t.f, &last, NULL, &k_cons);
  vc_expect(k_cons < n_adapt, "conserve, bdf2: no remesh in %d steps", n_adapt);
  vc_expect(d_cons2 < 1e-12, "alpha = 0, remesh_mass = conserve, bdf2: max |m/m0 - 1| = %.3e over %d steps with "
            "remeshes, expected round-off (< 1e-12)", d_cons2, n_adapt);
  (void)d_none;
  (void)d_rest;
  (void)d_paper;

  /* stable range: impose m0 = 1.01 m on a fixed sphere, no flow */
  double alphas[] = {0.5, 1.0, 1.5, 2.5};
  for (int k = 0; k < 4; k++) {
    coarse(&sc);
    sc.cell.shape = SCENE_SPHERE;
    sc.cell.radius = 0.8;
    sc.model.interface = SCENE_INTERFACE_FROZEN;
    sc.model.flow = SCENE_FLOW_OFF;
    sc.model.alpha = alphas[k];
    char name[64];
    snprintf(name, sizeof name, "range_alpha_%.1f", alphas[k]);
    run(name, &sc, 1, 12, 1.0 / 1.01, t.f, &last, NULL, NULL);
    /* m/m0' - 1 with m0' = m0 / 1.01: starts at 0.01, then (1 - alpha)^n 0.01 */
    double expect = 0.01 * pow(fabs(1 - alphas[k]), 12);
    vc_expect(fabs(fabs(last) - expect) <= 1e-6 + 1e-6 * expect,
              "alpha = %.1f: error after 12 steps %.4e, expected |1 - alpha|^12 * 1e-2 = %.4e", alphas[k], fabs(last),
              expect);
  }
  if (vc_table_close(&t) != 0) return 2;
  return vc_finish("mass");
}
