/* Run manifests and the state of output directories (ensemble.h). */
#include "ensemble.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gsl/gsl_cdf.h>

#include "pf_util.h"

static int bad_name(const char *s)
{
  if (!*s) return 1;
  for (; *s; s++)
    if (!isalnum((unsigned char)*s) && !strchr("._-", *s)) return 1;
  return 0;
}

/* section.key=value: a dot before the '=', something after it */
static int bad_override(const char *s)
{
  const char *eq = strchr(s, '='), *dot = strchr(s, '.');
  return !eq || !dot || dot > eq || dot == s || eq[1] == '\0';
}

#define FAIL(...)                                                                                                     \
  do {                                                                                                                \
    snprintf(err, n, __VA_ARGS__);                                                                                    \
    goto fail;                                                                                                        \
  } while (0)

static int resolve(ens_run *r)
{
  int st = PF_OK;
  PF_TRY(scene_load(r->scene, &r->sc));
  for (int i = 0; i < r->nover; i++) PF_TRY(scene_override(&r->sc, r->over[i]));
  PF_TRY(scene_validate(&r->sc));
  r->hash = ens_scene_hash(&r->sc);
  r->n_end = lround(r->sc.numerics.t_end / r->sc.numerics.dt);
done:
  return st;
}

int ens_manifest_read(const char *path, ens_manifest *M, char *err, size_t n)
{
  FILE *f = fopen(path, "r");
  char line[8192];
  int ln = 0, cap = 0;
  memset(M, 0, sizeof *M);
  snprintf(M->path, sizeof M->path, "%s", path);
  snprintf(M->engine, sizeof M->engine, "pfcell");
  if (!f) {
    snprintf(err, n, "%s: cannot read the manifest: %s", path, strerror(errno));
    return -1;
  }
  while (fgets(line, sizeof line, f)) {
    ln++;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') FAIL("%s:%d: line longer than %zu characters", path, ln, len);
    char *fld[ENS_MAXOVER + 4], *save = NULL;
    int nf = 0;
    for (char *p = strtok_r(line, " \t\r\n", &save); p; p = strtok_r(NULL, " \t\r\n", &save)) {
      if (nf == ENS_MAXOVER + 3) FAIL("%s:%d: more than %d overrides", path, ln, ENS_MAXOVER);
      fld[nf++] = p;
    }
    if (nf == 0 || fld[0][0] == '#') continue;
    if (strcmp(fld[0], "engine") == 0) {
      if (nf < 2 || nf > 2 + ENS_MAXENGARG)
        FAIL("%s:%d: 'engine' takes the program and at most %d arguments (got %d words)", path, ln, ENS_MAXENGARG, nf - 1);
      if (M->n > 0) FAIL("%s:%d: 'engine' must come before the first run", path, ln);
      if (strcmp(M->engine, "pfcell") != 0 || M->nengine_arg || strchr(fld[1], '/'))
        FAIL("%s:%d: 'engine %s': give it once, as a program name (no directory), e.g. pfcell or figure", path, ln,
             fld[1]);
      for (int i = 2; i < nf; i++) {
        if (strlen(fld[i]) >= ENS_PATH) FAIL("%s:%d: engine argument too long", path, ln);
        snprintf(M->engine_arg[M->nengine_arg++], ENS_PATH, "%s", fld[i]);
      }
      snprintf(M->engine, sizeof M->engine, "%s", fld[1]);
      continue;
    }
    if (nf < 3) FAIL("%s:%d: a run needs NAME SCENE OUT_DIR [section.key=value ...], got %d field%s", path, ln, nf,
                     nf == 1 ? "" : "s");
    if (bad_name(fld[0]) || strlen(fld[0]) >= sizeof M->run[0].name)
      FAIL("%s:%d: run name '%s': use letters, digits and ._- (at most 63)", path, ln, fld[0]);
    if (strlen(fld[1]) >= ENS_PATH || strlen(fld[2]) >= ENS_PATH) FAIL("%s:%d: path too long", path, ln);
    for (int i = 3; i < nf; i++)
      if (bad_override(fld[i]) || strlen(fld[i]) >= sizeof M->run[0].over[0])
        FAIL("%s:%d: '%s' is not an override section.key=value", path, ln, fld[i]);
    for (int k = 0; k < M->n; k++) {
      if (strcmp(M->run[k].name, fld[0]) == 0)
        FAIL("%s:%d: run name '%s' already used at line %d", path, ln, fld[0], M->run[k].line);
      if (strcmp(M->run[k].out, fld[2]) == 0)
        FAIL("%s:%d: output directory '%s' already used by run '%s' (line %d)", path, ln, fld[2], M->run[k].name,
             M->run[k].line);
    }
    if (M->n == cap) {
      cap = cap ? 2 * cap : 16;
      ens_run *nr = realloc(M->run, (size_t)cap * sizeof *nr);
      if (!nr) FAIL("%s:%d: out of memory", path, ln);
      M->run = nr;
    }
    ens_run *r = &M->run[M->n];
    memset(r, 0, sizeof *r);
    r->line = ln;
    snprintf(r->name, sizeof r->name, "%s", fld[0]);
    snprintf(r->scene, sizeof r->scene, "%s", fld[1]);
    snprintf(r->out, sizeof r->out, "%s", fld[2]);
    r->nover = nf - 3;
    for (int i = 3; i < nf; i++) snprintf(r->over[i - 3], sizeof r->over[0], "%s", fld[i]);
    if (resolve(r) != PF_OK) FAIL("%s:%d: run '%s': %s", path, ln, r->name, pf_error_message());
    M->n++;
  }
  if (ferror(f)) FAIL("%s: read error", path);
  if (M->n == 0) FAIL("%s: no runs (lines NAME SCENE OUT_DIR [section.key=value ...])", path);
  fclose(f);
  return 0;
fail:
  fclose(f);
  ens_manifest_free(M);
  return -1;
}

