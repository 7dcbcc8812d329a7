/* ensemble: run a manifest (reproduce/ensemble.h) of pfcell runs.
 *
 *   ensemble [-j N] [--progress SECONDS] MANIFEST       local: N engines at a time (default: cores)
 *   ensemble --plan MANIFEST                            the state of every run, nothing started
 *   ensemble --task I MANIFEST                          run I (from 0) in the foreground (Slurm)
 *   ensemble --slurm [--slurm-dir DIR] [--sbatch-arg A ...] [--then CMD] MANIFEST
 *                                                       a job array, one task per run left, and an
 *                                                       aggregation job after it (--done, then CMD)
 *   ensemble --done MANIFEST                            exit 0 when every run is finished
 *   ensemble --summary MANIFEST --out FILE [--times T1,T2,...] [--polar X] [--stats FILE] [--partial]
 *                                                       one row per run, direction statistics (--partial: the finished runs only)
 *
 * Resume rules (every mode): a run whose directory says finished (run_status.txt and the last
 * table row at t_end) or ended (a guard's end before t_end, such as the cell at the channel's
 * opening: guard.h) is skipped; an interrupted or killed one continues from its checkpoint;
 * one a guard stopped or that failed is not rerun; an output directory whose scene.ini is
 * another scene (ens_scene_hash) is refused before anything starts.  numerics.t_end is not part
 * of a run's identity: raised in the manifest, a finished run continues from its checkpoint to
 * the new end.  Each engine runs single-
 * threaded (OPENBLAS_NUM_THREADS=1, OMP_NUM_THREADS=1), its output in OUT/ensemble.log.
 * SIGINT or SIGTERM: no new run starts, every running engine gets SIGINT (it checkpoints and
 * stops), and the runner exits 130 when they have; rerunning continues them.
 * Exit status: 0 all finished, 1 a run failed, 2 usage, manifest or scene-identity error,
 * 130 interrupted. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ensemble.h"
#include "pf_util.h"

static volatile sig_atomic_t stop_flag;
static void on_signal(int sig) { stop_flag = sig; }

static int usage(void)
{
  fprintf(stderr, "usage: ensemble [-j N] [--progress SECONDS] MANIFEST\n"
                  "       ensemble --plan | --done MANIFEST\n"
                  "       ensemble --task I MANIFEST\n"
                  "       ensemble --slurm [--slurm-dir DIR] [--sbatch-arg ARG ...] [--then CMD] MANIFEST\n"
                  "       ensemble --summary MANIFEST --out FILE [--times T1,T2,...] [--polar X] [--stats FILE] [--partial]\n");
  return 2;
}

static char self_dir[PATH_MAX];

/* the engine: next to this program, one directory up (the build tree), or on PATH */
static void engine_path(const char *engine, char *buf, size_t n)
{
  const char *up[2] = {"", "/.."};
  for (int i = 0; i < 2; i++) {
    snprintf(buf, n, "%s%s/%s", self_dir, up[i], engine);
    if (access(buf, X_OK) == 0) return;
  }
  snprintf(buf, n, "%s", engine);
}

