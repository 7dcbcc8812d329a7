/* Surface diffusion on a fixed sphere: the diffuse-domain concentration equation against the
 * sharp-interface solution.  On a sphere of radius R the Legendre mode is an eigenfunction of
 * the Laplace-Beltrami operator, -Lap_Gamma P_l(cos theta) = l (l + 1) / R^2 P_l, so
 *   c = c0 + a P_l(cos theta) g_n,
 * with g_n = (1 + lambda dt)^{-n}, lambda = l (l + 1) / R^2, after n backward-Euler steps of
 * the sharp problem (the time discretisation is the same as the solver's, so only the
 * diffuse-domain and space errors remain).  R = 0.6, c0 = 1, a = 0.1, l = 1 and 2, dt = 0.004,
 * 25 steps; frozen interface, no flow, alpha = 0; eps = 0.08, 0.04, 0.02 (0.01 in the full run)
 * with h_int = eps / 4.  Error: max over the phi = 1/2 contour of |c - c_exact| / a.
 * Diffusion floor d_floor = 1e-4 (asserted: second order in eps) and the paper's 0.1 (reported).
 * Table reports/verify/surface_diffusion.dat: d_floor l eps h_int err rate ndof_p2.
 *
 * --decay: the l = 1 decay rate on a sphere of the cell's size, R = 1.  The paper's scaled equation
 * is c_t + div_Gamma(c u) - Lap_Gamma c = 0 (D = 1), so without flow the sharp rate is
 * l (l + 1) / R^2 = 2.  The sphere sits on the axis of a closed tube of radius 4 and length 16 (a
 * tube of radius 1 cannot hold it); frozen interface, no flow, alpha = 0, c = 1 + 0.1 P_1(cos theta),
 * dt = 0.01 (quick: 0.02) to t = 0.5.  c_1(t_n) = int (c - 1) cos theta dA / int cos^2 theta dA on
 * the phi = 1/2 contour (2-point Gauss per segment); the least-squares slope -s of log c_1 over
 * t in [0.05, 0.5] is the per-step factor exp(-s dt), and backward Euler multiplies an eigenmode
 * by 1 / (1 + lambda dt), so the rate is lambda = (exp(s dt) - 1) / dt: the time step drops out
 * (dt 0.01 and 0.02 give the same rate to 1e-6 at eps 0.04) and only the diffuse-domain and space
 * errors remain.  eps = 0.04, 0.02, 0.01 with h_int = eps / 4 (quick: 0.08, 0.04).
 * Floors: the paper's 0.1, and 1e-6, which vanishes against the O(eps^2) diffuse-domain error: its
 * own leak (below) is 3e-6, 1.5e-6 of the rate, where the existing study's 1e-4 would leak 1.5e-4
 * of it, as much as the whole diffuse-domain error at eps = 0.01 (1.6e-4).
 * Leak model (docs/threshold_theory.md, verify/threshold.c): off the band the c equation has no
 * capacity and reads D0 Lap c = 0, so c continues harmonically from the band, c_1 r P_1 inside and
 * B (r^-2 + h_1 r) P_1 outside, h_1 the tube's image term (cyl_image; 0 in unbounded fluid).  The
 * band loses the normal flux D0 (1 + (2 - h_1) / (1 + h_1)) c_1 (R = 1): an extra decay rate of
 * the mode, k_leak = 3 D0 / R unbounded, 0.2927 for D0 = 0.1 in this tube (0.1 through the inside,
 * 0.1927 through the outside).  The mass (l = 0) extends as a constant and loses nothing.
 * Measured (full): floor 1e-6: rate 1.99464, 1.99868, 1.99967 (error order 2.0); floor 0.1: 2.2758,
 * 2.2860, 2.2899, a leak of 0.2812, 0.2873, 0.2903 whose deficit against the model falls at first
 * order (3.9%, 1.9%, 0.8%): the band's O(eps) thickness.
 * Asserted: the floor-1e-6 relative error falls at order 2 +- 0.3 on the finest pair and is below
 * 3e-4 at eps = 0.01 (quick: 4e-3 at eps = 0.04); the paper's floor's leak, rate(0.1) - rate(1e-6)
 * at the same eps, within 3% of the model at eps = 0.01 (quick: 6% at 0.04), its deficit falling
 * with order 1 (0.7 to 1.5).
 * Table reports/verify/surface_diffusion_decay.dat (quick: fast/surface_diffusion_decay.dat). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_legendre.h>

#include "contour.h"
#include "fe.h"
#include "locate.h"
#include "pf_util.h"
#include "scene.h"
#include "sim.h"
#include "step.h"
#include "vcommon.h"

static double run(int l, double eps, double floor_d, int *ndof)
{
  scene sc;
  scene_defaults(&sc);
  sc.domain.length = 3;
  sc.cell.shape = SCENE_SPHERE;
  sc.cell.radius = 0.6;
  sc.model.interface = SCENE_INTERFACE_FROZEN;
  sc.model.flow = SCENE_FLOW_OFF;
  sc.model.alpha = 0;
  sc.model.eps = eps;
  sc.model.diffusion_floor = floor_d;
  sc.init.concentration = SCENE_INIT_MODE;
  sc.init.mode = l;
  sc.init.amplitude = 0.1;
  sc.numerics.dt = 0.004;
  sc.numerics.h_int = eps / 4;
  int nsteps = 25;
  sim *S = NULL;
  vc_die_on(sim_create(&sc, &S), "sim_create");
  for (int k = 0; k < nsteps; k++) vc_die_on(step_advance(S), "step_advance");
  double lambda = l * (l + 1) / (0.6 * 0.6), g = pow(1 + lambda * sc.numerics.dt, -nsteps);
  contour *c = NULL;
  locator *L = NULL;
  vc_die_on(contour_create(S->F->m, S->F->f[FIELD_PHI], 0.5, &c), "contour");
  vc_die_on(locate_create(S->F->m, &L), "locate");
  double err = 0;
  for (int i = 0; i < c->n; i++) {
    double x[2] = {0.5 * (c->seg[4 * i] + c->seg[4 * i + 2]), 0.5 * (c->seg[4 * i + 1] + c->seg[4 * i + 3])}, v;
    locate_eval(L, FE_P2, S->F->f[FIELD_C], x, &v);
    double ct = x[0] / hypot(x[0], x[1]);
    err = fmax(err, fabs(v - (1 + 0.1 * gsl_sf_legendre_Pl(l, ct) * g)) / 0.1);
  }
  *ndof = fe_ndof(S->F->m, FE_P2);
  contour_destroy(&c);
  locate_destroy(&L);
  sim_destroy(&S);
  return err;
}

/* Image coefficient of the axial dipole z / r^3 in an insulated (Neumann) tube of radius b: the
 * regular harmonic correction that cancels its normal derivative on the wall is h_1 z + O(r^3 / b^5)
 * near the centre, h_1 = 2 C / (pi b^3), C = int_0^inf x^2 K_1(x) / I_1(x) dx (from
 * z / r^3 = (2/pi) int k K_0(k rho) sin(k z) dk and a correction A(k) I_0(k rho) sin(k z) per k).
 * Neumann ends 2 b from the sphere change it by about exp(-3.83 * 2) = 5e-4 of h_1 (the tube's
 * first non-constant mode, J_0'(3.83) = 0, decays as exp(-3.83 z / b)). */
