/* Figure descriptions (figure.h): parse, check, expand the runs. */
#include "figure.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

typedef struct {
  figure *F;
  char *err;
  size_t n;
  int bad;
  char group[FIG_MAXLEVEL][64], spec[FIG_MAXLEVEL][FIG_STR]; /* [runs] lines, expanded at the end */
  int ngroup, line[FIG_MAXLEVEL];
  FILE *file;
  int lineno; /* this inih passes no line number to the handler: the reader counts them */
} fig_ctx;

static char *read_line(char *str, int num, void *stream)
{
  fig_ctx *c = stream;
  char *r = fgets(str, num, c->file);
  if (r) c->lineno++;
  return r;
}

#define BAD(...)                                                                                                      \
  do {                                                                                                                \
    if (!c->bad) snprintf(c->err, c->n, __VA_ARGS__);                                                                 \
    c->bad = 1;                                                                                                       \
    return 0;                                                                                                         \
  } while (0)

/* "1.36 end" -> times (end: -1), ascending */
static int parse_times(const char *v, double *t, int *nt)
{
  char buf[FIG_STR], *save = NULL;
  snprintf(buf, sizeof buf, "%s", v);
  *nt = 0;
  for (char *w = strtok_r(buf, " \t,", &save); w; w = strtok_r(NULL, " \t,", &save)) {
    char *end;
    double x = strcmp(w, "end") == 0 ? -1 : strtod(w, &end);
    if (*nt == FIG_MAXTIMES || (x != -1 && (*end || !(x > 0)))) return -1;
    if (*nt > 0 && t[*nt - 1] == -1) return -1; /* end comes last */
    if (*nt > 0 && x != -1 && x <= t[*nt - 1]) return -1;
    t[(*nt)++] = x;
  }
  return 0;
}

static int copy_str(char *dst, size_t n, const char *v) { return snprintf(dst, n, "%s", v) >= (int)n ? -1 : 0; }

static int on_figure(fig_ctx *c, const char *key, const char *v, int line)
{
  figure *F = c->F;
  int bad = 0;
  if (!strcmp(key, "title")) bad = copy_str(F->title, sizeof F->title, v);
  else if (!strcmp(key, "scene")) bad = copy_str(F->scene, sizeof F->scene, v);
  else if (!strcmp(key, "dir")) bad = copy_str(F->dir, sizeof F->dir, v);
  else if (!strcmp(key, "runs")) bad = copy_str(F->runs, sizeof F->runs, v);
  else if (!strcmp(key, "times")) bad = copy_str(F->times, sizeof F->times, v);
  else if (!strcmp(key, "gnuplot")) bad = copy_str(F->gnuplot, sizeof F->gnuplot, v);
  else if (!strcmp(key, "snapshots")) bad = parse_times(v, F->snap, &F->nsnap);
  else if (!strcmp(key, "profiles")) bad = parse_times(v, F->prof, &F->nprof);
  else if (!strcmp(key, "fit")) {
    bad = sscanf(v, "%lf %lf", &F->fit[0], &F->fit[1]) != 2 || !(F->fit[1] > F->fit[0]) || F->fit[0] < 0;
  } else if (!strcmp(key, "summary")) {
    char buf[FIG_STR], *save = NULL;
    snprintf(buf, sizeof buf, "%s", v);
    for (char *w = strtok_r(buf, " \t", &save); w && !bad; w = strtok_r(NULL, " \t", &save))
      bad = F->ncol == FIG_MAXCOL || copy_str(F->col[F->ncol++], sizeof F->col[0], w);
  } else BAD("%s:%d: [figure] has no key '%s' (title, scene, dir, runs, snapshots, profiles, summary, fit, times, "
             "gnuplot)", F->path, line, key);
  if (bad) BAD("%s:%d: [figure] %s = %s: not a valid value (times: ascending, > 0, 'end' last; fit: T0 T1)", F->path,
               line, key, v);
  return 1;
}

static int on_entry(void *user, const char *section, const char *key, const char *v)
{
  fig_ctx *c = user;
  int line = c->lineno;
  figure *F = c->F;
  if (c->bad) return 0;
  if (!strcmp(section, "figure")) return on_figure(c, key, v, line);
  if (!strcmp(section, "levels")) {
    for (int i = 0; i < F->nlevel; i++)
      if (!strcmp(F->level[i], key)) BAD("%s:%d: level '%s' given twice", F->path, line, key);
    if (F->nlevel == FIG_MAXLEVEL || copy_str(F->level[F->nlevel], sizeof F->level[0], key) ||
        copy_str(F->level_over[F->nlevel], sizeof F->level_over[0], v))
      BAD("%s:%d: too many levels, or a name or value too long", F->path, line);
    F->nlevel++;
    return 1;
  }
  if (!strcmp(section, "runs")) {
    if (c->ngroup == FIG_MAXLEVEL || copy_str(c->group[c->ngroup], sizeof c->group[0], key) ||
        copy_str(c->spec[c->ngroup], sizeof c->spec[0], v))
      BAD("%s:%d: too many run groups, or a line too long", F->path, line);
    c->line[c->ngroup++] = line;
    return 1;
  }
  BAD("%s:%d: unknown section [%s] (figure, levels, runs)", F->path, line, section);
}

static int add_override(fig_run *r, const char *w)
{
  if (!strncmp(w, "scene=", 6)) return copy_str(r->scene, sizeof r->scene, w + 6);
  if (r->nover == FIG_MAXOVER) return -1;
  return copy_str(r->over[r->nover++], sizeof r->over[0], w);
}

