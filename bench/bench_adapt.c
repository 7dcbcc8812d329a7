/* Cost of adapting the mesh to a moved interface and transferring the fields, against the
 * number of triangles.  Cigar cell of the paper (eps = 0.02) in the channel z in [-6, 6];
 * h_int = 0.25 2^{-k/2}.  For each size: build the mesh around the cell, move the phase field
 * by 0.05 (a few time steps of migration), then time fields_transfer's two phases: the rebuild
 * from the macro mesh around the new contour (adapt_s) and the transfer of the seven P2 fields
 * (phi, mu, u_z, u_rho, v_z, v_rho, c) and the P1 pressure (transfer_s).
 * Columns: ntri adapt_s transfer_s ndof_p2 nt_old. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapt.h"
#include "fe.h"
#include "fields.h"
#include "pf_util.h"

typedef struct { double a, b, eps, shift; } cigar;

static double phi_cigar(const double *x, void *ctx)
{
  const cigar *c = ctx;
  double z = x[0] - c->shift, dz = fabs(z) > c->b ? fabs(z) - c->b : 0.0;
  return 0.5 * (1 + tanh((c->a - hypot(dz, x[1])) / (sqrt(2.0) * c->eps)));
}

static int die(int st)
{
  fprintf(stderr, "bench_adapt: %s\n", pf_error_message());
  return st;
}

int main(int argc, char **argv)
{
  const char *out = "reports/bench/adapt.dat";
  int kmax = 13;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else if (strcmp(argv[i], "--kmax") == 0 && i + 1 < argc) kmax = atoi(argv[++i]);
    else { fprintf(stderr, "usage: bench_adapt [--out FILE] [--kmax K]\n"); return 2; }
  }
  mesh_channel geo = {-6.0, 6.0, 1.0, 0.0};
  cigar cell = {0.92, 0.70, 0.02, 0.0};
  adapt_params p;
  adapt_params_default(&p);
  p.eps = cell.eps;
  mesh *macro = NULL;
  int st;
  if ((st = adapt_macro(&geo, p.h_bulk, &macro))) return die(st);
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", out);
  FILE *f = fopen(tmp, "w");
  if (!f) { fprintf(stderr, "bench_adapt: cannot write %s\n", tmp); return 1; }
  fprintf(f, "# adapt and transfer cost (bench/bench_adapt.c); 7 P2 + 1 P1 fields transferred\n");
  fprintf(f, "# ntri adapt_s transfer_s ndof_p2 nt_old\n");
  for (int k = 6; k <= kmax; k++) {
    mesh *m = NULL;
    cell.shift = 0;
    p.h_int = 0.25 * pow(2.0, -0.5 * k);
    adapt_interface itf = {NULL, phi_cigar, &cell};
    if ((st = adapt_build(macro, &itf, &p, &m))) return die(st);
    fields *F = NULL;
    if ((st = fields_create(m, &F))) return die(st);
    cell.shift = 0.05;
    for (int i = 0; i < FIELD_NP2; i++) fe_interpolate(m, FE_P2, phi_cigar, &cell, F->f[i]);
    for (int i = 0; i < m->nv; i++) F->p[i] = m->x[2 * i];
    fields_report rep;
    if ((st = fields_transfer(F, macro, &p, 1e-4, &rep))) return die(st);
    fprintf(f, "%d %.5f %.5f %d %d\n", rep.nt_new, rep.t_build, rep.t_transfer, fe_ndof(F->m, FE_P2), rep.nt_old);
    fprintf(stderr, "bench_adapt: ntri %7d  adapt %.3f s  transfer %.3f s  (V change %.2e, mass change %.2e)\n",
            rep.nt_new, rep.t_build, rep.t_transfer, rep.V_new / rep.V_old - 1, rep.m_new / rep.m_old - 1);
    fields_destroy(&F);
  }
  if (fclose(f) != 0 || rename(tmp, out) != 0) { fprintf(stderr, "bench_adapt: cannot write %s\n", out); return 1; }
  mesh_destroy(&macro);
  return 0;
}
