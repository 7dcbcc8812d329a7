/* figure: one driver for every figure of the paper, each described by a file (figure.h,
 * reproduce/figures/figN.ini).
 *
 *   figure all FIG.ini [--dir DIR] [--scene FILE] [-j N] [--gnuplot PROG] [--no-run] [section.key=value ...]
 *   figure manifest FIG.ini [--dir DIR] [--scene FILE] [section.key=value ...]
 *   figure summary FIG.ini [--partial] [--dir DIR] [--scene FILE] [section.key=value ...]
 *   figure --figure FIG.ini run SCENE [section.key=value ...] --out DIR [--restart CK] [--quiet]
 *   figure table2 TABLE.ini [--out DIR]
 *
 * manifest writes DIR/manifest.txt (reproduce/ensemble.h), one line per run of the description,
 * with the engine line `engine figure --figure FIG.ini`; the ensemble runner then runs each as
 * `figure --figure FIG.ini run ...`, which is `pfcell run` (solver/run/run.h) plus, at the
 * description's times, grid snapshots and surface profiles in the run's directory:
 *   snap_tT.dat      z rho phi c u_z u_rho on a grid of spacing 0.02 over z_c +- 3, rho in [0, 1]
 *                    (z_c the cell's mid-point), lab frame;
 *   arrows_tT.dat    z rho u_z u_rho on a grid of spacing 0.1;
 *   surface_tT.dat   the surface profile (run_write_surface's columns), at every profile time.
 * summary writes DIR/summary.dat from the runs' timeseries.dat, one row per run with the
 * description's columns (QUANTITIES below); it refuses while a run has not finished (exit 3: a
 * guard stopped it or it failed; 4: not yet at t_end); --partial writes the rows of the runs that have
 * finished and says so in the header; with it DIR/directions.dat, the same runs by case (the
 * name without its seed: split, binomial probability, speeds, polarisation, peak).  all does
 * manifest, the runner (-j N, default one per core; resumable), summary, the runner's summary
 * (runs.dat, when the description gives times) and gnuplot (when it gives a gnuplot file); with
 * --no-run (or FIGURE_NO_RUN=1 in the environment, so that `FIGURE_NO_RUN=1 make reproduce-figN`
 * redraws a figure from the committed tables) the runner is skipped and the summary is partial.  table2 writes DIR/table2.dat
 * and table2.md (default DIR reports) from the summaries that reproduce/table2.ini names: per
 * row of the paper's Table II the directions found with the fraction of runs (a run slower than
 * active_min_speed at its end counts as undecided), the mirror's, the passive droplets' and
 * whether they agree with the paper.  Paths are as given (run
 * from the source tree: the manifest then names no machine path). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ini.h>

#include "ensemble.h"
#include "fe.h"
#include "figure.h"
#include "locate.h"
#include "pf_util.h"
#include "run.h"
#include "scene.h"
#include "sim.h"

#define PATHLEN 1024

static volatile sig_atomic_t stop_flag = 0;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

/* ---- the engine: pfcell run with the figure's snapshots and profiles ---- */

typedef struct {
  const char *dir;
  double times[2 * FIG_MAXTIMES];
  int ntimes, snap[2 * FIG_MAXTIMES]; /* snap[i]: grid files as well as the profile */
  int quiet;
  long every; /* progress line every this many steps */
} engine_ctx;

/* One grid file of the state: pass 0 the fields on spacing 0.02, pass 1 the arrows on 0.1, over
 * 3 on either side of the cell and out to the widest wall radius there.  A sloped wall (slant_deg)
 * leaves grid points outside the channel: the field grid keeps its rectangle with nan there (so
 * that gnuplot's image sees whole blocks), the arrows leave them out.  The header gives the wall,
 * R(z) = radius + tan(slant_deg) z, for the picture. */
static int write_grid(const sim *S, const sim_obs *o, locator *L, const char *dir, const char *tag, int pass)
{
  double zc = 0.5 * (o->z_left + o->z_right), half = 0.5 * S->sc.domain.length;
  double z0 = fmax(-half, zc - 3), z1 = fmin(half, zc + 3), h = pass ? 0.1 : 0.02;
  double R0 = S->sc.domain.radius, ta = tan(S->sc.domain.slant_deg * PF_PI / 180);
  double Rmax = fmax(R0 + ta * z0, R0 + ta * z1);
  const int fld[4] = {FIELD_PHI, FIELD_C, FIELD_UZ, FIELD_UR};
  char path[PATHLEN], tmp[PATHLEN + 8];
  snprintf(path, sizeof path, "%s/%s_%s.dat", dir, pass ? "arrows" : "snap", tag);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) return fprintf(stderr, "figure: cannot write %s\n", tmp), 1;
  fprintf(f, "# t = %.6f, cell ends z = %.6f %.6f; %s; wall R(z) = %.9g + %.9g z\n", S->t, o->z_left, o->z_right,
          pass ? "z rho u_z u_rho (arrows, lab frame)" : "z rho phi c u_z u_rho (grid blocks per z, lab frame)", R0, ta);
  int nz = (int)floor((z1 - z0) / h + 1e-9), nr = (int)lround(Rmax / h);
  for (int i = 0; i <= nz; i++) {
    for (int j = pass; j <= nr - pass; j++) {
      double x[2] = {z0 + h * i, h * j}, v[4] = {0, 0, 0, 0}, Rz = R0 + ta * x[0];
      int miss = x[1] > Rz + 1e-9;
      if (!miss && x[1] > Rz - 1e-3) x[1] = Rz - 1e-3; /* inside the wall */
      for (int k = 0; k < 4 && !miss; k++) miss |= locate_eval(L, FE_P2, S->F->f[fld[k]], x, &v[k]) != PF_OK;
      if (miss) {
        if (!pass) fprintf(f, "%.4f %.4f nan nan nan nan\n", x[0], x[1]);
        continue;
      }
      if (pass) fprintf(f, "%.4f %.4f %.5e %.5e\n", x[0], x[1], v[2], v[3]);
      else fprintf(f, "%.4f %.4f %.5f %.5f %.5e %.5e\n", x[0], x[1], v[0], v[1], v[2], v[3]);
    }
    if (!pass) fprintf(f, "\n");
  }
  if (pf_atomic_commit(f, tmp, path) != PF_OK) return fprintf(stderr, "figure: %s\n", pf_error_message()), 1;
  return 0;
}

static int write_snapshot(const sim *S, const sim_obs *o, const char *dir, const char *tag)
{
  locator *L = NULL;
  if (locate_create(S->F->m, &L) != PF_OK) return 1;
  int bad = write_grid(S, o, L, dir, tag, 0) || write_grid(S, o, L, dir, tag, 1);
  locate_destroy(&L);
  return bad;
}

