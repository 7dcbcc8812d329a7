/* Polarisation threshold: growth or decay rate of a small mode-1 concentration perturbation on a
 * frozen sphere against Pe, compared with the linear stability of the sharp model
 * (derivation: docs/threshold_theory.md; flow: docs/marangoni_exact.md).
 *
 * Sphere r < a (a = 0.5), interface frozen, c = 1 + b P_1(cos theta), b = 1e-3, sigma'(1) = 1.
 * Mode l of c drives the surface flow u_r = Q_l P_l, u_theta = W_l dP_l/dtheta with
 * (Q_l, W_l) = Pe delta c_l (q_l, w_l) from the 2x2 stress balance (mode_qw, as in marangoni.c).
 * On a frozen interface the diffuse equation d_t(|grad phi| c) + div(|grad phi| c v) = ... moves
 * surface mass along each ray but never across rays by the normal velocity (int d_r(r^2 f) dr = 0),
 * so its sharp limit is d_t c + div_Gamma(c u_t) - Lap_Gamma c = 0 (model A, no c H u_n term):
 *   lambda_l = -L/a^2 + Pe L w_l / a,              L = l (l + 1);
 *   l = 1: lambda_1 = -2/a^2 + 2 Pe / (3 (5a + 2)),  Pe_c(1) = 3 (5a + 2) / a^2 = 54 (a = 0.5).
 * A drop free to move (model B, div_Gamma(c u) with the normal part) has
 *   lambda_l = -L/a^2 + Pe (L w_l - 2 q_l) / a,  Pe_c(1) = (5a + 2) / a^2 = 18.
 * The scheme (implicit Euler for c, flow from c^{n-1}) has the per-step factor
 * (1 + dt m) / (1 + dt k), k = L/a^2, m = Pe L w_l / a: the comparison uses
 * lambda_dt = ln((1 + dt m) / (1 + dt k)) / dt (within 2% of lambda for dt k = 0.04).
 * Runs: step_advance with the box z in [-2, 2], rho in [0, 2] (closed: no-slip on all sides; open ends
 * let the held drop pump fluid through the box; the mode-1 far field is a dipole ~ r^-3), extension
 * on (the paper's model), alpha = 0, dt = 0.005.  Measured: c_1(t) = int (c - 1) cos theta dA /
 * int cos^2 theta dA on the phi = 1/2 contour (2-point Gauss per segment), its log-linear
 * least-squares rate from step 2 on, and W_eff = int u_theta (-sin theta) dA / int sin^2 theta dA
 * per unit c_1 after the last step, the diffuse solver's own mode-1 surface velocity (it settles
 * within 3 to 5 steps, while the off-band c relaxes), giving lambda_eff (model A with
 * w_1 -> W_eff / Pe).
 * Full run (make verify-full):
 *   block 1: W_eff / W at Pe = Pe_c^A for eps = 0.08, 0.04, 0.02 (h_int = eps/4, 6 steps).  The
 *     diffuse surface velocity falls short of the sharp one by a deficit 1 - W_eff/W of O(eps)
 *     (surface viscosity spread over the band resists the kink of u_theta across it); asserted:
 *     the deficit's order in eps on the finest pair within [0.8, 1.6] and W_eff/W > 0.7 at eps = 0.02.
 *   block 2: eps = 0.02, h_int = 0.005, 24 steps, Pe = 0, 0.8 and 1.2 times the diffuse threshold
 *     Pe_c(eps) = Pe_c^A / (W_eff/W); asserted: the rate changes sign across it.
 * Quick run (make verify): block 1 and block 2 at eps = 0.04 (h_int = 0.01), 16 steps.
 * W_eff is measured from the extension v, which carries c (u on the contour is reported too).
 * The diffusion floor of the c and v equations is 1e-4 here, so that only the Marangoni
 * transport is tested; block 3 (full) runs Pe = 0 with the paper's 0.1 against k + k_leak.
 * Asserted in both: the theory's closed forms; the Pe = 0 rate within 3% of -2/a^2 (time-discrete);
 * |lambda - lambda_eff| < 0.1 (k + m) (the transport is model A's; model B would be off by 2 m).
 * Tables reports/verify/threshold.dat (full), threshold_quick.dat (quick).
 * --free: the same drop free to move (Cahn-Hilliard interface, the paper's full scheme, h_int =
 *   eps/2, 40 steps of 0.005) at Pe = 0, Pe_c^B and 2 Pe_c^B, to compare with model B, the drop that
 *   swims (Pe_c^B = 18 at a = 0.5).  The measured rate is inverted through the time-discrete factor
 *   to the Marangoni rate m, and m / (Pe g_B) is asserted in [0.6, 1.05] (model A would give 1/3),
 *   the swimming speed u_cell / (Pe c_1 q_1) in [0.8, 1.1], and in the full run (eps = 0.04 and
 *   0.02) the order of the deficit 1 - m / m_B in [0.6, 1.6].  Tables threshold_free.dat (full),
 *   threshold_free_quick.dat (quick, eps = 0.04). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contour.h"
#include "fe.h"
#include "locate.h"
#include "pf_util.h"
#include "scene.h"
#include "sim.h"
#include "step.h"
#include "vcommon.h"

/* Surface values (Q, W) of mode l for the force amplitude S = Pe s_l (docs/marangoni_exact.md). */
static void mode_qw(int l, double a, double nu, double S, double *Q, double *W)
{
  double L = l * (l + 1.0), k = 2 * l + 1.0, g = 1 / a;
  double m11 = -k * (2 * L + 3) / L - 4 * g, m12 = 3 * k + 2 * L * g;
  double m21 = 3 * k / L + 2 * g, m22 = -2 * k - (L + nu * (L - 2)) * g;
  double det = m11 * m22 - m12 * m21;
  *Q = (2 * S * m22 + S * m12) / det;
  *W = (-S * m11 - 2 * S * m21) / det;
}

