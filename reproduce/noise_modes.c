/* noise_modes: the low Legendre content of a scene's initial concentration (issue 32, the noise
 * of Fig. 2).
 *
 *   noise_modes --out FILE [--seeds N] [--name NAME SCENE [section.key=value ...] --] ...
 *
 * For each named scene and seeds 1..N the initial state is built exactly as a run builds it
 * (sim_create: the initial adapted mesh, phi, and c from init.*; init.relax_time is not applied),
 * and c is projected on the Legendre polynomials P_l(cos theta), theta the angle from the +z axis
 * about the cell centre,
 * in the diffuse surface measure |grad phi| dA (the weight of the surface concentration):
 *   a_l = <c - <c>, P_l> / <P_l, P_l>,   <f, g> = 2 pi int |grad phi|* f g rho dz drho,
 * so that c = 1 + 0.002 P_1 gives a_1 = 0.002 (the Fig. 8 start).  A 1-mode of coefficient a_1
 * is c_R - c_L = 2 a_1, the quantity whose growth the threshold study fits.  FILE gets one row
 * per scene and seed (a_1, a_2, the rms of c - <c> on the surface) and, per scene, the mean
 * and rms of a_1 over the seeds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "pf_util.h"
#include "scene.h"
#include "sim.h"

/* <f, g> on the diffuse surface, with f and g given per P2 node */
static double surface_dot(const mesh *m, const double *phi, const double *f, const double *g, double cut)
{
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  int d[6];
  double pl[6], fl[6], gl[6], s = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]], fl[i] = f[d[i]], gl[i] = g[d[i]];
    fe_elem_eval(m, t, q, &E);
    for (int k = 0; k < E.nq; k++) {
      double gr[2];
      fe_eval_grad(&E, FE_P2, pl, k, gr);
      double ng = hypot(gr[0], gr[1]);
      if (ng > cut) s += E.w[k] * ng * fe_eval(&E, FE_P2, fl, k) * fe_eval(&E, FE_P2, gl, k);
    }
  }
  return 2 * PF_PI * s;
}

typedef struct { double a1, a2, rms; int ndof; } modes;

static int scene_modes(const scene *sc, modes *out)
{
  int st = PF_OK;
  sim *S = NULL;
  double *one = NULL, *dc = NULL, *p1 = NULL, *p2 = NULL;
  PF_TRY(sim_create(sc, &S));
  const mesh *m = S->F->m;
  int n = fe_ndof(m, FE_P2);
  const double *phi = S->F->f[FIELD_PHI], *c = S->F->f[FIELD_C], cut = sc->model.grad_cut;
  PF_ALLOC(one, n);
  PF_ALLOC(dc, n);
  PF_ALLOC(p1, n);
  PF_ALLOC(p2, n);
  for (int i = 0; i < n; i++) {
    double x[2];
    fe_dof_coord(m, FE_P2, i, x);
    double dz = x[0] - sc->cell.center, r = hypot(dz, x[1]), ct = r > 0 ? dz / r : 1;
    one[i] = 1, p1[i] = ct, p2[i] = 0.5 * (3 * ct * ct - 1);
  }
  double A = surface_dot(m, phi, one, one, cut), mean = surface_dot(m, phi, c, one, cut) / A;
  for (int i = 0; i < n; i++) dc[i] = c[i] - mean;
  out->a1 = surface_dot(m, phi, dc, p1, cut) / surface_dot(m, phi, p1, p1, cut);
  out->a2 = surface_dot(m, phi, dc, p2, cut) / surface_dot(m, phi, p2, p2, cut);
  out->rms = sqrt(surface_dot(m, phi, dc, dc, cut) / A);
  out->ndof = n;
done:
  free(one), free(dc), free(p1), free(p2);
  sim_destroy(&S);
  return st;
}

int main(int argc, char **argv)
{
  const char *outpath = NULL;
  int nseed = 10;
  enum { MAXS = 16 };
  const char *name[MAXS], *path[MAXS], *over[MAXS][16];
  int nover[MAXS] = {0}, ns = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--out") && i + 1 < argc) outpath = argv[++i];
    else if (!strcmp(argv[i], "--seeds") && i + 1 < argc) nseed = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--name") && i + 2 < argc && ns < MAXS) {
      name[ns] = argv[++i], path[ns] = argv[++i];
      while (i + 1 < argc && strcmp(argv[i + 1], "--") && nover[ns] < 16) over[ns][nover[ns]++] = argv[++i];
      if (i + 1 < argc) i++;
      ns++;
    } else return fprintf(stderr, "usage: noise_modes --out FILE [--seeds N] --name NAME SCENE [k=v ...] -- ...\n"), 2;
  }
  if (!outpath || ns == 0 || nseed < 1) return fprintf(stderr, "noise_modes: need --out and at least one --name\n"), 2;
  char tmp[1024];
  snprintf(tmp, sizeof tmp, "%s.tmp", outpath);
  FILE *f = fopen(tmp, "w");
  if (!f) return fprintf(stderr, "noise_modes: cannot write %s\n", tmp), 1;
  fprintf(f, "# Legendre content of the initial c on the diffuse surface (reproduce/noise_modes.c): a_l = <c - <c>, P_l> /\n"
             "# <P_l, P_l> in the measure |grad phi| dA; c_R - c_L of the 1-mode is 2 a_1\n");
  double sum[MAXS] = {0}, sq[MAXS] = {0};
  fprintf(f, "# name seed a_1 a_2 rms ndof_p2\n");
  for (int k = 0; k < ns; k++) {
    for (int s = 1; s <= nseed; s++) {
      scene sc;
      char seed[32];
      modes M = {0, 0, 0, 0};
      snprintf(seed, sizeof seed, "init.seed=%d", s);
      int bad = scene_load(path[k], &sc) != PF_OK;
      for (int j = 0; !bad && j < nover[k]; j++) bad = scene_override(&sc, over[k][j]) != PF_OK;
      bad = bad || scene_override(&sc, seed) != PF_OK || scene_validate(&sc) != PF_OK || scene_modes(&sc, &M) != PF_OK;
      if (bad) return fprintf(stderr, "noise_modes: %s: %s\n", name[k], pf_error_message()), fclose(f), 1;
      fprintf(f, "%s %d %.6e %.6e %.6e %d\n", name[k], s, M.a1, M.a2, M.rms, M.ndof);
      fflush(f);
      sum[k] += M.a1, sq[k] += M.a1 * M.a1;
    }
  }
  fprintf(f, "\n\n# per scene over the seeds: mean and rms of a_1\n# name seeds mean_a_1 rms_a_1\n");
  for (int k = 0; k < ns; k++) fprintf(f, "%s %d %.6e %.6e\n", name[k], nseed, sum[k] / nseed, sqrt(sq[k] / nseed));
  if (fclose(f) != 0 || rename(tmp, outpath) != 0) return fprintf(stderr, "noise_modes: cannot write %s\n", outpath), 1;
  return 0;
}
