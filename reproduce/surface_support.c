/* Where the diffuse surface measure |grad phi|* sits, and what a larger grad_cut removes.
 *
 *   surface_support OUT.dat CHECKPOINT.h5 EPS [D_NEAR]
 *
 * Reads the P2 phase field phi and concentration c of a checkpoint (fields_read) and splits
 * the surface area A = 2 pi int |grad phi|* rho dA and the surface mass m = 2 pi int
 * |grad phi|* c rho dA (degree-6 rule, as fe_surface_mass) by the distance d of the quadrature
 * point from the phi = 1/2 contour: "near" for d < D_NEAR eps (default 6; the tanh profile's
 * measure beyond 6 eps is about 2e-4 of it on each side), "far" beyond, and of the far part the
 * share within 4 eps (normal distance) of the channel wall rho = R(z) (mesh.h, slanted walls
 * too).  One row per cut g (|grad phi|* = |grad phi| where |grad phi| > g, else 0).  For the
 * equilibrium profile phi = (1 + tanh(x / (sqrt 2 eps))) / 2, |grad phi| = sqrt 2 phi (1 - phi) / eps,
 * so a cut g keeps 1 - 2 phi_g of the interface's measure, phi_g (1 - phi_g) = g eps / sqrt 2; the
 * column tail_rel = -2 (phi_g - phi_g0) / (1 - 2 phi_g0) (g0 the first cut) is the loss of such a
 * profile against the first cut, to compare with total_rel = A(g) / A(g0) - 1 (A = A_near +
 * A_far).  Where the wall truncates the outer tail (a cell's flank near the wall), the loss is
 * smaller.  Comment lines give fe_surface_mass at the first cut (equal to A and m of its row),
 * the far part's largest |grad phi| and its largest phi in the outer phase (phi < 1/2).
 * Written atomically (temporary file, then rename). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "contour.h"
#include "fe.h"
#include "fields.h"
#include "pf_util.h"

#define NCUT 12 /* CUTS increase: the binning loop below relies on it */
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
  double ca = cos(m->geo.slant_deg * PF_PI / 180.0);
  *wall_rho = mesh_wall_radius(&m->geo, 0.5 * (m->geo.z0 + m->geo.z1));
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
      int far = dist >= d_near * eps, wall = (mesh_wall_radius(&m->geo, E.x[k][0]) - E.x[k][1]) * ca < 4 * eps;
      double a = 2 * PF_PI * E.w[k] * ng, mc = a * fe_eval(&E, FE_P2, cl, k);
      if (far) {
        double ph = fe_eval(&E, FE_P2, pl, k);
        *gmax_far = fmax(*gmax_far, ng);
        if (ph < 0.5) *phimax_far = fmax(*phimax_far, ph);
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
  if (*end || !(eps > 0) || !isfinite(eps)) {
    fprintf(stderr, "surface_support: EPS = '%s' must be a positive finite number\n", argv[3]);
    return 2;
  }
  double d_near = 6;
  if (argc == 5) {
    d_near = strtod(argv[4], &end);
    if (*end || !(d_near > 0) || !(d_near <= 100)) {
      fprintf(stderr, "surface_support: D_NEAR = '%s' must be a number in (0, 100] (units of eps)\n", argv[4]);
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
  double A_lib = fe_surface_mass(F->m, F->f[FIELD_PHI], NULL, CUTS[0]);
  double m_lib = fe_surface_mass(F->m, F->f[FIELD_PHI], F->f[FIELD_C], CUTS[0]);
  char tmp[1024];
  FILE *out = pf_atomic_open(argv[1], tmp, sizeof tmp);
  if (!out) {
    fprintf(stderr, "surface_support: cannot write %s (through a temporary file beside it)\n", argv[1]);
    fields_destroy(&F);
    return 1;
  }
  fprintf(out,
          "# surface measure |grad phi|* by the distance d from the phi = 1/2 contour (reproduce/surface_support.c)\n"
          "# checkpoint %s: t = %.6g, eps = %g, %d triangles; near: d < %g eps, far: beyond; far_wall: far and\n"
          "# within 4 eps (normal distance) of the wall rho = R(z) (R = %g at the channel's middle)\n"
          "# fe_surface_mass at cut %g: area %.8e, mass %.8e\n"
          "# far part (|grad phi| > %g): largest |grad phi| %.4g, largest phi in the outer phase %.4g\n"
          "# cut: |grad phi|* = 0 where |grad phi| <= cut; A = 2 pi int |grad phi|* rho, m = the same with c;\n"
          "# near_rel = A_near / A_near(cut %g) - 1, total_rel the same of A_near + A_far; tail_rel: that of the\n"
          "# planar tanh profile (the header of the source)\n"
          "# cut A_near A_far m_near m_far m_far_wall m_far_share near_rel total_rel tail_rel\n",
          argv[2], t, eps, F->m->nt, d_near, R, CUTS[0], A_lib, m_lib, CUTS[0], gmax, phimax, CUTS[0]);
  double phig0 = 0, A0 = B[0].a_near + B[0].a_far;
  for (int j = 0; j < NCUT; j++) {
    double s = CUTS[j] * eps / sqrt(2.0), phig = s < 0.25 ? 0.5 * (1 - sqrt(1 - 4 * s)) : 0.5;
    if (j == 0) phig0 = phig;
    double mt = B[j].m_near + B[j].m_far, At = B[j].a_near + B[j].a_far;
    fprintf(out, "%g %.8e %.8e %.8e %.8e %.8e %.4e %.4e %.4e %.4e\n", CUTS[j], B[j].a_near, B[j].a_far, B[j].m_near,
            B[j].m_far, B[j].m_far_wall, mt > 0 ? B[j].m_far / mt : 0.0,
            B[0].a_near > 0 ? B[j].a_near / B[0].a_near - 1 : NAN, A0 > 0 ? At / A0 - 1 : NAN,
            -2 * (phig - phig0) / (1 - 2 * phig0));
  }
  fields_destroy(&F);
  if (pf_atomic_commit(out, tmp, argv[1]) != PF_OK) {
    fprintf(stderr, "surface_support: %s\n", pf_error_message());
    return 1;
  }
  return 0;
}
