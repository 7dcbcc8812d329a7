/* bench_stokes: cost of the axisymmetric Stokes solve against the number of unknowns.
 *
 * Case: straight channel z in [-6, 6], R = 1, nz = 4 nr macro cells; Poiseuille inflow of mean
 * speed 1 on the left, stress-free right end, no-slip wall, symmetry axis; a frozen diffuse
 * sphere phi = (1 + tanh((0.9 - r) / (sqrt(2) eps))) / 2, eps = 0.05, r = |(z, rho)|,
 * interpolated into P2, so the surface-viscosity terms (nu = 1) are assembled and timed.
 *
 * Per size: stokes_create (sparsity pattern + element position map), stokes_assemble,
 * stokes_solve (UMFPACK symbolic + numeric + solve), then --repeat re-assemblies and solves on
 * the same mesh, which must reuse the symbolic analysis (symbolic time 0); the *_reuse_s
 * columns are the minimum over these repeats, a guard against a busy machine.  After the
 * timed part, a separate UMFPACK symbolic analysis with the same ordering gives its estimates
 * of the LU fill and flop count, which do not depend on the load of the machine.
 * nr grows 4, 6, 8, 12, 16, ... until the system has at least --max-ndof unknowns.
 *
 * Each size runs in a forked child, so peak_rss_mb (VmHWM) belongs to that size alone
 * (--no-fork runs all sizes in one process; the column is then a running maximum).
 * The exponent of each phase, t ~ ndof^b, is a least-squares fit of log t on log ndof over
 * the larger half of the sizes, t the best time of the phase over all solves of a size (the
 * first solve's symbolic time for the symbolic phase); it is written as "# fit" lines.
 * The table goes to --out FILE (FILE.tmp, then renamed) or to stdout; progress to stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <umfpack.h>
#include <unistd.h>

#include "fe.h"
#include "mesh.h"
#include "pf_util.h"
#include "sp.h"
#include "stokes.h"

typedef struct {
  int nr, nz, ndof, nnz;
  double mesh, pattern;       /* seconds: mesh_create_channel, stokes_create */
  stokes_timing cold, warm;   /* first solve (symbolic + numeric), second (symbolic reused) */
  double rss, residual, umax; /* MiB; ||A x - b||_inf / ||b||_inf of the last solve; max u_z */
  double lu_nnz_est, flops_est; /* UMFPACK symbolic estimates (upper bounds) */
  int strategy, ordering_used;  /* UMFPACK Info[UMFPACK_STRATEGY_USED], Info[UMFPACK_ORDERING_USED] */
} bench_row;

typedef struct {
  lin_ordering ord;
  long max_ndof;
  const char *out;
  int fork_each, repeat;
} bench_opts;

#define NPHASE 4
static const char *phase_name[NPHASE] = {"assemble", "symbolic", "numeric", "solve"};

/* Best time of phase k over all solves of a size (the symbolic analysis runs once). */
static double phase_time(const bench_row *r, int k)
{
  const stokes_timing *c = &r->cold, *w = &r->warm;
  const double t[NPHASE] = {fmin(c->assemble, w->assemble), c->symbolic, fmin(c->numeric, w->numeric),
                            fmin(c->solve, w->solve)};
  return t[k];
}

static double sphere_phi(const double *x, void *ctx)
{
  (void)ctx;
  const double radius = 0.9, eps = 0.05;
  return 0.5 * (1.0 + tanh((radius - hypot(x[0], x[1])) / (sqrt(2.0) * eps)));
}

/* 4, 6, 8, 12, 16, 24, ...: alternately x 3/2 and x 4/3. */
static int next_nr(int nr) { return (nr & (nr - 1)) == 0 ? nr * 3 / 2 : nr * 4 / 3; }

/* Unknowns of the Taylor-Hood system on the nz x nr channel: 2 (2nz+1)(2nr+1) + (nz+1)(nr+1). */
static long predicted_ndof(int nr)
{
  long nz = 4L * nr;
  return 2 * (2 * nz + 1) * (2L * nr + 1) + (nz + 1) * (nr + 1L);
}

/* Assemble, solve, keep the phase timings. */
static int solve_once(stokes *S, const stokes_params *P, const double *phi, int n2, double *x, stokes_timing *tm)
{
  int st = PF_OK;
  PF_TRY(stokes_assemble(S, P, phi));
  PF_TRY(stokes_solve(S, x, x + n2, x + 2 * n2));
  *tm = *stokes_timings(S);
done:
  return st;
}

