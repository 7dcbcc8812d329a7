/* pfcell: command-line program.
 *
 *   pfcell run SCENE.ini [section.key=value ...] [--out DIR] [--restart CHECKPOINT] [--quiet]
 *   pfcell check SCENE.ini [section.key=value ...]
 *   pfcell demo [--out DIR]   Stokes demonstration
 *   pfcell --help | --version
 *
 * The library returns status codes; this program is the one place that prints them and
 * decides to exit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <signal.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "fe.h"
#include "run.h"
#include "scene.h"
#include "mesh.h"
#include "pf_util.h"
#include "stokes.h"

static void usage(FILE *f)
{
  fprintf(f,
          "usage: pfcell run SCENE.ini [section.key=value ...] [--out DIR] [--restart CHECKPOINT] [--quiet]\n"
          "       pfcell check SCENE.ini [section.key=value ...]\n"
          "       pfcell demo [--out DIR]\n"
          "       pfcell --help | --version\n"
          "\n"
          "  run    run the scene (docs/scenes.md lists every key); outputs in DIR (default\n"
          "         out/<scene name>): scene.ini, timeseries.dat, profiles/, fields.h5 + fields.xdmf\n"
          "         (ParaView), checkpoint.h5.  --restart DIR/checkpoint.h5 continues a run;\n"
          "         Ctrl-C or SIGTERM writes a checkpoint and stops (exit status 130 / 143).\n"
          "         Guards ([guards] keys) watch volume, surface mass, non-finite values, the\n"
          "         interface Courant number, topology and c < 0: they warn, or stop the run with\n"
          "         exit status 3; DIR/run_status.txt says how the run ended.\n"
          "  check  validate the scene and print it fully resolved, with every default\n"
          "  demo   Poiseuille inflow (mean speed 1) past a frozen cigar-shaped cell with a\n"
          "         viscous cortex (nu = 1) in a channel of radius 1 and length 12; writes\n"
          "         DIR/flow.dat (z rho u_z u_rho p phi on the vertex grid, gnuplot blocks),\n"
          "         DIR/centreline.dat (z u_z p on the axis) and DIR/summary.txt.\n"
          "         Default DIR: out/demo.\n");
}

/* Exit status of a run stopped by a guard (README: 0 done, 1 error, 2 usage, 3 guard, 128 + signal). */
#define PFCELL_EXIT_GUARD 3

static int die(int st)
{
  fprintf(stderr, "pfcell: %s: %s\n", pf_status_name(st), pf_error_message());
  return 1;
}

/* Cigar of the paper (length 3.24, height 1.84: cap radius 0.92, cylinder half length 0.70). */
typedef struct { double a, b, eps; } cigar;

static double cigar_phi(const double *x, void *ctx)
{
  const cigar *c = ctx;
  double dz = fabs(x[0]) > c->b ? fabs(x[0]) - c->b : 0.0;
  double r = c->a - hypot(dz, x[1]);
  return 0.5 * (1 + tanh(r / (sqrt(2.0) * c->eps)));
}

static FILE *open_out(const char *dir, const char *name, char *tmp, char *path)
{
  snprintf(path, 1024, "%s/%s", dir, name);
  return pf_atomic_open(path, tmp, 1040);
}

static int close_out(FILE *f, const char *tmp, const char *path) { return pf_atomic_commit(f, tmp, path) != PF_OK; }