static void progress(const sim *S, const sim_obs *o, double secs, double eta, void *vctx)
{
  engine_ctx *c = vctx;
  for (int i = 0; i < c->ntimes; i++) {
    if (S->step != lround(c->times[i] / S->sc.numerics.dt)) continue;
    char tag[32], path[PATHLEN];
    snprintf(tag, sizeof tag, "t%.2f", c->times[i]);
    snprintf(path, sizeof path, "%s/surface_%s.dat", c->dir, tag);
    if (run_write_surface(S, path) != PF_OK) fprintf(stderr, "figure: %s\n", pf_error_message());
    if (c->snap[i] && write_snapshot(S, o, c->dir, tag)) fprintf(stderr, "figure: snapshot %s failed\n", tag);
  }
  if (!c->quiet && S->step % c->every == 0)
    fprintf(stderr, "figure %s: step %ld t %.3f ndof %d V/V0-1 %+.2e u_cell %+.4e c_R-c_L %+.3e %.2f s/step ETA %.0f s\n",
            c->dir, S->step, S->t, o->ndof, o->V_rel - 1, o->u_cell, o->c_right - o->c_left, secs, eta);
}

static int has_time(const double *t, int n, double x, double t_end)
{
  for (int i = 0; i < n; i++)
    if ((t[i] < 0 ? t_end : t[i]) == x) return 1;
  return 0;
}

/* The profile and snapshot times up to t_end ('end': t_end itself), ascending, each once. */
static void engine_times(const figure *F, double t_end, engine_ctx *c)
{
  double all[2 * FIG_MAXTIMES];
  int n = 0;
  for (int i = 0; i < F->nprof; i++) all[n++] = F->prof[i] < 0 ? t_end : F->prof[i];
  for (int i = 0; i < F->nsnap; i++) all[n++] = F->snap[i] < 0 ? t_end : F->snap[i];
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++)
      if (all[j] < all[i]) { double x = all[i]; all[i] = all[j], all[j] = x; }
  for (int i = 0; i < n; i++) {
    if (c->ntimes > 0 && all[i] == c->times[c->ntimes - 1]) continue;
    if (all[i] > t_end + 1e-9) continue;
    c->snap[c->ntimes] = has_time(F->snap, F->nsnap, all[i], t_end);
    c->times[c->ntimes++] = all[i];
  }
}

/* figure --figure FIG run SCENE [key=value ...] --out DIR [--restart CK] [--quiet] */
static int engine(const figure *F, int argc, char **argv)
{
  const char *out = NULL, *restart = NULL;
  scene sc;
  engine_ctx c = {0};
  if (argc < 2 || scene_load(argv[1], &sc) != PF_OK) goto fail;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else if (strcmp(argv[i], "--restart") == 0 && i + 1 < argc) restart = argv[++i];
    else if (strcmp(argv[i], "--quiet") == 0) c.quiet = 1;
    else if (strchr(argv[i], '=') && argv[i][0] != '-') {
      if (scene_override(&sc, argv[i]) != PF_OK) goto fail;
    } else return fprintf(stderr, "figure run: unexpected argument %s\n", argv[i]), 2;
  }
  if (!out) return fprintf(stderr, "figure run: --out DIR is missing\n"), 2;
  if (scene_validate(&sc) != PF_OK) goto fail;
  c.dir = out;
  engine_times(F, sc.numerics.t_end, &c);
  c.every = lround(0.1 / sc.numerics.dt) > 0 ? lround(0.1 / sc.numerics.dt) : 1;
  run_options o = {.out = out, .restart = restart, .stop = &stop_flag, .progress = progress, .progress_ctx = &c};
  int stopped = 0;
  if (run_scene(&sc, &o, &stopped) != PF_OK) goto fail;
  if (stopped == RUN_GUARD_STOP) {
    fprintf(stderr, "figure: %s was stopped by a guard (%s/run_status.txt): it failed\n", out, out);
    return 3;
  }
  if (stopped == RUN_ENDED) return 0; /* finished early: run_status.txt says ended (run_end_time) */
  if (stopped) return fprintf(stderr, "figure: stopped; checkpoint in %s\n", out), 130;
  return 0;
fail:
  if (argc < 2) return fprintf(stderr, "figure run: SCENE is missing\n"), 2;
  fprintf(stderr, "figure: %s\n", pf_error_message());
  return 1;
}

/* ---- the manifest ---- */

static int run_scene_of(const fig_run *r, scene *sc)
{
  if (scene_load(r->scene, sc) != PF_OK) return 1;
  for (int i = 0; i < r->nover; i++)
    if (scene_override(sc, r->over[i]) != PF_OK) return 1;
  return scene_validate(sc) != PF_OK;
}

static int write_manifest(const figure *F)
{
  char path[PATHLEN], tmp[PATHLEN + 8];
  const char *over[FIG_MAXOVER];
  scene sc;
  for (int k = 0; k < F->nrun; k++)
    if (run_scene_of(&F->run[k], &sc))
      return fprintf(stderr, "figure: run %s: %s\n", F->run[k].name, pf_error_message()), 1;
  snprintf(path, sizeof path, "%s/manifest.txt", F->dir);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) return fprintf(stderr, "figure: cannot write %s\n", tmp), 1;
  fprintf(f, "# %s, %d run%s (written by figure manifest %s; run: ensemble -j N %s, then figure summary)\n"
             "# name scene out_dir overrides\nengine figure --figure %s\n",
          F->title, F->nrun, F->nrun == 1 ? "" : "s", F->path, path, F->path);
  for (int k = 0; k < F->nrun; k++) {
    const fig_run *r = &F->run[k];
    for (int i = 0; i < r->nover; i++) over[i] = r->over[i];
    ens_manifest_line(f, r->name, r->scene, r->out, over, r->nover);
  }
  if (pf_atomic_commit(f, tmp, path) != PF_OK) return fprintf(stderr, "figure: %s\n", pf_error_message()), 1;
  return 0;
}

/* ---- the summary ---- */

/* The columns of a run's timeseries.dat the summary uses, by name (ens_series_read). */
static const char *const SERIES_COLS[] = {"step", "t", "V_rel", "m_rel", "u_cell", "z_left", "z_right",
                                          "c_left", "c_right", "step_seconds"};
typedef ens_series series;
#define series_free ens_series_free

static int series_read(const char *dir, series *s)
{
  char err[512];
  return ens_series_read(dir, SERIES_COLS, 10, s, err, sizeof err) != 0;
}

enum { C_STEP, C_T, C_V, C_M, C_U, C_ZL, C_ZR, C_CL, C_CR, C_SECS };
#define LAST(s, c) ((s)->v[c][(s)->n - 1])
#define DC(s, i) ((s)->v[C_CR][i] - (s)->v[C_CL][i])

/* Least-squares slope of ln|c_R - c_L| over t in [t0, t1]; nan if the difference changes sign or
 * vanishes there, or fewer than 3 rows; *rms the residual's root mean square. */
