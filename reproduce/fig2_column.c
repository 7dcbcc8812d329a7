/* The fluid column of the Fig. 2 channel: why the channel's ends set the cell's speed.
 *
 *   fig2_column OUT.dat RUN_DIR [RUN_DIR ...]
 *
 * For each run (a pfcell output directory: scene.ini, fields.h5) the last stored field step is
 * read and the axis (rho = 0) of the channel is split into the column ahead of the cell, the
 * cell, and the column behind it.  A column is the part of the axis at least COLUMN_GAP from
 * the cell's ends (phi = 1/2 on the axis) and from the channel's ends.  Per column it fits
 * p = a + G z (least squares on the vertices) and takes the mean axis velocity u_axis.  In a
 * straight channel of radius R filled with fluid of viscosity eta_0 a developed (Poiseuille)
 * flow has G = -4 eta_0 u_axis / R^2, so poiseuille = -G R^2 / (4 eta_0 u_axis) is 1 when the
 * column is a Poiseuille column (reported only where |u_axis| > 1e-3, NaN for a column at rest).  dp_cell is the
 * pressure difference the cell holds across itself: the left column's fit at z_left minus the
 * right column's fit at z_right.  The mean flux speed of a column is u_axis / 2.
 *
 * u_cell is the run's cell speed at that time (its timeseries.dat row).
 *
 * The lumped model (comment lines at the end of OUT.dat, when the runs include closed ends and
 * open ends): the cell is a pump with linear curves in the column's axis velocity u,
 *   dp_cell = P0 + k u,   u_cell = U0 + a u,
 * fitted to the closed-end run (u = 0: P0, U0) and the longest open run (k, a), working against
 * a Poiseuille column of length L - l (l the cell's length in that run), dp_cell =
 * -4 eta_0 u (L - l) / R^2.  So u(L) = -P0 / (k + 4 eta_0 (L - l) / R^2), and the model
 * predicts the other open runs (printed against them) and the shortest open channel whose speed
 * changes by less than 1% when its length is doubled.
 *
 * OUT.dat columns (one row per run):
 *   ends length t u_axis_left u_axis_right G_left G_right poiseuille_left poiseuille_right
 *   dp_cell z_left z_right u_cell
 * written atomically (temporary file, then rename). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_h5.h"
#include "mesh.h"
#include "pf_util.h"
#include "scene.h"

#define PATHLEN 1024
#define COLUMN_GAP 1.5 /* distance of a column from a cell end */
#define END_GAP 0.5    /* distance of a column from a channel end */

typedef struct { double z, u, p, phi; } axis_pt;

static int cmp_z(const void *a, const void *b)
{
  double d = ((const axis_pt *)a)->z - ((const axis_pt *)b)->z;
  return (d > 0) - (d < 0);
}

typedef struct { double u_axis, G, a; int n; } column;

#define MAX_RUNS 64
typedef struct {
  scene_ends ends;
  double length, u, dp, l, u_cell, R, eta;
} run_row;

/* Mean u and least-squares line p = a + G z over the points with z in (z0, z1). */
static column fit_column(const axis_pt *P, int n, double z0, double z1)
{
  column c = {NAN, NAN, NAN, 0};
  double su = 0, sz = 0, sp = 0, szz = 0, szp = 0;
  for (int i = 0; i < n; i++) {
    if (P[i].z <= z0 || P[i].z >= z1) continue;
    c.n++;
    su += P[i].u; sz += P[i].z; sp += P[i].p; szz += P[i].z * P[i].z; szp += P[i].z * P[i].p;
  }
  if (c.n < 2) return c;
  double det = c.n * szz - sz * sz;
  c.u_axis = su / c.n;
  if (det <= 0) return c;
  c.G = (c.n * szp - sz * sp) / det;
  c.a = (sp - c.G * sz) / c.n;
  return c;
}

