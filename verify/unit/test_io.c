/* io_h5: a series of 3 steps on two different channel meshes with a P2 field (the interpolant of
 * a quadratic) and a P1 field, read back exactly; the tri6 ordering checked geometrically
 * (slot 3 is the midpoint of slots 0 and 1, ...); the XDMF text; error paths and cleanup.
 * Restarts: reopening a series for appending (dropping the steps after the checkpoint, also in
 * a layout-1 file), and extra datasets written next to the steps. */
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fe.h"
#include "io_h5.h"
#include "pf_util.h"
#include "unit.h"

typedef struct {
  char dir[64], h5[96], xdmf[96];
} tmp_files;

static void tmp_make(tmp_files *T)
{
  snprintf(T->dir, sizeof T->dir, "/tmp/pfcell_io_XXXXXX");
  ck_assert_ptr_nonnull(mkdtemp(T->dir));
  snprintf(T->h5, sizeof T->h5, "%s/fields.h5", T->dir);
  snprintf(T->xdmf, sizeof T->xdmf, "%s/fields.xdmf", T->dir);
}

static void tmp_remove(const tmp_files *T)
{
  remove(T->h5);
  remove(T->xdmf);
  rmdir(T->dir);
}

/* phi = 1 + 2 z - rho + c (z^2 / 2 + 0.3 z rho - 0.7 rho^2): in P2, so its interpolant is exact. */
static double quadratic(const double *x, void *ctx)
{
  double c = *(const double *)ctx, z = x[0], r = x[1];
  return 1 + 2 * z - r + c * (0.5 * z * z + 0.3 * z * r - 0.7 * r * r);
}

static double linear(const double *x, void *ctx) { return *(const double *)ctx * (3 * x[0] - x[1]) + 0.125; }

/* Three steps: mesh A, mesh B, mesh A again, at times 0, 0.25, 0.5. */
enum { NSTEP = 3 };
typedef struct {
  mesh *m[2];
  double *phi[NSTEP], *p[NSTEP], time[NSTEP];
} series;

static const mesh *step_mesh(const series *S, int k) { return S->m[k % 2]; }

static void series_make(series *S)
{
  S->m[0] = unit_channel(0, 2, 1, 0, 4, 2);
  S->m[1] = unit_channel(-1, 3, 0.5, 5, 6, 3);
  for (int k = 0; k < NSTEP; k++) {
    const mesh *m = step_mesh(S, k);
    double c = 1.0 + k;
    S->time[k] = 0.25 * k;
    S->phi[k] = malloc(sizeof(double) * (size_t)fe_ndof(m, FE_P2));
    S->p[k] = malloc(sizeof(double) * (size_t)fe_ndof(m, FE_P1));
    ck_assert(S->phi[k] && S->p[k]);
    fe_interpolate(m, FE_P2, quadratic, &c, S->phi[k]);
    fe_interpolate(m, FE_P1, linear, &c, S->p[k]);
  }
}

static void series_free(series *S)
{
  for (int k = 0; k < NSTEP; k++) {
    free(S->phi[k]);
    free(S->p[k]);
  }
  mesh_destroy(&S->m[0]);
  mesh_destroy(&S->m[1]);
}

static const char *const NAMES[2] = {"phi", "p"};
static const fe_order ORDERS[2] = {FE_P2, FE_P1};

static int write_one(io_h5 *w, const series *S, int k)
{
  const double *data[2] = {S->phi[k], S->p[k]};
  return io_h5_write_step(w, S->time[k], step_mesh(S, k), 2, NAMES, ORDERS, data);
}

static void write_series(const tmp_files *T, const series *S)
{
  io_h5 *w = NULL;
  int st = io_h5_create(T->h5, T->xdmf, &w);
  ck_assert_msg(st == PF_OK, "%s", pf_error_message());
  for (int k = 0; k < NSTEP; k++) {
    st = write_one(w, S, k);
    ck_assert_msg(st == PF_OK, "%s", pf_error_message());
    ck_assert_int_eq(io_h5_nsteps_written(w), k + 1);
  }
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  ck_assert_ptr_null(w);
}

static char *slurp(const char *path)
{
  FILE *fp = fopen(path, "rb");
  ck_assert_msg(fp != NULL, "cannot open %s", path);
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  rewind(fp);
  char *s = malloc((size_t)n + 1);
  ck_assert_ptr_nonnull(s);
  ck_assert_int_eq(fread(s, 1, (size_t)n, fp), n);
  s[n] = '\0';
  fclose(fp);
  return s;
}

static int count_str(const char *hay, const char *needle)
{
  int n = 0;
  for (const char *p = hay; (p = strstr(p, needle)) != NULL; p += strlen(needle)) n++;
  return n;
}

