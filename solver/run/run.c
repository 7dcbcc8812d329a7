#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cells.h"
#include "contour.h"
#include "fe.h"
#include "guard.h"
#include "io_h5.h"
#include "locate.h"
#include "pf_util.h"
#include "step.h"
#include "surface_force.h"
#include "timing.h"

#define PATHLEN 1200

static int make_dir(const char *dir)
{
  char buf[PATHLEN];
  int st = PF_OK;
  size_t n = strlen(dir);
  PF_CHECK(n > 0 && n < sizeof buf, PF_ERR_IO, "output directory name '%s' is empty or too long", dir);
  memcpy(buf, dir, n + 1);
  for (size_t i = 1; i <= n; i++)
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      PF_CHECK(mkdir(buf, 0777) == 0 || errno == EEXIST, PF_ERR_IO, "cannot create directory %s: %s", buf,
               strerror(errno));
      buf[i] = c;
    }
done:
  return st;
}

static long every(double interval, double dt)
{
  long n = lround(interval / dt);
  return n < 1 ? 1 : n;
}


/* ---- profiles ---- */

/* Surface profile: the phi = 1/2 contour joined into polylines (contour_polylines), one block per
 * chain, ordered by the chain's smallest z; each cell's chain runs from its left end on the axis
 * to its right end, through necks and over any shape; arc length s from the chain's start.
 * Column cell is the chain's index (a cell that pinches off gives one more). */
int run_write_surface(const sim *S, const char *path)
{
  int st = PF_OK, nch = 0, *first = NULL;
  contour *c = NULL;
  locator *L = NULL;
  double *pts = NULL;
  char tmp[PATHLEN];
  FILE *f = NULL;
  PF_TRY(contour_create(S->F->m, S->F->f[FIELD_PHI], 0.5, &c));
  PF_TRY(locate_create(S->F->m, &L));
  PF_TRY(contour_polylines(c, 1e-9, &nch, &first, &pts));
  PF_CHECK((f = pf_atomic_open(path, tmp, sizeof tmp)) != NULL, PF_ERR_IO, "cannot write %s", tmp);
  fprintf(f, "# surface profile at t = %.6f (phi = 1/2 contour as polylines, each from its left end)\n", S->t);
  fprintf(f, "# cell s z rho c u_z u_rho u_tangential sigma\n");
  for (int k = 0; k < nch; k++) {
    const double *P = pts + 2 * first[k];
    int n = first[k + 1] - first[k];
    double s = 0;
    for (int i = 0; i < n; i++) {
      if (i) s += hypot(P[2 * i] - P[2 * i - 2], P[2 * i + 1] - P[2 * i - 1]);
      double x[2] = {P[2 * i], P[2 * i + 1]}, cv = 0, uz = 0, ur = 0;
      locate_eval(L, FE_P2, S->F->f[FIELD_C], x, &cv);
      locate_eval(L, FE_P2, S->F->f[FIELD_UZ], x, &uz);
      locate_eval(L, FE_P2, S->F->f[FIELD_UR], x, &ur);
      /* tangent from the neighbouring points, oriented with increasing s */
      int a = i > 0 ? i - 1 : i, b = i + 1 < n ? i + 1 : i;
      double tz = P[2 * b] - P[2 * a], tr = P[2 * b + 1] - P[2 * a + 1], tl = hypot(tz, tr);
      double ut = tl > 0 ? (uz * tz + ur * tr) / tl : 0;
      double sig = S->sc.model.surface == SCENE_SURFACE_ACTIVE ? sforce_sigma(cv) : 1.0;
      fprintf(f, "%d %.6f %.6f %.6f %.6e %.6e %.6e %.6e %.6e\n", k, s, x[0], x[1], cv, uz, ur, ut, sig);
    }
    fprintf(f, "\n\n");
  }
  st = pf_atomic_commit(f, tmp, path); /* closes f, also on failure */
  f = NULL;
  PF_TRY(st);
done:
  if (f) fclose(f);
  free(first);
  free(pts);
  contour_destroy(&c);
  locate_destroy(&L);
  return st;
}

typedef struct { double z; int i; } anode;

static int cmp_anode(const void *a, const void *b)
{
  double d = ((const anode *)a)->z - ((const anode *)b)->z;
  return (d > 0) - (d < 0);
}