static double growth_rate(const series *s, double t0, double t1, double *rms)
{
  double st = 0, sy = 0, stt = 0, sty = 0, sign = 0;
  int n = 0;
  *rms = NAN;
  for (long i = 0; i < s->n; i++) {
    double t = s->v[C_T][i], d = DC(s, i);
    if (t < t0 - 1e-9 || t > t1 + 1e-9) continue;
    if (d == 0 || (sign != 0 && d * sign < 0)) return NAN;
    sign = d, n++;
    st += t, sy += log(fabs(d)), stt += t * t, sty += t * log(fabs(d));
  }
  if (n < 3) return NAN;
  double lam = (n * sty - st * sy) / (n * stt - st * st), b = (sy - lam * st) / n, r2 = 0;
  for (long i = 0; i < s->n; i++) {
    double t = s->v[C_T][i];
    if (t < t0 - 1e-9 || t > t1 + 1e-9) continue;
    double e = log(fabs(DC(s, i))) - (lam * t + b);
    r2 += e * e;
  }
  *rms = sqrt(r2 / n);
  return lam;
}

static double max_drift(const series *s, int col)
{
  double m = 0;
  for (long i = 0; i < s->n; i++) m = fmax(m, fabs(s->v[col][i] - 1));
  return m;
}

/* The run's seconds of steps: the sum of timing.dat's total column (every step, every process
 * segment); without it, the row's step time for every step since the last row (an estimate that
 * runs high when the rows fall on remeshing steps, as they do at adapt_interval 10 and rows
 * every 10 steps). */
static double wall_seconds(const char *dir, const series *s)
{
  static const char *const total[] = {"total"};
  char path[FIG_STR + 32], err[256];
  ens_series tm;
  double w = 0, prev = 0;
  snprintf(path, sizeof path, "%s/timing.dat", dir);
  if (ens_table_read(path, "step_from", total, 1, &tm, err, sizeof err) == 0) {
    for (long i = 0; i < tm.n; i++) w += tm.v[0][i];
    ens_series_free(&tm);
    return w;
  }
  for (long i = 0; i < s->n; i++) w += s->v[C_SECS][i] * (s->v[C_STEP][i] - prev), prev = s->v[C_STEP][i];
  return w;
}

/* One summary entry: column name, the run (its directory), its scene and series -> text. */
typedef void (*quantity_fn)(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n);
typedef struct { const char *name, *note; quantity_fn fn; } quantity;

#define Q(fname, fmt, expr)                                                                                          \
  static void fname(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)       \
  {                                                                                                                   \
    (void)F, (void)r, (void)sc, (void)s;                                                                              \
    snprintf(buf, n, fmt, expr);                                                                                      \
  }
Q(q_seed, "%lu", (unsigned long)sc->init.seed)
Q(q_pe, "%g", sc->model.Pe)
Q(q_eps, "%g", sc->model.eps)
Q(q_hint, "%g", sc->numerics.h_int)
Q(q_direction, "%s", LAST(s, C_U) > 0 ? "right" : "left")
Q(q_uend, "%.6e", LAST(s, C_U))
Q(q_zmid, "%.6f", 0.5 * (LAST(s, C_ZL) + LAST(s, C_ZR)))
Q(q_vdrift, "%.3e", max_drift(s, C_V))
Q(q_mdrift, "%.3e", max_drift(s, C_M))
Q(q_wall, "%.0f", wall_seconds(r->out, s))
Q(q_tlast, "%g", LAST(s, C_T))
Q(q_dc0, "%.6e", DC(s, 0))
Q(q_dcend, "%.6e", DC(s, s->n - 1))

static void q_lambda_window(const series *s, double t0, double t1, char *buf, size_t n, int want_rms)
{
  double rms, lam = growth_rate(s, t0, t1, &rms);
  snprintf(buf, n, "%.5e", want_rms ? rms : lam);
}
static void q_lambda(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)r, (void)sc;
  q_lambda_window(s, F->fit[0], F->fit[1], buf, n, 0);
}
static void q_lambda_rms(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)r, (void)sc;
  q_lambda_window(s, F->fit[0], F->fit[1], buf, n, 1);
}
static void q_lambda_first(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)r, (void)sc;
  q_lambda_window(s, F->fit[0], 0.5 * (F->fit[0] + F->fit[1]), buf, n, 0);
}
static void q_lambda_second(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)r, (void)sc;
  q_lambda_window(s, 0.5 * (F->fit[0] + F->fit[1]), F->fit[1], buf, n, 0);
}

/* mean u_cell over the fit window (rows in it; nan without rows) */
static void q_umean(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)r, (void)sc;
  double sum = 0;
  int k = 0;
  if (F->fit[1] <= 0) { /* no window in the description */
    snprintf(buf, n, "nan");
    return;
  }
  for (long i = 0; i < s->n; i++)
    if (s->v[C_T][i] >= F->fit[0] - 1e-9 && s->v[C_T][i] <= F->fit[1] + 1e-9) sum += s->v[C_U][i], k++;
  snprintf(buf, n, "%.6e", k ? sum / k : NAN);
}

static double run_end_time(const char *dir, const scene *sc);

/* The film between the cell and the wall at the end: the smallest R(z) - rho over the points of
 * the phi = 1/2 contour in RUN/surface_tT.dat, T = t_end or the time a guard ended the run
 * (run_end_time; nan without that profile), R(z) the wall radius (domain.radius + tan(slant_deg) z). */
static void q_film(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)F, (void)s;
  char path[PATHLEN + 64], line[512];
  snprintf(path, sizeof path, "%s/surface_t%.2f.dat", r->out, run_end_time(r->out, sc));
  FILE *f = fopen(path, "r");
  double gap = INFINITY, ta = tan(sc->domain.slant_deg * PF_PI / 180);
  while (f && fgets(line, sizeof line, f)) {
    int cell;
    double sarc, z, rho;
    if (line[0] == '#' || sscanf(line, "%d %lf %lf %lf", &cell, &sarc, &z, &rho) != 4) continue;
    gap = fmin(gap, sc->domain.radius + ta * z - rho);
  }
  if (f) fclose(f);
  snprintf(buf, n, "%.6e", isinf(gap) ? NAN : gap);
}

/* u_cell at t (the last row at or before it; nan before the first row) */
static double u_at(const series *s, double t)
{
  double u = NAN;
  for (long i = 0; i < s->n && s->v[C_T][i] <= t + 1e-9; i++) u = s->v[C_U][i];
  return u;
}

/* |u_cell(t_end) - u_cell(t_end - 2)| / |u_cell(t_end)|: below 0.02 the speed has levelled */
static void q_uchange(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)F, (void)r, (void)sc;
  double t = LAST(s, C_T), u1 = LAST(s, C_U), u0 = u_at(s, t - 2);
  snprintf(buf, n, "%.3e", fabs(u1 - u0) / fabs(u1));
}

/* the myosin's side at the end: rear when c_R - c_L and u_cell have opposite signs */
static void q_myosin(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)
{
  (void)F, (void)r, (void)sc;
  double dc = DC(s, s->n - 1), u = LAST(s, C_U);
  snprintf(buf, n, "%s", dc * u < 0 ? "rear" : dc * u > 0 ? "front" : "none");
}