START_TEST(test_io_roundtrip)
{
  tmp_files T;
  series S;
  tmp_make(&T);
  series_make(&S);
  write_series(&T, &S);
  int nstep = -1;
  ck_assert_int_eq(io_h5_nsteps(T.h5, &nstep), PF_OK);
  ck_assert_int_eq(nstep, NSTEP);
  for (int k = 0; k < NSTEP; k++) {
    const mesh *m0 = step_mesh(&S, k);
    mesh *m = NULL;
    double time = -1;
    int st = io_h5_read_mesh(T.h5, k, &time, &m);
    ck_assert_msg(st == PF_OK, "%s", pf_error_message());
    ck_assert(time == S.time[k]);
    ck_assert_int_eq(m->nv, m0->nv);
    ck_assert_int_eq(m->nt, m0->nt);
    ck_assert_int_eq(m->ne, m0->ne);
    ck_assert(memcmp(m->x, m0->x, sizeof(double) * 2 * (size_t)m0->nv) == 0);
    ck_assert(memcmp(m->tv, m0->tv, sizeof(int) * 3 * (size_t)m0->nt) == 0);
    ck_assert(memcmp(&m->geo, &m0->geo, sizeof m->geo) == 0);
    ck_assert_int_eq(mesh_check(m), PF_OK);

    int n2 = fe_ndof(m, FE_P2), nv = m->nv;
    double *u = malloc(sizeof(double) * (size_t)n2);
    ck_assert_ptr_nonnull(u);
    ck_assert_int_eq(io_h5_read_field(T.h5, k, "phi", m, FE_P2, u), PF_OK);
    ck_assert(unit_maxdiff(n2, u, S.phi[k]) == 0.0);
    ck_assert_int_eq(io_h5_read_field(T.h5, k, "p", m, FE_P1, u), PF_OK);
    ck_assert(unit_maxdiff(nv, u, S.p[k]) == 0.0);
    /* the P1 field at the P2 nodes: midpoint = mean of the end values */
    ck_assert_int_eq(io_h5_read_field(T.h5, k, "p", m, FE_P2, u), PF_OK);
    ck_assert(unit_maxdiff(nv, u, S.p[k]) == 0.0);
    for (int e = 0; e < m->ne; e++)
      ck_assert(u[nv + e] == 0.5 * (S.p[k][m->ev[2 * e]] + S.p[k][m->ev[2 * e + 1]]));
    free(u);

    /* raw datasets: nodes in dof order, tri6 in XDMF order */
    char name[64];
    int rows = 0, cols = 0;
    double *nodes = NULL, *tri6 = NULL, x[2];
    snprintf(name, sizeof name, "/step_%06d/nodes", k);
    ck_assert_int_eq(io_h5_read_array(T.h5, name, &rows, &cols, &nodes), PF_OK);
    ck_assert_int_eq(rows, n2);
    ck_assert_int_eq(cols, 2);
    for (int i = 0; i < n2; i++) {
      fe_dof_coord(m0, FE_P2, i, x);
      ck_assert(nodes[2 * i] == x[0] && nodes[2 * i + 1] == x[1]);
    }
    snprintf(name, sizeof name, "/step_%06d/tri6", k);
    ck_assert_int_eq(io_h5_read_array(T.h5, name, &rows, &cols, &tri6), PF_OK);
    ck_assert_int_eq(rows, m->nt);
    ck_assert_int_eq(cols, 6);
    for (int t = 0; t < m->nt; t++) {
      const double *c = tri6 + 6 * t;
      for (int s = 0; s < 3; s++) {
        ck_assert(c[s] == m0->tv[3 * t + s]);
        int a = (int)c[s], b = (int)c[(s + 1) % 3], mid = (int)c[3 + s]; /* slot 3 + s: mid(s, s + 1) */
        ck_assert(mid >= nv && mid < n2);
        for (int j = 0; j < 2; j++) ck_assert(nodes[2 * mid + j] == 0.5 * (nodes[2 * a + j] + nodes[2 * b + j]));
      }
    }
    free(nodes);
    free(tri6);
    mesh_destroy(&m);
  }
  series_free(&S);
  tmp_remove(&T);
}
END_TEST

