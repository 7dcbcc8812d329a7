/* pe_threshold: the critical Peclet number from a Fig. 8 summary (reproduce/figures/fig8.ini).
 *
 *   pe_threshold SUMMARY OUT [--suspects FILE NAME[=REF] ...]
 *
 * SUMMARY has one row per run, named CHANNEL_..., with the columns Pe, eps, h_int and lambda
 * (the growth rate of c_R - c_L over the fit window; figure.c).  Runs are grouped by channel
 * (the name up to the first '_'), eps and h_int, sorted by Pe (a group of one Pe is left out:
 * it cannot bracket); in each group the first sign change of lambda from negative to positive
 * brackets the threshold Pe_c, interpolated linearly in lambda between the two bracketing Pe (nan
 * when lambda does not change sign).  Where lambda
 * is nan (c_R - c_L changes sign inside the fit window: the 1-mode has decayed through zero),
 * the rate over the window's first half (lambda_first) stands in, and the row says so.  Where a
 * channel has Pe_c at three eps on h_int = eps, eps_1 > eps_2 > eps_3, the block "extrapolation"
 * fits Pe_c(eps) = Pe_c(0) + C eps^p through the three (p from the ratio of the two differences,
 * by bisection on p in (0.1, 8); nan when the differences do not have one sign) and gives Pe_c(0);
 * the same for three eps on h_int = eps/2, in a row named CHANNEL:h=eps/2.
 * Writes OUT (gnuplot-ready, two blocks).
 *
 * --suspects: the one-at-a-time table of issue 32.  Each NAME is a channel run with one choice
 * changed (a single Pe per rung), REF the channel it changes (default plain).  Per suspect row:
 * the reference's lambda at the same rung and Pe (linear in Pe between its two nearest rows;
 * nan outside its range), the difference, and the threshold it implies: the reference's Pe_c
 * shifted by -dlambda / (dlambda/dPe), with the slope of the reference's bracket (nan where the
 * reference has none at that rung). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "richardson.h"
#include "summary_read.h"

enum { MAXROW = 1024 };
typedef struct { char channel[64]; double Pe, eps, h, lambda; int first; } row;

static int read_summary(const char *path, row *R, int *nr)
{
  static sum_row S[MAXROW];
  const char *cols[] = {"Pe", "eps", "h_int", "lambda", "lambda_first"};
  if (summary_read(path, "pe_threshold", cols, 5, 4, S, MAXROW, nr)) return 1;
  for (int i = 0; i < *nr; i++) {
    row *r = &R[i];
    snprintf(r->channel, sizeof r->channel, "%.63s", S[i].channel);
    r->Pe = S[i].v[0], r->eps = S[i].v[1], r->h = S[i].v[2], r->lambda = S[i].v[3];
    /* lambda nan: c_R - c_L changed sign in the window; the first half's rate stands in */
    r->first = isnan(r->lambda) && !isnan(S[i].v[4]);
    if (r->first) r->lambda = S[i].v[4];
  }
  return 0;
}

static int by_group(const void *a, const void *b)
{
  const row *x = a, *y = b;
  int c = strcmp(x->channel, y->channel);
  if (c) return c;
  if (x->eps != y->eps) return x->eps > y->eps ? -1 : 1;
  if (x->h != y->h) return x->h > y->h ? -1 : 1;
  return (x->Pe > y->Pe) - (x->Pe < y->Pe);
}

typedef struct { char channel[64]; double eps, h, lo, llo, hi, lhi, pc; } bracket;

/* lambda of channel ch at (eps, h) and Pe: the row itself, or linear between the nearest rows
 * below and above (R sorted by by_group) */
