/* Fig. 2 of the paper: spontaneous symmetry breaking and migration of a cigar cell in a
 * channel (Pe 25, c = 1 plus seeded noise of width 0.1), for two seeds (cases I and II).
 *
 *   fig2 [--scene FILE] [--out DIR] [--seeds A,B] [--case I|II] [--resume] [--quiet] [section.key=value ...]
 *   fig2 --manifest FILE [--scene FILE] [--out DIR] [--seeds A,B] [section.key=value ...]
 *   fig2 run SCENE [section.key=value ...] --out DIR [--restart DIR/checkpoint.h5] [--quiet]
 *   fig2 --summary [--scene FILE] [--out DIR] [--seeds A,B] [section.key=value ...]
 *
 * make reproduce-fig2 goes through the ensemble runner (reproduce/ensemble.c): --manifest writes
 * the two cases as a manifest (engine fig2; lines caseI/caseII, SCENE, DIR/caseX, init.seed=S and
 * the overrides), the runner runs each as `fig2 run ...` (one case, the command line of pfcell
 * run, with this driver's snapshots), and --summary writes DIR/summary.dat afterwards.  Without
 * these the driver runs the cases itself, one after the other.
 * --case runs one case only (two processes can then run the cases side by side); the summary
 * is written when both cases have reached t_end.
 * Each case is a whole pfcell run (solver/run.h) in DIR/caseI, DIR/caseII: timeseries.dat,
 * profiles/, fields.h5 + fields.xdmf, checkpoint.h5.  --resume continues a case from its
 * checkpoint (an interrupted `make reproduce-fig2` loses at most one checkpoint interval).
 * During the run the driver writes, at the snapshot times (t = 1.36 and t_end, the paper's
 * panels b and d/e):
 *   caseX/snap_tT.dat      z rho phi c u_z u_rho on a regular grid (spacing 0.02) over
 *                          z_c +- 3, rho in [0, 1] (z_c the cell's mid-point), lab frame;
 *   caseX/arrows_tT.dat    z rho u_z u_rho on a coarser grid (spacing 0.1), for arrows;
 *   caseX/surface_tT.dat   the surface profile (run_write_surface's columns);
 * and surface profiles at the profile times (0.5, 1.36, 3, 6, 10, t_end, those up to t_end).
 * A case that a guard stops (run_status.txt, solver/run.h) fails the driver (exit status 3) and
 * gets no summary; so does one whose run_status.txt says anything but finished or interrupted.
 * After both cases, DIR/summary.dat: per case the seed, the direction, the end speed, the
 * largest volume and surface-mass drift over the run, and the run time.
 * The PNGs are drawn from these tables by reproduce/fig2.gp. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ensemble.h"
#include "fe.h"
#include "locate.h"
#include "pf_util.h"
#include "run.h"
#include "scene.h"
#include "sim.h"

#define PATHLEN 1024

static volatile sig_atomic_t stop_flag = 0;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

typedef struct {
  const char *dir;
  double times[16];
  int ntimes, snap[16]; /* snap[i]: grid files as well as the profile */
  int quiet;
  long every; /* progress line every this many steps */
} fig2_ctx;