/* the time of the last sign change of column col (or of c_R - c_L for col < 0) after t = 0.05
 * (the first rows are the start's transient): where the run settles into its final sign; 0 if
 * it never changes */
static double last_turn(const series *s, int col)
{
  double t_turn = 0, prev = 0;
  for (long i = 0; i < s->n; i++) {
    if (s->v[C_T][i] < 0.05) continue;
    double v = col < 0 ? DC(s, i) : s->v[col][i];
    if (isnan(v)) continue;
    if (v != 0 && prev != 0 && v * prev < 0) t_turn = s->v[C_T][i];
    if (v != 0) prev = v;
  }
  return t_turn;
}
Q(q_uturn, "%g", last_turn(s, C_U))
Q(q_dcturn, "%g", last_turn(s, -1))

/* the first time |c_R - c_L| reaches 0.5 (polarised; nan if never) */
static double t_polarised(const series *s)
{
  for (long i = 0; i < s->n; i++)
    if (fabs(DC(s, i)) >= 0.5) return s->v[C_T][i];
  return NAN;
}
Q(q_tpol, "%g", t_polarised(s))

/* the row of the largest |u_cell| */
static long peak_row(const series *s)
{
  long k = 0;
  for (long i = 1; i < s->n; i++)
    if (fabs(s->v[C_U][i]) > fabs(s->v[C_U][k])) k = i;
  return k;
}
Q(q_upeak, "%.6e", s->v[C_U][peak_row(s)])
Q(q_tpeak, "%g", s->v[C_T][peak_row(s)])

/* Two cells (cells.dat), read once per run (the three pair columns share it): the rows where
 * both are found (ncells 2), their u_cell; t_pair the last time after t = 0.05 their signs
 * differed (0: never), u0, u1 at the last such row; rows 0: no cells.dat or never two cells. */
typedef struct { long rows; double t_pair, u0, u1; } pair_info;

static const pair_info *pair_scan(const fig_run *r)
{
  static char done_for[PATHLEN] = "";
  static pair_info P;
  if (!strcmp(done_for, r->out)) return &P;
  snprintf(done_for, sizeof done_for, "%s", r->out);
  char path[PATHLEN + 32], line[1024];
  snprintf(path, sizeof path, "%s/cells.dat", r->out);
  FILE *f = fopen(path, "r");
  double t_prev = NAN, ua = NAN, ub = NAN;
  P = (pair_info){0, 0, NAN, NAN};
  while (f && fgets(line, sizeof line, f)) {
    long step;
    int cell, nc;
    double t, V, Vr, u;
    if (line[0] == '#' || sscanf(line, "%ld %lf %d %d %lf %lf %lf", &step, &t, &cell, &nc, &V, &Vr, &u) != 7) continue;
    if (nc != 2) continue;
    if (t != t_prev) ua = ub = NAN, t_prev = t;
    if (cell == 0) ua = u;
    else if (cell == 1) ub = u;
    if (!isnan(ua) && !isnan(ub)) {
      P.rows++;
      P.u0 = ua, P.u1 = ub;
      if (t > 0.05 && ua * ub < 0) P.t_pair = t;
    }
  }
  if (f) fclose(f);
  return &P;
}
#define PAIR_Q(fname, none, fmt, expr)                                                                            \
  static void fname(const figure *F, const fig_run *r, const scene *sc, const series *s, char *buf, size_t n)     \
  {                                                                                                                 \
    (void)F, (void)sc, (void)s;                                                                                     \
    const pair_info *p = pair_scan(r);                                                                              \
    if (!p->rows) snprintf(buf, n, "%s", none);                                                                     \
    else snprintf(buf, n, fmt, expr);                                                                               \
  }
PAIR_Q(q_pair_dir, "none", "%s", p->u0 * p->u1 < 0 ? "opposite" : p->u0 + p->u1 > 0 ? "same_right" : "same_left")
PAIR_Q(q_pair_t, "nan", "%g", p->t_pair)
PAIR_Q(q_pair_u, "nan", "%.6e", 0.5 * (p->u0 + p->u1))

static const quantity QUANTITIES[] = {
  {"seed", NULL, q_seed},
  {"Pe", NULL, q_pe},
  {"eps", NULL, q_eps},
  {"h_int", NULL, q_hint},
  {"direction", NULL, q_direction},
  {"u_cell_end", NULL, q_uend},
  {"z_mid_end", NULL, q_zmid},
  {"max_abs_V_rel_minus_1", NULL, q_vdrift},
  {"max_abs_m_rel_minus_1", NULL, q_mdrift},
  {"wall_s", "seconds of steps: the sum of timing.dat's total (without it, from the table rows)", q_wall},
  {"t_last", NULL, q_tlast},
  {"dc_0", NULL, q_dc0},
  {"dc_end", NULL, q_dcend},
  {"lambda", "slope of ln|c_R - c_L| over the fit window", q_lambda},
  {"lambda_rms", "its residual's rms", q_lambda_rms},
  {"lambda_first", "the slope over the window's first half", q_lambda_first},
  {"lambda_second", "over its second half", q_lambda_second},
  {"u_cell_mean", "mean u_cell over the fit window", q_umean},
  {"film_end", "smallest wall gap R(z) - rho of the phi = 1/2 contour at t_end", q_film},
  {"u_cell_change_2", "|u_cell(t_end) - u_cell(t_end - 2)| / |u_cell(t_end)|, levelled below 0.02", q_uchange},
  {"myosin", "rear or front: the side of the larger c at the end, against the motion", q_myosin},
  {"t_u_turn", "the last sign change of u_cell after t = 0.05 (0: none)", q_uturn},
  {"t_dc_turn", "the last sign change of c_R - c_L after t = 0.05 (0: none)", q_dcturn},
  {"t_polarised", "the first time |c_R - c_L| >= 0.5 (nan: never)", q_tpol},
  {"u_peak", "u_cell where |u_cell| is largest", q_upeak},
  {"t_peak", "its time", q_tpeak},
  {"pair_direction", "two cells (cells.dat) at the last row with both: same_left, same_right or opposite (none: never two)", q_pair_dir},
  {"t_pair", "the last time after t = 0.05 the two cells' u_cell had opposite signs (0: never)", q_pair_t},
  {"u_pair_end", "the mean of the two cells' u_cell at that last row", q_pair_u},
};
enum { NQUANT = (int)(sizeof QUANTITIES / sizeof QUANTITIES[0]) };

static const quantity *quantity_find(const char *name)
{
  for (int i = 0; i < NQUANT; i++)
    if (!strcmp(QUANTITIES[i].name, name)) return &QUANTITIES[i];
  return NULL;
}

/* The run in dir is not known to have failed: its run_status.txt says finished or ended (a
 * guard's end before t_end, guard.h), or says interrupted (a resumable run), or is absent (runs
 * older than the status file). */
static int run_usable(const char *dir)
{
  char path[PATHLEN + 32], word[32] = "";
  snprintf(path, sizeof path, "%s/run_status.txt", dir);
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  int n = fscanf(f, "%31s", word);
  fclose(f);
  return n == 1 && (strcmp(word, "finished") == 0 || strcmp(word, "ended") == 0 || strcmp(word, "interrupted") == 0);
}

