/* Where the diffuse surface measure |grad phi|* sits, and what a larger grad_cut removes.
 *
 *   surface_support OUT.dat CHECKPOINT.h5 EPS [D_NEAR]
 *
 * Reads the P2 phase field phi and concentration c of a checkpoint (fields_read) and splits
 * the surface area A = 2 pi int |grad phi|* rho dA and the surface mass m = 2 pi int
 * |grad phi|* c rho dA (degree-6 rule, as fe_surface_mass) by the distance d of the quadrature
 * point from the phi = 1/2 contour: "near" for d < D_NEAR eps (default 6; the tanh profile's
 * measure beyond 6 eps is about 2e-4 of it), "far" beyond, and of the far part the share within
 * 4 eps of the channel wall (the largest rho of the mesh).  One row per cut g (|grad phi|* =
 * |grad phi| where |grad phi| > g, else 0).  For the equilibrium profile
 * phi = (1 + tanh(x / (sqrt 2 eps))) / 2, |grad phi| = sqrt 2 phi (1 - phi) / eps, so a cut g
 * keeps 1 - 2 phi_g of the interface's measure, phi_g (1 - phi_g) = g eps / sqrt 2: the column
 * tail_rel is -2 phi_g, to compare with near_rel = A_near(g) / A_near(first g) - 1.
 * Comment lines give the far part's largest |grad phi| and phi (points above the first cut).
 * Written atomically (temporary file, then rename). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "contour.h"
#include "fe.h"
#include "fields.h"
#include "pf_util.h"

#define NCUT 12
static const double CUTS[NCUT] = {1e-4, 1e-3, 1e-2, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 1.0};

typedef struct { double a_near, a_far, m_near, m_far, m_far_wall; } bins;

static int measure(const fields *F, double eps, double d_near, bins *B, double *gmax_far, double *phimax_far,
                   double *wall_rho)
{
  int st = PF_OK;
  const mesh *m = F->m;
  const double *phi = F->f[FIELD_PHI], *c = F->f[FIELD_C];
  contour *C = NULL;
  PF_TRY(contour_create(m, phi, 0.5, &C));
  double R = 0;
  for (int i = 0; i < m->nv; i++) R = fmax(R, m->x[2 * i + 1]);
  *wall_rho = R;
  *gmax_far = *phimax_far = 0;
  for (int k = 0; k < NCUT; k++) B[k] = (bins){0, 0, 0, 0, 0};
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  int d[6];
  double pl[6], cl[6];
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]], cl[i] = c[d[i]];
    fe_elem_eval(m, t, q, &E);
    for (int k = 0; k < E.nq; k++) {
      double g[2];
      fe_eval_grad(&E, FE_P2, pl, k, g);
      double ng = hypot(g[0], g[1]);
      if (ng <= CUTS[0]) continue;
      double dist = contour_distance(C, E.x[k], 2 * d_near * eps);
      int far = dist >= d_near * eps, wall = R - E.x[k][1] < 4 * eps;
      double a = 2 * PF_PI * E.w[k] * ng, mc = a * fe_eval(&E, FE_P2, cl, k);
      if (far) {
        *gmax_far = fmax(*gmax_far, ng);
        *phimax_far = fmax(*phimax_far, fe_eval(&E, FE_P2, pl, k));
      }
      for (int j = 0; j < NCUT && ng > CUTS[j]; j++) {
        if (far) {
          B[j].a_far += a;
          B[j].m_far += mc;
          if (wall) B[j].m_far_wall += mc;
        } else {
          B[j].a_near += a;
          B[j].m_near += mc;
        }
      }
    }
  }
done:
  contour_destroy(&C);
  return st;
}

int main(int argc, char **argv)
{
  if (argc < 4 || argc > 5) {
    fprintf(stderr, "usage: surface_support OUT.dat CHECKPOINT.h5 EPS [D_NEAR]\n");
    return 2;
  }
  char *end;
  double eps = strtod(argv[3], &end);
  if (*end || !(eps > 0)) {
    fprintf(stderr, "surface_support: EPS = '%s' must be a positive number\n", argv[3]);
    return 2;
  }
  double d_near = 6;
  if (argc == 5) {
    d_near = strtod(argv[4], &end);
    if (*end || !(d_near > 0)) {
      fprintf(stderr, "surface_support: D_NEAR = '%s' must be a positive number (units of eps)\n", argv[4]);
      return 2;
    }
  }
  fields *F = NULL;
  double t = 0, gmax = 0, phimax = 0, R = 0;
  bins B[NCUT];
  if (fields_read(argv[2], &t, &F) != PF_OK || measure(F, eps, d_near, B, &gmax, &phimax, &R) != PF_OK) {
    fprintf(stderr, "surface_support: %s\n", pf_error_message());
    fields_destroy(&F);
    return 1;
  }
  char tmp[1024];
  FILE *out = pf_atomic_open(argv[1], tmp, sizeof tmp);
  if (!out) {
    perror(argv[1]);
    fields_destroy(&F);
    return 1;
  }
  fprintf(out,
          "# surface measure |grad phi|* by the distance d from the phi = 1/2 contour (reproduce/surface_support.c)\n"
          "# checkpoint %s: t = %.6g, eps = %g, %d triangles; near: d < %g eps, far: beyond; far_wall: far and\n"
          "# within 4 eps of the wall (rho > %g)\n"
          "# far part (|grad phi| > %g): largest |grad phi| %.4g, largest phi %.4g\n"
          "# cut: |grad phi|* = 0 where |grad phi| <= cut; A = 2 pi int |grad phi|* rho, m = the same with c;\n"
          "# near_rel = A_near / A_near(cut %g) - 1; tail_rel = -2 phi_cut of the tanh profile (the header of the source)\n"
          "# cut A_near A_far m_near m_far m_far_wall m_far_share near_rel tail_rel\n",
          argv[2], t, eps, F->m->nt, d_near, R - 4 * eps, CUTS[0], gmax, phimax, CUTS[0]);
  for (int j = 0; j < NCUT; j++) {
    double s = CUTS[j] * eps / sqrt(2.0), phig = s < 0.25 ? 0.5 * (1 - sqrt(1 - 4 * s)) : 0.5;
    double mt = B[j].m_near + B[j].m_far;
    fprintf(out, "%g %.8e %.8e %.8e %.8e %.8e %.4e %.4e %.4e\n", CUTS[j], B[j].a_near, B[j].a_far, B[j].m_near,
            B[j].m_far, B[j].m_far_wall, mt > 0 ? B[j].m_far / mt : 0.0, B[j].a_near / B[0].a_near - 1, -2 * phig);
  }
  fields_destroy(&F);
  if (pf_atomic_commit(out, tmp, argv[1]) != PF_OK) {
    fprintf(stderr, "surface_support: %s\n", pf_error_message());
    return 1;
  }
  return 0;
}