/* Centreline: the P2 nodes on the axis, by z. */
static int write_centreline(const sim *S, const char *path)
{
  int st = PF_OK, n = 0;
  const mesh *m = S->F->m;
  anode *nodes = NULL;
  char *seen = NULL, tmp[PATHLEN];
  FILE *f = NULL;
  int n2 = fe_ndof(m, FE_P2);
  PF_ALLOC(nodes, n2);
  PF_CALLOC(seen, n2);
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != MESH_AXIS) continue;
    int d[3];
    fe_edge_dofs(m, e, d);
    for (int k = 0; k < 3; k++)
      if (!seen[d[k]]) {
        double x[2];
        fe_dof_coord(m, FE_P2, d[k], x);
        seen[d[k]] = 1;
        nodes[n].z = x[0];
        nodes[n++].i = d[k];
      }
  }
  qsort(nodes, (size_t)n, sizeof *nodes, cmp_anode);
  PF_CHECK((f = pf_atomic_open(path, tmp, sizeof tmp)) != NULL, PF_ERR_IO, "cannot write %s", tmp);
  fprintf(f, "# centreline (rho = 0) at t = %.6f\n# z u_z v_z phi c\n", S->t);
  for (int k = 0; k < n; k++) {
    int i = nodes[k].i;
    fprintf(f, "%.6f %.6e %.6e %.6e %.6e\n", nodes[k].z, S->F->f[FIELD_UZ][i], S->F->f[FIELD_VZ][i], S->F->f[FIELD_PHI][i],
            S->F->f[FIELD_C][i]);
  }
  st = pf_atomic_commit(f, tmp, path); /* closes f, also on failure */
  f = NULL;
  PF_TRY(st);
done:
  if (f) fclose(f);
  free(nodes);
  free(seen);
  return st;
}

/* ---- checkpoint ---- */

/* The state array of a checkpoint: the history, then a 64-bit FNV-1a checksum of the history,
 * the mesh and every field, as two exact 32-bit halves.  Checkpoints written before the
 * checksum have ST_SUM_HI entries and are read without the check. */
enum { ST_T, ST_STEP, ST_V0, ST_M0, ST_LAST_ADAPT, ST_NREMESH, ST_SUM_HI, ST_SUM_LO, ST_N };

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ULL;
  return h;
}

/* h = FNV-1a of state[0 .. ST_SUM_HI - 1], the mesh (x, tv) and the fields in order. */
static uint64_t checkpoint_sum(const fields *F, const double *state)
{
  const mesh *m = F->m;
  int n2 = fe_ndof(m, FE_P2);
  uint64_t h = fnv1a(14695981039346656037ULL, state, sizeof(double) * ST_SUM_HI);
  h = fnv1a(h, m->x, sizeof(double) * 2 * (size_t)m->nv);
  h = fnv1a(h, m->tv, sizeof(int) * 3 * (size_t)m->nt);
  for (int k = 0; k < FIELD_NP2; k++) h = fnv1a(h, F->f[k], sizeof(double) * (size_t)n2);
  return fnv1a(h, F->p, sizeof(double) * (size_t)m->nv);
}

int run_checkpoint_write(const sim *S, const char *dir)
{
  int st = PF_OK;
  char h5[PATHLEN], xd[PATHLEN], fin[PATHLEN];
  snprintf(h5, sizeof h5, "%s/checkpoint.tmp.h5", dir);
  snprintf(xd, sizeof xd, "%s/checkpoint.tmp.xdmf", dir);
  snprintf(fin, sizeof fin, "%s/checkpoint.h5", dir);
  PF_TRY(fields_write(S->F, S->t, h5, xd));
  sim_history h = sim_get_history(S);
  double state[ST_N] = {h.t, (double)h.step, h.V0, h.m0, (double)h.last_adapt, (double)h.nremesh, 0, 0};
  uint64_t sum = checkpoint_sum(S->F, state);
  state[ST_SUM_HI] = (double)(sum >> 32);
  state[ST_SUM_LO] = (double)(sum & 0xffffffffu);
  PF_TRY(io_h5_write_array(h5, "state", 1, ST_N, state));
  /* on disk before it replaces the last one: a crash of the machine leaves one whole checkpoint */
  PF_CHECK(pf_sync_path(h5) == 0, PF_ERR_IO, "cannot write %s to disk: %s", h5, strerror(errno));
  PF_CHECK(rename(h5, fin) == 0, PF_ERR_IO, "cannot rename %s to %s: %s", h5, fin, strerror(errno));
  remove(xd);
done:
  if (st != PF_OK) remove(h5), remove(xd); /* the previous checkpoint.h5 stays as it was */
  return st;
}

/* A failed read: one message naming the file, with the reason underneath. */
static int not_a_checkpoint(int st, const char *path)
{
  char why[600];
  const char *m = pf_error_message();
  int n = (int)strcspn(m, "\n");
  snprintf(why, sizeof why, "%.*s", n > 590 ? 590 : n, m);
  return pf_error(st == PF_ERR_MEM ? st : PF_ERR_IO, __FILE__, __LINE__,
                  "%s is not a readable pfcell checkpoint (truncated, corrupted or not a checkpoint): %s", path, why);
}