static double lambda_at(const row *R, int nr, const char *ch, double eps, double h, double Pe)
{
  const row *below = NULL, *above = NULL;
  for (int i = 0; i < nr; i++) {
    if (strcmp(R[i].channel, ch) || R[i].eps != eps || R[i].h != h) continue;
    if (R[i].Pe == Pe) return R[i].lambda;
    if (R[i].Pe < Pe) below = &R[i];
    if (R[i].Pe > Pe && !above) above = &R[i];
  }
  if (!below || !above) return NAN;
  return below->lambda + (above->lambda - below->lambda) * (Pe - below->Pe) / (above->Pe - below->Pe);
}

static int write_suspects(const char *src, const char *path, const row *R, int nr, const bracket *B, int nb,
                          char **names, int nn)
{
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return fprintf(stderr, "pe_threshold: cannot write %s\n", tmp), 1;
  fprintf(f, "# one choice changed at a time (reproduce/pe_threshold.c from %s): lambda of the suspect and of\n"
             "# its reference channel at the same rung and Pe; Pe_c_implied = Pe_c_ref - dlambda / slope_ref, with\n"
             "# slope_ref = dlambda/dPe across the reference's bracket (threshold.dat); shift = Pe_c_implied - Pe_c_ref\n", src);
  fprintf(f, "# suspect ref eps h_int Pe lambda lambda_ref dlambda slope_ref Pe_c_ref Pe_c_implied shift lambda_from\n");
  for (int a = 0; a < nn; a++) {
    char name[64], ref[64] = "plain";
    const char *eq = strchr(names[a], '=');
    snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - names[a]) : (int)strlen(names[a]), names[a]);
    if (eq) snprintf(ref, sizeof ref, "%s", eq + 1);
    int found = 0;
    for (int i = 0; i < nr; i++) {
      if (strcmp(R[i].channel, name)) continue;
      found = 1;
      double lr = lambda_at(R, nr, ref, R[i].eps, R[i].h, R[i].Pe), slope = NAN, pcr = NAN;
      for (int b = 0; b < nb; b++)
        if (!strcmp(B[b].channel, ref) && B[b].eps == R[i].eps && B[b].h == R[i].h)
          slope = (B[b].lhi - B[b].llo) / (B[b].hi - B[b].lo), pcr = B[b].pc;
      double d = R[i].lambda - lr, pci = pcr - d / slope;
      fprintf(f, "%s %s %g %g %g %.5e %.5e %.5e %.5e %.4f %.4f %.4f %s\n", name, ref, R[i].eps, R[i].h, R[i].Pe,
              R[i].lambda, lr, d, slope, pcr, pci, pci - pcr, R[i].first ? "lambda_first" : "lambda");
    }
    if (!found) fprintf(f, "# %s: not run yet\n", name);
  }
  if (fclose(f) != 0 || rename(tmp, path) != 0) return fprintf(stderr, "pe_threshold: cannot write %s\n", path), 1;
  return 0;
}