START_TEST(test_io_xdmf)
{
  tmp_files T;
  series S;
  char want[256];
  tmp_make(&T);
  series_make(&S);
  io_h5 *w = NULL;
  ck_assert_int_eq(io_h5_create(T.h5, T.xdmf, &w), PF_OK);
  char *x = slurp(T.xdmf); /* an empty collection right away */
  ck_assert_int_eq(count_str(x, "<Grid "), 1);
  free(x);
  ck_assert_int_eq(write_one(w, &S, 0), PF_OK);
  x = slurp(T.xdmf); /* rewritten after each step */
  ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), 1);
  free(x);
  for (int k = 1; k < NSTEP; k++) ck_assert_int_eq(write_one(w, &S, k), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);

  x = slurp(T.xdmf);
  ck_assert_ptr_nonnull(strstr(x, "<Xdmf Version=\"3.0\""));
  ck_assert_ptr_nonnull(strstr(x, "CollectionType=\"Temporal\""));
  ck_assert_int_eq(count_str(x, "<Grid "), NSTEP + 1);
  ck_assert_int_eq(count_str(x, "</Grid>"), NSTEP + 1);
  ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), NSTEP);
  ck_assert_int_eq(count_str(x, "TopologyType=\"Triangle_6\""), NSTEP);
  ck_assert_int_eq(count_str(x, "<DataItem "), 4 * NSTEP);
  ck_assert_int_eq(count_str(x, "</DataItem>"), 4 * NSTEP);
  ck_assert_ptr_null(strstr(x, T.dir)); /* the HDF5 file is named without directories */
  ck_assert_ptr_nonnull(strstr(x, "</Xdmf>\n"));
  for (int k = 0; k < NSTEP; k++) {
    const mesh *m = step_mesh(&S, k);
    snprintf(want, sizeof want, "<Grid Name=\"step_%06d\" GridType=\"Uniform\">\n        <Time Value=\"%g\"/>\n"
             "        <Topology TopologyType=\"Triangle_6\" NumberOfElements=\"%d\">", k, S.time[k], m->nt);
    ck_assert_msg(strstr(x, want), "missing: %s", want);
    snprintf(want, sizeof want, "Dimensions=\"%d 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
             "fields.h5:/step_%06d/nodes<", m->nv + m->ne, k);
    ck_assert_msg(strstr(x, want), "missing: %s", want);
    const char *dsets[3] = {"tri6", "phi", "p"};
    for (int j = 0; j < 3; j++) {
      snprintf(want, sizeof want, ">fields.h5:/step_%06d/%s</DataItem>", k, dsets[j]);
      ck_assert_msg(strstr(x, want), "missing: %s", want);
    }
  }
  free(x);
  char tmp[128];
  snprintf(tmp, sizeof tmp, "%s.tmp", T.xdmf);
  ck_assert_int_ne(access(tmp, F_OK), 0);
  series_free(&S);
  tmp_remove(&T);
}
END_TEST

START_TEST(test_io_errors)
{
  io_h5 *w = (io_h5 *)&w; /* must be reset to NULL on failure */
  const char *bad = "/nonexistent_pfcell_dir/fields.h5";
  ck_assert_int_eq(io_h5_create(bad, "/nonexistent_pfcell_dir/fields.xdmf", &w), PF_ERR_IO);
  ck_assert_ptr_null(w);
  ck_assert_msg(strstr(pf_error_message(), bad), "message does not name the path: %s", pf_error_message());
  ck_assert_int_eq(io_h5_create("a/fields.h5", "b/fields.xdmf", &w), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_create("a/", "a/fields.xdmf", &w), PF_ERR_ARG);

  int n = -1;
  ck_assert_int_eq(io_h5_nsteps(bad, &n), PF_ERR_IO);
  ck_assert_ptr_nonnull(strstr(pf_error_message(), bad));
  mesh *m = NULL;
  ck_assert_int_eq(io_h5_read_mesh(bad, 0, NULL, &m), PF_ERR_IO);
  ck_assert_ptr_null(m);

  ck_assert_int_eq(io_h5_close(NULL), PF_OK);
  w = NULL;
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
}
END_TEST

/* Bad field lists are rejected before anything is written, and the writer stays usable; a
 * missing dataset is named in the message. */
START_TEST(test_io_bad_fields)
{
  tmp_files T;
  series S;
  tmp_make(&T);
  series_make(&S);
  io_h5 *w = NULL;
  ck_assert_int_eq(io_h5_create(T.h5, T.xdmf, &w), PF_OK);
  const double *data[2] = {S.phi[0], S.phi[0]};
  const char *bad_names[][2] = {{"a/b", "p"}, {"nodes", "p"}, {"phi", "phi"}, {"", "p"}};
  for (int j = 0; j < 4; j++)
    ck_assert_int_eq(io_h5_write_step(w, 0, S.m[0], 2, bad_names[j], ORDERS, data), PF_ERR_ARG);
  const fe_order bad_order[2] = {FE_P2, (fe_order)3};
  ck_assert_int_eq(io_h5_write_step(w, 0, S.m[0], 2, NAMES, bad_order, data), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_step(w, NAN, S.m[0], 2, NAMES, ORDERS, data), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_step(w, 0, NULL, 2, NAMES, ORDERS, data), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_nsteps_written(w), 0);
  ck_assert_int_eq(io_h5_write_step(w, 1.5, S.m[0], 0, NULL, NULL, NULL), PF_OK);
  ck_assert_int_eq(write_one(w, &S, 0), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);

  int n = -1;
  ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
  ck_assert_int_eq(n, 2);
  mesh *m = NULL;
  double t = 0;
  ck_assert_int_eq(io_h5_read_mesh(T.h5, 0, &t, &m), PF_OK);
  ck_assert(t == 1.5);
  double *u = malloc(sizeof(double) * (size_t)fe_ndof(m, FE_P2));
  ck_assert_ptr_nonnull(u);
  ck_assert_int_eq(io_h5_read_field(T.h5, 0, "phi", m, FE_P2, u), PF_ERR_IO); /* step 0 has no fields */
  ck_assert_msg(strstr(pf_error_message(), "/step_000000/phi"), "%s", pf_error_message());
  ck_assert_int_eq(io_h5_read_field(T.h5, 1, "phi", m, FE_P2, u), PF_OK);
  ck_assert_int_eq(io_h5_read_field(T.h5, 1, "phi", S.m[1], FE_P2, u), PF_ERR_ARG); /* wrong mesh */
  free(u);
  mesh_destroy(&m);
  series_free(&S);
  tmp_remove(&T);
}
END_TEST