/* ||A x - b||_inf / ||b||_inf for the assembled (Dirichlet-eliminated) system. */
static double relative_residual(const stokes *S, const double *x, double *ax)
{
  const sp_mat *A = stokes_system(S)->A;
  const double *b = stokes_rhs(S);
  double rmax = 0, bmax = 0;
  sp_matvec(A, x, ax);
  for (int i = 0; i < A->n; i++) {
    rmax = fmax(rmax, fabs(ax[i] - b[i]));
    bmax = fmax(bmax, fabs(b[i]));
  }
  return bmax > 0 ? rmax / bmax : rmax;
}

/* UMFPACK's symbolic estimates for A with the ordering lin_lu uses for ord (lin.c keeps its
 * Info array private, so the analysis is redone here, untimed). */
static int umf_estimates(const sp_mat *A, lin_ordering ord, bench_row *r)
{
  int st = PF_OK;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  void *sym = NULL;
  umfpack_di_defaults(control);
  control[UMFPACK_PRL] = 0;
  if (ord == LIN_ORDER_AMD) control[UMFPACK_ORDERING] = UMFPACK_ORDERING_AMD;
  if (ord == LIN_ORDER_METIS) control[UMFPACK_ORDERING] = UMFPACK_ORDERING_METIS;
  if (ord == LIN_ORDER_CHOLMOD) control[UMFPACK_ORDERING] = UMFPACK_ORDERING_CHOLMOD;
  if (ord == LIN_ORDER_BEST) control[UMFPACK_ORDERING] = UMFPACK_ORDERING_BEST;
  int s = umfpack_di_symbolic(A->n, A->n, A->Ap, A->Ai, A->Ax, &sym, control, info);
  PF_CHECK(s == UMFPACK_OK, PF_ERR_SOLVER, "UMFPACK symbolic (estimates) failed with status %d", s);
  r->lu_nnz_est = info[UMFPACK_LNZ_ESTIMATE] + info[UMFPACK_UNZ_ESTIMATE];
  r->flops_est = info[UMFPACK_FLOPS_ESTIMATE];
  r->strategy = (int)info[UMFPACK_STRATEGY_USED];
  r->ordering_used = (int)info[UMFPACK_ORDERING_USED];
done:
  if (sym) umfpack_di_free_symbolic(&sym);
  return st;
}

static void timing_min(stokes_timing *a, const stokes_timing *b)
{
  a->assemble = fmin(a->assemble, b->assemble);
  a->symbolic = fmax(a->symbolic, b->symbolic); /* must stay 0 */
  a->numeric = fmin(a->numeric, b->numeric);
  a->solve = fmin(a->solve, b->solve);
}

static int run_size(int nr, lin_ordering ord, int repeat, bench_row *r)
{
  int st = PF_OK;
  mesh *m = NULL;
  stokes *S = NULL;
  double *phi = NULL, *x = NULL, *ax = NULL;
  const mesh_channel geo = {-6.0, 6.0, 1.0, 0.0};
  stokes_params P;
  memset(r, 0, sizeof *r);
  r->nr = nr;
  r->nz = 4 * nr;
  double t0 = pf_time();
  PF_TRY(mesh_create_channel(&geo, r->nz, nr, &m));
  r->mesh = pf_time() - t0;
  int n2 = fe_ndof(m, FE_P2);
  PF_ALLOC(phi, n2);
  fe_interpolate(m, FE_P2, sphere_phi, NULL, phi);
  t0 = pf_time();
  PF_TRY(stokes_create(m, ord, &S));
  r->pattern = pf_time() - t0;
  r->ndof = stokes_ndof(S);
  r->nnz = stokes_system(S)->A->nnz;
  PF_CHECK(r->ndof == predicted_ndof(nr), PF_ERR_NUMERIC, "ndof %d, expected %ld", r->ndof, predicted_ndof(nr));
  PF_ALLOC(x, r->ndof);
  PF_ALLOC(ax, r->ndof);
  stokes_params_default(&P);
  P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_INFLOW, 1.0, NULL, NULL};
  P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_OPEN, 0.0, NULL, NULL};
  PF_TRY(solve_once(S, &P, phi, n2, x, &r->cold));
  for (int k = 0; k < repeat; k++) {
    stokes_timing tm;
    PF_TRY(solve_once(S, &P, phi, n2, x, &tm));
    if (k == 0) r->warm = tm;
    timing_min(&r->warm, &tm);
  }
  PF_CHECK(r->cold.symbolic > 0 && r->warm.symbolic == 0, PF_ERR_SOLVER,
           "symbolic analysis not reused: %.3g s, then up to %.3g s on the same pattern", r->cold.symbolic,
           r->warm.symbolic);
  r->residual = relative_residual(S, x, ax);
  for (int i = 0; i < n2; i++) r->umax = fmax(r->umax, x[i]);
  r->rss = pf_peak_rss_mb();
  PF_TRY(umf_estimates(stokes_system(S)->A, ord, r));