/* u_cell (column 5) of the timeseries.dat row at time t. */
static int read_u_cell(const char *dir, double t, double *u_cell)
{
  int st = PF_OK;
  char path[PATHLEN], line[4096];
  snprintf(path, sizeof path, "%s/timeseries.dat", dir);
  FILE *f = fopen(path, "r");
  PF_CHECK(f, PF_ERR_IO, "cannot open %s", path);
  *u_cell = NAN;
  while (fgets(line, sizeof line, f)) {
    double tr, v, m, u;
    long step;
    if (line[0] == '#' || sscanf(line, "%ld %lf %lf %lf %lf", &step, &tr, &v, &m, &u) != 5) continue;
    if (fabs(tr - t) < 1e-9) *u_cell = u;
  }
  fclose(f);
  PF_CHECK(!isnan(*u_cell), PF_ERR_IO, "%s: no row at t = %g", path, t);
done:
  return st;
}

static int one_run(const char *dir, FILE *out, run_row *row)
{
  int st = PF_OK, nstep = 0, nax = 0;
  mesh *m = NULL;
  double *u = NULL, *p = NULL, *phi = NULL, t = 0;
  axis_pt *P = NULL;
  scene sc;
  char path[PATHLEN];
  snprintf(path, sizeof path, "%s/scene.ini", dir);
  PF_TRY(scene_load(path, &sc));
  snprintf(path, sizeof path, "%s/fields.h5", dir);
  PF_TRY(io_h5_nsteps(path, &nstep));
  PF_CHECK(nstep > 0, PF_ERR_IO, "%s: no field steps", path);
  PF_TRY(io_h5_read_mesh(path, nstep - 1, &t, &m));
  PF_ALLOC(u, m->nv);
  PF_ALLOC(p, m->nv);
  PF_ALLOC(phi, m->nv);
  PF_ALLOC(P, m->nv);
  PF_TRY(io_h5_read_field(path, nstep - 1, "u_z", m, FE_P1, u));
  PF_TRY(io_h5_read_field(path, nstep - 1, "p", m, FE_P1, p));
  PF_TRY(io_h5_read_field(path, nstep - 1, "phi", m, FE_P1, phi));
  for (int i = 0; i < m->nv; i++)
    if (m->x[2 * i + 1] < 1e-12) P[nax++] = (axis_pt){m->x[2 * i], u[i], p[i], phi[i]};
  qsort(P, (size_t)nax, sizeof *P, cmp_z);
  /* the cell's ends: the first and the last phi = 1/2 crossing on the axis */
  double zl = NAN, zr = NAN;
  for (int i = 0; i + 1 < nax; i++) {
    double a = P[i].phi - 0.5, b = P[i + 1].phi - 0.5;
    if (a * b > 0 || a == b) continue;
    double z = P[i].z + (P[i + 1].z - P[i].z) * a / (a - b);
    if (isnan(zl)) zl = z;
    zr = z;
  }
  PF_CHECK(!isnan(zl) && zr > zl, PF_ERR_ARG, "%s: no cell on the axis at t = %g", path, t);
  double z0 = m->geo.z0, z1 = m->geo.z1, R = m->geo.R, eta = sc.model.eta_out;
  PF_CHECK(sc.model.eta_out_left == sc.model.eta_out_right && m->geo.slant_deg == 0, PF_ERR_ARG,
           "%s: the column fit needs a straight channel and a uniform exterior viscosity", dir);
  column L = fit_column(P, nax, z0 + END_GAP, zl - COLUMN_GAP);
  column Rc = fit_column(P, nax, zr + COLUMN_GAP, z1 - END_GAP);
  PF_CHECK(L.n >= 2 && Rc.n >= 2, PF_ERR_ARG, "%s: a column is shorter than two vertices", dir);
  double pl = fabs(L.u_axis) > 1e-3 ? -L.G * R * R / (4 * eta * L.u_axis) : NAN;
  double pr = fabs(Rc.u_axis) > 1e-3 ? -Rc.G * R * R / (4 * eta * Rc.u_axis) : NAN;
  double dp = (L.a + L.G * zl) - (Rc.a + Rc.G * zr), u_cell = NAN;
  PF_TRY(read_u_cell(dir, t, &u_cell));
  fprintf(out, "%s %g %g %.8e %.8e %.8e %.8e %.6f %.6f %.6e %.6f %.6f %.8e\n", scene_ends_name(sc.boundary.ends),
          z1 - z0, t, L.u_axis, Rc.u_axis, L.G, Rc.G, pl, pr, dp, zl, zr, u_cell);
  *row = (run_row){sc.boundary.ends, z1 - z0, 0.5 * (L.u_axis + Rc.u_axis), dp, zr - zl, u_cell, R, eta};
done:
  free(u); free(p); free(phi); free(P);
  mesh_destroy(&m);
  return st;
}