int run_checkpoint_read(sim *S, const char *path)
{
  int st = PF_OK, rows = 0, cols = 0;
  fields *F = NULL;
  double *state = NULL, t;
  if ((st = io_h5_read_array(path, "state", &rows, &cols, &state)) != PF_OK) goto unreadable;
  int n = rows * (cols ? cols : 1);
  PF_CHECK(n == ST_N || n == ST_SUM_HI, PF_ERR_IO,
           "%s is not a readable pfcell checkpoint: its state has %d entries, expected %d", path, n, ST_N);
  if ((st = fields_read(path, &t, &F)) != PF_OK) goto unreadable;
  uint64_t sum = checkpoint_sum(F, state);
  int same = n == ST_SUM_HI ||
             ((double)(sum >> 32) == state[ST_SUM_HI] && (double)(sum & 0xffffffffu) == state[ST_SUM_LO]);
  PF_CHECK(same, PF_ERR_IO, "%s is not a readable pfcell checkpoint: its checksum does not match its contents (corrupted)",
           path);
  PF_CHECK(isfinite(state[ST_T]) && state[ST_STEP] >= 0 && state[ST_V0] >= 0 && isfinite(state[ST_M0]), PF_ERR_IO,
           "%s is not a readable pfcell checkpoint: its state (t %g, step %g, V0 %g, m0 %g) is not a run's", path,
           state[ST_T], state[ST_STEP], state[ST_V0], state[ST_M0]);
  sim_history h = {state[ST_T], lround(state[ST_STEP]), state[ST_V0], state[ST_M0], lround(state[ST_LAST_ADAPT]),
                   (int)lround(state[ST_NREMESH])};
  PF_TRY(sim_set_state(S, F, &h));
  F = NULL;
  goto done;
unreadable:
  st = not_a_checkpoint(st, path);
done:
  fields_destroy(&F);
  free(state);
  return st;
}

/* ---- time series ---- */

static const char *TS_HEADER =
    "# step t V_rel m_rel u_cell z_left z_right u_left u_right c_left c_right ndof cells axis_cells courant "
    "step_seconds\n";

/* cells, axis_cells: the guards' cell count and the cells touching the axis (z_left ... c_right
 * are NaN when axis_cells = 0: no phi = 1/2 crossing on the axis); courant: the interface
 * Courant number (guard.h).  The wall-clock step_seconds stays the last column. */
static void ts_row(FILE *f, long step, const sim_obs *o, const guard_values *g, double secs)
{
  int cells = (int)g->value[GUARD_CELLS];
  fprintf(f, "%ld %.6f %.10f %.10f %.8e %.8f %.8f %.8e %.8e %.8e %.8e %d %d %d %.4e %.4f\n", step, o->t, o->V_rel,
          o->m_rel, o->u_cell, o->z_left, o->z_right, o->u_left, o->u_right, o->c_left, o->c_right, o->ndof, cells,
          cells - (int)g->value[GUARD_AXIS], g->value[GUARD_COURANT], secs);
  fflush(f);
}

/* The tables on disk up to the step about to be checkpointed: a restart from that checkpoint
 * keeps their rows to its step and writes the later ones anew, so after a crash of the machine
 * (not only of the process) no row between the table's end and the checkpoint is missing. */
static int checkpoint_after_tables(const sim *S, FILE *ts, FILE *cf, FILE *rf, const char *out)
{
  int st = PF_OK;
  PF_CHECK(pf_sync_stream(ts) == 0 && pf_sync_stream(cf) == 0 && pf_sync_stream(rf) == 0, PF_ERR_IO,
           "cannot write the tables of %s to disk: %s", out, strerror(errno));
  PF_TRY(run_checkpoint_write(S, out));
done:
  return st;
}

/* A table row's step: its first number, or the N of an event line "# event step=N ..."; -1 for
 * the other comment lines (the header, written anew). */
static long row_step(const char *line)
{
  const char *p = line;
  if (strncmp(line, "# event step=", 13) == 0) p = line + 13;
  else if (line[0] == '#') return -1;
  char *end;
  long step = strtol(p, &end, 10);
  return end != p && step >= 0 ? step : -1;
}

/* The header, then (restart) the rows and event lines up to step `upto`, atomically; reopen for
 * append. */