void ens_manifest_free(ens_manifest *M)
{
  free(M->run);
  M->run = NULL;
  M->n = 0;
}

void ens_manifest_line(FILE *f, const char *name, const char *scene, const char *out, const char *const *over,
                       int nover)
{
  fprintf(f, "%s %s %s", name, scene, out);
  for (int i = 0; i < nover; i++) fprintf(f, " %s", over[i]);
  fprintf(f, "\n");
}

/* Keys added to the scene after runs were committed under this hash: a line of one of them is
 * left out of the hash while it holds the default's value, so that a scene which does not use the
 * new key keeps the hash its committed runs were made with. */
static const char *const hash_new_keys[][2] = {
  {"[init]", "relax_time"},
  {"[model]", "friction_rule"},
  {"[numerics]", "stokes_solver"},
  {"[numerics]", "stokes_tol"},
  {"[numerics]", "stokes_refactor_its"},
  {"[numerics]", "capillary_stab"},
  {"[numerics]", "capillary_stab_form"},
  {"[numerics]", "marangoni_stab"},
  {"[guards]", "opening"},
  {"[guards]", "opening_action"},
  {"[numerics]", "cholesky"},
  {"[numerics]", "substep_courant"},
  {"[numerics]", "max_substeps"},
  {"[numerics]", "quadrature"},
};
#define N_HASH_NEW (sizeof hash_new_keys / sizeof hash_new_keys[0])

/* the line "name = value" of section.name in the written scene text, or NULL */
static const char *key_line(const char *text, const char *section, const char *name, size_t *len)
{
  int in = 0;
  size_t nl = strlen(name);
  for (const char *p = text; p && *p;) {
    const char *e = strchr(p, '\n');
    size_t l = e ? (size_t)(e - p) : strlen(p);
    if (l > 0 && p[0] == '[') in = strncmp(p, section, strlen(section)) == 0;
    else if (in && l > nl && strncmp(p, name, nl) == 0 && p[nl] == ' ') {
      *len = l;
      return p;
    }
    p = e ? e + 1 : NULL;
  }
  return NULL;
}

static char *scene_text(const scene *sc)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) return NULL;
  int st = scene_write(sc, f);
  fclose(f);
  if (st != PF_OK) {
    free(buf);
    return NULL;
  }
  return buf;
}

