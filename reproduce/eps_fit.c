/* eps_fit: Fig. 7's interface-width ladder from its summary (reproduce/figures/fig7.ini).
 *
 *   eps_fit SUMMARY OUT
 *
 * SUMMARY has one row per run, named CHANNEL_..., with the columns eps, h_int, u_cell_mean (the
 * mean speed over the description's window) and film_end (the smallest wall gap of the phi = 1/2
 * contour at t_end; figure.c).  Rows with h_int = eps are grouped by channel (the name up to the
 * first '_') and sorted by eps, widest first.  Per channel OUT gives
 *   - the film's power law film = a eps^b, least squares of ln film on ln eps over the rungs;
 *   - the speed's change between neighbouring rungs, the sign saying whether the cell is faster
 *     (|u| larger) at the smaller eps, as the paper says it should be;
 *   - through the three narrowest rungs, the speed's observed order p in u(eps) = u0 + C eps^p and
 *     its eps -> 0 value u0 (nan where the two differences differ in sign: no convergence seen).
 * Gnuplot-ready, two blocks: the rungs, then the fits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "richardson.h"
#include "summary_read.h"

enum { MAXROW = 256 };
typedef struct { char name[64], channel[64]; double eps, h, u, film; } row;

static int read_summary(const char *path, row *R, int *nr)
{
  static sum_row S[MAXROW];
  const char *cols[] = {"eps", "h_int", "u_cell_mean", "film_end"};
  if (summary_read(path, "eps_fit", cols, 4, 4, S, MAXROW, nr)) return 1;
  for (int i = 0; i < *nr; i++) {
    row *r = &R[i];
    snprintf(r->name, sizeof r->name, "%.63s", S[i].name);
    snprintf(r->channel, sizeof r->channel, "%.63s", S[i].channel);
    r->eps = S[i].v[0], r->h = S[i].v[1], r->u = S[i].v[2], r->film = S[i].v[3];
  }
  return 0;
}

static int by_channel(const void *a, const void *b)
{
  const row *x = a, *y = b;
  int c = strcmp(x->channel, y->channel);
  if (c) return c;
  return (x->eps < y->eps) - (x->eps > y->eps);
}

int main(int argc, char **argv)
{
  static row R[MAXROW], L[MAXROW];
  int nr = 0, nl = 0;
  if (argc != 3) return fprintf(stderr, "usage: eps_fit SUMMARY OUT\n"), 2;
  if (read_summary(argv[1], R, &nr)) return 1;
  for (int i = 0; i < nr; i++)
    if (R[i].h == R[i].eps) L[nl++] = R[i];
  qsort(L, (size_t)nl, sizeof *L, by_channel);
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", argv[2]);
  FILE *f = fopen(tmp, "w");
  if (!f) return fprintf(stderr, "eps_fit: cannot write %s\n", tmp), 1;
  fprintf(f, "# interface-width ladder (reproduce/eps_fit.c from %s), h_int = eps; u: u_cell_mean, film: film_end\n"
             "# du_to_next: u at the next smaller eps minus u here; faster_at_smaller: 1 if |u| grows as eps falls\n"
             "# channel run eps u film du_to_next faster_at_smaller\n", argv[1]);
  for (int i = 0; i < nl; i++) {
    int next = i + 1 < nl && !strcmp(L[i + 1].channel, L[i].channel);
    double du = next ? L[i + 1].u - L[i].u : NAN;
    fprintf(f, "%s %s %g %.6e %.6e %.6e %s\n", L[i].channel, L[i].name, L[i].eps, L[i].u, L[i].film, du,
            next ? (fabs(L[i + 1].u) > fabs(L[i].u) ? "1" : "0") : "-");
  }
  fprintf(f, "\n\n# per channel: film = a eps^b (least squares in log-log over n rungs); speed through the three\n"
             "# narrowest rungs: u(eps) = u0 + C eps^p (nan: the differences differ in sign)\n"
             "# channel n eps_min eps_max film_a film_b eps_1 eps_2 eps_3 p u0\n");
  for (int i = 0; i < nl;) {
    int j = i;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int nf = 0;
    while (j < nl && !strcmp(L[j].channel, L[i].channel)) {
      if (L[j].film > 0) {
        double x = log(L[j].eps), y = log(L[j].film);
        sx += x, sy += y, sxx += x * x, sxy += x * y, nf++;
      }
      j++;
    }
    double b = nf >= 2 ? (nf * sxy - sx * sy) / (nf * sxx - sx * sx) : NAN, a = nf >= 2 ? exp((sy - b * sx) / nf) : NAN;
    double p = NAN, u0 = NAN, e[3] = {NAN, NAN, NAN}, u[3];
    if (j - i >= 3) {
      for (int k = 0; k < 3; k++) e[k] = L[j - 3 + k].eps, u[k] = L[j - 3 + k].u;
      u0 = richardson3(e, u, &p);
    }
    fprintf(f, "%s %d %g %g %.5e %.4f %g %g %g %.3f %.6e\n", L[i].channel, j - i, L[j - 1].eps, L[i].eps, a, b, e[0], e[1],
            e[2], p, u0);
    i = j;
  }
  if (fclose(f) != 0 || rename(tmp, argv[2]) != 0) return fprintf(stderr, "eps_fit: cannot write %s\n", argv[2]), 1;
  return 0;
}