/* Grid samples of the state at time S->t (lab frame). */
static int write_snapshot(const sim *S, const sim_obs *o, const char *dir, const char *tag)
{
  locator *L = NULL;
  if (locate_create(S->F->m, &L) != PF_OK) return 1;
  double zc = 0.5 * (o->z_left + o->z_right), half = 0.5 * S->sc.domain.length;
  double z0 = fmax(-half, zc - 3), z1 = fmin(half, zc + 3);
  char path[PATHLEN], tmp[PATHLEN + 8];
  const int fld[4] = {FIELD_PHI, FIELD_C, FIELD_UZ, FIELD_UR};
  for (int pass = 0; pass < 2; pass++) {
    double h = pass ? 0.1 : 0.02;
    snprintf(path, sizeof path, "%s/%s_%s.dat", dir, pass ? "arrows" : "snap", tag);
    FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
    if (!f) {
      fprintf(stderr, "fig2: cannot write %s\n", tmp);
      locate_destroy(&L);
      return 1;
    }
    fprintf(f, "# t = %.6f, cell ends z = %.6f %.6f; %s\n", S->t, o->z_left, o->z_right,
            pass ? "z rho u_z u_rho (arrows, lab frame)" : "z rho phi c u_z u_rho (grid blocks per z, lab frame)");
    int nz = (int)floor((z1 - z0) / h + 1e-9), nr = (int)lround(1.0 / h);
    for (int i = 0; i <= nz; i++) {
      for (int j = pass; j <= nr - pass; j++) {
        double x[2] = {z0 + h * i, h * j}, v[4] = {0, 0, 0, 0};
        if (x[1] > 0.999) x[1] = 0.999; /* inside the wall */
        int miss = 0;
        for (int k = 0; k < 4; k++) miss |= locate_eval(L, FE_P2, S->F->f[fld[k]], x, &v[k]) != PF_OK;
        if (miss) continue;
        if (pass) fprintf(f, "%.4f %.4f %.5e %.5e\n", x[0], x[1], v[2], v[3]);
        else fprintf(f, "%.4f %.4f %.5f %.5f %.5e %.5e\n", x[0], x[1], v[0], v[1], v[2], v[3]);
      }
      if (!pass) fprintf(f, "\n");
    }
    if (pf_atomic_commit(f, tmp, path) != PF_OK) {
      fprintf(stderr, "fig2: %s\n", pf_error_message());
      locate_destroy(&L);
      return 1;
    }
  }
  locate_destroy(&L);
  return 0;
}

static void progress(const sim *S, const sim_obs *o, double secs, double eta, void *vctx)
{
  fig2_ctx *c = vctx;
  double dt = S->sc.numerics.dt;
  for (int i = 0; i < c->ntimes; i++) {
    if (S->step != lround(c->times[i] / dt)) continue;
    char tag[32], path[PATHLEN];
    snprintf(tag, sizeof tag, "t%.2f", c->times[i]);
    snprintf(path, sizeof path, "%s/surface_%s.dat", c->dir, tag);
    if (run_write_surface(S, path) != PF_OK) fprintf(stderr, "fig2: %s\n", pf_error_message());
    if (c->snap[i] && write_snapshot(S, o, c->dir, tag)) fprintf(stderr, "fig2: snapshot %s failed\n", tag);
  }
  if (!c->quiet && S->step % c->every == 0)
    fprintf(stderr, "fig2 %s: step %ld t %.3f ndof %d V/V0-1 %+.2e u_cell %+.4e c_R-c_L %+.3e %.2f s/step ETA %.0f s\n",
            c->dir, S->step, S->t, o->ndof, o->V_rel - 1, o->u_cell, o->c_right - o->c_left, secs, eta);
}

/* Per-case summary from the run's own timeseries.dat. */
typedef struct { double u_end, vdrift, mdrift, t_end, zmid_end, wall; long rows; } ts_sum;

static int summarise(const char *dir, ts_sum *s)
{
  char path[PATHLEN + 32], line[4096];
  snprintf(path, sizeof path, "%s/timeseries.dat", dir);
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  memset(s, 0, sizeof *s);
  double prev = 0;
  while (fgets(line, sizeof line, f)) {
    double v[16];
    int nv = 0;
    if (line[0] == '#') continue;
    for (char *p = line, *end; nv < 16; p = end) { /* 13 columns (older runs) or 16; step_seconds last */
      v[nv] = strtod(p, &end);
      if (end == p) break;
      nv++;
    }
    if (nv != 13 && nv != 16) continue;
    v[12] = v[nv - 1];
    s->t_end = v[1];
    s->vdrift = fmax(s->vdrift, fabs(v[2] - 1));
    s->mdrift = fmax(s->mdrift, fabs(v[3] - 1));
    s->u_end = v[4];
    s->zmid_end = 0.5 * (v[5] + v[6]);
    s->wall += v[12] * (v[0] - prev); /* the row's step time for every step since the last row */
    prev = v[0];
    s->rows++;
  }
  fclose(f);
  return s->rows == 0;
}