static int table_open(const char *path, const char *header, long upto, int fresh, FILE **out)
{
  int st = PF_OK;
  char tmp[PATHLEN], line[4096];
  FILE *in = NULL, *f = NULL;
  *out = NULL;
  PF_CHECK((f = pf_atomic_open(path, tmp, sizeof tmp)) != NULL, PF_ERR_IO, "cannot write %s", tmp);
  fputs(header, f);
  if (!fresh && (in = fopen(path, "r"))) {
    while (fgets(line, sizeof line, in)) {
      long step = row_step(line);
      if (step >= 0 && step <= upto && strchr(line, '\n')) fputs(line, f);
    }
    fclose(in);
    in = NULL;
  }
  st = pf_atomic_commit(f, tmp, path); /* closes f, also on failure */
  f = NULL;
  PF_TRY(st);
  PF_CHECK((*out = fopen(path, "a")) != NULL, PF_ERR_IO, "cannot append to %s: %s", path, strerror(errno));
done:
  if (f) fclose(f);
  if (in) fclose(in);
  return st;
}

/* ---- remesh.dat ---- */

static const char *REMESH_HEADER =
    "# step t remesh nt_old nt_new V_old V_new m_old m_new m_change mp_change build_s transfer_s\n"
    "# one row per step that remeshed (the last remesh of the step when sub-steps remeshed too; remesh: the run's count\n"
    "# so far, so gaps show them); V the sharp volume vol(phi > 1/2), m the surface mass 2 pi int |grad phi|* c rho on\n"
    "# the old and the new mesh before numerics.remesh_mass = conserve rescales c, m_change = m_new / m_old - 1, mp_change\n"
    "# the same for the bdf2 history (phi_prev, c_prev; 0 without one); the seconds of the rebuild and the transfer\n";

static void remesh_row(FILE *f, const sim *S)
{
  const fields_report *r = &S->last_remesh;
  double dm = r->m_old > 0 ? r->m_new / r->m_old - 1 : 0, dp = r->mp_old > 0 ? r->mp_new / r->mp_old - 1 : 0;
  fprintf(f, "%ld %.6f %d %d %d %.10e %.10e %.10e %.10e %.4e %.4e %.4f %.4f\n", S->step, S->t, S->nremesh, r->nt_old,
          r->nt_new, r->V_old, r->V_new, r->m_old, r->m_new, dm, dp, r->t_build, r->t_transfer);
}

/* ---- cells.dat ---- */

static const char *CELLS_HEADER =
    "# step t cell ncells V V_rel u_cell z_left z_right u_left u_right c_left c_right axis\n"
    "# one row per cell (components of phi > 1/2, solver/interface/cells.h) and table time, cell 0 the leftmost; V its\n"
    "# sharp volume, V_rel = V / its initial V (nan while ncells != cell.count), u_cell int phi u_z over its\n"
    "# region / that V; its ends on the axis (nan without one); axis 1 if it touches the axis.  A change\n"
    "# of ncells: a line '# event step=N t=T cells A -> B merged|split'\n";

static int cells_rows(FILE *f, const sim *S)
{
  int st = PF_OK;
  cells *C = NULL;
  sim_cell_obs *o = NULL;
  PF_TRY(cells_find(S->F->m, S->F->f[FIELD_PHI], &C));
  PF_ALLOC(o, C->n + 1);
  PF_TRY(sim_observe_cells(S, C, o));
  for (int k = 0; k < C->n; k++)
    fprintf(f, "%ld %.6f %d %d %.10e %.10f %.8e %.8f %.8f %.8e %.8e %.8e %.8e %d\n", S->step, S->t, k, C->n, o[k].V,
            o[k].V_rel, o[k].u_cell, o[k].z_left, o[k].z_right, o[k].u_left, o[k].u_right, o[k].c_left, o[k].c_right,
            o[k].axis);
  fflush(f);
done:
  free(o);
  cells_destroy(&C);
  return st;
}

/* The number of cells went from `from` to `to` at this step: an event line, and opt->on_cells. */
static void cells_event(FILE *f, const sim *S, const run_options *opt, int from, int to)
{
  fprintf(f, "# event step=%ld t=%.6f cells %d -> %d %s\n", S->step, S->t, from, to, to < from ? "merged" : "split");
  fflush(f);
  if (opt->on_cells) opt->on_cells(S->step, S->t, from, to, opt->on_cells_ctx);
}

/* ---- run_status.txt ---- */

/* The run's status file (README "Outputs"): a first line saying where the run stands, then one
 * line per guard warning.  Lines are "word key=value ...". */
typedef struct {
  char warn[GUARD_N][256];
  int nwarn;
} run_log;

/* dir/run_status.txt = line and the warnings, atomically.  Nonzero on failure; records no
 * error message, so that the error path can use it without losing the error it reports. */
