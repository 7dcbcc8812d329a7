/* Split against monolithic coupling of Cahn-Hilliard and Stokes (sim.h, coupled.h).
 * 1. Agreement: a passive droplet (eps 0.08, h_int 0.04, channel length 6) to t = 0.04 with
 *    dt = 0.01, 0.005, 0.0025 under both schemes; both are first order in time, so their
 *    difference (right end position and velocity) must fall like dt.
 * 2. Stability: the same droplet with large steps dt = 0.02 .. 0.16 to t = 0.32; reported: the
 *    largest end velocity and the volume at the end (a blow-up shows as huge or NaN values).
 * Tables reports/verify/coupling.dat (agreement) and coupling_stability.dat. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"
#include "scene.h"
#include "sim.h"
#include "step.h"
#include "vcommon.h"

typedef struct { double z, u, umax, V; int ok; } res;

static void run(scene_coupling cpl, double dt, double t_end, res *r)
{
  scene sc;
  vc_die_on(scene_defaults(&sc), "defaults");
  sc.domain.length = 6;
  sc.model.surface = SCENE_SURFACE_PASSIVE;
  sc.model.extension = SCENE_OFF;
  sc.model.coupling = cpl;
  sc.model.eps = 0.08;
  sc.numerics.h_int = 0.04;
  sc.numerics.dt = dt;
  sc.numerics.t_end = t_end;
  sim *S = NULL;
  vc_die_on(sim_create(&sc, &S), "sim_create");
  long n = lround(t_end / dt);
  r->umax = 0;
  r->ok = 1;
  for (long k = 0; k < n; k++) {
    int st = step_advance(S);
    if (st != PF_OK) { r->ok = 0; break; }
    sim_obs o;
    sim_observe(S, &o);
    r->z = o.z_right;
    r->u = o.u_right;
    r->V = o.V_rel;
    r->umax = fmax(r->umax, fabs(o.u_right));
    if (!isfinite(o.u_right) || fabs(o.u_right) > 1e3) { r->ok = 0; break; }
  }
  sim_destroy(&S);
}

int main(int argc, char **argv)
{
  static const char *const sw[] = {"--quick", NULL};
  vc_opts o = {"reports/verify", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, sw, "[--quick] [--out DIR]");
  vc_table t;
  if (vc_table_open(&t, o.out, "coupling.dat") != 0) return 2;
  fprintf(t.f, "# split vs monolithic, passive droplet to t = 0.04 (verify/coupling.c)\n");
  fprintf(t.f, "# dt z_right_split z_right_mono u_right_split u_right_mono diff_z diff_u rate_z rate_u\n");
  double dts[] = {0.01, 0.005, 0.0025}, dz[3], du[3];
  for (int k = 0; k < 3; k++) {
    res a, b;
    run(SCENE_COUPLING_SPLIT, dts[k], 0.04, &a);
    run(SCENE_COUPLING_MONOLITHIC, dts[k], 0.04, &b);
    dz[k] = fabs(a.z - b.z);
    du[k] = fabs(a.u - b.u);
    double rz = k ? vc_rate(dz[k - 1], dz[k], dts[k - 1], dts[k]) : NAN, ru = k ? vc_rate(du[k - 1], du[k], dts[k - 1], dts[k]) : NAN;
    fprintf(t.f, "%.4f %.8f %.8f %.6e %.6e %.3e %.3e %.3f %.3f\n", dts[k], a.z, b.z, a.u, b.u, dz[k], du[k], rz, ru);
    printf("dt=%.4f  z_right %.6f / %.6f  u_right %.4e / %.4e  |diff| %.2e %.2e  (%.2f %.2f)\n", dts[k], a.z, b.z, a.u,
           b.u, dz[k], du[k], rz, ru);
    fflush(stdout);
  }
  if (vc_table_close(&t) != 0) return 2;
  double rz = vc_rate(dz[1], dz[2], dts[1], dts[2]), ru = vc_rate(du[1], du[2], dts[1], dts[2]);
  vc_expect(rz >= 0.8, "split and monolithic end positions differ at order %.2f in dt, expected >= 0.8", rz);
  vc_expect(ru >= 0.8, "split and monolithic end velocities differ at order %.2f in dt, expected >= 0.8", ru);
  if (!(o.flags & 1)) {
    if (vc_table_open(&t, o.out, "coupling_stability.dat") != 0) return 2;
    fprintf(t.f, "# large time steps to t = 0.32, passive droplet (verify/coupling.c); ok = 0: blew up or failed\n");
    fprintf(t.f, "# dt ok_split max_u_split V_rel_split ok_mono max_u_mono V_rel_mono\n");
    double big[] = {0.02, 0.04, 0.08, 0.16};
    for (int k = 0; k < 4; k++) {
      res a, b;
      run(SCENE_COUPLING_SPLIT, big[k], 0.32, &a);
      run(SCENE_COUPLING_MONOLITHIC, big[k], 0.32, &b);
      fprintf(t.f, "%.3f %d %.4e %.6f %d %.4e %.6f\n", big[k], a.ok, a.umax, a.V, b.ok, b.umax, b.V);
      printf("dt=%.3f  split: ok %d max|u_right| %.3e V %.5f   monolithic: ok %d max|u_right| %.3e V %.5f\n", big[k], a.ok,
             a.umax, a.V, b.ok, b.umax, b.V);
      fflush(stdout);
    }
    if (vc_table_close(&t) != 0) return 2;
  }
  return vc_finish("coupling");
}