int main(int argc, char **argv)
{
  static row R[MAXROW];
  static bracket B[MAXROW];
  int nr = 0, nb = 0;
  if (argc < 3 || (argc > 3 && (strcmp(argv[3], "--suspects") || argc < 5)))
    return fprintf(stderr, "usage: pe_threshold SUMMARY OUT [--suspects FILE NAME[=REF] ...]\n"), 2;
  if (read_summary(argv[1], R, &nr)) return 1;
  qsort(R, (size_t)nr, sizeof *R, by_group);
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", argv[2]);
  FILE *f = fopen(tmp, "w");
  if (!f) return fprintf(stderr, "pe_threshold: cannot write %s\n", tmp), 1;
  fprintf(f, "# critical Peclet number per channel and rung (reproduce/pe_threshold.c from %s): the first sign\n"
             "# change of lambda (growth rate of c_R - c_L) from - to + between Pe_lo and Pe_hi, Pe_c by linear\n"
             "# interpolation in lambda; nan: no sign change among the Pe run; groups with a single Pe are left out\n", argv[1]);
  fprintf(f, "# lambda_lo_from, lambda_hi_from: the column used (lambda, or lambda_first where lambda is nan)\n");
  fprintf(f, "# channel eps h_int n_Pe Pe_min Pe_max Pe_lo lambda_lo Pe_hi lambda_hi Pe_c lambda_lo_from lambda_hi_from\n");
  /* the ladders: per channel and mesh ratio (h_int = eps, h_int = eps/2) */
  char ch[64][80];
  double ce[64][8], cp[64][8];
  int nch = 0, nce[64] = {0};
  for (int i = 0; i < nr;) {
    int j = i;
    while (j < nr && !strcmp(R[j].channel, R[i].channel) && R[j].eps == R[i].eps && R[j].h == R[i].h)
      j++;
    if (j - i < 2) { /* one Pe: no bracket possible (a suspect's run, or a channel just begun) */
      i = j;
      continue;
    }
    double lo = NAN, llo = NAN, hi = NAN, lhi = NAN, pc = NAN;
    const char *flo = "-", *fhi = "-";
    for (int k = i; k + 1 < j; k++)
      if (R[k].lambda < 0 && R[k + 1].lambda >= 0) {
        lo = R[k].Pe, llo = R[k].lambda, hi = R[k + 1].Pe, lhi = R[k + 1].lambda;
        pc = lo + (hi - lo) * (-llo) / (lhi - llo);
        flo = R[k].first ? "lambda_first" : "lambda", fhi = R[k + 1].first ? "lambda_first" : "lambda";
        break;
      }
    if (!isnan(pc) && nb < MAXROW) {
      B[nb] = (bracket){"", R[i].eps, R[i].h, lo, llo, hi, lhi, pc};
      snprintf(B[nb++].channel, sizeof B[0].channel, "%s", R[i].channel);
    }
    fprintf(f, "%s %g %g %d %g %g %g %.5e %g %.5e %.4f %s %s\n", R[i].channel, R[i].eps, R[i].h, j - i, R[i].Pe,
            R[j - 1].Pe, lo, llo, hi, lhi, pc, flo, fhi);
    int full = R[i].h == R[i].eps, half = fabs(R[i].h - 0.5 * R[i].eps) < 1e-9 * R[i].eps;
    if (full || half) {
      char key[80];
      snprintf(key, sizeof key, "%s%s", R[i].channel, half ? ":h=eps/2" : "");
      int c = 0;
      while (c < nch && strcmp(ch[c], key)) c++;
      if (c == nch && nch < 64) snprintf(ch[nch++], sizeof ch[0], "%s", key);
      if (c < 64 && nce[c] < 8) ce[c][nce[c]] = R[i].eps, cp[c][nce[c]++] = pc;
    }
    i = j;
  }
  fprintf(f, "\n\n# extrapolation: Pe_c(eps) = Pe_c0 + C eps^p through the first three eps on h_int = eps (widest first);\n"
             "# CHANNEL:h=eps/2: the same on h_int = eps/2\n");
  fprintf(f, "# channel eps_1 eps_2 eps_3 Pe_c_1 Pe_c_2 Pe_c_3 p Pe_c0\n");
  for (int c = 0; c < nch; c++) {
    if (nce[c] < 3) continue;
    double p, e[3] = {ce[c][0], ce[c][1], ce[c][2]}, P[3] = {cp[c][0], cp[c][1], cp[c][2]};
    double P0 = richardson3(e, P, &p);
    fprintf(f, "%s %g %g %g %.4f %.4f %.4f %.3f %.4f\n", ch[c], e[0], e[1], e[2], P[0], P[1], P[2], p, P0);
  }
  if (fclose(f) != 0 || rename(tmp, argv[2]) != 0) return fprintf(stderr, "pe_threshold: cannot write %s\n", argv[2]), 1;
  if (argc > 3) return write_suspects(argv[1], argv[4], R, nr, B, nb, argv + 5, argc - 5);
  return 0;
}