done:
  stokes_destroy(&S);
  mesh_destroy(&m);
  free(phi);
  free(x);
  free(ax);
  return st;
}

static int read_full(int fd, void *buf, size_t len)
{
  size_t got = 0;
  while (got < len) {
    ssize_t k = read(fd, (char *)buf + got, len - got);
    if (k <= 0) return -1;
    got += (size_t)k;
  }
  return 0;
}

/* run_size in a child process, which hands its row back through a pipe. */
static int run_size_forked(int nr, lin_ordering ord, int repeat, bench_row *r)
{
  int fd[2], status = 0;
  fflush(NULL);
  if (pipe(fd) != 0) return pf_error(PF_ERR_IO, __FILE__, __LINE__, "pipe failed");
  pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]);
    close(fd[1]);
    return pf_error(PF_ERR_IO, __FILE__, __LINE__, "fork failed");
  }
  if (pid == 0) {
    close(fd[0]);
    int st = run_size(nr, ord, repeat, r);
    if (st != PF_OK) fprintf(stderr, "bench_stokes: nr = %d: %s\n", nr, pf_error_message());
    else if (write(fd[1], r, sizeof *r) != (ssize_t)sizeof *r) st = PF_ERR_IO;
    _exit(st == PF_OK ? 0 : 1);
  }
  close(fd[1]);
  int bad = read_full(fd[0], r, sizeof *r);
  close(fd[0]);
  waitpid(pid, &status, 0);
  if (bad || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return pf_error(PF_ERR_SOLVER, __FILE__, __LINE__, "size nr = %d failed in its child process (status %d)", nr,
                    status);
  return PF_OK;
}

/* Least squares of log t = log c + b log ndof over rows lo .. nrow - 1 with t > 0. */
static int fit_power(const bench_row *rows, int lo, int nrow, int k, double *b, double *c)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int i = lo; i < nrow; i++) {
    double t = phase_time(&rows[i], k);
    if (t <= 0) continue;
    double lx = log(rows[i].ndof), ly = log(t);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, n++;
  }
  double det = n * sxx - sx * sx;
  if (n < 2 || det <= 0) return -1;
  *b = (n * sxy - sx * sy) / det;
  *c = exp((sy - *b * sx) / n);
  return 0;
}

/* Paths of the mapped shared objects whose file name contains key (space separated). */
static void mapped_libs(const char *key, char *buf, size_t len)
{
  FILE *f = fopen("/proc/self/maps", "r");
  char line[1024];
  snprintf(buf, len, "?");
  if (!f) return;
  buf[0] = '\0';
  while (fgets(line, sizeof line, f)) {
    char *path = strchr(line, '/');
    if (!path) continue;
    path[strcspn(path, "\n")] = '\0';
    const char *base = strrchr(path, '/') + 1;
    if (!strstr(base, key) || strstr(buf, path)) continue;
    size_t used = strlen(buf);
    snprintf(buf + used, len - used, "%s%s", used ? " " : "", path);
  }
  fclose(f);
  if (!buf[0]) snprintf(buf, len, "none");
}

static void cpu_model(char *buf, size_t len)
{
  FILE *f = fopen("/proc/cpuinfo", "r");
  char line[512];
  snprintf(buf, len, "?");
  if (!f) return;
  while (fgets(line, sizeof line, f))
    if (strncmp(line, "model name", 10) == 0 && strchr(line, ':')) {
      char *v = strchr(line, ':') + 1;
      v += strspn(v, " \t");
      v[strcspn(v, "\n")] = '\0';
      snprintf(buf, len, "%s", v);
      break;
    }
  fclose(f);
}