/* The time the run ends at: the t= of an "ended" run_status.txt (a guard ended it, guard.h), else
 * t_end.  The profiles and quantities "at the end" are taken there. */
static double run_end_time(const char *dir, const scene *sc)
{
  char path[PATHLEN + 32], line[512] = "";
  snprintf(path, sizeof path, "%s/run_status.txt", dir);
  FILE *f = fopen(path, "r");
  if (f) {
    if (!fgets(line, sizeof line, f)) line[0] = 0;
    fclose(f);
  }
  const char *t = strstr(line, " t=");
  double x;
  if (strncmp(line, "ended", 5) == 0 && t && sscanf(t + 3, "%lf", &x) == 1) return x;
  return sc->numerics.t_end;
}

/* "# run COLUMNS (NOTES)": one note in brackets as it is, several as "name: note; ..." */
static void summary_header(FILE *f, const quantity *const *q, int nq)
{
  int nnote = 0;
  fprintf(f, "# %s", "case");
  for (int i = 0; i < nq; i++) fprintf(f, " %s", q[i]->name), nnote += q[i]->note != NULL;
  for (int i = 0, k = 0; i < nq; i++) {
    if (!q[i]->note) continue;
    if (nnote == 1) fprintf(f, " (%s)", q[i]->note);
    else fprintf(f, "%s%s: %s%s", k ? "; " : " (", q[i]->name, q[i]->note, k == nnote - 1 ? ")" : "");
    k++;
  }
  fprintf(f, "\n");
}

/* The run's surface profile and centreline at each profile time as RUN/surface_tT.dat and
 * RUN/centreline_tT.dat: the engine writes the surface during the run; for a run another engine
 * ran (pfcell), and for the centreline, the run's own profiles/ table of that step (the same
 * writers, run.c) is copied. */
static void profiles_complete(const figure *F, const fig_run *r, const scene *sc, double t_last)
{
  static const char *const what[] = {"surface", "centreline"};
  double t_end = run_end_time(r->out, sc);
  for (int i = 0; i < F->nprof; i++)
    for (int w = 0; w < 2; w++) {
      double t = F->prof[i] < 0 ? t_end : F->prof[i];
      if (t > t_end + 1e-9 || t > t_last + 0.5 * sc->numerics.dt) continue; /* after a guard's end, or not reached yet */
      char want[PATHLEN], from[PATHLEN], buf[65536];
      snprintf(want, sizeof want, "%s/%s_t%.2f.dat", r->out, what[w], t);
      snprintf(from, sizeof from, "%s/profiles/%s_%08ld.dat", r->out, what[w], lround(t / sc->numerics.dt));
      struct stat sb;
      if (stat(want, &sb) == 0 || stat(from, &sb) != 0) continue;
      /* pf_atomic_*: an interrupted copy never stands as the profile */
      char tmp[PATHLEN + 8];
      FILE *a = fopen(from, "rb"), *b = a ? pf_atomic_open(want, tmp, sizeof tmp) : NULL;
      size_t n;
      while (b && (n = fread(buf, 1, sizeof buf, a)) > 0 && fwrite(buf, 1, n, b) == n) {}
      int read_bad = a && ferror(a);
      if (a) fclose(a);
      if (b && read_bad) {
        fclose(b);
        remove(tmp);
      }
      if (!b || read_bad || pf_atomic_commit(b, tmp, want) != PF_OK) fprintf(stderr, "figure: cannot write %s\n", want);
    }
}

/* 0: run k has finished at t_end (or a guard ended it before, run_end_time); 3: it failed (a
 * guard's stop, an error); 4: not yet at its end */
static int run_done(const figure *F, int k)
{
  series s;
  scene sc;
  const fig_run *r = &F->run[k];
  if (run_scene_of(r, &sc) || series_read(r->out, &s)) return run_usable(r->out) ? 4 : 3;
  double t_last = LAST(&s, C_T); /* series_read fails on a table without rows */
  series_free(&s);
  /* the profile times a running (or stopped) run has passed are copied as well, for the
   * figures of --partial */
  profiles_complete(F, r, &sc, t_last);
  if (!run_usable(r->out)) return 3;
  return t_last < run_end_time(r->out, &sc) - 0.5 * sc.numerics.dt ? 4 : 0;
}

/* ---- DIR/directions.dat: the runs by case ---- */

/* A run's case: its name without the seed's level (a token s1, s2, ...), so that the seeds of
 * one set of conditions share it. */
static void case_of(const char *name, char *out, size_t n)
{
  char buf[64], *save = NULL;
  size_t len = 0;
  snprintf(buf, sizeof buf, "%s", name);
  out[0] = 0;
  for (char *w = strtok_r(buf, "_", &save); w; w = strtok_r(NULL, "_", &save)) {
    if (w[0] == 's' && w[1] && strspn(w + 1, "0123456789") == strlen(w + 1)) continue;
    len += (size_t)snprintf(out + len, len < n ? n - len : 0, "%s%s", len ? "_" : "", w);
  }
}

/* mean and sample standard deviation of the finite values among v[0..n) (nan without; sd nan
 * with one) */
static void mean_sd(const double *v, int n, double *mean, double *sd)
{
  double s = 0, q = 0;
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) s += v[i], m++;
  *mean = m ? s / m : NAN;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) q += (v[i] - *mean) * (v[i] - *mean);
  *sd = m > 1 ? sqrt(q / (m - 1)) : NAN;
}

/* |u_cell| at t, nan if the run ended before t */
static double speed_at(const series *s, double t)
{
  return LAST(s, C_T) < t - 1e-9 ? NAN : fabs(u_at(s, t));
}

/* |u_cell| at the end below this: no side chosen (above the drift of a relaxing cigar, 3e-4 to
 * 8e-4: notes/2026-12-20-pilots.md; Table II's passive_min_speed) */
#define FIG_UNDECIDED 1e-3

/* One row per case over its finished runs (done[k]): how many go left, right (the sign of u_cell
 * at the end) or are undecided (|u_cell| < FIG_UNDECIDED there), the two-sided binomial
 * probability of the decided split without a cue, the speed |u_cell| at t = 10 and 20, the time
 * to polarise (|c_R - c_L| >= 0.5) of those that did, the peak speed and its time. */