/* The run in dir is not known to have failed: its run_status.txt says finished, or says
 * interrupted (a resumable case), or is absent (runs older than the status file). */
static int run_finished(const char *dir)
{
  char path[PATHLEN + 32], word[32] = "";
  snprintf(path, sizeof path, "%s/run_status.txt", dir);
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  int n = fscanf(f, "%31s", word);
  fclose(f);
  return n == 1 && (strcmp(word, "finished") == 0 || strcmp(word, "interrupted") == 0);
}

static int usage(void)
{
  fprintf(stderr, "usage: fig2 [--scene FILE] [--out DIR] [--seeds A,B] [--case I|II] [--resume] [--quiet] "
                  "[section.key=value ...]\n"
                  "       fig2 --manifest FILE [--scene FILE] [--out DIR] [--seeds A,B] [section.key=value ...]\n"
                  "       fig2 --summary [--scene FILE] [--out DIR] [--seeds A,B] [section.key=value ...]\n"
                  "       fig2 run SCENE [section.key=value ...] --out DIR [--restart DIR/checkpoint.h5] [--quiet]\n");
  return 2;
}

/* One case: the run in dir (from restart if not NULL) with the snapshot and profile times of
 * its t_end.  Returns 0 finished, 3 stopped by a guard, 130 interrupted, 1 error. */
static int run_case(const scene *sc, const char *dir, const char *restart, int quiet)
{
  fig2_ctx c = {.dir = dir, .quiet = quiet};
  const double pt[] = {0.5, 1.36, 3, 6, 10};
  for (int i = 0; i < 5; i++)
    if (pt[i] < sc->numerics.t_end - 1e-9) {
      c.snap[c.ntimes] = pt[i] == 1.36;
      c.times[c.ntimes++] = pt[i];
    }
  c.snap[c.ntimes] = 1;
  c.times[c.ntimes++] = sc->numerics.t_end;
  c.every = lround(0.1 / sc->numerics.dt) > 0 ? lround(0.1 / sc->numerics.dt) : 1;
  run_options o = {.out = dir, .restart = restart, .stop = &stop_flag, .progress = progress, .progress_ctx = &c};
  int stopped = 0;
  if (run_scene(sc, &o, &stopped) != PF_OK) {
    fprintf(stderr, "fig2: %s\n", pf_error_message());
    return 1;
  }
  if (stopped == RUN_GUARD_STOP) {
    fprintf(stderr, "fig2: %s was stopped by a guard (%s/run_status.txt): it failed, no summary or figure\n", dir, dir);
    return 3;
  }
  if (stopped) {
    fprintf(stderr, "fig2: stopped; checkpoint in %s, continue with --resume\n", dir);
    return 130;
  }
  return 0;
}

/* fig2 run SCENE [key=value ...] --out DIR [--restart CK] [--quiet]: one case, the command line
 * of `pfcell run` (the engine of reproduce/ensemble) */
static int engine(int argc, char **argv)
{
  const char *out = NULL, *restart = NULL;
  int quiet = 0;
  scene sc;
  if (argc < 3 || scene_load(argv[2], &sc) != PF_OK) goto fail;
  for (int i = 3; i < argc; i++) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else if (strcmp(argv[i], "--restart") == 0 && i + 1 < argc) restart = argv[++i];
    else if (strcmp(argv[i], "--quiet") == 0) quiet = 1;
    else if (strchr(argv[i], '=') && argv[i][0] != '-') {
      if (scene_override(&sc, argv[i]) != PF_OK) goto fail;
    } else return usage();
  }
  if (!out) return usage();
  if (scene_validate(&sc) != PF_OK) goto fail;
  return run_case(&sc, out, restart, quiet);