static double image_integrand(double x, void *unused)
{
  (void)unused;
  if (x < 1e-8) return 2; /* K_1 ~ 1/x, I_1 ~ x/2 */
  if (x > 300) return 0;
  return x * x * gsl_sf_bessel_K1_scaled(x) / gsl_sf_bessel_I1_scaled(x) * exp(-2 * x);
}

static double cyl_image(double b)
{
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  gsl_function F = {image_integrand, NULL};
  double C = NAN, err;
  if (!w || gsl_integration_qagiu(&F, 0, 1e-13, 1e-12, 1000, w, &C, &err)) C = NAN;
  gsl_integration_workspace_free(w);
  return 2 * C / (PF_PI * b * b * b);
}

/* Extra l = 1 decay rate of a unit sphere through the floor D0: inward flux 1, outward (2 - h_1) / (1 + h_1). */
static double k_leak(double D0, double b)
{
  double h1 = cyl_image(b);
  return D0 * (1 + (2 - h1) / (1 + h1));
}

/* Mode-1 amplitude of c - c0 on the contour (sphere centred at the origin). */
static double mode1(const sim *S, const locator *L, const contour *ct)
{
  double s = 0, n = 0, gs[2] = {0.5 - 0.5 / sqrt(3.0), 0.5 + 0.5 / sqrt(3.0)};
  for (int k = 0; k < ct->n; k++) {
    const double *g = ct->seg + 4 * k;
    double len = hypot(g[2] - g[0], g[3] - g[1]);
    for (int j = 0; j < 2; j++) {
      double x[2] = {g[0] + gs[j] * (g[2] - g[0]), g[1] + gs[j] * (g[3] - g[1])}, v;
      vc_die_on(locate_eval(L, FE_P2, S->F->f[FIELD_C], x, &v), "locate_eval");
      double cth = x[0] / hypot(x[0], x[1]), dA = 0.5 * len * x[1];
      s += dA * (v - S->sc.init.c0) * cth, n += dA * cth * cth;
    }
  }
  return s / n;
}

