/* io_h5: a series of 3 steps on two different channel meshes with a P2 field (the interpolant of
 * a quadratic) and a P1 field, read back exactly; the tri6 ordering checked geometrically
 * (slot 3 is the midpoint of slots 0 and 1, ...); the XDMF text; error paths and cleanup. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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
  suite_add_tcase(s, tc);
  return s;
}