/* Make every allocation of create / write / close fail in turn: a clean PF_ERR_MEM each time,
 * no leak (under ASan or valgrind), and the XDMF never lists more steps than the file holds. */
START_TEST(test_io_alloc_fail)
{
  tmp_files T;
  series S;
  tmp_make(&T);
  series_make(&S);
  int done = 0;
  for (long k = 1; k < 200 && !done; k++) {
    io_h5 *w = NULL;
    pf_alloc_fail_after(k);
    int st = io_h5_create(T.h5, T.xdmf, &w);
    for (int j = 0; j < 2 && st == PF_OK; j++) st = write_one(w, &S, j);
    pf_alloc_fail_after(0);
    ck_assert_msg(st == PF_OK || st == PF_ERR_MEM, "k = %ld: status %d: %s", k, st, pf_error_message());
    if (w) {
      int nw = io_h5_nsteps_written(w), n = -1;
      ck_assert_int_eq(io_h5_close(&w), PF_OK);
      ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
      ck_assert_int_eq(n, nw);
      char *x = slurp(T.xdmf);
      ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), nw);
      free(x);
    }
    done = st == PF_OK;
  }
  ck_assert_msg(done, "create + 2 steps never succeeded");
  series_free(&S);
  tmp_remove(&T);
}
END_TEST

/* ---- restarts ---- */

/* XDMF grid of step k in x: its time, and the names of its Attribute elements joined by ' '. */
static double grid_info(const char *x, int k, char *names, size_t n)
{
  char tag[64];
  snprintf(tag, sizeof tag, "<Grid Name=\"step_%06d\"", k);
  const char *g = strstr(x, tag), *end = g ? strstr(g, "</Grid>") : NULL, *a = g;
  ck_assert_msg(g && end, "no grid %s", tag);
  names[0] = '\0';
  while ((a = strstr(a, "<Attribute Name=\"")) != NULL && a < end) {
    a += strlen("<Attribute Name=\"");
    size_t len = strcspn(a, "\""), used = strlen(names);
    ck_assert(used + len + 2 < n);
    snprintf(names + used, n - used, "%s%.*s", used ? " " : "", (int)len, a);
  }
  const char *t = strstr(g, "<Time Value=\"");
  ck_assert(t && t < end);
  return strtod(t + strlen("<Time Value=\""), NULL);
}

/* A run that is restarted: steps j = 0..3 at times 0, 0.1, 0.2, 0.3, then (after a restart
 * from the checkpoint at 0.15) j = 4, 5 at 0.2, 0.25.  Step j is on mesh j % 2 with phi and p
 * scaled by 1 + j; even j writes (phi, p), odd j writes (p, phi): not in name order. */
enum { NRUN = 6 };
static const double RUN_TIME[NRUN] = {0, 0.1, 0.2, 0.3, 0.2, 0.25};
typedef struct {
  mesh *m[2];
  double *phi[NRUN], *p[NRUN];
} run;

static void run_make(run *R)
{
  R->m[0] = unit_channel(0, 2, 1, 0, 4, 2);
  R->m[1] = unit_channel(-1, 3, 0.5, 5, 6, 3);
  for (int j = 0; j < NRUN; j++) {
    const mesh *m = R->m[j % 2];
    double c = 1.0 + j;
    R->phi[j] = malloc(sizeof(double) * (size_t)fe_ndof(m, FE_P2));
    R->p[j] = malloc(sizeof(double) * (size_t)fe_ndof(m, FE_P1));
    ck_assert(R->phi[j] && R->p[j]);
    fe_interpolate(m, FE_P2, quadratic, &c, R->phi[j]);
    fe_interpolate(m, FE_P1, linear, &c, R->p[j]);
  }
}

static void run_free(run *R)
{
  for (int j = 0; j < NRUN; j++) {
    free(R->phi[j]);
    free(R->p[j]);
  }
  mesh_destroy(&R->m[0]);
  mesh_destroy(&R->m[1]);
}

