#include "timing.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

#define PATHLEN 1200

static const char *HEADER =
    "# where the time goes (s, sums over the steps of each process segment of the run)\n"
    "# step_from step_to steps mean_ndof ch stokes_assemble stokes_factor stokes_solve extension concentration "
    "adapt output total factorisations krylov_its\n";

void timing_add(timing_table *T, long step, const sim_timing *tm, int ndof, double output, double total)
{
  T->to = step;
  T->ndof_sum += ndof;
  T->ch += tm->ch;
  T->assemble += tm->stokes_assemble;
  T->factor += tm->stokes_factor;
  T->solve += tm->stokes_solve;
  T->extension += tm->extension;
  T->concentration += tm->concentration;
  T->adapt += tm->adapt;
  T->output += output;
  T->total += total;
  T->factorisations += tm->factorisations;
  T->krylov_its += tm->krylov_its;
}

/* Append line (n characters) to the kept rows, growing the buffer geometrically. */
static int keep_line(timing_table *T, size_t *len, size_t *cap, const char *line, size_t n)
{
  int st = PF_OK;
  if (*len + n + 1 > *cap) {
    size_t c = 2 * (*len + n + 1);
    char *k = pf_realloc(T->kept, c);
    PF_CHECK(k != NULL, PF_ERR_MEM, "out of memory keeping %zu bytes of timing rows", c);
    T->kept = k;
    *cap = c;
  }
  memcpy(T->kept + *len, line, n + 1);
  *len += n;
done:
  return st;
}

int timing_open(timing_table *T, const char *path, long step, int fresh)
{
  int st = PF_OK;
  char line[1024];
  size_t len = 0, cap = 1;
  FILE *in = NULL;
  memset(T, 0, sizeof *T);
  T->from = T->to = step;
  PF_ALLOC(T->kept, cap);
  T->kept[0] = '\0';
  if (fresh || !(in = fopen(path, "r"))) goto done;
  while (fgets(line, sizeof line, in)) {
    long from, to;
    if (line[0] == '#' || sscanf(line, "%ld %ld", &from, &to) != 2 || to > step || !strchr(line, '\n')) continue;
    PF_TRY(keep_line(T, &len, &cap, line, strlen(line)));
  }
done:
  if (in) fclose(in);
  if (st != PF_OK) timing_close(T);
  return st;
}

int timing_write(const timing_table *T, const char *path)
{
  int st = PF_OK;
  char tmp[PATHLEN];
  FILE *f = NULL;
  long n = T->to - T->from;
  PF_CHECK((f = pf_atomic_open(path, tmp, sizeof tmp)) != NULL, PF_ERR_IO, "cannot write %s", tmp);
  fputs(HEADER, f);
  fputs(T->kept, f);
  if (n > 0)
    fprintf(f, "%ld %ld %ld %.0f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %ld %ld\n", T->from, T->to, n,
            T->ndof_sum / (double)n, T->ch, T->assemble, T->factor, T->solve, T->extension, T->concentration,
            T->adapt, T->output, T->total, T->factorisations, T->krylov_its);
  PF_TRY(pf_atomic_commit(f, tmp, path));
done:
  return st;
}

void timing_close(timing_table *T)
{
  free(T->kept);
  T->kept = NULL;
}