static int status_write(const char *dir, const run_log *lg, const char *line)
{
  char path[PATHLEN], tmp[PATHLEN + 8];
  snprintf(path, sizeof path, "%s/run_status.txt", dir);
  FILE *f = pf_atomic_open(path, tmp, sizeof tmp);
  if (!f) return 1;
  int bad = fprintf(f, "%s\n", line) < 0;
  for (int i = 0; i < lg->nwarn; i++) bad |= fprintf(f, "%s\n", lg->warn[i]) < 0;
  bad |= fflush(f) != 0;
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, path) != 0) {
    remove(tmp);
    return 1;
  }
  return 0;
}

static int status_set(const char *dir, const run_log *lg, const char *line)
{
  int st = PF_OK;
  PF_CHECK(status_write(dir, lg, line) == 0, PF_ERR_IO, "cannot write %s/run_status.txt: %s", dir, strerror(errno));
done:
  return st;
}

/* "word guard=NAME step=N t=T value=X threshold=H" */
static void event_line(const guard_event *ev, const char *word, char *buf, size_t n)
{
  snprintf(buf, n, "%s guard=%s step=%ld t=%.10g value=%.6g threshold=%.6g", word, guard_name(ev->kind), ev->step,
           ev->t, ev->value, ev->threshold);
}

/* The warnings of the run that wrote the checkpoint (its run_status.txt, beside it) up to the
 * checkpoint's step stay in the log, and those guards do not warn again. */
static void status_resume(const char *ckpt, long upto, run_log *lg, guard_state *gs)
{
  char path[PATHLEN], line[256], name[64];
  const char *slash = strrchr(ckpt, '/');
  snprintf(path, sizeof path, "%.*s/run_status.txt", slash ? (int)(slash - ckpt) : 1, slash ? ckpt : ".");
  FILE *f = fopen(path, "r");
  if (!f) return;
  while (fgets(line, sizeof line, f) && lg->nwarn < GUARD_N) {
    long step;
    line[strcspn(line, "\n")] = '\0';
    if (sscanf(line, "warning guard=%63s step=%ld", name, &step) != 2 || step > upto) continue;
    int k = guard_lookup(name);
    if (k < 0 || gs->warned[k]) continue;
    gs->warned[k] = 1;
    snprintf(lg->warn[lg->nwarn++], sizeof lg->warn[0], "%s", line);
  }
  fclose(f);
}

/* The guards on the state after a step: report each event (opt->on_guard), log the warnings,
 * on a stop write the status and set *halt; an end (guard.h) counts at a table step only
 * (at_table), where it sets *ending and keeps its event in *end (the first one; the run writes
 * this step's outputs and then finishes, run_finish). */
static int guard_step(const sim *S, const run_options *opt, guard_state *gs, run_log *lg, const char *out,
                      long ckpt_step, int at_table, guard_values *gv, int *halt, guard_event *end, int *ending)
{
  int st = PF_OK, nev = 0;
  guard_event ev[GUARD_N];
  char line[512], running[128];
  *halt = 0;
  PF_TRY(guard_check(S, gs, ev, &nev, gv));
  for (int i = 0; i < nev; i++) {
    if (ev[i].action == SCENE_GUARD_END) {
      if (!at_table || *ending) continue;
      *ending = 1;
      *end = ev[i];
    }
    if (opt->on_guard) opt->on_guard(&ev[i], ckpt_step, opt->on_guard_ctx);
    if (ev[i].action == SCENE_GUARD_WARN && lg->nwarn < GUARD_N)
      event_line(&ev[i], "warning", lg->warn[lg->nwarn++], sizeof lg->warn[0]);
  }
  if (nev && ev[0].action == SCENE_GUARD_STOP) {
    *halt = 1;
    event_line(&ev[0], "stopped", line, sizeof line - 64);
    size_t len = strlen(line);
    if (ckpt_step >= 0) snprintf(line + len, sizeof line - len, " checkpoint_step=%ld", ckpt_step);
    else snprintf(line + len, sizeof line - len, " checkpoint_step=none");
    PF_TRY(status_set(out, lg, line));
  } else if (nev) {
    snprintf(running, sizeof running, "running step=%ld t=%.10g", S->step, S->t);
    PF_TRY(status_set(out, lg, running));
  }
done:
  return st;
}