fail:
  if (argc < 3) return usage();
  fprintf(stderr, "fig2: %s\n", pf_error_message());
  return 1;
}

typedef struct {
  const char *scene_path, *out, *over[64];
  int nover;
  unsigned long seeds[2];
} fig2_args;

static const char *const names[2] = {"caseI", "caseII"};

/* the scene of case k: the scene file, its seed, the overrides */
static int case_scene(const fig2_args *A, int k, scene *sc)
{
  char seed[64];
  snprintf(seed, sizeof seed, "init.seed=%lu", A->seeds[k]);
  if (scene_load(A->scene_path, sc) != PF_OK || scene_override(sc, seed) != PF_OK) return 1;
  for (int i = 0; i < A->nover; i++)
    if (scene_override(sc, A->over[i]) != PF_OK) return 1;
  return scene_validate(sc) != PF_OK;
}

/* the manifest of both cases (reproduce/ensemble.h; engine fig2) */
static int write_manifest(const fig2_args *A, const char *path)
{
  char tmp[PATHLEN + 8], dir[PATHLEN], seed[64];
  const char *over[66];
  scene sc;
  for (int k = 0; k < 2; k++)
    if (case_scene(A, k, &sc)) return fprintf(stderr, "fig2: %s\n", pf_error_message()), 1;
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) return fprintf(stderr, "fig2: cannot write %s\n", tmp), 1;
  fprintf(f, "# Fig. 2, both cases (written by fig2 --manifest; run: ensemble -j N %s, then fig2 --summary)\n"
             "# name scene out_dir overrides\nengine fig2\n", path);
  for (int k = 0; k < 2; k++) {
    snprintf(seed, sizeof seed, "init.seed=%lu", A->seeds[k]);
    snprintf(dir, sizeof dir, "%s/%s", A->out, names[k]);
    over[0] = seed;
    for (int i = 0; i < A->nover; i++) over[i + 1] = A->over[i];
    ens_manifest_line(f, names[k], A->scene_path, dir, over, A->nover + 1);
  }
  if (pf_atomic_commit(f, tmp, path) != PF_OK) return fprintf(stderr, "fig2: %s\n", pf_error_message()), 1;
  return 0;
}

/* DIR/summary.dat from both cases' tables; 0 written, 3 a case failed, 4 a case not at t_end */
static int write_summary(const fig2_args *A)
{
  ts_sum sum[2];
  scene sc;
  if (case_scene(A, 0, &sc)) return fprintf(stderr, "fig2: %s\n", pf_error_message()), 1;
  for (int k = 0; k < 2; k++) {
    char dir[PATHLEN - 64];
    snprintf(dir, sizeof dir, "%s/%s", A->out, names[k]);
    if (!run_finished(dir)) {
      fprintf(stderr, "fig2: %s/run_status.txt does not say finished (stopped by a guard, failed or running); no "
              "summary\n", dir);
      return 3;
    }
    if (summarise(dir, &sum[k]) || sum[k].t_end < sc.numerics.t_end - 0.5 * sc.numerics.dt) {
      fprintf(stderr, "fig2: %s has not reached t_end = %g yet; no summary\n", dir, sc.numerics.t_end);
      return 4;
    }
  }
  char path[PATHLEN], tmp[PATHLEN + 8];
  snprintf(path, sizeof path, "%s/summary.dat", A->out);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) {
    fprintf(stderr, "fig2: cannot write %s\n", tmp);
    return 1;
  }
  fprintf(f, "# Fig. 2 runs (%s, t_end = %g, dt = %g, eps = %g, h_int = %g); direction: sign of u_cell at the end\n",
          A->scene_path, sc.numerics.t_end, sc.numerics.dt, sc.model.eps, sc.numerics.h_int);
  fprintf(f, "# case seed direction u_cell_end z_mid_end max_abs_V_rel_minus_1 max_abs_m_rel_minus_1 wall_s (sum of step times, from the table rows)\n");
  for (int k = 0; k < 2; k++)
    fprintf(f, "%s %lu %s %.6e %.6f %.3e %.3e %.0f\n", names[k], A->seeds[k], sum[k].u_end > 0 ? "right" : "left",
            sum[k].u_end, sum[k].zmid_end, sum[k].vdrift, sum[k].mdrift, sum[k].wall);
  if (pf_atomic_commit(f, tmp, path) != PF_OK) return fprintf(stderr, "fig2: %s\n", pf_error_message()), 1;
  printf("fig2: case I (seed %lu) moves %s at %.4e, case II (seed %lu) moves %s at %.4e; volume drift %.2e, %.2e; "
         "surface-mass drift %.2e, %.2e\n", A->seeds[0], sum[0].u_end > 0 ? "right" : "left", sum[0].u_end,
         A->seeds[1], sum[1].u_end > 0 ? "right" : "left", sum[1].u_end, sum[0].vdrift, sum[1].vdrift, sum[0].mdrift,
         sum[1].mdrift);
  return 0;
}