static const char *run_fields(int j) { return j % 2 ? "p phi" : "phi p"; }

static int run_write(io_h5 *w, const run *R, int j)
{
  static const char *const names[2][2] = {{"phi", "p"}, {"p", "phi"}};
  static const fe_order orders[2][2] = {{FE_P2, FE_P1}, {FE_P1, FE_P2}};
  const double *const data[2][2] = {{R->phi[j], R->p[j]}, {R->p[j], R->phi[j]}};
  return io_h5_write_step(w, RUN_TIME[j], R->m[j % 2], 2, names[j % 2], orders[j % 2], data[j % 2]);
}

/* Step k of the file is run step j: time, mesh and both fields exactly. */
static void run_check_step(const char *h5, int k, const run *R, int j)
{
  mesh *m = NULL;
  double time = -1;
  int st = io_h5_read_mesh(h5, k, &time, &m);
  ck_assert_msg(st == PF_OK, "%s", pf_error_message());
  ck_assert(time == RUN_TIME[j]);
  ck_assert_int_eq(m->nv, R->m[j % 2]->nv);
  ck_assert(memcmp(m->x, R->m[j % 2]->x, sizeof(double) * 2 * (size_t)m->nv) == 0);
  double *u = malloc(sizeof(double) * (size_t)fe_ndof(m, FE_P2));
  ck_assert_ptr_nonnull(u);
  ck_assert_int_eq(io_h5_read_field(h5, k, "phi", m, FE_P2, u), PF_OK);
  ck_assert(unit_maxdiff(fe_ndof(m, FE_P2), u, R->phi[j]) == 0.0);
  ck_assert_int_eq(io_h5_read_field(h5, k, "p", m, FE_P1, u), PF_OK);
  ck_assert(unit_maxdiff(m->nv, u, R->p[j]) == 0.0);
  free(u);
  mesh_destroy(&m);
}

/* The XDMF lists exactly the run steps js[0..n-1], with their times and fields in write order. */
static void run_check_xdmf(const char *xdmf, int n, const int *js)
{
  char names[128];
  char *x = slurp(xdmf);
  ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), n);
  ck_assert_int_eq(count_str(x, "</Grid>"), n + 1);
  for (int k = 0; k < n; k++) {
    ck_assert(grid_info(x, k, names, sizeof names) == RUN_TIME[js[k]]);
    ck_assert_str_eq(names, run_fields(js[k]));
  }
  free(x);
}

START_TEST(test_io_append)
{
  static const int before[2] = {0, 1}, after[4] = {0, 1, 4, 5};
  tmp_files T;
  run R;
  io_h5 *w = NULL;
  int n = -1;
  tmp_make(&T);
  run_make(&R);
  ck_assert_int_eq(io_h5_create(T.h5, T.xdmf, &w), PF_OK);
  for (int j = 0; j < 4; j++) ck_assert_int_eq(run_write(w, &R, j), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);

  int st = io_h5_open_append(T.h5, T.xdmf, 0.15, &w);
  ck_assert_msg(st == PF_OK, "%s", pf_error_message());
  ck_assert_int_eq(io_h5_nsteps_written(w), 2);
  run_check_xdmf(T.xdmf, 2, before); /* rewritten at once: steps 2, 3 are gone */
  for (int j = 4; j < NRUN; j++) ck_assert_int_eq(run_write(w, &R, j), PF_OK);
  ck_assert_int_eq(io_h5_nsteps_written(w), 4);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);

  ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
  ck_assert_int_eq(n, 4);
  for (int k = 0; k < 4; k++) run_check_step(T.h5, k, &R, after[k]);
  run_check_xdmf(T.xdmf, 4, after);

  /* t_keep beyond the last step keeps all; below the first drops all */
  ck_assert_int_eq(io_h5_open_append(T.h5, T.xdmf, INFINITY, &w), PF_OK);
  ck_assert_int_eq(io_h5_nsteps_written(w), 4);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  run_check_xdmf(T.xdmf, 4, after);
  ck_assert_int_eq(io_h5_open_append(T.h5, T.xdmf, -1, &w), PF_OK);
  ck_assert_int_eq(io_h5_nsteps_written(w), 0);
  ck_assert_int_eq(run_write(w, &R, 1), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
  ck_assert_int_eq(n, 1);
  run_check_step(T.h5, 0, &R, 1);
  run_check_xdmf(T.xdmf, 1, before + 1);
  run_free(&R);
  tmp_remove(&T);
}
END_TEST