/* "error status=NAME message=FIRST LINE OF THE MESSAGE" (best effort: the error stays the one reported). */
static void status_error(const char *out, const run_log *lg, int err)
{
  char line[1024];
  const char *msg = pf_error_message();
  int n = (int)strcspn(msg, "\n");
  static const char *const word[] = {"ok", "arg", "memory", "solver", "io", "input", "numeric"};
  snprintf(line, sizeof line, "error status=%s message=%.*s", err > 0 && err <= PF_ERR_NUMERIC ? word[err] : "unknown",
           n > 900 ? 900 : n, msg);
  status_write(out, lg, line);
}

/* ---- the run ---- */

static int write_tables(const sim *S, const sim_obs *o, const guard_values *g, const char *out, FILE *ts,
                        FILE *cf, double secs)
{
  int st = PF_OK;
  char path[PATHLEN];
  ts_row(ts, S->step, o, g, secs);
  PF_TRY(cells_rows(cf, S));
  snprintf(path, sizeof path, "%s/profiles/surface_%08ld.dat", out, S->step);
  PF_TRY(run_write_surface(S, path));
  snprintf(path, sizeof path, "%s/profiles/centreline_%08ld.dat", out, S->step);
  PF_TRY(write_centreline(S, path));
done:
  return st;
}

/* A restart continues the run that wrote the checkpoint: that run's scene.ini (beside the
 * checkpoint) must equal sc but for the keys a continuation may change. */
static int check_restart_scene(const scene *sc, const char *ckpt)
{
  static const char *const may_change[] = {"numerics.t_end", "output.table_interval", "output.field_interval",
                                           "output.checkpoint_interval", "guards.volume", "guards.volume_action",
                                           "guards.mass", "guards.mass_action", "guards.finite_action",
                                           "guards.courant", "guards.courant_action", "guards.topology_action",
                                           "guards.c_negative", "guards.c_negative_action", NULL};
  int st = PF_OK;
  char path[PATHLEN], what[256];
  const char *slash = strrchr(ckpt, '/');
  int dlen = slash ? (int)(slash - ckpt) : 1;
  snprintf(path, sizeof path, "%.*s/scene.ini", dlen, slash ? ckpt : ".");
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "pfcell: warning: no %s beside the checkpoint %s, so the restart cannot check that it continues "
                    "the same scene\n", path, ckpt);
    return PF_OK;
  }
  fclose(f);
  scene old;
  PF_TRY(scene_load(path, &old));
  PF_CHECK(scene_first_difference(&old, sc, may_change, what, sizeof what) < 0, PF_ERR_INPUT,
           "restart from %s: the run that wrote it (%s) had another scene: %s in this run. A restart "
           "continues the same scene; only numerics.t_end, the output.* intervals and the guards.* keys may change",
           ckpt, path, what);
done:
  return st;
}

/* One run's state: the simulation, its open outputs, its guards and the schedule of its outputs. */
typedef struct {
  const scene *sc;
  const run_options *opt;
  const char *out;
  sim *S;
  io_h5 *fw;
  FILE *ts, *cf, *rf;
  int nremesh; /* S->nremesh at the last remesh.dat row */
  char tpath[PATHLEN];
  timing_table prof;
  guard_state gs;
  guard_values gv;
  run_log lg;
  int have_dir, ncell, halt;
  int ending;         /* a guard's end (guard.h) came at this step: it is the run's last */
  guard_event end_ev; /* that guard's event */
  long ckpt_step; /* the checkpoint on disk, -1 none */
  long n_table, n_field, n_ckpt, n_end, steps_here;
  double wall0;
  sim_obs o;
} run_ctx;