static int demo(const char *out)
{
  int st = PF_OK, nr = 24, nz = 12 * nr;
  mesh_channel geo = {-6.0, 6.0, 1.0, 0.0};
  cigar cell = {0.92, 0.70, 0.06};
  mesh *m = NULL;
  stokes *S = NULL;
  stokes_params P;
  double *uz = NULL, *ur = NULL, *p = NULL, *phi = NULL;
  char path[1024], tmp[1040];
  FILE *f;

  mkdir(out, 0777);
  PF_TRY(mesh_create_channel(&geo, nz, nr, &m));
  int n2 = fe_ndof(m, FE_P2);
  PF_ALLOC(uz, n2);
  PF_ALLOC(ur, n2);
  PF_ALLOC(phi, n2);
  PF_ALLOC(p, m->nv);
  fe_interpolate(m, FE_P2, cigar_phi, &cell, phi);
  stokes_params_default(&P);
  P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_INFLOW, 1.0, NULL, NULL};
  P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0.0, NULL, NULL};
  PF_TRY(stokes_create(m, LIN_ORDER_DEFAULT, &S));
  PF_TRY(stokes_assemble(S, &P, phi));
  PF_TRY(stokes_solve(S, uz, ur, p));
  const stokes_timing *tm = stokes_timings(S);

  PF_CHECK((f = open_out(out, "flow.dat", tmp, path)) != NULL, PF_ERR_IO, "cannot write %s", path);
  fprintf(f, "# pfcell demo: frozen cigar cell, inflow u_in = 1; vertex grid, one block per z\n");
  fprintf(f, "# z rho u_z u_rho p phi\n");
  for (int i = 0; i <= nz; i++) {
    for (int j = 0; j <= nr; j++) {
      int v = i * (nr + 1) + j;
      fprintf(f, "%.6f %.6f %.6e %.6e %.6e %.6e\n", m->x[2 * v], m->x[2 * v + 1], uz[v], ur[v], p[v], phi[v]);
    }
    fprintf(f, "\n");
  }
  PF_CHECK(close_out(f, tmp, path) == 0, PF_ERR_IO, "cannot write %s", path);
  PF_CHECK((f = open_out(out, "centreline.dat", tmp, path)) != NULL, PF_ERR_IO, "cannot write %s", path);
  fprintf(f, "# z u_z p phi (rho = 0)\n");
  for (int i = 0; i <= nz; i++) {
    int v = i * (nr + 1);
    fprintf(f, "%.6f %.6e %.6e %.6e\n", m->x[2 * v], uz[v], p[v], phi[v]);
  }
  PF_CHECK(close_out(f, tmp, path) == 0, PF_ERR_IO, "cannot write %s", path);
  double dp = p[0] - p[nz * (nr + 1)], dp_pois = 8.0 * 1.0 * (geo.z1 - geo.z0);
  PF_CHECK((f = open_out(out, "summary.txt", tmp, path)) != NULL, PF_ERR_IO, "cannot write %s", path);
  fprintf(f, "unknowns %d, triangles %d\n", stokes_ndof(S), m->nt);
  fprintf(f, "pressure drop %.4f (empty channel, Poiseuille: %.4f; extra from the cell %.4f)\n", dp, dp_pois,
          dp - dp_pois);
  fprintf(f, "centre velocity of the cell (axis, z = 0): %.4f (inflow mean 1, Poiseuille axis 2)\n",
          uz[(nz / 2) * (nr + 1)]);
  fprintf(f, "seconds: assemble %.3f, symbolic %.3f, numeric %.3f, solve %.3f\n", tm->assemble, tm->symbolic,
          tm->numeric, tm->solve);
  PF_CHECK(close_out(f, tmp, path) == 0, PF_ERR_IO, "cannot write %s", path);
  printf("pfcell demo: %d unknowns; pressure drop %.4f (Poiseuille %.4f); wrote %s/{flow.dat,centreline.dat,summary.txt}\n",
         stokes_ndof(S), dp, dp_pois, out);
done:
  stokes_destroy(&S);
  mesh_destroy(&m);
  free(uz);
  free(ur);
  free(p);
  free(phi);
  return st;
}

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

static void progress(const sim *S, const sim_obs *o, double secs, double eta, void *ctx)
{
  static double last;
  (void)ctx;
  double now = pf_time();
  if (now - last < 1.0 && S->step * S->sc.numerics.dt < S->sc.numerics.t_end - 0.5 * S->sc.numerics.dt) return;
  last = now;
  fprintf(stderr,
          "step %6ld  t %8.4f  ndof %7d  V/V0-1 %+.2e  m/m0-1 %+.2e  u_cell %+.4e  %.2f s/step (CH %.2f, Stokes "
          "%.2f+%.2f+%.2f, ext %.2f, c %.2f, adapt %.2f)  ETA %.0f s\n",
          S->step, S->t, o->ndof, o->V_rel - 1, o->m_rel - 1, o->u_cell, secs, S->tm.ch, S->tm.stokes_assemble,
          S->tm.stokes_factor, S->tm.stokes_solve, S->tm.extension, S->tm.concentration, S->tm.adapt, eta);
}

/* A guard reports (guard.h): one line on stderr, even with --quiet; a stop is kept for the end. */
typedef struct {
  guard_event stop;
  long checkpoint_step;
  int stopped;
} guard_seen;

static void on_guard(const guard_event *ev, long checkpoint_step, void *ctx)
{
  guard_seen *g = ctx;
  char what[256];
  guard_describe(ev, what, sizeof what);
  if (ev->action == SCENE_GUARD_STOP) {
    g->stop = *ev;
    g->checkpoint_step = checkpoint_step;
    g->stopped = 1;
    return;
  }
  if (ev->action == SCENE_GUARD_END) {
    fprintf(stderr, "pfcell: guard %s at step %ld, t = %g: %s: the run ends here (guards.%s_action = end)\n",
            guard_name(ev->kind), ev->step, ev->t, what, guard_name(ev->kind));
    return;
  }
  fprintf(stderr, "pfcell: warning: guard %s at step %ld, t = %g: %s (reported once; guards.%s_action = stop "
                  "stops the run)\n", guard_name(ev->kind), ev->step, ev->t, what,
          ev->kind == GUARD_CELLS || ev->kind == GUARD_AXIS ? "topology" : guard_name(ev->kind));
}

/* The number of cells changed (run.h): one line on stderr, even with --quiet. */
static void on_cells(long step, double t, int from, int to, void *ctx)
{
  (void)ctx;
  fprintf(stderr, "pfcell: step %ld, t = %g: the cells %s: %d -> %d cells (components of phi > 1/2); cells.dat "
                  "numbers them again from the left\n", step, t, to < from ? "merged" : "split", from, to);
}

