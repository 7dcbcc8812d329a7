/* Fig. 1 (bottom) of the paper: the phase field of the cigar cell in the channel and the
 * adaptive mesh that resolves it (whole domain and a zoom on the interface).
 * Cell: length 3.24, height 1.84 (cap radius 0.92, cylinder half length 0.70), eps = 0.02,
 * channel z in [-6, 6], R = 1, h_bulk = 0.25, h_int = 5.52e-3 (paper Table I), mesh from
 * repeated interpolate, mark, refine (solver/interface/adapt.h).  Writes gnuplot-ready tables to --out:
 *   phi_grid.dat      z rho phi on a regular grid over the cell (blocks per z)
 *   contour.dat       the phi = 1/2 segments
 *   mesh_edges.dat    every mesh edge as a two-point segment
 *   mesh_zoom.dat     the edges near the right cap, z in [1.2, 1.9], rho in [0, 0.7]
 *   summary.txt       triangle and DOF counts */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "adapt.h"
#include "contour.h"
#include "fe.h"
#include "locate.h"
#include "pf_util.h"

typedef struct { double a, b, eps; } cigar;

static double phi_cigar(const double *x, void *ctx)
{
  const cigar *c = ctx;
  double dz = fabs(x[0]) > c->b ? fabs(x[0]) - c->b : 0.0;
  return 0.5 * (1 + tanh((c->a - hypot(dz, x[1])) / (sqrt(2.0) * c->eps)));
}

static FILE *open_tmp(const char *dir, const char *name, char *path, char *tmp)
{
  snprintf(path, 1024, "%s/%s", dir, name);
  FILE *f = pf_atomic_open(path, tmp, 1040);
  if (!f) fprintf(stderr, "fig1: cannot write %s\n", tmp);
  return f;
}

static int commit(FILE *f, const char *path, const char *tmp)
{
  if (pf_atomic_commit(f, tmp, path) != PF_OK) {
    fprintf(stderr, "fig1: %s\n", pf_error_message());
    return 1;
  }
  return 0;
}

static int die(int st)
{
  fprintf(stderr, "fig1: %s: %s\n", pf_status_name(st), pf_error_message());
  return 1;
}

int main(int argc, char **argv)
{
  const char *out = "reports/fig1";
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else { fprintf(stderr, "usage: fig1 [--out DIR]\n"); return 2; }
  }
  mkdir(out, 0777); /* its parent (reports/) is in the repository */
  mesh_channel geo = {-6.0, 6.0, 1.0, 0.0};
  cigar cell = {0.92, 0.70, 0.02};
  adapt_params ap;
  adapt_params_default(&ap);
  ap.eps = cell.eps;
  mesh *macro = NULL, *m = NULL;
  locator *L = NULL;
  contour *c = NULL;
  int st;
  if ((st = adapt_macro(&geo, ap.h_bulk, &macro))) return die(st);
  adapt_interface itf = {NULL, phi_cigar, &cell};
  double t0 = pf_time();
  if ((st = adapt_build(macro, &itf, &ap, &m))) return die(st);
  double tb = pf_time() - t0;
  int n2 = fe_ndof(m, FE_P2);
  double *phi = malloc(sizeof(double) * n2);
  fe_interpolate(m, FE_P2, phi_cigar, &cell, phi);
  if ((st = locate_create(m, &L)) || (st = contour_create(m, phi, 0.5, &c))) return die(st);

  char path[1024], tmp[1040];
  FILE *f;
  if (!(f = open_tmp(out, "phi_grid.dat", path, tmp))) return 1;
  fprintf(f, "# z rho phi (P2 field on the adaptive mesh, sampled)\n");
  for (int i = 0; i <= 500; i++) {
    for (int j = 0; j <= 100; j++) {
      double x[2] = {-2.5 + 5.0 * i / 500, 1.0 * j / 100}, v = 0;
      locate_eval(L, FE_P2, phi, x, &v);
      fprintf(f, "%.4f %.4f %.5f\n", x[0], x[1], v);
    }
    fprintf(f, "\n");
  }
  if (commit(f, path, tmp)) return 1;
  if (!(f = open_tmp(out, "contour.dat", path, tmp))) return 1;
  fprintf(f, "# phi = 1/2 segments: z rho, blank line between segments\n");
  for (int i = 0; i < c->n; i++) {
    const double *s = c->seg + 4 * i;
    fprintf(f, "%.6f %.6f\n%.6f %.6f\n\n", s[0], s[1], s[2], s[3]);
  }
  if (commit(f, path, tmp)) return 1;
  FILE *fz;
  char pathz[1024], tmpz[1040];
  if (!(f = open_tmp(out, "mesh_edges.dat", path, tmp)) || !(fz = open_tmp(out, "mesh_zoom.dat", pathz, tmpz))) return 1;
  fprintf(f, "# mesh edges: z rho, blank line between edges\n");
  fprintf(fz, "# mesh edges near the right cap (z in [1.2, 1.9], rho in [0, 0.7])\n");
  for (int e = 0; e < m->ne; e++) {
    const double *a = m->x + 2 * m->ev[2 * e], *b = m->x + 2 * m->ev[2 * e + 1];
    fprintf(f, "%.6f %.6f\n%.6f %.6f\n\n", a[0], a[1], b[0], b[1]);
    if (fmax(a[0], b[0]) >= 1.2 && fmin(a[0], b[0]) <= 1.9 && fmin(a[1], b[1]) <= 0.7)
      fprintf(fz, "%.6f %.6f\n%.6f %.6f\n\n", a[0], a[1], b[0], b[1]);
  }
  if (commit(f, path, tmp) || commit(fz, pathz, tmpz)) return 1;
  if (!(f = open_tmp(out, "summary.txt", path, tmp))) return 1;
  fprintf(f, "cigar cell, eps = %.3g, h_int = %.4g, h_bulk = %.3g, margin = %.3g eps, grade = %.4f\n", ap.eps, ap.h_int,
          ap.h_bulk, ap.margin, ap.grade);
  fprintf(f, "triangles %d, vertices %d, edges %d, P2 nodes %d, Stokes unknowns (2 P2 + P1) %d\n", m->nt, m->nv, m->ne,
          n2, 2 * n2 + m->nv);
  fprintf(f, "sharp volume V(phi > 1/2) = %.6f (exact cigar: %.6f)\n", contour_volume(m, phi, 0.5),
          PF_PI * cell.a * cell.a * (2 * cell.b) + 4.0 / 3.0 * PF_PI * pow(cell.a, 3));
  fprintf(f, "mesh build %.3f s\n", tb);
  if (commit(f, path, tmp)) return 1;
  printf("fig1: %d triangles, %d P2 nodes; tables in %s\n", m->nt, n2, out);
  free(phi);
  locate_destroy(&L);
  contour_destroy(&c);
  mesh_destroy(&m);
  mesh_destroy(&macro);
  return 0;
}
