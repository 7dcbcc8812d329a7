/* A figure's summary.dat (reproduce/figure.c) read by column name, shared by pe_threshold.c,
 * eps_fit.c and fig6_pairs.c (header-only: those tools link nothing else). */
#ifndef PF_SUMMARY_READ_H
#define PF_SUMMARY_READ_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { SUM_MAXCOL = 8, SUM_MAXF = 64 };
typedef struct { char name[64], channel[64]; double v[SUM_MAXCOL]; char s[SUM_MAXCOL][32]; } sum_row;

/* Rows of path: name (first field), channel (the name up to the first '_') and the columns cols
 * (from the header "# case NAME ... (notes)"), as numbers (v) and as the words they are (s: for
 * columns such as a direction); the first nreq must be in the header, the others are NAN (and "")
 * where absent.  At most max rows.  Returns 0, or 1 with a message on stderr. */
static inline int summary_read(const char *path, const char *prog, const char *const *cols, int ncol, int nreq,
                               sum_row *R, int max, int *nr)
{
  FILE *f = fopen(path, "r");
  char line[8192];
  int idx[SUM_MAXCOL], have = 0, nn = 0;
  if (!f) return fprintf(stderr, "%s: cannot read %s\n", prog, path), 1;
  *nr = 0;
  while (fgets(line, sizeof line, f)) {
    char *save = NULL, *w[SUM_MAXF];
    int n = 0;
    for (char *p = strtok_r(line, " \t\n", &save); p && n < SUM_MAXF; p = strtok_r(NULL, " \t\n", &save)) w[n++] = p;
    if (n == 0) continue;
    if (!strcmp(w[0], "#") && n > 1 && !strcmp(w[1], "case")) {
      for (int c = 0; c < ncol; c++) idx[c] = -1;
      for (nn = 1; nn < n && w[nn][0] != '('; nn++)
        for (int c = 0; c < ncol; c++)
          if (!strcmp(w[nn], cols[c])) idx[c] = nn - 1;
      nn--; /* the row's fields: the name and the columns */
      have = 1;
      for (int c = 0; c < nreq; c++) have &= idx[c] >= 0;
      continue;
    }
    if (w[0][0] == '#') continue;
    if (!have || n < nn) {
      fclose(f);
      fprintf(stderr, "%s: %s: needs a header \"# case ...\" with", prog, path);
      for (int c = 0; c < nreq; c++) fprintf(stderr, " %s", cols[c]);
      return fprintf(stderr, "\n"), 1;
    }
    if (*nr == max) break;
    sum_row *r = &R[(*nr)++];
    snprintf(r->name, sizeof r->name, "%s", w[0]);
    snprintf(r->channel, sizeof r->channel, "%.*s", (int)strcspn(w[0], "_"), w[0]);
    for (int c = 0; c < ncol; c++) {
      r->v[c] = idx[c] >= 0 ? strtod(w[idx[c]], NULL) : NAN;
      snprintf(r->s[c], sizeof r->s[c], "%.31s", idx[c] >= 0 ? w[idx[c]] : "");
    }
  }
  fclose(f);
  return 0;
}

#endif