static int write_directions(const figure *F, const int *done)
{
  char path[PATHLEN], tmp[PATHLEN + 8], key[FIG_MAXRUN][64];
  snprintf(path, sizeof path, "%s/directions.dat", F->dir);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) return fprintf(stderr, "figure: cannot write %s\n", tmp), 1;
  fprintf(f, "# %s by case (a case: the run name without its seed), finished runs only (figure summary); left,\n"
             "# right: the sign of u_cell at the end, undecided: |u_cell| < %g there; p_two_sided: P(a split at\n"
             "# least this uneven, to either side | Binomial(left + right, 1/2)), the chance of it without a cue;\n"
             "# u10, u20: |u_cell| at t = 10, 20 (mean, sample sd; runs that reached it); polarised: runs with\n"
             "# |c_R - c_L| >= 0.5 at some time, t_pol its first time (mean, sd); u_peak, t_peak: the largest\n"
             "# |u_cell| and its time (means)\n"
             "# case runs left right undecided p_two_sided u10_mean u10_sd u20_mean u20_sd polarised t_pol_mean "
             "t_pol_sd u_peak_mean t_peak_mean\n",
          F->title, FIG_UNDECIDED);
  for (int k = 0; k < F->nrun; k++) case_of(F->run[k].name, key[k], sizeof key[k]);
  for (int k = 0; k < F->nrun; k++) {
    int first = 1;
    for (int j = 0; j < k; j++) first &= strcmp(key[j], key[k]) != 0;
    if (!first) continue;
    int n = 0, left = 0, right = 0, und = 0, npol = 0;
    double u10[FIG_MAXRUN], u20[FIG_MAXRUN], tp[FIG_MAXRUN], up[FIG_MAXRUN], tk[FIG_MAXRUN];
    for (int j = k; j < F->nrun; j++) {
      series s;
      if (!done[j] || strcmp(key[j], key[k]) || series_read(F->run[j].out, &s)) continue;
      double ue = LAST(&s, C_U);
      if (fabs(ue) < FIG_UNDECIDED) und++;
      else if (ue > 0) right++;
      else left++;
      u10[n] = speed_at(&s, 10), u20[n] = speed_at(&s, 20), tp[n] = t_polarised(&s);
      npol += isfinite(tp[n]);
      long pk = peak_row(&s);
      up[n] = fabs(s.v[C_U][pk]), tk[n] = s.v[C_T][pk];
      n++;
      series_free(&s);
    }
    if (n == 0) continue;
    double p2, m[10];
    ens_binomial_p(left, right, &p2);
    mean_sd(u10, n, &m[0], &m[1]);
    mean_sd(u20, n, &m[2], &m[3]);
    mean_sd(tp, n, &m[4], &m[5]);
    mean_sd(up, n, &m[6], &m[7]);
    mean_sd(tk, n, &m[8], &m[9]);
    fprintf(f, "%s %d %d %d %d %.4g %.4e %.3e %.4e %.3e %d %.4g %.3g %.4e %.4g\n", key[k], n, left, right, und, p2,
            m[0], m[1], m[2], m[3], npol, m[4], m[5], m[6], m[8]);
  }
  if (pf_atomic_commit(f, tmp, path) != PF_OK) return fprintf(stderr, "figure: %s\n", pf_error_message()), 1;
  return 0;
}

/* DIR/summary.dat, one row per run; partial: the finished runs only (the header says how many);
 * then DIR/directions.dat from the same runs */
static int write_summary(const figure *F, int partial)
{
  const quantity *q[FIG_MAXCOL];
  int done[FIG_MAXRUN], ndone = 0;
  scene sc0;
  for (int i = 0; i < F->ncol; i++)
    if (!(q[i] = quantity_find(F->col[i]))) return fprintf(stderr, "figure: %s: no summary column %s\n", F->path, F->col[i]), 2;
  if (run_scene_of(&F->run[0], &sc0)) return fprintf(stderr, "figure: %s\n", pf_error_message()), 1;
  for (int k = 0; k < F->nrun; k++) {
    int st = run_done(F, k);
    done[k] = st == 0, ndone += st == 0;
    if (st == 0 || partial) continue;
    if (st == 3)
      fprintf(stderr, "figure: %s/run_status.txt does not say finished (stopped by a guard, failed or running); no "
              "summary\n", F->run[k].out);
    else fprintf(stderr, "figure: %s has not reached t_end yet; no summary\n", F->run[k].out);
    return st;
  }
  char path[PATHLEN], tmp[PATHLEN + 8], buf[128];
  snprintf(path, sizeof path, "%s/summary.dat", F->dir);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) return fprintf(stderr, "figure: cannot write %s\n", tmp), 1;
  fprintf(f, "# %s runs; the first, %s: %s, t_end = %g, dt = %g, eps = %g, h_int = %g (every run's overrides: "
             "manifest.txt); direction: sign of u_cell at the end\n",
          F->title, F->run[0].name, F->run[0].scene, sc0.numerics.t_end, sc0.numerics.dt, sc0.model.eps,
          sc0.numerics.h_int);
  if (ndone < F->nrun) fprintf(f, "# partial: %d of the %d runs have finished\n", ndone, F->nrun);
  if (F->fit[1] > 0) fprintf(f, "# fit window of the growth rates: t in [%g, %g]\n", F->fit[0], F->fit[1]);
  summary_header(f, q, F->ncol);
  for (int k = 0; k < F->nrun; k++) {
    series s;
    scene sc;
    if (!done[k]) continue;
    run_scene_of(&F->run[k], &sc);
    series_read(F->run[k].out, &s);
    fprintf(f, "%s", F->run[k].name);
    for (int i = 0; i < F->ncol; i++) q[i]->fn(F, &F->run[k], &sc, &s, buf, sizeof buf), fprintf(f, " %s", buf);
    fprintf(f, "\n");
    printf("figure: %s: %s, u_cell %.4e at t = %g\n", F->run[k].name, LAST(&s, C_U) > 0 ? "right" : "left",
           LAST(&s, C_U), LAST(&s, C_T));
    series_free(&s);
  }
  if (pf_atomic_commit(f, tmp, path) != PF_OK) return fprintf(stderr, "figure: %s\n", pf_error_message()), 1;
  return write_directions(F, done);
}

/* ---- Table II from the summaries (reproduce/table2.ini) ---- */

typedef struct {
  char mode[32], paper[64], paper_passive[8], figure[FIG_STR], active[64], mirror[64], passive[64], suffix[32];
  char passive_suffix[32]; /* the passive droplets' suffix; empty: suffix (they need no time step of their own) */
  int has_passive_suffix;
} t2_row;
typedef struct { t2_row row[16]; int n; double vmin, amin; } t2_set;

static int t2_entry(void *user, const char *section, const char *key, const char *v)
{
  t2_set *T = user;
  if (!strcmp(section, "table2")) {
    if (!strcmp(key, "passive_min_speed")) T->vmin = strtod(v, NULL);
    else if (!strcmp(key, "active_min_speed")) T->amin = strtod(v, NULL);
    else return 0;
    return 1;
  }
  if (T->n == 0 || strcmp(T->row[T->n - 1].mode, section)) {
    if (T->n == 16) return 0;
    snprintf(T->row[T->n++].mode, sizeof T->row[0].mode, "%s", section);
  }
  t2_row *r = &T->row[T->n - 1];
  if (!strcmp(key, "paper")) snprintf(r->paper, sizeof r->paper, "%s", v);
  else if (!strcmp(key, "paper_passive")) snprintf(r->paper_passive, sizeof r->paper_passive, "%s", v);
  else if (!strcmp(key, "figure")) snprintf(r->figure, sizeof r->figure, "%s", v);
  else if (!strcmp(key, "active")) snprintf(r->active, sizeof r->active, "%s", v);
  else if (!strcmp(key, "mirror")) snprintf(r->mirror, sizeof r->mirror, "%s", v);
  else if (!strcmp(key, "passive")) snprintf(r->passive, sizeof r->passive, "%s", v);
  else if (!strcmp(key, "suffix")) snprintf(r->suffix, sizeof r->suffix, "%s", v);
  else if (!strcmp(key, "passive_suffix"))
    snprintf(r->passive_suffix, sizeof r->passive_suffix, "%s", v), r->has_passive_suffix = 1;
  else return 0;
  return 1;
}