/* Growth rate per unit Pe of mode l: model A (frozen sphere, tangential transport) or B (with the
 * c div_Gamma(u_n n) = c (2/a) u_n term). */
static double growth_per_pe(int l, double a, double nu, int model_b)
{
  double q, w, L = l * (l + 1.0);
  mode_qw(l, a, nu, 1, &q, &w);
  return (L * w - (model_b ? 2 * q : 0)) / a;
}

static double pe_crit(int l, double a, double nu, int model_b)
{
  return l * (l + 1.0) / (a * a) / growth_per_pe(l, a, nu, model_b);
}

/* Rate of the time-discrete linear scheme: k diffusion (implicit), m Marangoni (explicit). */
static double rate_dt(double k, double m, double dt) { return log((1 + dt * m) / (1 + dt * k)) / dt; }

static void check_theory(double a, double nu)
{
  double q1, w1, q2, w2, D = 175 * a * a + 100 * a * nu + 110 * a + 32 * nu;
  mode_qw(1, a, nu, 1, &q1, &w1);
  mode_qw(2, a, nu, 1, &q2, &w2);
  vc_expect(fabs(q1 + 2 * a / (3 * (5 * a + 2))) < 1e-14 && fabs(w1 + q1 / 2) < 1e-14,
            "mode 1: Q = %.15g, W = %.15g, expected Q = -2a/(3(5a+2)), W = -Q/2", q1, w1);
  vc_expect(fabs(q2 + 2 * a * (5 * a + 8 * nu) / D) < 1e-14 && fabs(w2 - 15 * a * a / D) < 1e-14,
            "mode 2: Q = %.15g, W = %.15g differ from the closed forms", q2, w2);
  vc_expect(fabs(pe_crit(1, a, nu, 0) - 3 * (5 * a + 2) / (a * a)) < 1e-10 &&
                fabs(pe_crit(1, a, nu, 1) - (5 * a + 2) / (a * a)) < 1e-10 &&
                fabs(pe_crit(2, a, nu, 0) - D / (15 * a * a * a)) < 1e-10 &&
                fabs(pe_crit(2, a, nu, 1) - 6 * D / (a * a * (110 * a + 32 * nu))) < 1e-10,
            "Pe_c closed forms disagree with mode_qw");
  printf("theory a = %g nu = %g: model A (frozen) Pe_c(1) = %.4f Pe_c(2) = %.4f; model B (moving) Pe_c(1) = %.4f "
         "Pe_c(2) = %.4f\n", a, nu, pe_crit(1, a, nu, 0), pe_crit(2, a, nu, 0), pe_crit(1, a, nu, 1),
         pe_crit(2, a, nu, 1));
}