static void write_header(FILE *f, const bench_opts *o, const bench_row *rows, int nrow)
{
  char buf[2048];
  time_t now = time(NULL);
  strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S %z", localtime(&now));
  fprintf(f, "# bench_stokes: axisymmetric Stokes (P2/P1) in a straight channel z in [-6,6], R = 1, nz = 4 nr;\n");
  fprintf(f, "#   inflow left (mean speed 1), open right, frozen tanh sphere phi (radius 0.9, eps 0.05), nu = 1\n");
  fprintf(f, "# date: %s\n", buf);
  fprintf(f, "# ordering: %s\n", lin_ordering_name(o->ord));
  fprintf(f, "# umfpack: %d.%d.%d (%s)\n", UMFPACK_MAIN_VERSION, UMFPACK_SUB_VERSION, UMFPACK_SUBSUB_VERSION,
          UMFPACK_DATE);
  mapped_libs("blas", buf, sizeof buf);
  fprintf(f, "# blas_loaded: %s\n", buf);
  mapped_libs("lapack", buf, sizeof buf);
  fprintf(f, "# lapack_loaded: %s\n", buf);
  const char *thr = getenv("OPENBLAS_NUM_THREADS");
  fprintf(f, "# OPENBLAS_NUM_THREADS: %s\n", thr ? thr : "unset");
  cpu_model(buf, sizeof buf);
  fprintf(f, "# machine: %ld cores, %s\n", sysconf(_SC_NPROCESSORS_ONLN), buf);
  fprintf(f, "# peak_rss_mb: %s\n", o->fork_each ? "VmHWM of a fresh (forked) process per size"
                                                 : "VmHWM of one process for all sizes (running maximum)");
  fprintf(f, "# times in seconds; *_reuse_s: minimum over %d re-assemblies and solves on the same mesh (symbolic\n",
          o->repeat);
  fprintf(f, "#   reused); pattern_s: stokes_create (pattern + position map); total_s: pattern + assemble +\n");
  fprintf(f, "#   symbolic + numeric + solve of the first solve; total_best_s: the same with the minimum over all\n");
  fprintf(f, "#   solves of assemble, numeric and solve; residual: ||A x - b||_inf / ||b||_inf of the last solve;\n");
  fprintf(f, "#   lu_nnz_est, flops_est: UMFPACK symbolic estimates; strategy: %d unsymmetric, %d symmetric;\n",
          UMFPACK_STRATEGY_UNSYMMETRIC, UMFPACK_STRATEGY_SYMMETRIC);
  fprintf(f, "#   ordering_used: %d cholmod, %d amd/colamd, %d metis\n", UMFPACK_ORDERING_CHOLMOD, UMFPACK_ORDERING_AMD,
          UMFPACK_ORDERING_METIS);
  fprintf(f, "# fit: least squares of log t on log ndof, t the best time over all solves of a size\n");
  int lo = nrow / 2;
  for (int k = 0; k < NPHASE; k++) {
    double b, c;
    if (fit_power(rows, lo, nrow, k, &b, &c) == 0)
      fprintf(f, "# fit %s exponent %.3f prefactor %.4e over ndof %d..%d\n", phase_name[k], b, c, rows[lo].ndof,
              rows[nrow - 1].ndof);
  }
  fprintf(f, "# ndof assemble_s symbolic_s numeric_s solve_s peak_rss_mb nr nz nnz pattern_s assemble_reuse_s "
             "symbolic_reuse_s numeric_reuse_s solve_reuse_s total_s total_best_s residual umax lu_nnz_est flops_est "
             "strategy ordering_used\n");
}

static void write_row(FILE *f, const bench_row *r)
{
  const stokes_timing *c = &r->cold, *w = &r->warm;
  double total = r->pattern + c->assemble + c->symbolic + c->numeric + c->solve;
  double best = r->pattern;
  for (int k = 0; k < NPHASE; k++) best += phase_time(r, k);
  fprintf(f, "%d %.6f %.6f %.6f %.6f %.1f %d %d %d %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.2e %.6f %.4e %.4e %d %d\n",
          r->ndof, c->assemble, c->symbolic, c->numeric, c->solve, r->rss, r->nr, r->nz, r->nnz, r->pattern,
          w->assemble, w->symbolic, w->numeric, w->solve, total, best, r->residual, r->umax, r->lu_nnz_est,
          r->flops_est, r->strategy, r->ordering_used);
}