/* The output directory, the state (new or from the checkpoint), scene.ini and the open tables. */
static int run_open(run_ctx *R)
{
  int st = PF_OK, noff = 0;
  const scene *sc = R->sc;
  const run_options *opt = R->opt;
  char path[PATHLEN], xpath[PATHLEN], tmp[PATHLEN], line[256];
  FILE *f = NULL;
  if (opt->restart) PF_TRY(check_restart_scene(sc, opt->restart)); /* before anything is written */
  PF_TRY(make_dir(R->out));
  R->have_dir = 1;
  snprintf(path, sizeof path, "%s/profiles", R->out);
  PF_TRY(make_dir(path));
  PF_TRY(sim_create(sc, &R->S));
  if (opt->restart) PF_TRY(run_checkpoint_read(R->S, opt->restart));
  R->ckpt_step = opt->restart ? R->S->step : -1;
  if (opt->restart) status_resume(opt->restart, R->S->step, &R->lg, &R->gs);
  snprintf(line, sizeof line, "running step=%ld t=%.10g", R->S->step, R->S->t);
  PF_TRY(status_set(R->out, &R->lg, line));

  snprintf(path, sizeof path, "%s/scene.ini", R->out);
  PF_CHECK((f = pf_atomic_open(path, tmp, sizeof tmp)) != NULL, PF_ERR_IO, "cannot write %s", tmp);
  PF_TRY(scene_write(sc, f));
  st = pf_atomic_commit(f, tmp, path); /* closes f, also on failure */
  f = NULL;
  PF_TRY(st);

  snprintf(path, sizeof path, "%s/timeseries.dat", R->out);
  PF_TRY(table_open(path, TS_HEADER, R->S->step, opt->restart == NULL, &R->ts));
  snprintf(path, sizeof path, "%s/cells.dat", R->out);
  PF_TRY(table_open(path, CELLS_HEADER, R->S->step, opt->restart == NULL, &R->cf));
  snprintf(path, sizeof path, "%s/remesh.dat", R->out);
  PF_TRY(table_open(path, REMESH_HEADER, R->S->step, opt->restart == NULL, &R->rf));
  R->nremesh = R->S->nremesh;
  PF_TRY(cells_count(R->S->F->m, R->S->F->f[FIELD_PHI], &R->ncell, &noff)); /* for the events */
  snprintf(R->tpath, sizeof R->tpath, "%s/timing.dat", R->out);
  PF_TRY(timing_open(&R->prof, R->tpath, R->S->step, opt->restart == NULL));
  snprintf(path, sizeof path, "%s/fields.h5", R->out);
  snprintf(xpath, sizeof xpath, "%s/fields.xdmf", R->out);
  if (opt->restart) PF_TRY(io_h5_open_append(path, xpath, R->S->t + 0.5 * sc->numerics.dt, &R->fw));
  else PF_TRY(io_h5_create(path, xpath, &R->fw));

  R->n_table = every(sc->output.table_interval, sc->numerics.dt);
  R->n_field = every(sc->output.field_interval, sc->numerics.dt);
  R->n_ckpt = every(sc->output.checkpoint_interval, sc->numerics.dt);
  R->n_end = lround(sc->numerics.t_end / sc->numerics.dt);
  R->wall0 = pf_time();
done:
  if (f) fclose(f);
  return st;
}

/* Whether this step writes the table rows (and so may end the run: guard.h). */
static int table_step(const run_ctx *R) { return R->S->step % R->n_table == 0 || R->S->step == R->n_end; }

/* A new run's step 0: guards, tables, fields and a first checkpoint (so that a run a guard
 * stops early still leaves one). */
static int run_start(run_ctx *R, int *stopped)
{
  int st = PF_OK;
  sim *S = R->S;
  PF_TRY(guard_step(S, R->opt, &R->gs, &R->lg, R->out, R->ckpt_step, 1, &R->gv, &R->halt, &R->end_ev, &R->ending));
  if (R->halt) *stopped = RUN_GUARD_STOP;
  PF_TRY(sim_observe(S, &R->o));
  PF_TRY(write_tables(S, &R->o, &R->gv, R->out, R->ts, R->cf, 0));
  PF_TRY(fields_append(S->F, S->t, R->fw));
  if (!R->halt) {
    PF_TRY(checkpoint_after_tables(S, R->ts, R->cf, R->rf, R->out));
    R->ckpt_step = 0;
  }
  if (R->ending && !R->halt) *stopped = RUN_ENDED, R->halt = 1;
done:
  return st;
}

/* The outputs of a step the guards passed: cell events, tables, fields, checkpoint, timing. */
static int run_outputs(run_ctx *R, double secs, double t0, double t1)
{
  int st = PF_OK;
  sim *S = R->S;
  const run_options *opt = R->opt;
  if ((int)R->gv.value[GUARD_CELLS] != R->ncell) {
    cells_event(R->cf, S, opt, R->ncell, (int)R->gv.value[GUARD_CELLS]);
    R->ncell = (int)R->gv.value[GUARD_CELLS];
  }
  if (S->nremesh != R->nremesh) {
    remesh_row(R->rf, S);
    R->nremesh = S->nremesh;
  }
  int table = table_step(R);
  if (table || opt->progress) PF_TRY(sim_observe(S, &R->o)); /* once per step, shared by both */
  if (table) PF_TRY(write_tables(S, &R->o, &R->gv, R->out, R->ts, R->cf, secs));
  if (S->step % R->n_field == 0 || S->step == R->n_end || R->ending) PF_TRY(fields_append(S->F, S->t, R->fw));
  if (S->step % R->n_ckpt == 0) {
    PF_TRY(checkpoint_after_tables(S, R->ts, R->cf, R->rf, R->out));
    R->ckpt_step = S->step;
  }
  double t2 = pf_time();
  timing_add(&R->prof, S->step, &S->tm, S->st ? stokes_ndof(S->st) : 2 * fe_ndof(S->F->m, FE_P2) + S->F->m->nv,
             t2 - t1, t2 - t0);
  if (S->step % R->n_ckpt == 0) PF_TRY(timing_write(&R->prof, R->tpath));
done:
  return st;
}