/* Mode-1 amplitudes on the phi = 1/2 contour, in one pass: c_1 of c - 1, and W of
 * u_theta = W dP_1/dtheta for u (wu) and for its extension v (wv). */
static int surface_modes(const sim *S, const locator *Lc, const contour *ct, double z0, double *c1, double *wu,
                         double *wv)
{
  static const int fld[5] = {FIELD_C, FIELD_UZ, FIELD_UR, FIELD_VZ, FIELD_VR};
  double s[5] = {0, 0, 0, 0, 0}, gs[2] = {0.5 - 0.5 / sqrt(3.0), 0.5 + 0.5 / sqrt(3.0)};
  for (int k = 0; k < ct->n; k++) {
    const double *g = ct->seg + 4 * k;
    double len = hypot(g[2] - g[0], g[3] - g[1]);
    for (int j = 0; j < 2; j++) {
      double x[2] = {g[0] + gs[j] * (g[2] - g[0]), g[1] + gs[j] * (g[3] - g[1])}, v[5];
      for (int q = 0; q < 5; q++)
        if (locate_eval(Lc, FE_P2, S->F->f[fld[q]], x, &v[q])) return -1;
      double r = hypot(x[0] - z0, x[1]), cth = (x[0] - z0) / r, sth = x[1] / r, dA = 0.5 * len * x[1];
      s[0] += dA * (v[0] - S->sc.init.c0) * cth, s[1] += dA * cth * cth;
      s[2] += dA * (-v[1] * sth + v[2] * cth) * (-sth), s[3] += dA * sth * sth;
      s[4] += dA * (-v[3] * sth + v[4] * cth) * (-sth);
    }
  }
  *c1 = s[0] / s[1];
  *wu = s[2] / s[3];
  *wv = s[4] / s[3];
  return 0;
}

typedef struct {
  double Pe, eps, h, dt, floor;
  int steps;
  int free;   /* 1: the drop moves (Cahn-Hilliard, model B); 0: phi frozen (model A) */
  double rate, resid, secs;
  double uc;  /* free: u_cell per unit c_1 after the last step (u^n is driven by c^{n-1}) */
  int ndof;
  double wt[64], vt[64]; /* per unit c_1 after each step: W of u and of its extension v */
} run;

/* Least-squares slope of log c_1 against t over samples n0..n, and the rms residual. */
static double fit_rate(const double *t, const double *c1, int n0, int n, double *resid)
{
  double st = 0, sy = 0, stt = 0, sty = 0, N = n - n0 + 1;
  for (int i = n0; i <= n; i++) {
    double y = log(fabs(c1[i]));
    st += t[i], sy += y, stt += t[i] * t[i], sty += t[i] * y;
  }
  double k = (N * sty - st * sy) / (N * stt - st * st), b = (sy - k * st) / N, r = 0;
  for (int i = n0; i <= n; i++) {
    double e = log(fabs(c1[i])) - (b + k * t[i]);
    r += e * e;
  }
  *resid = sqrt(r / N);
  return k;
}

/* Mode-1 amplitudes of the current state about the cell centre (the mid-point of the cell's ends on
 * the axis; 0 for the frozen sphere).  The locator and the contour are built anew, since the free
 * drop's mesh adapts. */
