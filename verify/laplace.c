/* Laplace's law for a static droplet: a sphere of radius R = 0.5 with uniform tension
 * (sigma = 1, surface = passive) in a closed box z in [-1.5, 1.5], rho in [0, 1.5], frozen
 * interface, one Stokes solve with the capillary force Pe 3 sqrt 2 mu grad phi.  In these
 * units the pressure jump is  dp = Pe sigma H = 2 Pe / R  (H the total curvature); the
 * diffuse interface approaches it as eps -> 0 with h_int refined with eps.  The flow should
 * vanish; what remains are the spurious currents of the discrete force balance.
 * dp_numeric = p at the centre - p at the box corner (z0, R_box).
 * Table reports/verify/laplace.dat: eps h_int dp_numeric dp_exact rel_err max_spurious_u. */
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

typedef struct { double eps, h, dp, err, umax; int ndof; } row;

static void solve(double eps, double h_int, double Pe, row *r)
{
  scene sc;
  scene_defaults(&sc);
  sc.domain.length = 3;
  sc.domain.radius = 1.5;
  sc.cell.shape = SCENE_SPHERE;
  sc.cell.radius = 0.5;
  sc.model.interface = SCENE_INTERFACE_FROZEN;
  sc.model.surface = SCENE_SURFACE_PASSIVE;
  sc.model.extension = SCENE_OFF;
  sc.model.Pe = Pe;
  sc.model.eps = eps;
  sc.boundary.ends = SCENE_ENDS_CLOSED;
  sc.numerics.h_int = h_int;
  sc.numerics.t_end = sc.numerics.dt;
  sim *S = NULL;
  vc_die_on(sim_create(&sc, &S), "sim_create");
  vc_die_on(step_advance(S), "step_advance");
  const mesh *m = S->F->m;
  int ic = -1, io = -1;
  for (int v = 0; v < m->nv; v++) {
    const double *x = m->x + 2 * v;
    if (fabs(x[0]) < 1e-12 && x[1] < 1e-12) ic = v;
    if (fabs(x[0] + 1.5) < 1e-12 && fabs(x[1] - 1.5) < 1e-12) io = v;
  }
  if (ic < 0 || io < 0) { fprintf(stderr, "laplace: no vertex at the centre or the corner\n"); exit(2); }
  int n2 = fe_ndof(m, FE_P2);
  double umax = 0;
  for (int i = 0; i < n2; i++) umax = fmax(umax, hypot(S->F->f[FIELD_UZ][i], S->F->f[FIELD_UR][i]));
  r->eps = eps;
  r->h = h_int;
  r->dp = S->F->p[ic] - S->F->p[io];
  r->err = fabs(r->dp / (2 * Pe / 0.5) - 1);
  r->umax = umax;
  r->ndof = 2 * n2 + m->nv;
  sim_destroy(&S);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  double Pe = 1.0, exact = 2 * Pe / 0.5;
  double eps_list[] = {0.08, 0.04, 0.02, 0.01};
  int ne = (o.flags & 1) ? 2 : 4;
  row r[8];
  vc_table t;
  if (vc_table_open(&t, o.out, "laplace.dat") != 0) return 2;
  fprintf(t.f, "# Laplace law, static sphere R = 0.5, Pe = 1, sigma = 1 (verify/laplace.c); h_int = eps / 4\n");
  fprintf(t.f, "# eps h_int dp_numeric dp_exact rel_err max_spurious_u ndof\n");
  for (int k = 0; k < ne; k++) {
    solve(eps_list[k], eps_list[k] / 4, Pe, &r[k]);
    fprintf(t.f, "%.4f %.5f %.6f %.6f %.4e %.4e %d\n", r[k].eps, r[k].h, r[k].dp, exact, r[k].err, r[k].umax, r[k].ndof);
    printf("eps=%.3f h_int=%.4f ndof=%7d  dp=%.5f (exact %.5f, rel err %.2e)  max|u|=%.2e\n", r[k].eps, r[k].h,
           r[k].ndof, r[k].dp, exact, r[k].err, r[k].umax);
    fflush(stdout);
  }
  /* the same eps on a finer mesh: the error is the diffuse-interface (eps) error, not h */
  if (!(o.flags & 1)) {
    row rf;
    solve(0.04, 0.005, Pe, &rf);
    fprintf(t.f, "%.4f %.5f %.6f %.6f %.4e %.4e %d\n", rf.eps, rf.h, rf.dp, exact, rf.err, rf.umax, rf.ndof);
    printf("eps=%.3f h_int=%.4f ndof=%7d  dp=%.5f (exact %.5f, rel err %.2e)  max|u|=%.2e\n", rf.eps, rf.h, rf.ndof,
           rf.dp, exact, rf.err, rf.umax);
    vc_expect(fabs(rf.dp - r[1].dp) < 0.1 * fabs(r[1].dp - exact), "eps = 0.04: halving h_int changes dp by %.2e, "
              "more than a tenth of the eps error %.2e", fabs(rf.dp - r[1].dp), fabs(r[1].dp - exact));
  }
  if (vc_table_close(&t) != 0) return 2;
  int L = ne - 1;
  double rate = log(r[L - 1].err / r[L].err) / log(r[L - 1].eps / r[L].eps);
  vc_expect(rate >= 0.8, "Laplace-law error falls with order %.2f in eps, expected >= 0.8", rate);
  vc_expect(r[L].err < 0.05, "Laplace-law error %.3e at eps = %g, expected < 5%%", r[L].err, r[L].eps);
  vc_expect(r[L].umax < r[0].umax, "spurious currents %.2e at the smallest eps, %.2e at the largest: expected to fall",
            r[L].umax, r[0].umax);
  return vc_finish("laplace");
}
