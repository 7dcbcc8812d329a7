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
 * Table reports/verify/surface_diffusion.dat: d_floor l eps h_int err rate ndof_p2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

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

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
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