static void sample(const sim *S, double *c1, double *wu, double *wv)
{
  locator *Lc = NULL;
  contour *ct = NULL;
  sim_obs o;
  vc_die_on(sim_observe(S, &o), "sim_observe");
  double z0 = S->sc.model.interface == SCENE_INTERFACE_FROZEN ? 0 : 0.5 * (o.z_left + o.z_right);
  vc_die_on(locate_create(S->F->m, &Lc), "locate_create");
  vc_die_on(contour_create(S->F->m, S->F->f[FIELD_PHI], 0.5, &ct), "contour_create");
  vc_die_on(surface_modes(S, Lc, ct, z0, c1, wu, wv), "surface_modes");
  contour_destroy(&ct);
  locate_destroy(&Lc);
}

/* Least-squares line rate = icpt + slope Pe through runs R[0..n-1]. */
static void pe_line(const run *R, int n, double *slope, double *icpt)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) sx += R[i].Pe, sy += R[i].rate, sxx += R[i].Pe * R[i].Pe, sxy += R[i].Pe * R[i].rate;
  *slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  *icpt = (sy - *slope * sx) / n;
}

static void simulate(double a, double nu, double b, run *R)
{
  double t0 = pf_time(), tt[64], c1[64], wu, wv;
  scene sc;
  scene_defaults(&sc);
  sc.domain.length = 4;
  sc.domain.radius = 2;
  sc.boundary.ends = SCENE_ENDS_CLOSED; /* open ends would let the held drop pump fluid through the box */
  sc.cell.shape = SCENE_SPHERE;
  sc.cell.radius = a;
  sc.cell.center = 0;
  sc.model.interface = R->free ? SCENE_INTERFACE_CH : SCENE_INTERFACE_FROZEN;
  sc.model.flow = SCENE_FLOW_STOKES;
  sc.model.surface = SCENE_SURFACE_ACTIVE;
  sc.model.extension = SCENE_ON;
  sc.model.Pe = R->Pe;
  sc.model.nu = nu;
  sc.model.eps = R->eps;
  sc.model.alpha = 0;
  sc.init.concentration = SCENE_INIT_MODE;
  sc.init.mode = 1;
  sc.init.amplitude = b;
  sc.init.c0 = 1;
  sc.numerics.h_int = R->h;
  sc.numerics.dt = R->dt;
  sc.model.diffusion_floor = R->floor;
  sim *S = NULL;
  vc_die_on(sim_create(&sc, &S), "sim_create");
  sample(S, &c1[0], &wu, &wv);
  tt[0] = 0;
  for (int n = 1; n <= R->steps; n++) {
    vc_die_on(step_advance(S), "step_advance");
    sample(S, &c1[n], &wu, &wv);
    R->wt[n] = wu / c1[n - 1]; /* u^n and v^n are driven by c^{n-1} */
    R->vt[n] = wv / c1[n - 1];
    tt[n] = S->t;
  }
  R->rate = fit_rate(tt, c1, R->free ? R->steps / 4 : 2, R->steps, &R->resid);
  sim_obs o;
  sim_observe(S, &o);
  R->ndof = o.ndof;
  R->uc = o.u_cell / c1[R->steps - 1];
  sim_destroy(&S);
  R->secs = pf_time() - t0;
}

/* Extra decay of mode l through the diffusion floor D0 = diffusion_floor: off the band the c
 * equation reduces to D0 Lap c = 0, so c continues harmonically (r^l P_l inside, r^-(l+1) P_l
 * outside) and the band loses D0 (2l + 1)/a c_l per unit area: k -> k + D0 (2l + 1)/a (for a
 * band thin against a; docs/threshold_theory.md). */
static double k_leak(int l, double a, double floor) { return floor * (2 * l + 1) / a; }