typedef struct {
  double eps, floor, tube, dt, t0, t1;
  int steps;
  double s, rate, rms, secs; /* fitted log slope (-), backward-Euler rate, rms of the fit, run time */
  int ndof;
} decay_run;

/* The run and the log-linear least-squares fit over t0 <= t_n <= t1. */
static void decay_simulate(decay_run *R)
{
  double t0 = pf_time(), st = 0, sy = 0, stt = 0, sty = 0, tt[256], y[256];
  int N = 0;
  scene sc;
  scene_defaults(&sc);
  sc.domain.length = 4 * R->tube;
  sc.domain.radius = R->tube;
  sc.boundary.ends = SCENE_ENDS_CLOSED;
  sc.cell.shape = SCENE_SPHERE;
  sc.cell.radius = 1;
  sc.cell.center = 0;
  sc.model.interface = SCENE_INTERFACE_FROZEN;
  sc.model.flow = SCENE_FLOW_OFF;
  sc.model.alpha = 0;
  sc.model.eps = R->eps;
  sc.model.diffusion_floor = R->floor;
  sc.init.concentration = SCENE_INIT_MODE;
  sc.init.mode = 1;
  sc.init.amplitude = 0.1;
  sc.init.c0 = 1;
  sc.numerics.dt = R->dt;
  sc.numerics.h_int = R->eps / 4;
  /* phi is frozen, so the matrix is the same every step: keep its factorisation (FGMRES to 1e-12
   * from the last solution; at eps 0.08 and 0.04 the rates agree with a new factorisation per step
   * to the 6 printed decimals, at half the time) */
  sc.numerics.solver = SCENE_SOLVER_REUSE;
  sc.numerics.krylov_tol = 1e-12;
  sim *S = NULL;
  contour *ct = NULL;
  locator *L = NULL;
  vc_die_on(sim_create(&sc, &S), "sim_create");
  vc_die_on(contour_create(S->F->m, S->F->f[FIELD_PHI], 0.5, &ct), "contour"); /* frozen: one mesh */
  vc_die_on(locate_create(S->F->m, &L), "locate");
  for (int n = 1; n <= R->steps && N < 256; n++) {
    vc_die_on(step_advance(S), "step_advance");
    if (S->t < R->t0 - 1e-9 || S->t > R->t1 + 1e-9) continue;
    tt[N] = S->t, y[N] = log(fabs(mode1(S, L, ct)));
    st += tt[N], sy += y[N], stt += tt[N] * tt[N], sty += tt[N] * y[N], N++;
  }
  double k = (N * sty - st * sy) / (N * stt - st * st), b = (sy - k * st) / N, r = 0;
  for (int i = 0; i < N; i++) r += (y[i] - b - k * tt[i]) * (y[i] - b - k * tt[i]);
  R->s = -k;
  R->rate = (exp(R->s * R->dt) - 1) / R->dt;
  R->rms = sqrt(r / N);
  R->ndof = fe_ndof(S->F->m, FE_P2);
  contour_destroy(&ct);
  locate_destroy(&L);
  sim_destroy(&S);
  R->secs = pf_time() - t0;
}