static int add_level(const figure *F, fig_run *r, const char *lv)
{
  for (int i = 0; i < F->nlevel; i++) {
    if (strcmp(F->level[i], lv)) continue;
    char buf[FIG_STR], *save = NULL;
    snprintf(buf, sizeof buf, "%s", F->level_over[i]);
    for (char *w = strtok_r(buf, " \t", &save); w; w = strtok_r(NULL, " \t", &save))
      if (add_override(r, w)) return -1;
    return 0;
  }
  return -2;
}

/* One [runs] line: the product of its '|'-separated lists of levels. */
static int expand(fig_ctx *c, int g, const char *const *extra, int nextra)
{
  figure *F = c->F;
  char lists[8][FIG_MAXLEVEL][48], buf[FIG_STR], *save = NULL;
  int nl = 0, len[8] = {0}, idx[8] = {0};
  snprintf(buf, sizeof buf, "%s", c->spec[g]);
  for (char *part = strtok_r(buf, "|", &save); part; part = strtok_r(NULL, "|", &save)) {
    if (nl == 8) BAD("%s:%d: more than 8 lists of levels", F->path, c->line[g]);
    char *s2 = NULL;
    for (char *w = strtok_r(part, " \t", &s2); w; w = strtok_r(NULL, " \t", &s2))
      if (len[nl] < FIG_MAXLEVEL) snprintf(lists[nl][len[nl]++], 48, "%s", w);
    if (len[nl] == 0) BAD("%s:%d: an empty list of levels", F->path, c->line[g]);
    nl++;
  }
  if (nl == 0) BAD("%s:%d: run group '%s' names no levels", F->path, c->line[g], c->group[g]);
  for (;;) {
    if (F->nrun == FIG_MAXRUN) BAD("%s: more than %d runs", F->path, FIG_MAXRUN);
    fig_run *r = &F->run[F->nrun];
    memset(r, 0, sizeof *r);
    snprintf(r->group, sizeof r->group, "%s", c->group[g]);
    snprintf(r->scene, sizeof r->scene, "%s", F->scene);
    for (int k = 0; k < nl; k++) {
      char lv[48];
      int unnamed = lists[k][idx[k]][0] == '('; /* (LEVEL): its overrides, not its name */
      snprintf(lv, sizeof lv, "%.*s", (int)strlen(lists[k][idx[k]]) - 2 * unnamed, lists[k][idx[k]] + unnamed);
      int st = add_level(F, r, lv);
      if (st == -2) BAD("%s:%d: level '%s' is not defined in [levels]", F->path, c->line[g], lv);
      if (st) BAD("%s:%d: too many overrides in run of level '%s'", F->path, c->line[g], lv);
      size_t used = strlen(r->name);
      if (!unnamed && snprintf(r->name + used, sizeof r->name - used, "%s%s", used ? "_" : "", lv) >=
                          (int)(sizeof r->name - used))
        BAD("%s:%d: run name too long", F->path, c->line[g]);
    }
    for (int i = 0; i < nextra; i++)
      if (add_override(r, extra[i])) BAD("%s: too many overrides", F->path);
    for (int i = 0; i < F->nrun; i++)
      if (!strcmp(F->run[i].name, r->name)) BAD("%s:%d: run %s comes twice", F->path, c->line[g], r->name);
    if (snprintf(r->out, sizeof r->out, "%s%s%s/%s", F->dir, F->runs[0] ? "/" : "", F->runs, r->name) >=
        (int)sizeof r->out)
      BAD("%s: output path too long", F->path);
    F->nrun++;
    int k = nl - 1; /* the next combination, the last list fastest */
    while (k >= 0 && ++idx[k] == len[k]) idx[k--] = 0;
    if (k < 0) return 1;
  }
}

int fig_read(const char *path, const char *dir, const char *scene, const char *const *extra, int nextra,
             figure *F, char *err, size_t n)
{
  static fig_ctx c;
  memset(F, 0, sizeof *F);
  memset(&c, 0, sizeof c);
  c.F = F, c.err = err, c.n = n;
  snprintf(F->path, sizeof F->path, "%s", path);
  F->run = calloc(FIG_MAXRUN, sizeof *F->run);
  if (!F->run) return snprintf(err, n, "out of memory"), -1;
  c.file = fopen(path, "r");
  if (!c.file) return snprintf(err, n, "%s: cannot read the figure description", path), fig_free(F), -1;
  int st = ini_parse_stream(read_line, &c, on_entry, &c);
  fclose(c.file);
  if (st > 0 && !c.bad) return snprintf(err, n, "%s:%d: syntax error", path, st), fig_free(F), -1;
  if (c.bad) return fig_free(F), -1;
  if (dir) snprintf(F->dir, sizeof F->dir, "%s", dir);
  if (scene) snprintf(F->scene, sizeof F->scene, "%s", scene);
  if (!F->scene[0] || !F->dir[0] || !F->title[0])
    return snprintf(err, n, "%s: [figure] needs title, scene and dir", path), fig_free(F), -1;
  for (int g = 0; g < c.ngroup; g++)
    if (!expand(&c, g, extra, nextra)) return fig_free(F), -1;
  if (F->nrun == 0) return snprintf(err, n, "%s: [runs] defines no run", path), fig_free(F), -1;
  return 0;
}

void fig_free(figure *F)
{
  free(F->run);
  F->run = NULL;
}