/* Load SCENE.ini and apply the section.key=value arguments; the rest stay for the caller. */
static int load_scene(int argc, char **argv, int first, scene *sc, int *used)
{
  int st = PF_OK;
  PF_TRY(scene_load(argv[first], sc));
  for (int i = first + 1; i < argc; i++) {
    if (argv[i][0] == '-' || !strchr(argv[i], '=')) continue;
    PF_TRY(scene_override(sc, argv[i]));
    used[i] = 1;
  }
  PF_TRY(scene_validate(sc));
done:
  return st;
}

/* out/<scene file name without directories and .ini> */
static void default_out(const char *scene_path, char *buf, size_t n)
{
  const char *b = strrchr(scene_path, '/');
  b = b ? b + 1 : scene_path;
  size_t len = strlen(b);
  if (len > 4 && strcmp(b + len - 4, ".ini") == 0) len -= 4;
  snprintf(buf, n, "out/%.*s", (int)len, b);
}

static int cmd_run(int argc, char **argv, int check_only)
{
  scene sc;
  int used[256] = {0}, quiet = 0, st, stopped = 0;
  const char *out = NULL, *restart = NULL;
  char outbuf[1024];
  if (argc < 3 || argc > 255) {
    usage(stderr);
    return 2;
  }
  if ((st = load_scene(argc, argv, 2, &sc, used))) return die(st);
  for (int i = 3; i < argc; i++) {
    if (used[i]) continue;
    if (!check_only && strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else if (!check_only && strcmp(argv[i], "--restart") == 0 && i + 1 < argc) restart = argv[++i];
    else if (!check_only && strcmp(argv[i], "--quiet") == 0) quiet = 1;
    else {
      fprintf(stderr, "pfcell %s: unknown argument '%s'\n", argv[1], argv[i]);
      usage(stderr);
      return 2;
    }
  }
  if (check_only) {
    scene_write(&sc, stdout);
    return 0;
  }
  if (!out) {
    default_out(argv[2], outbuf, sizeof outbuf);
    out = outbuf;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  guard_seen gs = {0};
  run_options opt = {out, restart, &stop_signal, 0, quiet ? NULL : progress, NULL, on_guard, &gs, on_cells, NULL};
  if ((st = run_scene(&sc, &opt, &stopped))) return die(st);
  if (stopped == RUN_GUARD_STOP) {
    char what[256], ck[1200] = "no checkpoint was written before it";
    guard_describe(&gs.stop, what, sizeof what);
    if (gs.checkpoint_step >= 0)
      snprintf(ck, sizeof ck, "the checkpoint of step %ld (%s/checkpoint.h5) is kept", gs.checkpoint_step, out);
    fprintf(stderr, "pfcell: stopped by guard %s at step %ld, t = %g: %s; the results are not trustworthy (a "
                    "smaller numerics.dt usually helps). No output of step %ld was written; %s; status in "
                    "%s/run_status.txt\n",
            guard_name(gs.stop.kind), gs.stop.step, gs.stop.t, what, gs.stop.step, ck, out);
    return PFCELL_EXIT_GUARD;
  }
  if (stopped == RUN_ENDED) {
    if (!quiet) fprintf(stderr, "pfcell: ended before t_end by a guard (%s/run_status.txt); outputs in %s\n", out, out);
    return 0;
  }
  if (stopped) {
    fprintf(stderr, "pfcell: stopped by signal %d; checkpoint written: continue with --restart %s/checkpoint.h5\n",
            (int)stop_signal, out);
    return 128 + (int)stop_signal;
  }
  if (!quiet) fprintf(stderr, "pfcell: done; outputs in %s\n", out);
  return 0;
}

/* Keep freed memory in the heap: every factorisation allocates and frees tens of megabytes, and
 * glibc's defaults hand blocks above 128 kB back to the kernel (mmap/munmap), so the next step
 * pays the page faults again: 266,000 faults and 0.95 s of system time in 10 steps at 45,000
 * unknowns, against 95,000 and 0.45 s with these settings (perf stat; results unchanged; peak RSS
 * 347 MB against 241 MB). */
static void keep_heap(void)
{
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
}

int main(int argc, char **argv)
{
  pf_debug_init();
  keep_heap();
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("pfcell %s\n", PFCELL_VERSION);
    return 0;
  }
  if (strcmp(argv[1], "run") == 0) return cmd_run(argc, argv, 0);
  if (strcmp(argv[1], "check") == 0) return cmd_run(argc, argv, 1);
  if (strcmp(argv[1], "demo") == 0) {
    const char *out = "out/demo";
    for (int i = 2; i < argc; i++) {
      if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
        out = argv[++i];
      } else {
        fprintf(stderr, "pfcell demo: unknown option '%s'\n", argv[i]);
        usage(stderr);
        return 2;
      }
    }
    int st = demo(out);
    return st ? die(st) : 0;
  }
  fprintf(stderr, "pfcell: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
