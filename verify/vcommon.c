#include "vcommon.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mesh.h"
#include "pf_util.h"

static int n_pass, n_fail;

int vc_mkdir_p(const char *dir)
{
  char buf[1024];
  size_t n = strlen(dir);
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, dir, n + 1);
  for (size_t i = 1; i <= n; i++)
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      buf[i] = c;
    }
  return 0;
}

int vc_table_open(vc_table *t, const char *dir, const char *name)
{
  if (vc_mkdir_p(dir) != 0) return -1;
  snprintf(t->path, sizeof t->path, "%s/%s", dir, name);
  snprintf(t->tmp, sizeof t->tmp, "%s.tmp", t->path);
  t->f = fopen(t->tmp, "w");
  return t->f ? 0 : -1;
}

int vc_table_close(vc_table *t)
{
  if (!t->f) return -1;
  int bad = fflush(t->f) != 0;
  bad |= fclose(t->f) != 0;
  t->f = NULL;
  if (bad) return -1;
  return rename(t->tmp, t->path);
}

double vc_rate(double e0, double e1, double h0, double h1) { return log(e0 / e1) / log(h0 / h1); }

void vc_expect(int ok, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  if (ok) {
    n_pass++;
  } else {
    n_fail++;
    fprintf(stderr, "FAIL: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
  }
  va_end(ap);
}

int vc_finish(const char *name)
{
  printf("%s: %d passed, %d failed\n", name, n_pass, n_fail);
  return n_fail ? 1 : 0;
}

void vc_die_on(int st, const char *what)
{
  if (st == PF_OK) return;
  fprintf(stderr, "%s: %s: %s\n", what, pf_status_name(st), pf_error_message());
  exit(2);
}

void vc_parse(int argc, char **argv, vc_opts *o, const char *const *switches, const char *usage)
{
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      o->out = argv[++i];
    } else if (strcmp(argv[i], "--levels") == 0 && i + 1 < argc) {
      char *end;
      long v = strtol(argv[++i], &end, 10);
      if (*end || v < 2 || v > 12) {
        fprintf(stderr, "%s: --levels %s: expected an integer in [2, 12]\n", argv[0], argv[i]);
        exit(2);
      }
      o->levels = (int)v;
    } else {
      int k = 0, found = 0;
      for (; switches && switches[k]; k++)
        if (strcmp(argv[i], switches[k]) == 0) { o->flags |= 1 << k; found = 1; }
      if (!found) {
        fprintf(stderr, "%s: unknown option '%s'\nusage: %s %s\n", argv[0], argv[i], argv[0], usage);
        exit(2);
      }
    }
  }
}

void vc_perturb_structured(mesh *m, int nr, double h, double zkeep)
{
  for (int v = 0; v < m->nv; v++) {
    int i = v / (nr + 1), j = v % (nr + 1);
    double *x = m->x + 2 * v;
    int on_end = fabs(x[0] - m->geo.z0) < 1e-12 || fabs(x[0] - m->geo.z1) < 1e-12;
    int on_line = zkeep > 0 && fabs(fabs(x[0]) - zkeep) < 1e-12;
    if (!on_end && !on_line) x[0] += 0.15 * h * ((i + j) % 2 ? 1 : -1);
    if (j != 0 && j != nr) x[1] += 0.1 * h * (i % 2 ? 1 : -1);
  }
}