START_TEST(test_io_append_missing)
{
  tmp_files T;
  run R;
  io_h5 *w = NULL;
  int n = -1;
  tmp_make(&T);
  run_make(&R);
  int st = io_h5_open_append(T.h5, T.xdmf, 1.0, &w);
  ck_assert_msg(st == PF_OK, "%s", pf_error_message());
  ck_assert_int_eq(io_h5_nsteps_written(w), 0);
  run_check_xdmf(T.xdmf, 0, NULL);
  ck_assert_int_eq(run_write(w, &R, 0), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
  ck_assert_int_eq(n, 1);
  run_check_step(T.h5, 0, &R, 0);
  run_free(&R);
  tmp_remove(&T);
}
END_TEST

/* Root attribute io_h5_version of an HDF5 file: read (set = 0) or written (set = 1). */
static int h5_version(const char *path, int set, int v)
{
  hid_t f = H5Fopen(path, set ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  ck_assert(f >= 0);
  if (set) {
    hid_t s = H5Screate(H5S_SCALAR), a = H5Acreate2(f, "io_h5_version", H5T_STD_I32LE, s, H5P_DEFAULT, H5P_DEFAULT);
    ck_assert(s >= 0 && a >= 0 && H5Awrite(a, H5T_NATIVE_INT, &v) >= 0);
    H5Aclose(a);
    H5Sclose(s);
  } else {
    ck_assert(H5LTget_attribute_int(f, "/", "io_h5_version", &v) >= 0);
  }
  ck_assert(H5Fclose(f) >= 0);
  return v;
}

/* dst: the steps of the io_h5 file src in layout 1, as written before version 2 (the step
 * groups do not track the order in which their links were created). */
static void make_layout1(const char *src, const char *dst)
{
  static const char *attrs[] = {"time", "z0", "z1", "R", "slant_deg"};
  static const char *dsets[] = {"nodes", "tri6", "vertices", "triangles", "phi", "p"};
  int n = 0;
  ck_assert_int_eq(io_h5_nsteps(src, &n), PF_OK);
  hid_t fs = H5Fopen(src, H5F_ACC_RDONLY, H5P_DEFAULT), fd = H5Fcreate(dst, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t sc = H5Screate(H5S_SCALAR);
  ck_assert(fs >= 0 && fd >= 0 && sc >= 0);
  for (int k = 0; k < n; k++) {
    char g[32];
    snprintf(g, sizeof g, "step_%06d", k);
    hid_t gs = H5Gopen2(fs, g, H5P_DEFAULT), gd = H5Gcreate2(fd, g, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ck_assert(gs >= 0 && gd >= 0);
    for (int i = 0; i < 5; i++) {
      double v = 0;
      hid_t ad = H5Acreate2(gd, attrs[i], H5T_IEEE_F64LE, sc, H5P_DEFAULT, H5P_DEFAULT);
      ck_assert(ad >= 0 && H5LTget_attribute_double(gs, ".", attrs[i], &v) >= 0);
      ck_assert(H5Awrite(ad, H5T_NATIVE_DOUBLE, &v) >= 0);
      H5Aclose(ad);
    }
    for (int i = 0; i < 6; i++) ck_assert(H5Ocopy(gs, dsets[i], gd, dsets[i], H5P_DEFAULT, H5P_DEFAULT) >= 0);
    H5Gclose(gs);
    H5Gclose(gd);
  }
  H5Sclose(sc);
  H5Fclose(fs);
  ck_assert(H5Fclose(fd) >= 0);
  h5_version(dst, 1, 1);
}

/* A layout-1 file lists its old fields in name order (p before phi), its new ones in write
 * order, and keeps version 1, which promises nothing about the order of the old steps. */
START_TEST(test_io_append_layout1)
{
  tmp_files T;
  run R;
  io_h5 *w = NULL;
  char names[128], v2[128];
  tmp_make(&T);
  run_make(&R);
  snprintf(v2, sizeof v2, "%s/v2.h5", T.dir);
  ck_assert_int_eq(io_h5_create(v2, T.xdmf, &w), PF_OK);
  for (int j = 0; j < 3; j++) ck_assert_int_eq(run_write(w, &R, j), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  ck_assert_int_eq(h5_version(v2, 0, 0), 2);
  make_layout1(v2, T.h5);
  remove(v2);

  int st = io_h5_open_append(T.h5, T.xdmf, 0.15, &w);
  ck_assert_msg(st == PF_OK, "%s", pf_error_message());
  ck_assert_int_eq(io_h5_nsteps_written(w), 2);
  ck_assert_int_eq(run_write(w, &R, 4), PF_OK);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  char *x = slurp(T.xdmf);
  ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), 3);
  for (int k = 0; k < 2; k++) {
    ck_assert(grid_info(x, k, names, sizeof names) == RUN_TIME[k]);
    ck_assert_str_eq(names, "p phi");
  }
  ck_assert(grid_info(x, 2, names, sizeof names) == RUN_TIME[4]);
  ck_assert_str_eq(names, "phi p");
  free(x);
  ck_assert_int_eq(h5_version(T.h5, 0, 0), 1);
  run_check_step(T.h5, 0, &R, 0);
  run_check_step(T.h5, 1, &R, 1);
  run_check_step(T.h5, 2, &R, 4);
  run_free(&R);
  tmp_remove(&T);
}
END_TEST

START_TEST(test_io_array)
{
  tmp_files T;
  series S;
  io_h5 *w = NULL;
  int rows = 0, cols = 0, n = -1;
  double *a = NULL, state[5] = {0.125, 42, -1.5e-7, 3, PF_PI}, mat[12];
  for (int i = 0; i < 12; i++) mat[i] = 0.5 * i - 2;
  tmp_make(&T);
  series_make(&S);
  write_series(&T, &S);
  ck_assert_int_eq(io_h5_write_array(T.h5, "/state/scalars", 5, 1, state), PF_OK); /* makes /state */
  ck_assert_int_eq(io_h5_write_array(T.h5, "matrix", 3, 4, mat), PF_OK);
  ck_assert_int_eq(io_h5_read_array(T.h5, "/state/scalars", &rows, &cols, &a), PF_OK);
  ck_assert(rows == 5 && cols == 1 && memcmp(a, state, sizeof state) == 0);
  free(a);
  ck_assert_int_eq(io_h5_read_array(T.h5, "/matrix", &rows, &cols, &a), PF_OK);
  ck_assert(rows == 3 && cols == 4 && memcmp(a, mat, sizeof mat) == 0);
  free(a);
  /* replaced, with another shape */
  ck_assert_int_eq(io_h5_write_array(T.h5, "/state/scalars", 2, 6, mat), PF_OK);
  ck_assert_int_eq(io_h5_read_array(T.h5, "/state/scalars", &rows, &cols, &a), PF_OK);
  ck_assert(rows == 2 && cols == 6 && memcmp(a, mat, sizeof mat) == 0);
  free(a);

  /* never into the step groups, never over a group, never an empty shape */
  ck_assert_int_eq(io_h5_write_array(T.h5, "/step_000001/phi", 1, 1, state), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_array(T.h5, "step_000003", 1, 1, state), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_array(T.h5, "/state", 1, 1, state), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_array(T.h5, "/x", 0, 1, state), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_array(T.h5, "/x/", 1, 1, state), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_array(T.h5, "/x", 1, 1, NULL), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_write_array(T.h5, "/matrix/x", 1, 1, state), PF_ERR_IO); /* below a dataset */
  ck_assert_int_eq(io_h5_write_array(T.h5, "/step_state", 1, 1, state), PF_OK);    /* not a step */
  char missing[128];
  snprintf(missing, sizeof missing, "%s/missing.h5", T.dir);
  ck_assert_int_eq(io_h5_write_array(missing, "/x", 1, 1, state), PF_ERR_IO);
  ck_assert_msg(strstr(pf_error_message(), missing), "%s", pf_error_message());

  /* the steps are untouched, and appending ignores the extra datasets */
  ck_assert_int_eq(io_h5_read_array(T.h5, "/state/scalars", &rows, &cols, &a), PF_OK);
  ck_assert(rows == 2 && cols == 6);
  free(a);
  ck_assert_int_eq(io_h5_open_append(T.h5, T.xdmf, INFINITY, &w), PF_OK);
  ck_assert_int_eq(io_h5_nsteps_written(w), NSTEP);
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
  ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
  ck_assert_int_eq(n, NSTEP);
  series_free(&S);
  tmp_remove(&T);
}
END_TEST

/* open_append fails with PF_ERR_IO naming the file, sets *out = NULL, and changes nothing. */
static void append_fails(const char *h5, const char *xdmf, double t_keep, const char *msg)
{
  io_h5 *w = (io_h5 *)&w;
  ck_assert_int_eq(io_h5_open_append(h5, xdmf, t_keep, &w), PF_ERR_IO);
  ck_assert_ptr_null(w);
  ck_assert_msg(strstr(pf_error_message(), h5), "message does not name %s: %s", h5, pf_error_message());
  ck_assert_msg(!msg || strstr(pf_error_message(), msg), "message lacks \"%s\": %s", msg, pf_error_message());
}

START_TEST(test_io_append_errors)
{
  tmp_files T;
  series S;
  char path[128], xdmf[128];
  io_h5 *w = (io_h5 *)&w;
  int n = -1;
  tmp_make(&T);
  series_make(&S);
  /* directories that cannot hold the files */
  append_fails("/nonexistent_pfcell_dir/fields.h5", "/nonexistent_pfcell_dir/fields.xdmf", 1, NULL);
  snprintf(path, sizeof path, "%s/plain/fields.h5", T.dir); /* "plain" is a file: even root cannot */
  snprintf(xdmf, sizeof xdmf, "%s/plain/fields.xdmf", T.dir);
  snprintf(T.h5, sizeof T.h5, "%s/plain", T.dir);
  FILE *fp = fopen(T.h5, "w");
  ck_assert_ptr_nonnull(fp);
  fputs("not an HDF5 file\n", fp);
  fclose(fp);
  append_fails(path, xdmf, 1, NULL);
  if (geteuid() != 0) { /* permissions do not stop root */
    ck_assert_int_eq(chmod(T.dir, 0500), 0);
    snprintf(path, sizeof path, "%s/new.h5", T.dir);
    snprintf(xdmf, sizeof xdmf, "%s/new.xdmf", T.dir);
    append_fails(path, xdmf, 1, NULL);
    ck_assert_int_eq(chmod(T.dir, 0700), 0);
  }
  /* not io_h5 files: text, HDF5 without the version, a future version */
  snprintf(xdmf, sizeof xdmf, "%s/plain.xdmf", T.dir);
  append_fails(T.h5, xdmf, 1, NULL);
  ck_assert_int_ne(access(xdmf, F_OK), 0);
  remove(T.h5);
  snprintf(T.h5, sizeof T.h5, "%s/fields.h5", T.dir);
  hid_t f = H5Fcreate(T.h5, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ck_assert(f >= 0 && H5Fclose(f) >= 0);
  append_fails(T.h5, T.xdmf, 1, "not an io_h5 file");
  ck_assert_int_ne(access(T.xdmf, F_OK), 0);
  h5_version(T.h5, 1, 99);
  append_fails(T.h5, T.xdmf, 1, "version 99");

  /* a damaged step: nothing is deleted, the XDMF stays as it was */
  write_series(&T, &S);
  f = H5Fopen(T.h5, H5F_ACC_RDWR, H5P_DEFAULT);
  ck_assert(f >= 0 && H5Ldelete(f, "/step_000001/tri6", H5P_DEFAULT) >= 0 && H5Fclose(f) >= 0);
  append_fails(T.h5, T.xdmf, 0.3, "/step_000001/tri6");
  ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
  ck_assert_int_eq(n, NSTEP);
  char *x = slurp(T.xdmf);
  ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), NSTEP);
  free(x);

  ck_assert_int_eq(io_h5_open_append(T.h5, T.xdmf, NAN, &w), PF_ERR_ARG);
  ck_assert_ptr_null(w);
  ck_assert_int_eq(io_h5_open_append(T.h5, "elsewhere/fields.xdmf", 1, &w), PF_ERR_ARG);
  ck_assert_int_eq(io_h5_open_append(T.h5, T.xdmf, 1, NULL), PF_ERR_ARG);
  series_free(&S);
  remove(path);
  tmp_remove(&T);
}
END_TEST

/* Every allocation of open_append + one step fails in turn: PF_ERR_MEM, no leak, and a failed
 * open_append leaves the file and the XDMF as they were. */
START_TEST(test_io_append_alloc_fail)
{
  tmp_files T;
  series S;
  int done = 0;
  tmp_make(&T);
  series_make(&S);
  for (long k = 1; k < 200 && !done; k++) {
    io_h5 *w = NULL;
    int n = -1;
    write_series(&T, &S);
    pf_alloc_fail_after(k);
    int st = io_h5_open_append(T.h5, T.xdmf, 0.3, &w); /* keeps steps 0, 1 */
    if (st == PF_OK) st = write_one(w, &S, 2);
    pf_alloc_fail_after(0);
    ck_assert_msg(st == PF_OK || st == PF_ERR_MEM, "k = %ld: status %d: %s", k, st, pf_error_message());
    int nw = w ? io_h5_nsteps_written(w) : NSTEP;
    ck_assert_int_eq(io_h5_close(&w), PF_OK);
    ck_assert_int_eq(io_h5_nsteps(T.h5, &n), PF_OK);
    ck_assert_int_eq(n, nw);
    char *x = slurp(T.xdmf);
    ck_assert_int_eq(count_str(x, "<Grid Name=\"step_"), nw);
    free(x);
    done = st == PF_OK;
  }
  ck_assert_msg(done, "open_append + 1 step never succeeded");
  series_free(&S);
  tmp_remove(&T);
}
END_TEST

Suite *suite_io(void)
{
  Suite *s = suite_create("io");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_io_roundtrip);
  tcase_add_test(tc, test_io_xdmf);
  tcase_add_test(tc, test_io_errors);
  tcase_add_test(tc, test_io_bad_fields);
  tcase_add_test(tc, test_io_alloc_fail);
  tcase_add_test(tc, test_io_append);
  tcase_add_test(tc, test_io_append_missing);
  tcase_add_test(tc, test_io_append_layout1);
  tcase_add_test(tc, test_io_array);
  tcase_add_test(tc, test_io_append_errors);
  tcase_add_test(tc, test_io_append_alloc_fail);
  suite_add_tcase(s, tc);
  return s;
}