static int write_table(const bench_opts *o, const bench_row *rows, int nrow)
{
  int st = PF_OK;
  char tmp[4096];
  FILE *f = stdout;
  if (o->out) {
    PF_CHECK(snprintf(tmp, sizeof tmp, "%s.tmp", o->out) < (int)sizeof tmp, PF_ERR_IO, "path too long: %s", o->out);
    PF_CHECK((f = fopen(tmp, "w")) != NULL, PF_ERR_IO, "cannot write %s", tmp);
  }
  write_header(f, o, rows, nrow);
  for (int i = 0; i < nrow; i++) write_row(f, &rows[i]);
  if (o->out) {
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    f = NULL;
    PF_CHECK(!bad, PF_ERR_IO, "error writing %s", tmp);
    PF_CHECK(rename(tmp, o->out) == 0, PF_ERR_IO, "cannot rename %s to %s", tmp, o->out);
  } else {
    fflush(stdout);
  }
done:
  if (f && f != stdout) fclose(f);
  return st;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: bench_stokes [--ordering default|amd|metis|cholmod|best] [--max-ndof N] [--out FILE] "
             "[--repeat K] [--no-fork]\n"
             "  nr = 4, 6, 8, 12, ... until ndof >= N (default 200000); table to FILE or stdout;\n"
             "  K >= 1 timed re-assemblies and solves with the symbolic analysis reused (default 2)\n");
}

static int parse_ordering(const char *s, lin_ordering *ord)
{
  for (int k = LIN_ORDER_DEFAULT; k <= LIN_ORDER_BEST; k++)
    if (strcmp(s, lin_ordering_name((lin_ordering)k)) == 0) {
      *ord = (lin_ordering)k;
      return 0;
    }
  return -1;
}

/* Integer option value >= lo; -1 when malformed. */
static int parse_long(const char *v, long lo, long *out)
{
  char *e;
  long k = strtol(v, &e, 10);
  if (*v == '\0' || *e != '\0' || k < lo) return -1;
  *out = k;
  return 0;
}

static int parse_args(int argc, char **argv, bench_opts *o)
{
  long k;
  *o = (bench_opts){LIN_ORDER_DEFAULT, 200000, NULL, 1, 2};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      exit(0);
    }
    if (strcmp(a, "--no-fork") == 0) {
      o->fork_each = 0;
      continue;
    }
    if (!v) return -1;
    i++;
    if (strcmp(a, "--ordering") == 0) {
      if (parse_ordering(v, &o->ord)) return -1;
    } else if (strcmp(a, "--max-ndof") == 0) {
      if (parse_long(v, 1, &o->max_ndof)) return -1;
    } else if (strcmp(a, "--repeat") == 0) {
      if (parse_long(v, 1, &k) || k > 1000) return -1;
      o->repeat = (int)k;
    } else if (strcmp(a, "--out") == 0) {
      o->out = v;
    } else {
      return -1;
    }
  }
  return 0;
}

int main(int argc, char **argv)
{
  bench_opts o;
  bench_row rows[64];
  int nrow = 0;
  if (parse_args(argc, argv, &o)) {
    usage(stderr);
    return 2;
  }
  double t_all = pf_time();
  for (int nr = 4; nrow < 64; nr = next_nr(nr)) {
    double t0 = pf_time();
    bench_row *r = &rows[nrow];
    int st = o.fork_each ? run_size_forked(nr, o.ord, o.repeat, r) : run_size(nr, o.ord, o.repeat, r);
    if (st != PF_OK) {
      fprintf(stderr, "bench_stokes: %s\n", pf_error_message());
      return 1;
    }
    nrow++;
    fprintf(stderr, "[bench_stokes %s] nr %3d ndof %7d: assemble %.3f symbolic %.3f numeric %.3f solve %.3f "
                    "(reuse: symbolic %.3f numeric %.3f) rss %.0f MiB res %.1e LU %.3g flops %.3g  [%.1f s]\n",
            lin_ordering_name(o.ord), nr, r->ndof, r->cold.assemble, r->cold.symbolic, r->cold.numeric, r->cold.solve,
            r->warm.symbolic, r->warm.numeric, r->rss, r->residual, r->lu_nnz_est, r->flops_est, pf_time() - t0);
    if (r->ndof >= o.max_ndof) break;
  }
  if (write_table(&o, rows, nrow) != PF_OK) {
    fprintf(stderr, "bench_stokes: %s\n", pf_error_message());
    return 1;
  }
  fprintf(stderr, "[bench_stokes %s] %d sizes in %.1f s%s%s\n", lin_ordering_name(o.ord), nrow, pf_time() - t_all,
          o.out ? ", table in " : "", o.out ? o.out : "");
  return 0;
}
