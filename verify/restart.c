/* Restart determinism: a passive droplet run for 2N steps in one go, and the same scene run
 * for N steps, stopped (checkpoint), and continued with --restart for N more, must give the
 * same time series (every column but the wall-clock step_seconds) and the same final fields
 * bit for bit.  The remesh interval is 2 so the runs remesh across the restart.  The split run's
 * timing.dat must hold one row per process segment (steps 0..4 and 4..8) whose phase times fit
 * within the segment's total.  Then a restart with a changed scene key must be refused before it
 * writes anything, and one that changes only t_end and an output interval must go on.
 * The remesh table (remesh.dat) must continue the same way, but for its two wall-clock columns.
 * The two-step scheme (numerics.time_scheme = bdf2) keeps its history in the checkpoint: the
 * same droplet with bdf2, stopped after 1 step (history of phi and c only) and after 3, must
 * continue to the same time series as its uninterrupted run.  With the block Stokes solver
 * (numerics.stokes_solver = block) the checkpoint keeps u and p (the Krylov solve's first guess)
 * but not the factor of an earlier step, so the restarted run agrees only to within the solver's
 * tolerance: every column to 1e-5 of its largest value (at least 0.01: u_cell of the symmetric
 * droplet is round-off), at the default stokes_tol 1e-9; likewise with the factor reuse
 * (numerics.solver = reuse at krylov_tol 1e-11). */
#ifdef _OPENMP
#include <omp.h>
#endif
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "io_h5.h"
#include "pf_util.h"
#include "run.h"
#include "scene.h"
#include "vcommon.h"

static void droplet(scene *sc)
{
  scene_defaults(sc);
  sc->domain.length = 6;
  sc->model.surface = SCENE_SURFACE_PASSIVE;
  sc->model.extension = SCENE_OFF;
  sc->model.eps = 0.08;
  sc->numerics.h_int = 0.04;
  sc->numerics.dt = 0.01;
  sc->numerics.t_end = 0.08;
  sc->numerics.adapt_interval = 2;
  sc->output.table_interval = 0.01;
  sc->output.field_interval = 0.02;
  sc->output.checkpoint_interval = 1;
}

/* The rows of a table without its last ndrop columns, concatenated. */
static char *rows_drop(const char *path, int ndrop)
{
  FILE *f = fopen(path, "r");
  if (!f) { fprintf(stderr, "restart: cannot read %s\n", path); exit(2); }
  size_t cap = 1 << 16, n = 0;
  char *out = malloc(cap), line[4096];
  out[0] = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    for (int k = 0; k < ndrop; k++) {
      char *last = strrchr(line, ' ');
      if (last) *last = 0;
    }
    size_t l = strlen(line);
    if (n + l + 2 > cap) out = realloc(out, cap *= 2);
    memcpy(out + n, line, l);
    n += l;
    out[n++] = '\n';
    out[n] = 0;
  }
  fclose(f);
  return out;
}

/* A time series' rows without the wall-clock step_seconds. */
static char *rows(const char *path) { return rows_drop(path, 1); }

/* sc run whole into OUT/NAME_whole and stopped after `first` steps and restarted into
 * OUT/NAME_split: the two time series' rows (all but the step_seconds column) into *ra, *rb. */