/* Rate runs at one eps for Pe = ratio[i] * Pref: the table rows and the assertions. */
static void rate_runs(vc_table *t, double a, double nu, double b, double eps, double h, double dt, int steps,
                      double floor, const double *ratio, int nr, double Pref, run *R)
{
  double k = 2 / (a * a), kl = k + k_leak(1, a, floor), g = growth_per_pe(1, a, nu, 0), gB = growth_per_pe(1, a, nu, 1);
  for (int i = 0; i < nr; i++) {
    R[i] = (run){.Pe = ratio[i] * Pref, .eps = eps, .h = h, .dt = dt, .steps = steps, .floor = floor};
    simulate(a, nu, b, &R[i]);
    double m = R[i].Pe * g, lA = -k + m, lAd = rate_dt(k, m, dt), lB = -k + R[i].Pe * gB;
    /* the transport velocity is the extension v; per unit c_1 after the last step (the off-band c
     * relaxes over the first steps) */
    double wv = R[i].vt[steps], wu = R[i].wt[steps], meff = 2 * wv / a, Wex = R[i].Pe * g * a / 2;
    double leff = rate_dt(kl, meff, dt), wr = R[i].Pe > 0 ? wv / Wex : NAN, wru = R[i].Pe > 0 ? wu / Wex : NAN;
    fprintf(t->f, "%.4f %.3f %.3f %.4f %.4f %d %.0e %.5f %.5f %.5f %.5f %.5f %.5f %.5f %.2e %d %.1f\n", R[i].Pe,
            R[i].Pe / pe_crit(1, a, nu, 0), eps, h, dt, steps, floor, R[i].rate, lA, lAd, leff, lB, wr, wru,
            R[i].resid, R[i].ndof, R[i].secs);
    fflush(t->f);
    printf("eps %.3f floor %.0e Pe %7.3f (%.3f Pe_c^A): lambda %+.4f, model A %+.4f (dt: %+.4f), with W_eff and the "
           "leak %+.4f, model B %+.4f; W_v/W %.4f, W_u/W %.4f; fit rms %.1e; %d dofs, %.1f s\n", eps, floor, R[i].Pe,
           R[i].Pe / pe_crit(1, a, nu, 0), R[i].rate, lA, lAd, leff, lB, wr, wru, R[i].resid, R[i].ndof, R[i].secs);
    fflush(stdout);
    if (ratio[i] == 0)
      vc_expect(fabs(R[i].rate - leff) < 0.03 * kl, "Pe = 0, floor %g: rate %.4f, expected %.4f (surface diffusion "
                "and the floor leak) within 3%%", floor, R[i].rate, leff);
    vc_expect(fabs(R[i].rate - leff) < 0.1 * (kl + meff), "Pe = %.2f: rate %.4f against %.4f from the diffuse "
              "W_eff: transport differs from model A by more than 10%% of k + m", R[i].Pe, R[i].rate, leff);
  }
}

/* The free drop (model B): phi evolves by Cahn-Hilliard and the drop swims, so the normal velocity
 * carries |grad phi| and the transport gains the c (2/a) u_n term.  Runs at Pe = 0, 1 and 2 times the
 * sharp Pe_c^B for each eps (h_int = eps/2), 40 steps of 0.005, rate fitted from step 10 on (the
 * off-band c and the band profile settle first). */