int main(int argc, char **argv)
{
  fig2_args A = {.scene_path = "data/scenes/fig2.ini", .out = "reports/fig2", .seeds = {1, 2}};
  const char *manifest = NULL;
  int resume = 0, quiet = 0, only = -1, summary_only = 0;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  if (argc > 1 && strcmp(argv[1], "run") == 0) return engine(argc, argv);
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--scene") == 0 && i + 1 < argc) A.scene_path = argv[++i];
    else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) A.out = argv[++i];
    else if (strcmp(argv[i], "--manifest") == 0 && i + 1 < argc) manifest = argv[++i];
    else if (strcmp(argv[i], "--summary") == 0) summary_only = 1;
    else if (strcmp(argv[i], "--seeds") == 0 && i + 1 < argc) {
      if (sscanf(argv[++i], "%lu,%lu", &A.seeds[0], &A.seeds[1]) != 2) return usage();
    } else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc) {
      i++;
      if (strcmp(argv[i], "I") == 0) only = 0;
      else if (strcmp(argv[i], "II") == 0) only = 1;
      else return usage();
    } else if (strcmp(argv[i], "--resume") == 0) resume = 1;
    else if (strcmp(argv[i], "--quiet") == 0) quiet = 1;
    else if (strchr(argv[i], '=') && argv[i][0] != '-' && A.nover < 64) A.over[A.nover++] = argv[i];
    else return usage();
  }
  if (mkdir(A.out, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "fig2: cannot create %s\n", A.out);
    return 1;
  }
  if (manifest) return write_manifest(&A, manifest);
  if (summary_only) return write_summary(&A);
  for (int k = 0; k < 2; k++) {
    char dir[PATHLEN - 64], ck[PATHLEN];
    scene sc;
    if (only >= 0 && only != k) continue;
    if (case_scene(&A, k, &sc)) return fprintf(stderr, "fig2: %s\n", pf_error_message()), 1;
    snprintf(dir, sizeof dir, "%s/%s", A.out, names[k]);
    snprintf(ck, sizeof ck, "%s/checkpoint.h5", dir);
    struct stat sb;
    int have_ck = resume && stat(ck, &sb) == 0;
    if (!quiet)
      fprintf(stderr, "fig2: %s, seed %lu%s -> %s\n", names[k], A.seeds[k], have_ck ? " (resumed)" : "", dir);
    int rc = run_case(&sc, dir, have_ck ? ck : NULL, quiet);
    if (rc) return rc;
  }
  /* the summary needs both cases at t_end (with --case the other may still be running) */
  int rc = write_summary(&A);
  return rc == 4 ? 0 : rc;
}