/* The lumped pump-and-column model of the header, as comment lines. */
static void lumped_model(FILE *out, const run_row *r, int n)
{
  int ic = -1, io = -1;
  for (int i = 0; i < n; i++) {
    if (r[i].ends == SCENE_ENDS_CLOSED && ic < 0) ic = i;
    if (r[i].ends == SCENE_ENDS_OPEN && (io < 0 || r[i].length > r[io].length)) io = i;
  }
  if (ic < 0 || io < 0 || fabs(r[io].u) < 1e-3) return;
  const run_row *o = &r[io];
  double P0 = r[ic].dp, U0 = r[ic].u_cell, k = (o->dp - P0) / o->u, a = (o->u_cell - U0) / o->u;
  double c = 4 * o->eta / (o->R * o->R), l = o->l;
#define MODEL_U(L) (U0 - a * P0 / (k + c * ((L) - l)))
  fprintf(out, "# lumped model, fitted to closed ends (length %g) and open ends (length %g):\n"
               "#   dp_cell = %.4f + %.4f u_axis, u_cell = %.5f + %.5f u_axis, column length L - %.4f\n",
          r[ic].length, o->length, P0, k, U0, a, l);
  for (int i = 0; i < n; i++) {
    if (r[i].ends != SCENE_ENDS_OPEN || i == io) continue;
    double u = -P0 / (k + c * (r[i].length - l)), U = MODEL_U(r[i].length);
    fprintf(out, "#   predicts open length %g: u_axis %.5f (run %.5f, %.2g off), u_cell %.5f (run %.5f, %.2g off)\n",
            r[i].length, u, r[i].u, fabs(u - r[i].u) / fabs(r[i].u), U, r[i].u_cell,
            fabs(U - r[i].u_cell) / fabs(r[i].u_cell));
  }
  /* the shortest length L (to 0.1%) at which doubling L changes u_cell by less than 1% */
  double L = 2 * l;
  while (L < 1e9 && fabs(MODEL_U(L) - MODEL_U(2 * L)) >= 0.01 * fabs(MODEL_U(2 * L))) L *= 1.001;
  fprintf(out, "#   doubling an open channel changes u_cell by less than 1%% for L > %.0f; there u_cell = %.5f, "
               "%.2g from the closed-end %.5f\n",
          L, MODEL_U(L), fabs(MODEL_U(L) - U0) / fabs(U0), U0);
#undef MODEL_U
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: fig2_column OUT.dat RUN_DIR [RUN_DIR ...]\n");
    return 2;
  }
  char tmp[PATHLEN];
  FILE *out = pf_atomic_open(argv[1], tmp, sizeof tmp);
  if (!out) { perror(argv[1]); return 1; }
  fprintf(out, "# The fluid column of the channel on the axis, at each run's last field step (reproduce/fig2_column.c)\n"
               "# u_axis: mean axis velocity of the column left/right of the cell (>= %g from the cell's ends, >= %g from the channel's);\n"
               "# G: least-squares dp/dz there; poiseuille = -G R^2 / (4 eta_0 u_axis), 1 for a Poiseuille column;\n"
               "# dp_cell = p_left(z_left) - p_right(z_right) from the two fits\n"
               "# u_cell: the cell speed at t (timeseries.dat)\n"
               "# ends length t u_axis_left u_axis_right G_left G_right poiseuille_left poiseuille_right dp_cell z_left z_right u_cell\n",
          COLUMN_GAP, END_GAP);
  if (argc - 2 > MAX_RUNS) {
    fprintf(stderr, "fig2_column: at most %d runs\n", MAX_RUNS);
    return 2;
  }
  run_row rows[MAX_RUNS];
  for (int i = 2; i < argc; i++)
    if (one_run(argv[i], out, &rows[i - 2]) != PF_OK) {
      fprintf(stderr, "fig2_column: %s\n", pf_error_message());
      fclose(out);
      remove(tmp);
      return 1;
    }
  lumped_model(out, rows, argc - 2);
  if (pf_atomic_commit(out, tmp, argv[1]) != PF_OK) {
    fprintf(stderr, "fig2_column: %s\n", pf_error_message());
    return 1;
  }
  return 0;
}