/* The table and the assertions: per eps, both floors; quick: eps 0.08 and 0.04 with dt 0.02. */
static void decay_study(int quick, const char *out)
{
  double ef[] = {0.04, 0.02, 0.01}, eq[] = {0.08, 0.04}, floors[] = {1e-6, 0.1}, exact = 2, tube = 4;
  double dt = quick ? 0.02 : 0.01, bound = quick ? 4e-3 : 3e-4, ltol = quick ? 0.06 : 0.03;
  const double *es = quick ? eq : ef;
  int ne = quick ? 2 : 3;
  decay_run R[2][3];
  for (int k = 0; k < ne; k++)
    for (int f = 0; f < 2; f++) {
      R[f][k] = (decay_run){.eps = es[k], .floor = floors[f], .tube = tube, .dt = dt, .t0 = 0.05, .t1 = 0.5,
                            .steps = (int)lround(0.5 / dt)};
      decay_simulate(&R[f][k]);
      printf("floor=%g eps=%.3f ndof_p2=%7d: rate %.6f (exact %g, with the leak model %.6f), fit rms %.1e, %.1f s\n",
             floors[f], es[k], R[f][k].ndof, R[f][k].rate, exact, exact + k_leak(floors[f], tube), R[f][k].rms,
             R[f][k].secs);
      fflush(stdout);
    }
  vc_table t;
  if (vc_table_open(&t, out, "surface_diffusion_decay.dat") != 0) exit(2);
  fprintf(t.f, "# l = 1 decay rate of c = 1 + 0.1 P_1 on a frozen sphere R = 1 in a closed tube of radius %g, length "
          "%g, no flow, dt %g, fit t in [0.05, 0.5] (verify/surface_diffusion.c --decay)\n", tube, 4 * tube, dt);
  fprintf(t.f, "# rate: backward-Euler rate (exp(s dt) - 1)/dt of the fitted log slope -s; rate_exact = l(l+1)/R^2; "
          "rel_err = (rate - rate_exact)/rate_exact; order: of |rel_err| (floor 1e-6) or of the leak's deficit "
          "1 - leak/leak_model (floor 0.1) against the previous eps; leak = rate - (rate at the floor 1e-6 and the same "
          "eps); leak_model = D0 (1 + (2 - h_1)/(1 + h_1)), h_1 = %.6f the tube's image term (3 D0 unbounded)\n",
          cyl_image(tube));
  fprintf(t.f, "# d_floor eps h_int rate rate_exact rel_err order leak leak_model fit_rms ndof_p2 seconds\n");
  double lm = k_leak(floors[1], tube), dev[3], o = NAN;
  for (int f = 0; f < 2; f++) {
    for (int k = 0; k < ne; k++) {
      const decay_run *r = &R[f][k];
      double leak = f ? r->rate - R[0][k].rate : NAN;
      dev[k] = f ? 1 - leak / lm : fabs(r->rate - exact) / exact;
      o = k ? vc_rate(fabs(dev[k - 1]), fabs(dev[k]), es[k - 1], es[k]) : NAN;
      fprintf(t.f, "%g %.4f %.5f %.7f %g %.4e %.3f %.6f %.6f %.1e %d %.1f\n", r->floor, r->eps, r->eps / 4, r->rate,
              exact, (r->rate - exact) / exact, o, leak, k_leak(r->floor, tube), r->rms, r->ndof, r->secs);
    }
    fprintf(t.f, "\n\n");
    double e = es[ne - 1];
    if (f == 0) {
      vc_expect(fabs(o - 2) <= 0.3, "floor 1e-6: the rate's error falls with order %.2f in eps, expected 2 +- 0.3", o);
      vc_expect(dev[ne - 1] < bound, "floor 1e-6: rate %.6f at eps = %g, relative error %.2e, expected below %.0e",
                R[0][ne - 1].rate, e, dev[ne - 1], bound);
    } else {
      vc_expect(fabs(dev[ne - 1]) < ltol, "floor 0.1: leak %.6f at eps = %g against the model's %.6f: %.2f%%, expected "
                "within %.0f%%", R[1][ne - 1].rate - R[0][ne - 1].rate, e, lm, 100 * dev[ne - 1], 100 * ltol);
      vc_expect(o > 0.7 && o < 1.5, "floor 0.1: the leak's deficit 1 - leak/model falls with order %.2f in eps, "
                "expected 1 (0.7 to 1.5)", o);
    }
  }
  if (vc_table_close(&t) != 0) exit(2);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", "--decay", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--decay] [--out DIR]");
  if (o.flags & 2) {
    decay_study(o.flags & 1, o.out);
    return vc_finish("surface_diffusion --decay");
  }
  double eps[] = {0.08, 0.04, 0.02, 0.01};
  int ne = (o.flags & 1) ? 3 : 4;
  vc_table t;
  if (vc_table_open(&t, o.out, "surface_diffusion.dat") != 0) return 2;
  fprintf(t.f, "# diffuse-domain surface diffusion on a sphere R = 0.6 vs the sharp solution (verify/surface_diffusion.c)\n");
  fprintf(t.f, "# d_floor l eps h_int err_max_rel rate ndof_p2\n");
  /* the diffusion floor max(|grad phi|*, d_floor) lets c diffuse through the bulk too: with the
   * paper's 0.1 that leak is an O(d_floor) modelling error that does not vanish with eps, so the
   * convergence in eps is shown (and asserted) with a small floor, and the paper's reported */
  double floors[] = {1e-4, 0.1};
  int nf = (o.flags & 1) ? 1 : 2, nl = (o.flags & 1) ? 1 : 2;
  for (int f = 0; f < nf; f++)
    for (int l = 1; l <= nl; l++) {
      double e[4];
      for (int k = 0; k < ne; k++) {
        int nd;
        e[k] = run(l, eps[k], floors[f], &nd);
        double r = k ? vc_rate(e[k - 1], e[k], eps[k - 1], eps[k]) : NAN;
        fprintf(t.f, "%g %d %.4f %.5f %.4e %.3f %d\n", floors[f], l, eps[k], eps[k] / 4, e[k], r, nd);
        printf("floor=%g l=%d eps=%.3f ndof_p2=%7d  max|c - c_sharp|/a = %.3e (%.2f)\n", floors[f], l, eps[k], nd, e[k], r);
        fflush(stdout);
      }
      fprintf(t.f, "\n\n");
      if (f > 0) continue;
      double r = vc_rate(e[ne - 2], e[ne - 1], eps[ne - 2], eps[ne - 1]);
      vc_expect(fabs(r - 2) <= 0.3, "l = %d: diffuse-domain error falls with order %.2f in eps, expected 2 +- 0.3", l, r);
      vc_expect(e[ne - 1] < 2e-3, "l = %d: error %.3e at eps = %g, expected < 0.2%% of the amplitude", l, e[ne - 1],
                eps[ne - 1]);
    }
  if (vc_table_close(&t) != 0) return 2;
  return vc_finish("surface_diffusion");
}
