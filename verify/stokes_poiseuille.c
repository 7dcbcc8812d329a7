/* Poiseuille flow in a straight channel of radius R: the exact solution
 *     u_z = G (R^2 - rho^2) / (4 eta),  u_rho = 0,  p = p_left - G (z - z0),
 * lies in the Taylor-Hood space (u quadratic, p linear) and the quadrature integrates every
 * term exactly, so the discrete solution must equal it to round-off on any mesh.
 * Case "pressure": both ends PARALLEL (u_rho = 0, normal stress -p_end), G = (p_left - p_right) / L.
 * Case "inflow":   left end INFLOW (u_z = 2 u_in (1 - (rho/R)^2)), right end PARALLEL with p = 0,
 *                  so G = 8 eta u_in / R^2.
 * Both on the structured mesh and on one with interior vertices moved off the grid, eta = 2.
 * The discrete divergence ||div u_h|| / ||grad u_h|| is reported and asserted at round-off. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fe.h"
#include "mesh.h"
#include "pf_util.h"
#include "stokes.h"
#include "vcommon.h"

typedef struct { double G, eta, R, pl, z0; } poiseuille;

static void solve_case(int inflow, int perturb, vc_table *t)
{
  mesh_channel geo = {-3.0, 3.0, 1.3, 0.0};
  mesh *m = NULL;
  stokes *S = NULL;
  stokes_params P;
  int nz = 24, nr = 6;
  vc_die_on(mesh_create_channel(&geo, nz, nr, &m), "mesh");
  if (perturb)
    for (int v = 0; v < m->nv; v++) {
      int i = v / (nr + 1), j = v % (nr + 1);
      if (i == 0 || i == nz || j == 0 || j == nr) continue;
      m->x[2 * v] += 0.2 * 0.25 * sin(3.1 * v);
      m->x[2 * v + 1] += 0.2 * (geo.R / nr) * cos(1.7 * v);
    }
  vc_die_on(mesh_check(m), "mesh_check");
  poiseuille ex = {0, 2.0, geo.R, 0, geo.z0};
  double L = geo.z1 - geo.z0, u_in = 0.7;
  stokes_params_default(&P);
  P.eta_in = P.eta_out_left = P.eta_out_right = ex.eta;
  if (inflow) {
    P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_INFLOW, u_in, NULL, NULL};
    P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0.0, NULL, NULL};
    ex.G = 8 * ex.eta * u_in / (ex.R * ex.R);
    ex.pl = ex.G * L;
  } else {
    ex.pl = 3.0;
    P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_PARALLEL, ex.pl, NULL, NULL};
    P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0.0, NULL, NULL};
    ex.G = ex.pl / L;
  }
  int n2 = fe_ndof(m, FE_P2);
  double *uz = malloc(sizeof(double) * n2), *ur = malloc(sizeof(double) * n2), *p = malloc(sizeof(double) * m->nv);
  vc_die_on(stokes_create(m, LIN_ORDER_DEFAULT, &S), "stokes_create");
  vc_die_on(stokes_assemble(S, &P, NULL), "stokes_assemble");
  vc_die_on(stokes_solve(S, uz, ur, p), "stokes_solve");
  double eu = 0, ep = 0, umax = ex.G * ex.R * ex.R / (4 * ex.eta);
  for (int i = 0; i < n2; i++) {
    double x[2];
    fe_dof_coord(m, FE_P2, i, x);
    double e = hypot(uz[i] - ex.G * (ex.R * ex.R - x[1] * x[1]) / (4 * ex.eta), ur[i]);
    if (e > eu) eu = e;
  }
  for (int i = 0; i < m->nv; i++) {
    double e = fabs(p[i] - (ex.pl - ex.G * (m->x[2 * i] - ex.z0)));
    if (e > ep) ep = e;
  }
  double div, grad;
  stokes_div_norm(m, uz, ur, &div, &grad);
  const char *name = inflow ? "inflow" : "pressure";
  fprintf(t->f, "%s %d %d %.3e %.3e %.3e\n", name, perturb, stokes_ndof(S), eu / umax, ep / ex.pl, div / grad);
  printf("%-8s perturbed=%d ndof=%d  max|u-u_ex|/u_max=%.2e  max|p-p_ex|/p_left=%.2e  |div u|/|grad u|=%.2e\n", name,
         perturb, stokes_ndof(S), eu / umax, ep / ex.pl, div / grad);
  vc_expect(eu / umax < 1e-11, "%s (perturbed %d): velocity error %.2e is not at round-off", name, perturb, eu / umax);
  vc_expect(ep / ex.pl < 1e-11, "%s (perturbed %d): pressure error %.2e is not at round-off", name, perturb, ep / ex.pl);
  vc_expect(div / grad < 1e-11, "%s (perturbed %d): divergence %.2e is not at round-off", name, perturb, div / grad);
  stokes_destroy(&S);
  mesh_destroy(&m);
  free(uz);
  free(ur);
  free(p);
}

int main(int argc, char **argv)
{
  vc_opts o = {"reports/verify", 0, 0};
  vc_table t;
  pf_debug_init();
  vc_parse(argc, argv, &o, NULL, "[--out DIR]");
  if (vc_table_open(&t, o.out, "poiseuille.dat") != 0) { fprintf(stderr, "cannot write %s/poiseuille.dat\n", o.out); return 2; }
  fprintf(t.f, "# Poiseuille flow, exact in P2/P1 (verify/stokes_poiseuille.c)\n");
  fprintf(t.f, "# case perturbed ndof max_err_u_rel max_err_p_rel div_L2_over_grad_L2\n");
  for (int inflow = 0; inflow < 2; inflow++)
    for (int perturb = 0; perturb < 2; perturb++) solve_case(inflow, perturb, &t);
  if (vc_table_close(&t) != 0) return 2;
  return vc_finish("stokes_poiseuille");
}