uint64_t ens_scene_hash(const scene *sc)
{
  uint64_t h = 14695981039346656037ull;
  scene def;
  char *buf = scene_text(sc), *dbuf = NULL;
  if (!buf || scene_defaults(&def) != PF_OK || !(dbuf = scene_text(&def))) {
    free(buf);
    return 0;
  }
  /* section and key lines only: comments (';') and blank lines are documentation; numerics.t_end
   * is left out, so that raising it continues a finished run from its checkpoint (lowering it
   * finds the run finished); so are the new keys at their defaults (hash_new_keys) */
  const char *skip[N_HASH_NEW], *dline;
  size_t skip_len[N_HASH_NEW], dlen;
  for (size_t k = 0; k < N_HASH_NEW; k++) {
    skip[k] = key_line(buf, hash_new_keys[k][0], hash_new_keys[k][1], &skip_len[k]);
    dline = key_line(dbuf, hash_new_keys[k][0], hash_new_keys[k][1], &dlen);
    if (skip[k] && (!dline || dlen != skip_len[k] || memcmp(dline, skip[k], dlen) != 0)) skip[k] = NULL;
  }
  int numerics = 0;
  for (char *p = buf; p && *p;) {
    char *e = strchr(p, '\n');
    size_t l = e ? (size_t)(e - p) : strlen(p);
    if (l > 0 && p[0] == '[') numerics = strncmp(p, "[numerics]", 10) == 0;
    int left_out = numerics && strncmp(p, "t_end ", 6) == 0;
    for (size_t k = 0; k < N_HASH_NEW; k++) left_out |= p == skip[k];
    if (l > 0 && p[0] != ';' && !left_out)
      for (size_t i = 0; i <= l; i++) { /* the line and its '\n' */
        h ^= (unsigned char)(i < l ? p[i] : '\n');
        h *= 1099511628211ull;
      }
    p = e ? e + 1 : NULL;
  }
  free(buf);
  free(dbuf);
  return h;
}

static int file_exists(const char *dir, const char *name)
{
  char path[ENS_PATH + 64];
  struct stat sb;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return stat(path, &sb) == 0;
}

int ens_series_read(const char *out, const char *const *want, int nwant, ens_series *s, char *err, size_t n)
{
  char path[ENS_PATH + 32];
  snprintf(path, sizeof path, "%s/timeseries.dat", out);
  return ens_table_read(path, "step", want, nwant, s, err, n);
}

int ens_table_read(const char *path, const char *first, const char *const *want, int nwant, ens_series *s, char *err,
                   size_t n)
{
  char line[4096];
  int col[ENS_MAXSER], have = 0;
  FILE *f = fopen(path, "r");
  memset(s, 0, sizeof *s);
  if (nwant > ENS_MAXSER) return snprintf(err, n, "more than %d columns", ENS_MAXSER), -1;
  s->ncol = nwant;
  if (!f) return snprintf(err, n, "cannot read %s", path), -1;
  while (fgets(line, sizeof line, f)) {
    char *fld[64], *save = NULL;
    int nf = 0;
    for (char *p = strtok_r(line, " \t\r\n", &save); p && nf < 64; p = strtok_r(NULL, " \t\r\n", &save)) fld[nf++] = p;
    if (nf > 2 && strcmp(fld[0], "#") == 0 && strcmp(fld[1], first) == 0) {
      have = 1;
      for (int k = 0; k < nwant; k++) {
        col[k] = -1;
        for (int c = 1; c < nf; c++)
          if (strcmp(fld[c], want[k]) == 0) col[k] = c - 1;
        if (col[k] < 0) return fclose(f), ens_series_free(s), snprintf(err, n, "%s: no column %s in its header", path, want[k]), -1;
      }
      continue;
    }
    if (nf == 0 || fld[0][0] == '#') continue;
    if (!have) return fclose(f), ens_series_free(s), snprintf(err, n, "%s: data before the '# %s ...' header", path, first), -1;
    if (s->n == s->cap) {
      s->cap = s->cap ? 2 * s->cap : 256;
      for (int k = 0; k < nwant; k++)
        if (!(s->v[k] = realloc(s->v[k], (size_t)s->cap * sizeof(double)))) exit(1);
    }
    for (int k = 0; k < nwant; k++) s->v[k][s->n] = col[k] < nf ? strtod(fld[col[k]], NULL) : NAN;
    s->n++;
  }
  fclose(f);
  if (s->n == 0) return ens_series_free(s), snprintf(err, n, "%s: no rows", path), -1;
  return 0;
}