static void whole_and_split(const scene *sc, const char *out, const char *name, int first, int exact, char **ra,
                            char **rb)
{
  char a[1024], b[1024], ck[1100], ta[1100], tb[1100];
  int stopped = 0;
  snprintf(a, sizeof a, "%s/%s_whole", out, name);
  snprintf(b, sizeof b, "%s/%s_split", out, name);
  run_options whole = {a, NULL, NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(sc, &whole, &stopped), "whole run");
  run_options part = {b, NULL, NULL, first, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(sc, &part, &stopped), "first part");
  snprintf(ck, sizeof ck, "%s/checkpoint.h5", b);
  run_options rest = {b, ck, NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(sc, &rest, &stopped), "restarted part");
  snprintf(ta, sizeof ta, "%s/timeseries.dat", a);
  snprintf(tb, sizeof tb, "%s/timeseries.dat", b);
  *ra = rows(ta);
  *rb = rows(tb);
  /* remesh.dat (one row per remeshing step; run.c) continues across the restart as well: the same
   * rows but for its two wall-clock columns, and at least one (adapt_interval 2); exact = 0 (the
   * block solver) compares only the time series, to a tolerance */
  snprintf(ta, sizeof ta, "%s/remesh.dat", a);
  snprintf(tb, sizeof tb, "%s/remesh.dat", b);
  char *ma = rows_drop(ta, 2), *mb = rows_drop(tb, 2);
  vc_expect(strchr(ma, '\n') != NULL, "%s: no remesh row in %s (adapt_interval %d)", name, ta, sc->numerics.adapt_interval);
  vc_expect(!exact || strcmp(ma, mb) == 0, "%s, restarted after %d steps: remesh tables differ:\n--- whole\n%s--- restarted\n%s",
            name, first, ma, mb);
  free(ma);
  free(mb);
}

/* whole_and_split: the time series must agree. */
static void same_after_restart(const scene *sc, const char *out, const char *name, int first)
{
  char *ra, *rb;
  whole_and_split(sc, out, name, first, 1, &ra, &rb);
  vc_expect(strcmp(ra, rb) == 0, "%s, restarted after %d steps: time series differ:\n--- whole\n%s--- restarted\n%s",
            name, first, ra, rb);
  free(ra);
  free(rb);
}

/* As same_after_restart, but the time series need agree only to rtol of each column's largest
 * magnitude or 0.01, whichever is larger (the block Stokes solver: a restart has the fields, not the factor, so the Krylov
 * iterates of the two runs part at the solver's tolerance).  Returns the largest relative
 * difference found (also when it is within rtol). */
/* The numbers of text, in order, into v (at most max); returns how many. */
static int numbers(const char *text, double *v, int max)
{
  int n = 0;
  for (const char *p = text; n < max;) {
    char *e;
    double x = strtod(p, &e);
    if (e == p) break;
    v[n++] = x;
    p = e;
  }
  return n;
}

static double close_after_restart(const scene *sc, const char *out, const char *name, int first, double rtol)
{
  char *ra, *rb;
  whole_and_split(sc, out, name, first, 0, &ra, &rb);
  enum { MAXV = 4096 };
  static double va[MAXV], vb[MAXV];
  int na = numbers(ra, va, MAXV), nb = numbers(rb, vb, MAXV), ncol = 0;
  for (char *p = ra; *p && *p != '\n'; p++) /* columns of the first row */
    if (*p != ' ' && (p == ra || p[-1] == ' ')) ncol++;
  vc_expect(na == nb && na > 0 && ncol > 0 && na % ncol == 0, "%s: %d and %d numbers in the two time series (%d columns)",
            name, na, nb, ncol);
  double worst = 0;
  for (int c = 0; na == nb && ncol > 0 && c < ncol; c++) {
    double big = 0, d = 0;
    for (int r = c; r < na; r += ncol) big = fmax(big, fabs(va[r])), d = fmax(d, fabs(va[r] - vb[r]));
    double rel = d / fmax(big, 1e-2);
    worst = fmax(worst, rel);
    vc_expect(rel <= rtol, "%s, restarted after %d steps: column %d differs by %.3g of its largest value (bound %.1g)",
              name, first, c + 1, rel, rtol);
  }
  free(ra);
  free(rb);
  return worst;
}