static int mkdir_p(const char *dir)
{
  char p[ENS_PATH];
  snprintf(p, sizeof p, "%s", dir);
  for (char *s = p + 1; *s; s++)
    if (*s == '/') {
      *s = 0;
      if (mkdir(p, 0777) != 0 && errno != EEXIST) return -1;
      *s = '/';
    }
  return mkdir(p, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

/* Replace this process by the engine for run r (resume: from its checkpoint), output appended to
 * OUT/ensemble.log.  Returns only on failure. */
static void exec_run(const ens_manifest *M, const ens_run *r, int resume)
{
  char eng[PATH_MAX + 64], log[ENS_PATH + 32], ck[ENS_PATH + 32];
  const char *argv[ENS_MAXOVER + ENS_MAXENGARG + 12];
  int a = 0;
  engine_path(M->engine, eng, sizeof eng);
  snprintf(log, sizeof log, "%s/ensemble.log", r->out);
  snprintf(ck, sizeof ck, "%s/checkpoint.h5", r->out);
  if (mkdir_p(r->out) != 0) {
    fprintf(stderr, "ensemble: %s: cannot create %s: %s\n", r->name, r->out, strerror(errno));
    return;
  }
  int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
  if (fd < 0) {
    fprintf(stderr, "ensemble: %s: cannot write %s: %s\n", r->name, log, strerror(errno));
    return;
  }
  dprintf(fd, "ensemble: %s %s (%s, line %d)\n", resume ? "resumes" : "starts", r->name, M->path, r->line);
  dup2(fd, 1);
  dup2(fd, 2);
  close(fd);
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  setenv("OMP_NUM_THREADS", "1", 1);
  argv[a++] = eng;
  for (int i = 0; i < M->nengine_arg; i++) argv[a++] = M->engine_arg[i];
  argv[a++] = "run";
  argv[a++] = r->scene;
  for (int i = 0; i < r->nover; i++) argv[a++] = r->over[i];
  argv[a++] = "--out";
  argv[a++] = r->out;
  if (resume) {
    argv[a++] = "--restart";
    argv[a++] = ck;
  }
  argv[a++] = "--quiet";
  argv[a] = NULL;
  execvp(eng, (char *const *)argv);
  fprintf(stderr, "ensemble: %s: cannot run the engine %s: %s\n", r->name, eng, strerror(errno));
}

/* The state of every run; prints one line per run unless quiet.  Returns the number refused. */
static int plan(const ens_manifest *M, ens_state *st, int quiet)
{
  int refused = 0;
  for (int i = 0; i < M->n; i++) {
    char why[1024];
    st[i] = ens_run_state(&M->run[i], why, sizeof why);
    if (st[i] == ENS_MISMATCH) {
      refused++;
      fprintf(stderr, "ensemble: %s:%d: run %s refused: %s; the directory is not reused: remove it or give the "
                      "run another output directory\n", M->path, M->run[i].line, M->run[i].name, why);
    } else if (!quiet) {
      printf("ensemble: %s: %s (%s)\n", M->run[i].name, ens_state_name(st[i]), why);
    }
  }
  return refused;
}

typedef struct { pid_t pid; int idx; double start; } child;

/* seconds left: the running runs' own seconds per step, the others' at the mean of the measured
 * runs, scheduled in manifest order on j slots.  -1 when nothing is measured yet. */
static double eta(const ens_manifest *M, const ens_state *st, const int *queue, int qhead, int nq,
                  const child *ch, int nch, int j)
{
  double slot[256] = {0}, mean = 0;
  int nmeas = 0;
  ens_progress p;
  for (int i = 0; i < M->n; i++)
    if (ens_read_progress(M->run[i].out, &p) > 1 && p.secs_per_step > 0) mean += p.secs_per_step, nmeas++;
  if (nmeas == 0) return -1;
  mean /= nmeas;
  if (j > 256) j = 256;
  for (int c = 0; c < nch; c++) {
    const ens_run *r = &M->run[ch[c].idx];
    ens_read_progress(r->out, &p);
    double s = p.rows > 1 && p.secs_per_step > 0 ? p.secs_per_step : mean;
    slot[c % j] += s * (double)(r->n_end - p.step);
  }
  for (int q = qhead; q < nq; q++) {
    const ens_run *r = &M->run[queue[q]];
    ens_read_progress(r->out, &p);
    int k = 0;
    for (int s = 1; s < j; s++)
      if (slot[s] < slot[k]) k = s;
    slot[k] += mean * (double)(r->n_end - (st[queue[q]] == ENS_RESUME ? p.step : 0));
  }
  double m = 0;
  for (int s = 0; s < j; s++) m = fmax(m, slot[s]);
  return m;
}

static void progress_line(int done, int running, int failed, int left, double e)
{
  char t[64] = "unknown (no step timed yet)";
  if (e >= 0) snprintf(t, sizeof t, "%.0f s", e);
  if (e == -2) snprintf(t, sizeof t, "none: stopped, run the manifest again to continue");
  printf("ensemble: %d done, %d running, %d failed, %d left; ETA %s\n", done, running, failed, left, t);
  fflush(stdout);
}

static int run_local(const ens_manifest *M, int j, double every)
{
  ens_state *st = calloc((size_t)M->n, sizeof *st);
  int *queue = calloc((size_t)M->n, sizeof *queue), nq = 0, qhead = 0, done = 0, failed = 0, nch = 0, fwd = 0;
  int stopped = 0; /* interrupted in this call: left to do */
  child *ch = calloc((size_t)j, sizeof *ch);
  char eng[PATH_MAX + 64];
  if (!st || !queue || !ch) return fprintf(stderr, "ensemble: out of memory\n"), 1;
  if (plan(M, st, 0)) return 2;
  for (int i = 0; i < M->n; i++) {
    if (st[i] == ENS_DONE) done++;
    else if (st[i] == ENS_FAILED) failed++;
    else queue[nq++] = i;
  }
  engine_path(M->engine, eng, sizeof eng);
  printf("ensemble: %s: %d runs, engine %s, -j %d: %d done, %d failed earlier, %d to run\n", M->path, M->n, eng, j,
         done, failed, nq);
  fflush(stdout);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  double last = 0;
  while (nch > 0 || (!stop_flag && qhead < nq)) {
    int changed = 0;
    while (!stop_flag && nch < j && qhead < nq) {
      int i = queue[qhead++];
      fflush(stdout);
      pid_t pid = fork();
      if (pid < 0) {
        fprintf(stderr, "ensemble: fork: %s\n", strerror(errno));
        stop_flag = SIGTERM;
        qhead--;
        break;
      }
      if (pid == 0) {
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        prctl(PR_SET_PDEATHSIG, SIGTERM); /* the runner killed: the engine checkpoints and stops */
        exec_run(M, &M->run[i], st[i] == ENS_RESUME);
        _exit(127);
      }
      ch[nch++] = (child){pid, i, pf_time()};
      printf("ensemble: %s: %s (pid %ld)\n", M->run[i].name, st[i] == ENS_RESUME ? "resumes" : "starts", (long)pid);
      changed = 1;
    }
    int ws;
    pid_t pid = waitpid(-1, &ws, WNOHANG);
    if (pid > 0) {
      int c = 0;
      while (c < nch && ch[c].pid != pid) c++;
      if (c == nch) continue;
      const ens_run *r = &M->run[ch[c].idx];
      int code = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
      double wall = pf_time() - ch[c].start;
      char why[1024];
      ens_state now = ens_run_state(r, why, sizeof why);
      if (code == 0 && now == ENS_DONE) {
        done++;
        printf("ensemble: %s: finished (%.1f s)\n", r->name, wall);
      } else if ((code == 130 || code == 143) && stop_flag) {
        printf("ensemble: %s: interrupted after %.1f s, checkpoint written (%s)\n", r->name, wall, why);
        stopped++;
      } else {
        failed++;
        printf("ensemble: %s: failed, exit status %d after %.1f s (%s); its output: %s/ensemble.log\n", r->name, code,
               wall, why, r->out);
      }
      ch[c] = ch[--nch];
      changed = 1;
    } else if (stop_flag && !fwd) {
      printf("ensemble: signal %d: no new runs; asking %d running engine%s to checkpoint and stop\n", (int)stop_flag,
             nch, nch == 1 ? "" : "s");
      for (int c = 0; c < nch; c++) kill(ch[c].pid, SIGINT);
      fwd = 1;
    } else {
      struct timespec ts = {0, 100000000};
      nanosleep(&ts, NULL);
    }
    double now = pf_time();
    if (changed || now - last >= every) {
      progress_line(done, nch, failed, nq - qhead + stopped, eta(M, st, queue, qhead, nq, ch, nch, j));
      last = now;
    }
  }
  if (stop_flag) progress_line(done, 0, failed, M->n - done - failed, -2);
  free(st), free(queue), free(ch);
  return stop_flag ? 130 : failed ? 1 : 0;
}

static int run_task(const ens_manifest *M, int i)
{
  ens_state st[1];
  char why[1024];
  if (i < 0 || i >= M->n) return fprintf(stderr, "ensemble: --task %d: the manifest has runs 0 to %d\n", i, M->n - 1), 2;
  st[0] = ens_run_state(&M->run[i], why, sizeof why);
  printf("ensemble: task %d, run %s: %s (%s)\n", i, M->run[i].name, ens_state_name(st[0]), why);
  fflush(stdout);
  if (st[0] == ENS_MISMATCH) return 2;
  if (st[0] == ENS_DONE) return 0;
  if (st[0] == ENS_FAILED) return 1;
  exec_run(M, &M->run[i], st[0] == ENS_RESUME);
  return 1;
}

static int run_done(const ens_run *r)
{
  char why[1024];
  return ens_run_state(r, why, sizeof why) == ENS_DONE;
}

static int all_done(const ens_manifest *M)
{
  int notdone = 0;
  for (int i = 0; i < M->n; i++) {
    char why[1024];
    ens_state s = ens_run_state(&M->run[i], why, sizeof why);
    if (s != ENS_DONE) {
      notdone++;
      fprintf(stderr, "ensemble: %s: not finished: %s (%s)\n", M->run[i].name, ens_state_name(s), why);
    }
  }
  if (!notdone) printf("ensemble: %s: all %d runs finished\n", M->path, M->n);
  return notdone ? 1 : 0;
}

/* ---- Slurm ---- */

/* argv's standard output in buf (first line); returns the exit status */
static int capture(char *const *argv, char *buf, size_t n)
{
  int fd[2];
  if (pipe(fd) != 0) return -1;
  pid_t pid = fork();
  if (pid == 0) {
    dup2(fd[1], 1);
    close(fd[0]);
    close(fd[1]);
    execvp(argv[0], argv);
    fprintf(stderr, "ensemble: cannot run %s: %s\n", argv[0], strerror(errno));
    _exit(127);
  }
  close(fd[1]);
  size_t len = 0;
  ssize_t k;
  while (pid > 0 && len + 1 < n && (k = read(fd[0], buf + len, n - 1 - len)) > 0) len += (size_t)k;
  buf[len] = 0;
  buf[strcspn(buf, "\r\n")] = 0;
  close(fd[0]);
  int ws;
  if (pid < 0 || waitpid(pid, &ws, 0) < 0) return -1;
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
}

static int write_script(const char *path, const char *text)
{
  char tmp[ENS_PATH + 16];
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f || fputs(text, f) < 0 || pf_atomic_commit(f, tmp, path) != PF_OK || chmod(path, 0755) != 0) {
    fprintf(stderr, "ensemble: cannot write %s\n", path);
    return -1;
  }
  return 0;
}

static int submit(const char *what, const char *script, const char *dep, char **extra, int nextra, char *id, size_t n)
{
  char *argv[80], depbuf[128];
  int a = 0;
  argv[a++] = "sbatch";
  argv[a++] = "--parsable";
  if (dep) {
    snprintf(depbuf, sizeof depbuf, "--dependency=afterany:%s", dep);
    argv[a++] = depbuf;
  }
  for (int i = 0; i < nextra && a < 76; i++) argv[a++] = extra[i];
  if (what) argv[a++] = (char *)what;
  argv[a++] = (char *)script;
  argv[a] = NULL;
  int code = capture(argv, id, n);
  id[strcspn(id, ";")] = 0; /* "jobid;cluster" */
  if (code != 0 || !*id) {
    fprintf(stderr, "ensemble: sbatch %s failed (exit status %d)\n", script, code);
    return -1;
  }
  return 0;
}

static int run_slurm(const ens_manifest *M, const char *dir, char **extra, int nextra, const char *then)
{
  ens_state *st = calloc((size_t)M->n, sizeof *st);
  char cwd[PATH_MAX], self[PATH_MAX + 16], man[PATH_MAX], text[4 * PATH_MAX + 16384], path[ENS_PATH + 32], list[8192] = "";
  char array_id[128] = "", agg_id[128];
  if (!st) return 1;
  if (plan(M, st, 0)) return 2;
  size_t len = 0;
  int ntask = 0;
  for (int i = 0; i < M->n; i++)
    if (st[i] == ENS_FRESH || st[i] == ENS_RESUME) {
      len += (size_t)snprintf(list + len, sizeof list - len, "%s%d", ntask ? "," : "", i);
      ntask++;
    }
  if (!getcwd(cwd, sizeof cwd) || !realpath(M->path, man)) return fprintf(stderr, "ensemble: %s\n", strerror(errno)), 1;
  snprintf(self, sizeof self, "%s/ensemble", self_dir);
  if (strchr(cwd, '\'') || strchr(man, '\'') || strchr(self, '\'') || strchr(dir, '\''))
    return fprintf(stderr, "ensemble: --slurm: paths with a ' are not supported\n"), 2;
  if (mkdir_p(dir) != 0) return fprintf(stderr, "ensemble: cannot create %s: %s\n", dir, strerror(errno)), 1;
  snprintf(text, sizeof text,
           "#!/bin/sh\n# written by ensemble --slurm: one task per run of %s (ensemble --task)\n"
           "#SBATCH --job-name=pfcell-ensemble\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
           "#SBATCH --chdir=%s\n#SBATCH --output=%s/task-%%a.out\nexec '%s' --task \"$SLURM_ARRAY_TASK_ID\" '%s'\n",
           man, cwd, dir, self, man);
  snprintf(path, sizeof path, "%s/array.sh", dir);
  if (write_script(path, text)) return 1;
  if (ntask > 0) {
    char arr[8200];
    snprintf(arr, sizeof arr, "--array=%s", list);
    if (submit(arr, path, NULL, extra, nextra, array_id, sizeof array_id)) return 1;
    printf("ensemble: submitted array job %s: tasks %s (%d of %d runs; the others are done or failed)\n", array_id,
           list, ntask, M->n);
  } else {
    printf("ensemble: no run left to submit\n");
  }
  snprintf(text, sizeof text,
           "#!/bin/sh\n# written by ensemble --slurm: after the array, every run finished, then the aggregation\n"
           "#SBATCH --job-name=pfcell-ensemble-aggregate\n#SBATCH --ntasks=1\n#SBATCH --chdir=%s\n"
           "#SBATCH --output=%s/aggregate.out\n'%s' --done '%s' || exit 1\n%s\n",
           cwd, dir, self, man, then ? then : "");
  snprintf(path, sizeof path, "%s/aggregate.sh", dir);
  if (write_script(path, text)) return 1;
  if (submit(NULL, path, ntask ? array_id : NULL, extra, nextra, agg_id, sizeof agg_id)) return 1;
  printf("ensemble: submitted aggregation job %s%s%s; scripts and logs in %s\n", agg_id,
         ntask ? " after array job " : "", ntask ? array_id : "", dir);
  free(st);
  return 0;
}

/* ---- summary ---- */


static int summary(const ens_manifest *M, const char *outpath, const double *times, int nt, double polar,
                   const char *statspath, int partial)
{
  char tmp[ENS_PATH + 16], err[1024];
  int left = 0, right = 0, ndone = M->n;
  if (!partial && all_done(M)) return 1;
  if (partial)
    for (int i = 0; i < M->n; i++) ndone -= !run_done(&M->run[i]);
  FILE *f = pf_atomic_open(outpath, tmp, sizeof tmp);
  if (!f) return fprintf(stderr, "ensemble: cannot write %s\n", outpath), 1;
  fprintf(f, "# ensemble summary of %s: one row per run; direction: sign of u_cell at the end; u_cell at the stated "
             "times (nan: no row there); t_polarise: first t with |c_right - c_left| >= %g (nan: never)\n",
          M->path, polar);
  fprintf(f, "# name direction");
  for (int k = 0; k < nt; k++) fprintf(f, " u_cell_t%g", times[k]);
  fprintf(f, " t_polarise dc_end z_mid_end max_abs_V_rel_minus_1 max_abs_m_rel_minus_1 t_last\n");
  if (ndone < M->n) fprintf(f, "# partial: %d of the %d runs have finished\n", ndone, M->n);
  for (int i = 0; i < M->n; i++) {
    if (partial && !run_done(&M->run[i])) continue;
    static const char *const want[8] = {"t", "V_rel", "m_rel", "u_cell", "z_left", "z_right", "c_left", "c_right"};
    ens_series s;
    if (ens_series_read(M->run[i].out, want, 8, &s, err, sizeof err)) {
      fprintf(stderr, "ensemble: %s: %s\n", M->run[i].name, err);
      fclose(f);
      remove(tmp);
      return 1;
    }
    long e = s.n - 1;
    double dt = M->run[i].sc.numerics.dt, tpol = NAN, dv = 0, dm = 0, u = s.v[3][e];
    for (long r = 0; r < s.n; r++) {
      if (isnan(tpol) && fabs(s.v[7][r] - s.v[6][r]) >= polar) tpol = s.v[0][r];
      dv = fmax(dv, fabs(s.v[1][r] - 1));
      dm = fmax(dm, fabs(s.v[2][r] - 1));
    }
    const char *dir = u > 0 ? "right" : u < 0 ? "left" : "none";
    left += u < 0, right += u > 0;
    fprintf(f, "%s %s", M->run[i].name, dir);
    for (int k = 0; k < nt; k++) {
      double v = NAN;
      for (long r = 0; r < s.n; r++)
        if (fabs(s.v[0][r] - times[k]) < 0.5 * dt) v = s.v[3][r];
      fprintf(f, " %.6e", v);
    }
    fprintf(f, " %.6g %.6e %.6f %.3e %.3e %.6g\n", tpol, s.v[7][e] - s.v[6][e], 0.5 * (s.v[4][e] + s.v[5][e]), dv, dm,
            s.v[0][e]);
    ens_series_free(&s);
  }
  if (pf_atomic_commit(f, tmp, outpath) != PF_OK) return fprintf(stderr, "ensemble: %s\n", pf_error_message()), 1;
  int nrun = left + right, k = left > right ? left : right;
  double p2, p1 = ens_binomial_p(left, right, &p2);
  printf("ensemble: %s: %d runs left, %d right; P(at least %d of %d to one chosen side | no guidance) = %.4g, to "
         "either side %.4g\n", outpath, left, right, k, nrun, p1, p2);
  if (statspath) {
    f = pf_atomic_open(statspath, tmp, sizeof tmp);
    if (!f) return fprintf(stderr, "ensemble: cannot write %s\n", statspath), 1;
    fprintf(f, "# direction statistics of %s (runs with u_cell = 0 at the end not counted); p_one_side: P(X >= "
               "majority), X ~ Binomial(runs, 1/2); p_two_sided: at least that bias to either side\n", M->path);
    fprintf(f, "# runs left right majority p_one_side p_two_sided\n%d %d %d %d %.6g %.6g\n", nrun, left, right, k, p1,
            p2);
    if (pf_atomic_commit(f, tmp, statspath) != PF_OK) return fprintf(stderr, "ensemble: %s\n", pf_error_message()), 1;
  }
  return 0;
}

static int parse_times(const char *s, double *t, int max)
{
  int n = 0;
  for (char *end; *s && n < max; s = *end == ',' ? end + 1 : end) {
    t[n] = strtod(s, &end);
    if (end == s || (*end && *end != ',')) return -1;
    n++;
  }
  return n;
}

int main(int argc, char **argv)
{
  enum { LOCAL, PLAN, TASK, SLURM, DONE, SUMMARY } mode = LOCAL;
  int partial = 0;
  const char *manifest = NULL, *out = NULL, *stats = NULL, *then = NULL, *sdir = NULL;
  char *extra[64];
  int j = (int)sysconf(_SC_NPROCESSORS_ONLN), task = -1, nextra = 0, nt = 0;
  double every = 30, polar = 0.5, times[32];
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    char *end;
    if (strcmp(a, "-j") == 0 && v) {
      j = (int)strtol(v, &end, 10), i++;
      if (*end || j < 1 || j > 256) return fprintf(stderr, "ensemble: -j %s: need 1 to 256\n", v), 2;
    } else if (strcmp(a, "--progress") == 0 && v) {
      every = strtod(v, &end), i++;
      if (*end || !(every > 0)) return fprintf(stderr, "ensemble: --progress %s: need seconds > 0\n", v), 2;
    } else if (strcmp(a, "--task") == 0 && v) {
      mode = TASK, task = (int)strtol(v, &end, 10), i++;
      if (*end) return fprintf(stderr, "ensemble: --task %s: need a run index\n", v), 2;
    } else if (strcmp(a, "--plan") == 0) mode = PLAN;
    else if (strcmp(a, "--done") == 0) mode = DONE;
    else if (strcmp(a, "--slurm") == 0) mode = SLURM;
    else if (strcmp(a, "--summary") == 0) mode = SUMMARY;
    else if (strcmp(a, "--partial") == 0) partial = 1;
    else if (strcmp(a, "--slurm-dir") == 0 && v) sdir = v, i++;
    else if (strcmp(a, "--sbatch-arg") == 0 && v && nextra < 64) extra[nextra++] = argv[++i];
    else if (strcmp(a, "--then") == 0 && v) then = v, i++;
    else if (strcmp(a, "--out") == 0 && v) out = v, i++;
    else if (strcmp(a, "--stats") == 0 && v) stats = v, i++;
    else if (strcmp(a, "--polar") == 0 && v) polar = strtod(v, NULL), i++;
    else if (strcmp(a, "--times") == 0 && v) {
      if ((nt = parse_times(v, times, 32)) < 0) return fprintf(stderr, "ensemble: --times %s: need T1,T2,...\n", v), 2;
      i++;
    } else if (a[0] != '-' && !manifest) manifest = a;
    else return usage();
  }
  if (!manifest || (mode == SUMMARY && !out)) return usage();
  char self[PATH_MAX];
  if (realpath("/proc/self/exe", self)) {
    char *s = strrchr(self, '/');
    if (s) *s = 0;
    snprintf(self_dir, sizeof self_dir, "%s", self);
  }
  ens_manifest M;
  char err[2048];
  if (ens_manifest_read(manifest, &M, err, sizeof err)) return fprintf(stderr, "ensemble: %s\n", err), 2;
  int rc = 0;
  ens_state *st = calloc((size_t)M.n, sizeof *st);
  char defdir[ENS_PATH + 16];
  switch (mode) {
  case LOCAL: rc = run_local(&M, j, every); break;
  case PLAN: rc = st && plan(&M, st, 0) ? 2 : 0; break;
  case TASK: rc = run_task(&M, task); break;
  case DONE: rc = all_done(&M); break;
  case SUMMARY: rc = summary(&M, out, times, nt, polar, stats, partial); break;
  case SLURM:
    snprintf(defdir, sizeof defdir, "%s.slurm", manifest);
    rc = run_slurm(&M, sdir ? sdir : defdir, extra, nextra, then);
    break;
  }
  free(st);
  ens_manifest_free(&M);
  return rc;
}