void ens_series_free(ens_series *s)
{
  for (int k = 0; k < ENS_MAXSER; k++) free(s->v[k]), s->v[k] = NULL;
}

int ens_row_numbers(const char *line, double *v, int max)
{
  int nv = 0;
  for (const char *q = line; nv < max;) {
    char *end;
    v[nv] = strtod(q, &end);
    if (end == q) break;
    nv++, q = end;
  }
  return nv;
}

long ens_read_progress(const char *out, ens_progress *p)
{
  char path[ENS_PATH + 64], line[4096];
  memset(p, 0, sizeof *p);
  snprintf(path, sizeof path, "%s/timeseries.dat", out);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  double sum = 0;
  long nsum = 0;
  while (fgets(line, sizeof line, f)) {
    double v[32];
    if (line[0] == '#') continue;
    int nv = ens_row_numbers(line, v, 32);
    if (nv < 3) continue;
    p->step = lround(v[0]);
    p->t = v[1];
    p->rows++;
    if (p->step > 0) sum += v[nv - 1], nsum++;
  }
  fclose(f);
  p->secs_per_step = nsum ? sum / (double)nsum : 0;
  return p->rows;
}

const char *ens_state_name(ens_state s)
{
  static const char *const w[] = {"fresh", "resume", "done", "failed", "mismatch"};
  return s <= ENS_MISMATCH ? w[s] : "?";
}

ens_state ens_run_state(const ens_run *r, char *why, size_t n)
{
  char path[ENS_PATH + 64], status[512] = "";
  snprintf(why, n, "no earlier run in %s", r->out);
  if (!file_exists(r->out, "scene.ini")) return ENS_FRESH;
  snprintf(path, sizeof path, "%s/scene.ini", r->out);
  scene old;
  if (scene_load(path, &old) != PF_OK) {
    snprintf(why, n, "%s is not a scene this pfcell reads (%s)", path, pf_error_message());
    return ENS_MISMATCH;
  }
  uint64_t h = ens_scene_hash(&old);
  if (h != r->hash) {
    char what[256];
    scene_first_difference(&old, &r->sc, NULL, what, sizeof what);
    snprintf(why, n, "%s has scene %016llx, the manifest's run is %016llx (first difference, there against here: %s)", path,
             (unsigned long long)h, (unsigned long long)r->hash, what);
    return ENS_MISMATCH;
  }
  snprintf(path, sizeof path, "%s/run_status.txt", r->out);
  FILE *f = fopen(path, "r");
  if (f) {
    if (!fgets(status, sizeof status, f)) status[0] = 0;
    fclose(f);
    status[strcspn(status, "\r\n")] = 0;
  }
  int ck = file_exists(r->out, "checkpoint.h5");
  ens_progress p;
  ens_read_progress(r->out, &p);
  if (strncmp(status, "stopped", 7) == 0 || strncmp(status, "error", 5) == 0) {
    snprintf(why, n, "%s: %s (remove %s to run it again)", path, status, r->out);
    return ENS_FAILED;
  }
  if (strncmp(status, "ended", 5) == 0 && p.rows > 0) { /* a guard's end (guard.h): done before t_end */
    snprintf(why, n, "ended at step %ld, t = %g, before t_end (%s)", p.step, p.t, status);
    return ENS_DONE;
  }
  if (strncmp(status, "finished", 8) == 0 && p.rows > 0 && p.step >= r->n_end) {
    snprintf(why, n, "finished at step %ld, t = %g", p.step, p.t);
    return ENS_DONE;
  }
  if (ck) {
    snprintf(why, n, "%s (table to step %ld): continues from %s/checkpoint.h5", *status ? status : "no run_status.txt",
             p.step, r->out);
    return ENS_RESUME;
  }
  snprintf(why, n, "%s without a checkpoint: starts over", *status ? status : "no run_status.txt");
  return ENS_FRESH;
}

double ens_binomial_p(int left, int right, double *two_sided)
{
  int n = left + right, k = left > right ? left : right;
  double p1 = k > 0 ? gsl_cdf_binomial_Q((unsigned)(k - 1), 0.5, (unsigned)n) : 1.0;
  *two_sided = 2 * k == n ? 1.0 : fmin(1.0, 2 * p1);
  return p1;
}