int main(int argc, char **argv)
{
  vc_opts o = {"build/verify-fast", 0, 0};
  pf_debug_init();
  vc_parse(argc, argv, &o, NULL, "[--out DIR]");
  char a[1024], b[1024], ck[1100], ta[1100], tb[1100];
  snprintf(a, sizeof a, "%s/restart_whole", o.out);
  snprintf(b, sizeof b, "%s/restart_split", o.out);
  scene sc;
  droplet(&sc);
  int stopped = 0;
  run_options whole = {a, NULL, NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(&sc, &whole, &stopped), "whole run");
  run_options first = {b, NULL, NULL, 4, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(&sc, &first, &stopped), "first half");
  vc_expect(stopped == 1, "the first half stops after 4 steps");
  snprintf(ck, sizeof ck, "%s/checkpoint.h5", b);
  run_options second = {b, ck, NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(&sc, &second, &stopped), "restarted half");
  snprintf(ta, sizeof ta, "%s/timeseries.dat", a);
  snprintf(tb, sizeof tb, "%s/timeseries.dat", b);
  char *ra = rows(ta), *rb = rows(tb);
  vc_expect(strcmp(ra, rb) == 0, "time series differ:\n--- whole\n%s--- restarted\n%s", ra, rb);
  int nrow = 0;
  for (char *p = ra; *p; p++) nrow += *p == '\n';
  vc_expect(nrow == 9, "%d rows in the time series, expected 9 (t = 0 .. 0.08)", nrow);
  /* final fields, bit for bit */
  char ca[1100];
  snprintf(ca, sizeof ca, "%s/checkpoint.h5", a);
  mesh *ma = NULL, *mb = NULL;
  double t1, t2;
  vc_die_on(io_h5_read_mesh(ca, 0, &t1, &ma), "read mesh");
  vc_die_on(io_h5_read_mesh(ck, 0, &t2, &mb), "read mesh");
  vc_expect(t1 == t2 && ma->nt == mb->nt && ma->nv == mb->nv, "final meshes differ (%d vs %d triangles)", ma->nt, mb->nt);
  if (ma->nt == mb->nt && ma->nv == mb->nv) {
    static const char *names[] = {"phi", "mu", "u_z", "u_rho", "c"};
    int n2 = fe_ndof(ma, FE_P2);
    double *ua = malloc(sizeof(double) * n2), *ub = malloc(sizeof(double) * n2);
    for (int k = 0; k < 5; k++) {
      vc_die_on(io_h5_read_field(ca, 0, names[k], ma, FE_P2, ua), "read field");
      vc_die_on(io_h5_read_field(ck, 0, names[k], mb, FE_P2, ub), "read field");
      vc_expect(memcmp(ua, ub, sizeof(double) * n2) == 0, "final field %s differs after the restart", names[k]);
    }
    free(ua);
    free(ub);
  }
  int ns = 0;
  char fb[1100];
  snprintf(fb, sizeof fb, "%s/fields.h5", b);
  vc_die_on(io_h5_nsteps(fb, &ns), "fields");
  vc_expect(ns == 5, "restarted fields.h5 holds %d steps, expected 5 (t = 0, 0.02, .., 0.08)", ns);
  /* timing.dat: one row per process segment, steps 0..4 and 4..8, the phases within the total */
  char tm[1100], line[1024];
  snprintf(tm, sizeof tm, "%s/timing.dat", b);
  FILE *f = fopen(tm, "r");
  vc_expect(f != NULL, "no %s", tm);
  long seg[2][3] = {{0}};
  int nseg = 0;
  while (f && fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    double v[10];
    long from, to, n, nfac, nits;
    int k = sscanf(line, "%ld %ld %ld %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %ld %ld", &from, &to, &n, &v[0], &v[1],
                   &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &nfac, &nits);
    vc_expect(k == 15, "timing.dat row '%s' has %d of 15 columns", line, k);
    if (nseg < 2) seg[nseg][0] = from, seg[nseg][1] = to, seg[nseg][2] = n;
    vc_expect(k < 15 || (nfac >= n && nits == 0), /* solver = direct: every system factorised every step */
              "timing.dat segment %ld..%ld: %ld factorisations and %ld Krylov iterations in %ld direct steps", from, to,
              nfac, nits, n);
    /* the phases add up to the wall clock on one thread; on two, Cahn-Hilliard runs beside the
     * Stokes matrix (solver/step/step.c) and their seconds overlap */
    double parts = 0, lanes = 1;
#ifdef _OPENMP
    lanes = omp_get_max_threads() >= 2 ? 2 : 1;
#endif
    for (int j = 1; j < 9; j++) parts += v[j];
    vc_expect(v[0] > 0 && parts > 0 && parts <= lanes * v[9] * (1 + 1e-9) + 2e-3,
              "timing.dat segment %ld..%ld: phases %.4f s exceed %g times the total %.4f s", from, to, parts, lanes,
              v[9]);
    nseg++;
  }
  if (f) fclose(f);
  vc_expect(nseg == 2 && seg[0][0] == 0 && seg[0][1] == 4 && seg[0][2] == 4 && seg[1][0] == 4 && seg[1][1] == 8 &&
                seg[1][2] == 4,
            "timing.dat: %d segments (%ld..%ld, %ld..%ld), expected 0..4 and 4..8", nseg, seg[0][0], seg[0][1],
            seg[1][0], seg[1][1]);
  /* a restart continues the same scene: another eps is refused, naming the key and both values */
  scene other = sc;
  vc_die_on(scene_override(&other, "model.eps=0.07"), "override");
  char sb[1100];
  snprintf(sb, sizeof sb, "%s/scene.ini", b);
  scene before;
  vc_die_on(scene_load(sb, &before), "scene.ini of the split run");
  int rc = run_scene(&other, &second, &stopped);
  const char *msg = pf_error_message();
  vc_expect(rc == PF_ERR_INPUT && strstr(msg, "model.eps = 0.08 against 0.07") != NULL,
            "a restart with model.eps changed gave status %d, message '%s'; expected refusal naming model.eps", rc, msg);
  pf_error_clear();
  scene after;
  vc_die_on(scene_load(sb, &after), "scene.ini of the split run");
  vc_expect(scene_first_difference(&before, &after, NULL, NULL, 0) < 0,
            "the refused restart rewrote %s", sb);
  /* t_end and the output intervals may change: one more step with a later t_end */
  scene later = sc;
  vc_die_on(scene_override(&later, "numerics.t_end=0.1"), "override");
  vc_die_on(scene_override(&later, "output.field_interval=0.05"), "override");
  run_options more = {b, ck, NULL, 1, NULL, NULL, NULL, NULL, NULL, NULL};
  vc_die_on(run_scene(&later, &more, &stopped), "restart with a later t_end");
  vc_expect(stopped == 1, "the continued run stops after its one step");
  /* bdf2: the history across a restart (and the remeshes every 2 steps) */
  scene s2 = sc;
  s2.numerics.time_scheme = SCENE_TIME_BDF2;
  same_after_restart(&s2, o.out, "restart_bdf2_1", 1);
  same_after_restart(&s2, o.out, "restart_bdf2_3", 3);
  /* the block Stokes solver (numerics.stokes_solver = block) at its default tolerance 1e-9,
   * stopped after 3 steps (between remeshes) */
  scene sb3 = sc;
  sb3.numerics.stokes_solver = SCENE_STOKES_BLOCK;
  double worst = close_after_restart(&sb3, o.out, "restart_block", 3, 1e-5);
  printf("restart: block solver, largest relative difference of a time-series column after a restart: %.3g\n", worst);
  /* at tol 1e-9 a solve takes more than the default 30 iterations, so the factor is new at every
   * step and the restart is bitwise; with stokes_refactor_its 1000 the factor is kept across
   * steps, which the checkpoint cannot carry */
  sb3.numerics.stokes_refactor_its = 1000;
  worst = close_after_restart(&sb3, o.out, "restart_block_kept", 3, 1e-5);
  printf("restart: block solver, factor kept: largest relative difference %.3g\n", worst);
  /* factor reuse (numerics.solver = reuse, at the tolerance of decisions 32): the checkpoint has
   * the fields, not the factors, so the restarted run factorises where the other reused */
  scene sr = sc;
  sr.numerics.solver = SCENE_SOLVER_REUSE;
  sr.numerics.krylov_tol = 1e-11;
  sr.numerics.krylov_max_its = 40;
  worst = close_after_restart(&sr, o.out, "restart_reuse", 3, 1e-5);
  printf("restart: factor reuse at 1e-11: largest relative difference %.3g\n", worst);
  mesh_destroy(&ma);
  mesh_destroy(&mb);
  free(ra);
  free(rb);
  return vc_finish("restart");
}