/* Runs of DIR/summary.dat whose names start with prefix and end with suffix (may be empty): how
 * many, how many go right and how many left at |u_cell_end| >= amin (the others are undecided),
 * and the smallest |u_cell_end| among them.  Returns -1 without a summary. */
static int t2_count(const char *dir, const char *prefix, const char *suffix, double amin, int *right, int *left,
                    double *umin)
{
  size_t ls = strlen(suffix);
  char path[PATHLEN], line[8192];
  snprintf(path, sizeof path, "%s/summary.dat", dir);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  int n = 0, idir = -1, iu = -1;
  *right = *left = 0, *umin = INFINITY;
  while (fgets(line, sizeof line, f)) {
    char *w[64], *save = NULL;
    int nw = 0;
    for (char *p = strtok_r(line, " \t\n", &save); p && nw < 64; p = strtok_r(NULL, " \t\n", &save)) w[nw++] = p;
    if (nw > 1 && !strcmp(w[0], "#") && !strcmp(w[1], "case")) {
      for (int i = 2; i < nw; i++) {
        if (!strcmp(w[i], "direction")) idir = i - 1;
        if (!strcmp(w[i], "u_cell_end")) iu = i - 1;
      }
      continue;
    }
    if (nw == 0 || w[0][0] == '#' || strncmp(w[0], prefix, strlen(prefix)) || idir < 0 || iu < 0 || nw <= iu) continue;
    size_t lw = strlen(w[0]);
    if (lw < ls || strcmp(w[0] + lw - ls, suffix)) continue;
    n++;
    double u = fabs(strtod(w[iu], NULL));
    *right += !strcmp(w[idir], "right") && u >= amin;
    *left += !strcmp(w[idir], "left") && u >= amin;
    *umin = fmin(*umin, u);
  }
  fclose(f);
  return n;
}

static int write_table2(const char *tablepath, const char *outdir)
{
  static t2_set T;
  memset(&T, 0, sizeof T);
  T.vmin = 1e-3;
  T.amin = 1e-3; /* directions.dat's undecided: |u_cell| < 0.001 at the end */
  if (ini_parse(tablepath, t2_entry, &T) != 0) return fprintf(stderr, "figure: %s: bad table description\n", tablepath), 2;
  char path[PATHLEN], tmp[PATHLEN + 8], md[PATHLEN], tmd[PATHLEN + 8], err[1024];
  snprintf(path, sizeof path, "%s/table2.dat", outdir);
  snprintf(md, sizeof md, "%s/table2.md", outdir);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp), *g = f ? pf_atomic_open(md, tmd, sizeof tmd) : NULL;
  if (!f || !g) return fprintf(stderr, "figure: cannot write %s\n", f ? tmd : tmp), 1;
  fprintf(f, "# Table II regenerated from the figures' summaries (figure table2 %s); active: runs with the cue to\n"
             "# the right that go right at |u_cell_end| >= %g / all; mirror: runs with the cue to the left that go\n"
             "# left at |u_cell_end| >= %g / all; undecided: active and mirror runs below that speed (neither way);\n"
             "# passive: the passive droplets that go right at |u_cell_end| >= %g / all; agree: directions and\n"
             "# passive column as the paper's (yes), directions only (partial), no, or not run (no summary yet)\n"
             "# mode paper paper_passive active mirror passive passive_follows agree undecided\n",
          tablepath, T.amin, T.amin, T.vmin);
  fprintf(g, "| mode | paper | passive droplets (paper) | active: right | mirror: left | passive: follow | agrees | undecided |\n"
             "|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < T.n; i++) {
    const t2_row *r = &T.row[i];
    figure F;
    int na = -1, nm = -1, np = -1, ra = 0, la = 0, rm = 0, lm = 0, rp = 0, lp = 0, und = 0;
    double ua, um, up;
    if (fig_read(r->figure, NULL, NULL, NULL, 0, &F, err, sizeof err) == 0) {
      na = t2_count(F.dir, r->active, r->suffix, T.amin, &ra, &la, &ua);
      nm = t2_count(F.dir, r->mirror, r->suffix, T.amin, &rm, &lm, &um);
      /* the passive column's own rule below (the slowest passive run against passive_min_speed) */
      np = t2_count(F.dir, r->passive, r->has_passive_suffix ? r->passive_suffix : r->suffix, 0, &rp, &lp, &up);
      fig_free(&F);
    }
    char a[32] = "-", m[32] = "-", p[32] = "-", follows[8] = "-", agree[16] = "not_run", paper[64];
    if (na > 0) {
      snprintf(a, sizeof a, "%d/%d", ra, na);
      und = na - ra - la + (nm > 0 ? nm - rm - lm : 0);
      if (nm > 0) snprintf(m, sizeof m, "%d/%d", lm, nm);
      if (np > 0) {
        snprintf(p, sizeof p, "%d/%d", up >= T.vmin ? rp : 0, np);
        snprintf(follows, sizeof follows, "%s", 2 * (up >= T.vmin ? rp : 0) > np ? "yes" : "no");
      }
      int dirs = 2 * ra > na && (nm <= 0 || 2 * lm > nm);
      snprintf(agree, sizeof agree, "%s", !dirs ? "no" : np > 0 && !strcmp(follows, r->paper_passive) ? "yes" : "partial");
    }
    snprintf(paper, sizeof paper, "%s", r->paper);
    for (char *c = paper; *c; c++)
      if (*c == ' ') *c = '_';
    char ustr[16] = "-";
    if (na > 0) snprintf(ustr, sizeof ustr, "%d", und);
    fprintf(f, "%s %s %s %s %s %s %s %s %s\n", r->mode, paper, r->paper_passive, a, m, p, follows, agree, ustr);
    fprintf(g, "| %s | %s | %s | %s | %s | %s | %s | %s |\n", r->mode, r->paper, r->paper_passive, a, m, p,
            !strcmp(agree, "not_run") ? "not run" : agree, ustr);
  }
  if (pf_atomic_commit(f, tmp, path) != PF_OK || pf_atomic_commit(g, tmd, md) != PF_OK)
    return fprintf(stderr, "figure: %s\n", pf_error_message()), 1;
  return 0;
}

/* ---- all: manifest, runner, summaries, gnuplot ---- */

