/* The prescribed velocity of the extension study and its eps^2 correction, shared by
 * verify/extension.c (the study, whose header derives them) and verify/extension_probe.c.
 *   u = (sin z + 0.5 rho^2, 0.5 rho cos z);
 *   v_2 = (pi^2/6) (u_nn/2 + Delta r u_n) per component, n the interface normal, lap = Delta r. */
#ifndef PF_EXTENSION_EXACT_H
#define PF_EXTENSION_EXACT_H

#include <math.h>

#include "pf_util.h"

static inline double ext_uz(const double *x, void *ctx) { (void)ctx; return sin(x[0]) + 0.5 * x[1] * x[1]; }
static inline double ext_ur(const double *x, void *ctx) { (void)ctx; return 0.5 * x[1] * cos(x[0]); }

static inline void ext_v2(const double *x, const double *n, double lap, double *v2)
{
  double z = x[0], r = x[1], k = PF_PI * PF_PI / 6;
  /* gradients and Hessians (zz, z rho, rho rho) of u_z and u_rho */
  double gz[2] = {cos(z), r}, hz[3] = {-sin(z), 0, 1};
  double gr[2] = {-0.5 * r * sin(z), 0.5 * cos(z)}, hr[3] = {-0.5 * r * cos(z), -0.5 * sin(z), 0};
  const double *g[2] = {gz, gr}, *h[2] = {hz, hr};
  for (int c = 0; c < 2; c++) {
    double un = n[0] * g[c][0] + n[1] * g[c][1];
    double unn = n[0] * n[0] * h[c][0] + 2 * n[0] * n[1] * h[c][1] + n[1] * n[1] * h[c][2];
    v2[c] = k * (0.5 * unn + lap * un);
  }
}

#endif