static void free_study(int quick, const char *out, double a, double nu, double b, double dt, double floor)
{
  double gB = growth_per_pe(1, a, nu, 1), gA = growth_per_pe(1, a, nu, 0), PcB = pe_crit(1, a, nu, 1), q1, w1;
  double k = 2 / (a * a), kl = k + k_leak(1, a, floor);
  mode_qw(1, a, nu, 1, &q1, &w1);
  vc_table t;
  if (vc_table_open(&t, out, quick ? "threshold_free_quick.dat" : "threshold_free.dat") != 0) exit(2);
  fprintf(t.f, "# Polarisation threshold of a free drop: rate of c = 1 + %g P_1 on a sphere a = %g that evolves by "
               "Cahn-Hilliard and swims, nu = %g, box z in [-2, 2], rho in [0, 2] (closed, no-slip), extension on, "
               "alpha = 0, diffusion floor %g (verify/threshold.c --free, docs/threshold_theory.md)\n", b, a, nu, floor);
  fprintf(t.f, "# theory model B (moving drop): lambda = -2/a^2 + Pe %.6f, Pe_c^B = %.4f, translation U = Pe c_1 q_1, "
               "q_1 = %.6f; model A (frozen) would have slope %.6f\n", gB, PcB, q1, gA);
  fprintf(t.f, "# Pe Pe/Pe_c^B eps h_int dt steps lambda lambda_B_dt lambda_A_dt m_ratio U_ratio deficit_order "
               "fit_rms ndof seconds (lambda: fitted rate of c_1 about the cell centre, steps 10..40; m_ratio: the "
               "Marangoni rate m from (1 + dt m) = (1 + dt k) exp(lambda dt), over model B's Pe g_B; deficit_order: "
               "of 1 - m_ratio against the previous eps; U_ratio = u_cell / (Pe c_1 q_1) after the last step)\n");
  double esf[] = {0.04, 0.02}, esq[] = {0.04}, ratio[] = {0, 1, 2}, def[2][3];
  const double *es = quick ? esq : esf;
  int ne = quick ? 1 : 2, steps = 40;
  for (int e = 0; e < ne; e++) {
    run R[3];
    for (int i = 0; i < 3; i++) {
      R[i] = (run){.Pe = ratio[i] * PcB, .eps = es[e], .h = es[e] / 2, .dt = dt, .steps = steps, .floor = floor,
                   .free = 1};
      simulate(a, nu, b, &R[i]);
      double lB = rate_dt(kl, R[i].Pe * gB, dt), lA = rate_dt(kl, R[i].Pe * gA, dt);
      double ur = R[i].Pe > 0 ? R[i].uc / (R[i].Pe * q1) : NAN;
      /* the Marangoni rate m of the time-discrete scheme, inverted from the measured lambda:
       * (1 + dt m) = (1 + dt k) exp(lambda dt); model B has m = Pe gB */
      double meff = ((1 + dt * kl) * exp(R[i].rate * dt) - 1) / dt, mr = R[i].Pe > 0 ? meff / (R[i].Pe * gB) : NAN;
      def[e][i] = 1 - mr;
      double ord = e > 0 && i > 0 ? log(def[e - 1][i] / def[e][i]) / log(es[e - 1] / es[e]) : NAN;
      fprintf(t.f, "%.4f %.2f %.3f %.4f %.4f %d %.5f %.5f %.5f %.4f %.4f %.3f %.2e %d %.1f\n", R[i].Pe, ratio[i], es[e],
              R[i].h, dt, steps, R[i].rate, lB, lA, mr, ur, ord, R[i].resid, R[i].ndof, R[i].secs);
      fflush(t.f);
      printf("free drop eps %.3f Pe %7.3f (%.0f Pe_c^B): lambda %+.4f, model B %+.4f, model A %+.4f; m / m_B %.4f "
             "(deficit order %.3f); u_cell / U_B %.4f; fit rms %.1e; %d dofs, %.1f s\n", es[e], R[i].Pe, ratio[i],
             R[i].rate, lB, lA, mr, ord, ur, R[i].resid, R[i].ndof, R[i].secs);
      fflush(stdout);
      if (ratio[i] == 0) {
        vc_expect(fabs(R[i].rate - rate_dt(kl, 0, dt)) < 0.03 * kl, "free drop, Pe = 0: rate %.4f, expected %.4f "
                  "within 3%%", R[i].rate, rate_dt(kl, 0, dt));
        continue;
      }
      /* model A's m is a third of model B's: a transport that missed the normal part would fail */
      vc_expect(mr > 0.6 && mr < 1.05, "free drop eps %.2f Pe %.1f: m / m_B = %.4f (model A: %.3f), expected 0.6 to "
                "1.05", es[e], R[i].Pe, mr, gA / gB);
      vc_expect(ur > 0.8 && ur < 1.1, "free drop, Pe = %.2f: u_cell / (Pe c_1 q_1) = %.4f, expected 0.8 to 1.1",
                R[i].Pe, ur);
      if (e > 0)
        vc_expect(ord > 0.6 && ord < 1.6, "free drop Pe %.1f: deficit order %.3f between eps %.2f and %.2f, expected "
                  "1 (0.6 to 1.6)", R[i].Pe, ord, es[e - 1], es[e]);
    }
    double slope, icpt;
    pe_line(R, 3, &slope, &icpt);
    double Pfit = -icpt / slope;
    fprintf(t.f, "# eps %.3f: fitted lambda = %.5f + %.6f Pe, Pe_c = %.4f (sharp model B %.4f)\n\n\n", es[e], icpt,
            slope, Pfit, PcB);
    fflush(t.f);
    printf("free drop eps %.3f: fitted lambda = %.4f + %.6f Pe: Pe_c = %.3f (sharp model B %.3f)\n", es[e], icpt,
           slope, Pfit, PcB);
    vc_expect(R[0].rate < 0 && R[2].rate > 0, "free drop eps %.2f: rates %.4f (Pe 0) and %.4f (2 Pe_c^B): no sign "
              "change", es[e], R[0].rate, R[2].rate);
  }
  if (vc_table_close(&t) != 0) exit(2);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", "--free", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--free] [--out DIR]");
  int quick = o.flags & 1;
  /* floor: the c and v equations' diffusion floor; 1e-4 isolates the Marangoni transport (the
   * paper's 0.1 adds the leak k_leak, shown by one run of the full study) */
  double a = 0.5, nu = 1, b = 1e-3, t0 = pf_time(), dt = 0.005, floor = 1e-4;
  check_theory(a, nu);
  if (o.flags & 2) {
    free_study(quick, o.out, a, nu, b, dt, floor);
    printf("total %.0f s\n", pf_time() - t0);
    return vc_finish("threshold --free");
  }
  double g = growth_per_pe(1, a, nu, 0), gB = growth_per_pe(1, a, nu, 1), Pc = pe_crit(1, a, nu, 0);
  vc_table t;
  if (vc_table_open(&t, o.out, quick ? "threshold_quick.dat" : "threshold.dat") != 0) return 2;
  fprintf(t.f, "# Polarisation threshold: rate of c = 1 + %g P_1 on a frozen sphere a = %g, nu = %g, box z in [-2, 2], "
               "rho in [0, 2] (closed, no-slip), extension on, alpha = 0 (verify/threshold.c, "
               "docs/threshold_theory.md)\n", b, a, nu);
  fprintf(t.f, "# theory (model A, frozen sphere): lambda = -2/a^2 + Pe %.6f, Pe_c = %.4f; model B (moving drop): "
               "lambda = -2/a^2 + Pe %.6f, Pe_c = %.4f; lambda_dt = ln((1 + dt m)/(1 + dt k))/dt, k = 2/a^2, m = Pe g; "
               "the diffusion floor D0 adds k_leak = 3 D0 / a to k\n", g, Pc, gB, pe_crit(1, a, nu, 1));
  /* Block 1: the diffuse mode-1 surface velocity W_eff / W against eps (h_int = eps/4, Pe = Pe_c^A,
   * 6 steps: W_eff per unit c_1 is steady after 3 to 5 steps); its deficit 1 - W_eff/W is O(eps).
   * Quick: eps = 0.04 only. */
  double esf[] = {0.08, 0.04, 0.02}, esq[] = {0.04}, def[3];
  const double *es = quick ? esq : esf;
  int ne = quick ? 1 : 3;
  double eps_r = es[ne - 1];
  fprintf(t.f, "# block 1: eps h_int W_v_ratio deficit order W_u_ratio ndof seconds (W_v: the extension v, which "
               "carries c; W_u: u on the contour; after 6 steps; deficit = 1 - W_v_ratio; order = log2 of the "
               "deficit ratio)\n");
  for (int i = 0; i < ne; i++) {
    run r = {.Pe = Pc, .eps = es[i], .h = es[i] / 4, .dt = dt, .steps = 6, .floor = floor};
    simulate(a, nu, b, &r);
    double W = Pc * g * a / 2, wr = r.vt[6] / W;
    def[i] = 1 - wr;
    double ord = i > 0 ? log(def[i - 1] / def[i]) / log(es[i - 1] / es[i]) : NAN;
    fprintf(t.f, "%.3f %.4f %.5f %.5f %.3f %.5f %d %.1f\n", es[i], es[i] / 4, wr, def[i], ord, r.wt[6] / W, r.ndof,
            r.secs);
    fflush(t.f);
    printf("eps %.3f: W_v/W %.4f (steps 1..6: %.4f %.4f %.4f %.4f %.4f %.4f), W_u/W %.4f, deficit order %.3f; "
           "%d dofs, %.1f s\n", es[i], wr, r.vt[1] / W, r.vt[2] / W, r.vt[3] / W, r.vt[4] / W, r.vt[5] / W, wr,
           r.wt[6] / W, ord, r.ndof, r.secs);
    fflush(stdout);
    if (i > 0 && i == ne - 1) /* the finest pair: eps = 0.08 (eps/a = 0.16) is not yet asymptotic */
      vc_expect(ord > 0.8 && ord < 1.6, "W_eff deficit order %.3f between eps %.2f and %.2f, expected 1 (0.8 to 1.6)",
                ord, es[i - 1], es[i]);
  }
  if (!quick) vc_expect(def[2] < 0.3, "eps = 0.02: W_eff / W = %.3f, expected above 0.7", 1 - def[2]);
  /* the diffuse model's own threshold at the finest eps */
  double Pref = Pc * (1 + k_leak(1, a, floor) / (2 / (a * a))) / (1 - def[ne - 1]);
  fprintf(t.f, "\n\n# block 2: eps = %.3f, Pe relative to the diffuse threshold Pe_c(eps) = Pe_c^A (1 + k_leak/k) / "
               "W_ratio = %.4f\n", eps_r, Pref);
  fprintf(t.f, "# lambda: fitted rate of c_1 on the phi = 1/2 contour (steps 2..N); fit_rms: rms of the log fit; "
               "W_v_ratio, W_u_ratio = W_eff / W_exact of v and of u per unit c_1 after the last step; lambda_eff: "
               "model A with W_v and the floor leak (time-discrete)\n");
  fprintf(t.f, "# Pe Pe/Pe_c eps h_int dt steps floor lambda lambda_A lambda_A_dt lambda_eff lambda_B W_v_ratio "
               "W_u_ratio fit_rms ndof seconds\n");
  double ratio[] = {0, 0.8, 1.2};
  int nr = 3, steps = quick ? 16 : 24;
  run R[8];
  rate_runs(&t, a, nu, b, eps_r, eps_r / 4, dt, steps, floor, ratio, nr, Pref, R);
  /* across the diffuse threshold the rate changes sign */
  vc_expect(R[1].rate < 0 && R[2].rate > 0, "eps = %.2f: rates %.4f at 0.8 Pe_c(eps) and %.4f at 1.2 Pe_c(eps): "
              "no sign change at the diffuse threshold %.2f", eps_r, R[1].rate, R[2].rate, Pref);
  /* Pe_c from the least-squares line lambda(Pe) through the runs */
  double slope, icpt;
  pe_line(R, nr, &slope, &icpt);
  double Pfit = -icpt / slope;
  /* lambda_dt vanishes where m = k too: the time step does not move Pe_c */
  fprintf(t.f, "\n\n# fitted line lambda = %.5f + %.6f Pe: Pe_c = %.4f (diffuse Pe_c(eps) %.4f, sharp %.4f)\n", icpt,
          slope, Pfit, Pref, Pc);
  printf("fitted lambda = %.4f + %.6f Pe: Pe_c = %.3f (diffuse %.3f, sharp %.3f)\n", icpt, slope, Pfit, Pref, Pc);
  if (!quick) {
    /* block 3: the paper's floor 0.1 at Pe = 0: the leak k_leak = 3 D0 / a = 0.6 (7.5% of k) */
    fprintf(t.f, "\n\n# block 3: the paper's diffusion floor, Pe = 0 (same columns as block 2)\n");
    double r0 = 0;
    run Rp[1];
    rate_runs(&t, a, nu, b, eps_r, eps_r / 4, dt, steps, 0.1, &r0, 1, Pref, Rp);
  }
  if (vc_table_close(&t) != 0) return 2;
  printf("total %.0f s\n", pf_time() - t0);
  return vc_finish("threshold");
}