static int spawn(char *const *argv)
{
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) return fprintf(stderr, "figure: cannot fork: %s\n", strerror(errno)), 1;
  if (pid == 0) {
    execvp(argv[0], argv);
    fprintf(stderr, "figure: cannot run %s: %s\n", argv[0], strerror(errno));
    _exit(127);
  }
  int ws;
  while (waitpid(pid, &ws, 0) < 0)
    if (errno != EINTR) return 1;
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
}

static int run_all(const figure *F, const char *self, const char *jobs, const char *gnuplot, int no_run)
{
  char ens[PATHLEN], man[PATHLEN], out[PATHLEN], expr[PATHLEN + 16];
  const char *slash = strrchr(self, '/');
  snprintf(ens, sizeof ens, "%.*sensemble", slash ? (int)(slash - self + 1) : 0, self);
  snprintf(man, sizeof man, "%s/manifest.txt", F->dir);
  int rc = write_manifest(F);
  if (rc) return rc;
  char *run[] = {ens, "-j", (char *)jobs, man, NULL}, *run_default[] = {ens, man, NULL};
  if (no_run) fprintf(stderr, "figure: --no-run: no run starts; the tables and figures of the finished runs\n");
  else if ((rc = spawn(jobs ? run : run_default))) return rc;
  if ((rc = write_summary(F, no_run))) return rc;
  if (F->times[0]) { /* runs.dat; directions.dat is write_summary's, by case */
    snprintf(out, sizeof out, "%s/runs.dat", F->dir);
    char *sum[] = {ens, "--summary", man, "--times", (char *)F->times, "--out", out, no_run ? "--partial" : NULL, NULL};
    if ((rc = spawn(sum))) return rc;
  }
  if (F->gnuplot[0]) {
    snprintf(expr, sizeof expr, "dir='%s'", F->dir);
    char *gp[] = {(char *)gnuplot, "-e", expr, (char *)F->gnuplot, NULL};
    if ((rc = spawn(gp))) return rc;
  }
  return 0;
}

static int usage(void)
{
  fprintf(stderr, "usage: figure all FIG.ini [--dir DIR] [--scene FILE] [-j N] [--gnuplot PROG] [--only RUN,...] [--fit T0,T1] [--no-run]\n"
                  "                  [section.key=value ...]\n"
                  "       figure manifest|summary FIG.ini [--partial] [--dir DIR] [--scene FILE] [--only RUN,...] [--fit T0,T1]\n"
                  "                  [section.key=value ...]\n"
                  "       figure --figure FIG.ini run SCENE [section.key=value ...] --out DIR [--restart CK] [--quiet]\n"
                  "       figure table2 TABLE.ini [--out DIR]\n");
  return 2;
}

/* --only A,B,...: keep the runs of those names (in the description's order); an unknown name
 * is an error */
static int select_runs(figure *F, const char *list)
{
  char buf[4096], *save = NULL;
  int keep[FIG_MAXRUN] = {0}, n = 0;
  snprintf(buf, sizeof buf, "%s", list);
  for (char *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
    int k = 0;
    while (k < F->nrun && strcmp(F->run[k].name, w)) k++;
    if (k == F->nrun) return fprintf(stderr, "figure: --only: %s has no run '%s'\n", F->path, w), 1;
    keep[k] = 1;
  }
  for (int k = 0; k < F->nrun; k++)
    if (keep[k]) F->run[n++] = F->run[k];
  if (n == 0) return fprintf(stderr, "figure: --only '%s' names no run\n", list), 1;
  F->nrun = n;
  return 0;
}

/* --fit T0,T1: the window of the growth-rate and mean columns in place of the description's */
static int set_fit(figure *F, const char *text)
{
  char *e1, *e2;
  double a = strtod(text, &e1), b = NAN;
  e2 = e1;
  if (*e1 == ',') b = strtod(e1 + 1, &e2);
  if (e1 == text || *e1 != ',' || e2 == e1 + 1 || *e2 || !(a >= 0 && b > a)) return fprintf(stderr, "figure: --fit %s: want T0,T1 with 0 <= T0 < T1\n", text), 1;
  F->fit[0] = a, F->fit[1] = b;
  return 0;
}

int main(int argc, char **argv)
{
  figure F;
  char err[1024];
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  if (argc >= 4 && strcmp(argv[1], "--figure") == 0 && strcmp(argv[3], "run") == 0) {
    if (fig_read(argv[2], NULL, NULL, NULL, 0, &F, err, sizeof err)) return fprintf(stderr, "figure: %s\n", err), 2;
    int rc = engine(&F, argc - 3, argv + 3);
    fig_free(&F);
    return rc;
  }
  if (argc >= 3 && strcmp(argv[1], "table2") == 0)
    return write_table2(argv[2], argc >= 5 && strcmp(argv[3], "--out") == 0 ? argv[4] : "reports");
  if (argc < 3) return usage();
  const char *mode = argv[1], *dir = NULL, *scene_path = NULL, *jobs = NULL, *gnuplot = "gnuplot", *only = NULL,
             *fit = NULL;
  const char *extra[FIG_MAXOVER];
  int nextra = 0, partial = 0, no_run = 0;
  const char *env_no_run = getenv("FIGURE_NO_RUN");
  if (env_no_run && env_no_run[0] && strcmp(env_no_run, "0") != 0) no_run = 1;
  for (int i = 3; i < argc; i++) {
    if (strcmp(argv[i], "--dir") == 0 && i + 1 < argc) dir = argv[++i];
    else if (strcmp(argv[i], "--scene") == 0 && i + 1 < argc) scene_path = argv[++i];
    else if (strcmp(argv[i], "-j") == 0 && i + 1 < argc) jobs = argv[++i];
    else if (strcmp(argv[i], "--partial") == 0) partial = 1;
    else if (strcmp(argv[i], "--no-run") == 0) no_run = 1;
    else if (strcmp(argv[i], "--gnuplot") == 0 && i + 1 < argc) gnuplot = argv[++i];
    else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc) only = argv[++i];
    else if (strcmp(argv[i], "--fit") == 0 && i + 1 < argc) fit = argv[++i];
    else if (strchr(argv[i], '=') && argv[i][0] != '-' && nextra < FIG_MAXOVER) extra[nextra++] = argv[i];
    else return usage();
  }
  if (fig_read(argv[2], dir, scene_path, extra, nextra, &F, err, sizeof err))
    return fprintf(stderr, "figure: %s\n", err), 2;
  int rc;
  if ((only && select_runs(&F, only)) || (fit && set_fit(&F, fit))) rc = 2;
  else if (mkdir(F.dir, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "figure: cannot create %s\n", F.dir);
    rc = 1;
  }
  else if (!strcmp(mode, "manifest")) rc = write_manifest(&F);
  else if (!strcmp(mode, "summary")) rc = write_summary(&F, partial);
  else if (!strcmp(mode, "all")) rc = run_all(&F, argv[0], jobs, gnuplot, no_run);
  else rc = usage();
  fig_free(&F);
  return rc;
}