/* One step: advance, the guards before any output of the step (a stop keeps the outputs and the
 * checkpoint of the steps before), the outputs, the progress callback. */
static int run_step(run_ctx *R, int *stopped)
{
  int st = PF_OK;
  sim *S = R->S;
  double t0 = pf_time();
  PF_TRY(step_advance(S));
  R->steps_here++;
  double t1 = pf_time(), secs = t1 - t0;
  PF_TRY(guard_step(S, R->opt, &R->gs, &R->lg, R->out, R->ckpt_step, table_step(R), &R->gv, &R->halt, &R->end_ev,
                    &R->ending));
  if (R->halt) {
    *stopped = RUN_GUARD_STOP;
    goto done;
  }
  PF_TRY(run_outputs(R, secs, t0, t1));
  if (R->ending) *stopped = RUN_ENDED, R->halt = 1;
  if (R->opt->progress) {
    double per = (pf_time() - R->wall0) / (double)R->steps_here;
    R->opt->progress(S, &R->o, secs, per * (double)(R->n_end - S->step), R->opt->progress_ctx);
  }
done:
  return st;
}

/* The last checkpoint and the status line (a guard's stop wrote its own): "finished ...",
 * "interrupted ..." or, after a guard's end, "ended guard=NAME step=N t=T value=X threshold=H
 * checkpoint_step=N". */
static int run_finish(run_ctx *R, int stopped)
{
  int st = PF_OK;
  char line[512];
  if (stopped != RUN_GUARD_STOP) {
    PF_TRY(checkpoint_after_tables(R->S, R->ts, R->cf, R->rf, R->out));
    if (stopped == RUN_ENDED) {
      event_line(&R->end_ev, "ended", line, sizeof line - 64);
      size_t len = strlen(line);
      snprintf(line + len, sizeof line - len, " checkpoint_step=%ld", R->S->step);
    } else
      snprintf(line, sizeof line, "%s step=%ld t=%.10g checkpoint_step=%ld", stopped ? "interrupted" : "finished",
               R->S->step, R->S->t, R->S->step);
  }
  PF_TRY(timing_write(&R->prof, R->tpath));
  if (stopped != RUN_GUARD_STOP) PF_TRY(status_set(R->out, &R->lg, line));
done:
  return st;
}

static int run_close(run_ctx *R, int st)
{
  if (st != PF_OK && R->have_dir) status_error(R->out, &R->lg, st);
  timing_close(&R->prof);
  if (R->ts) fclose(R->ts);
  if (R->cf) fclose(R->cf);
  if (R->rf) fclose(R->rf);
  if (R->fw) {
    int s2 = io_h5_close(&R->fw);
    if (st == PF_OK) st = s2;
  }
  sim_destroy(&R->S);
  return st;
}

int run_scene(const scene *sc, const run_options *opt, int *stopped)
{
  int st = PF_OK;
  run_ctx R = {.sc = sc, .opt = opt, .out = opt->out};
  *stopped = RUN_FINISHED;
  PF_TRY(run_open(&R));
  if (!opt->restart && sc->init.relax_time > 0) { /* the passive pre-phase, before t = 0 */
    int rs = 0;
    char line[160];
    snprintf(line, sizeof line, "relaxing before t = 0 (init.relax_time = %g, a passive droplet)", sc->init.relax_time);
    PF_TRY(status_set(R.out, &R.lg, line));
    PF_TRY(sim_relax(R.S, opt->stop, &rs));
    if (rs) { /* nothing to keep: the run starts over */
      *stopped = RUN_INTERRUPTED;
      PF_TRY(status_set(R.out, &R.lg, "interrupted during the relaxation before t = 0 (no checkpoint: starts over)"));
      goto done;
    }
    snprintf(line, sizeof line, "running step=0 t=0 (relaxed for %g)", sc->init.relax_time);
    PF_TRY(status_set(R.out, &R.lg, line));
  }
  if (!opt->restart) PF_TRY(run_start(&R, stopped));
  while (R.S->step < R.n_end && !R.halt) {
    if ((opt->stop && *opt->stop) || (opt->max_steps > 0 && R.steps_here >= opt->max_steps)) {
      *stopped = RUN_INTERRUPTED;
      break;
    }
    PF_TRY(run_step(&R, stopped));
  }
  PF_TRY(run_finish(&R, *stopped));
done:
  return run_close(&R, st);
}
