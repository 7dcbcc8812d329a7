/* fig6_pairs: each Fig. 6 pair against a lone cell at the same Pe and rung (issue 35).
 *
 *   fig6_pairs SUMMARY OUT
 *
 * SUMMARY is Fig. 6's summary.dat (figure summary, reproduce/figures/fig6.ini): one row per run,
 * named KIND_peP_sS_RUNG, where KIND is pair (two cells from noise), single (a lone cell from
 * noise) or single_polar (a lone cell from the polarised start), P the Peclet number with 'p' for
 * the decimal point (pe18p6 = 18.6), S the seed and RUNG the rest of the name (m011, r02, ...).
 * Columns used: u_cell_end, pair_direction, t_pair, u_pair_end, t_last.  Other names are skipped.
 *
 * OUT, two gnuplot blocks:
 *   0: per pair run: Pe, rung, seed, pair_direction, t_pair, u_pair_end, t_last, then the lone
 *      cells of the same Pe and rung (seed 1): u_cell at the end of the one from noise and of the
 *      one from the polarised start with their end times, and ratio = |u_pair_end| / |u_polar|
 *      (nan where that run is not in the summary);
 *   1: per Pe and rung: the pairs, how many end with both cells moving the same way
 *      (pair_direction same_left or same_right), the mean of |u_pair_end| over the pairs that have
 *      one (and how many), the polarised lone cell's |u_cell| and the ratio of the two.
 * The lone cell of a pair is the run of seed 1 (else the lowest seed).  Its end time is in the
 * table: a lone cell that the channel's end stops early (t_polar) is compared at its own end.
 * The lone cell from noise does not break symmetry within the run below our threshold
 * (notes/2026-12-25-fig6-pair-vs-single.md), so the polarised one carries "a single cell's speed". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "summary_read.h"

enum { MAXROW = 512 };
enum { KIND_PAIR, KIND_SINGLE, KIND_POLAR, KIND_OTHER };
typedef struct { int kind, seed; double Pe; char rung[64]; const sum_row *s; } run;

/* KIND_peP_sS_RUNG -> kind, Pe, seed, rung; 1 when the name is not of that form */
static int parse_name(const char *name, run *r)
{
  char buf[64], *tok[16], *save = NULL;
  int n = 0, ip = -1;
  snprintf(buf, sizeof buf, "%.63s", name);
  for (char *p = strtok_r(buf, "_", &save); p && n < 16; p = strtok_r(NULL, "_", &save)) tok[n++] = p;
  for (int i = 1; i < n && ip < 0; i++)
    if (tok[i][0] == 'p' && tok[i][1] == 'e' && tok[i][2] >= '0' && tok[i][2] <= '9') ip = i;
  if (ip < 0 || ip + 2 >= n || tok[ip + 1][0] != 's' || tok[ip + 1][1] < '0' || tok[ip + 1][1] > '9') return 1;
  if (ip == 1 && !strcmp(tok[0], "pair")) r->kind = KIND_PAIR;
  else if (ip == 1 && !strcmp(tok[0], "single")) r->kind = KIND_SINGLE;
  else if (ip == 2 && !strcmp(tok[0], "single") && !strcmp(tok[1], "polar")) r->kind = KIND_POLAR;
  else r->kind = KIND_OTHER;
  char pe[32], *end;
  snprintf(pe, sizeof pe, "%s", tok[ip] + 2);
  for (char *c = pe; *c; c++)
    if (*c == 'p') *c = '.';
  r->Pe = strtod(pe, &end);
  if (*end) return 1;
  r->seed = (int)strtol(tok[ip + 1] + 1, &end, 10);
  if (*end || r->seed < 0) return 1;
  r->rung[0] = 0;
  for (int i = ip + 2; i < n; i++) {
    size_t l = strlen(r->rung);
    snprintf(r->rung + l, sizeof r->rung - l, "%s%s", l ? "_" : "", tok[i]);
  }
  return 0;
}

/* r is of this kind, at the Pe and rung of g */
static int same_group(const run *r, int kind, const run *g)
{
  return r->kind == kind && fabs(r->Pe - g->Pe) < 1e-9 && !strcmp(r->rung, g->rung);
}

/* the lone cell of this kind at the Pe and rung of pair g: seed 1, else the lowest seed; NULL if none */
static const run *lone(const run *R, int nr, int kind, const run *g)
{
  const run *best = NULL;
  for (int i = 0; i < nr; i++)
    if (same_group(&R[i], kind, g)) {
      if (R[i].seed == 1) return &R[i];
      if (!best || R[i].seed < best->seed) best = &R[i];
    }
  return best;
}

/* |a| / |b|, nan unless both are finite and b is not 0 */
static double ratio_abs(double a, double b) { return isfinite(a) && isfinite(b) && b != 0 ? fabs(a) / fabs(b) : NAN; }

int main(int argc, char **argv)
{
  static sum_row S[MAXROW];
  static run R[MAXROW];
  const char *cols[] = {"u_cell_end", "pair_direction", "t_pair", "u_pair_end", "t_last"};
  int ns = 0, nr = 0;
  if (argc != 3) return fprintf(stderr, "usage: fig6_pairs SUMMARY OUT\n"), 2;
  if (summary_read(argv[1], "fig6_pairs", cols, 5, 5, S, MAXROW, &ns)) return 1;
  for (int i = 0; i < ns; i++) {
    run r = {.s = &S[i]};
    if (parse_name(S[i].name, &r) == 0 && r.kind != KIND_OTHER) R[nr++] = r;
  }
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", argv[2]);
  FILE *f = fopen(tmp, "w");
  if (!f) return fprintf(stderr, "fig6_pairs: cannot write %s\n", tmp), 1;
  fprintf(f, "# Fig. 6: each pair against a lone cell at the same Pe and rung (fig6_pairs, from %s)\n", argv[1]);
  fprintf(f, "# u_noise, t_noise: u_cell and the end time of the lone cell from noise (single_*); u_polar, t_polar:\n"
             "# of the lone cell from the polarised start (single_polar_*); ratio = |u_pair_end| / |u_polar|;\n"
             "# pair_direction, t_pair, u_pair_end: summary.dat's (the cells' mean u_cell at the last row with both)\n");
  fprintf(f, "# Pe rung seed pair_direction t_pair u_pair_end t_last u_noise t_noise u_polar t_polar ratio\n");
  for (int i = 0; i < nr; i++) {
    if (R[i].kind != KIND_PAIR) continue;
    const run *a = lone(R, nr, KIND_SINGLE, &R[i]), *b = lone(R, nr, KIND_POLAR, &R[i]);
    const sum_row *s = R[i].s;
    double ratio = b ? ratio_abs(s->v[3], b->s->v[0]) : NAN;
    fprintf(f, "%g %s %d %s %g %.6e %g %.6e %g %.6e %g %.4g\n", R[i].Pe, R[i].rung, R[i].seed, s->s[1], s->v[2],
            s->v[3], s->v[4], a ? a->s->v[0] : NAN, a ? a->s->v[4] : NAN, b ? b->s->v[0] : NAN,
            b ? b->s->v[4] : NAN, ratio);
  }
  fprintf(f, "\n\n# per Pe and rung: pairs, same_way (both cells the same way at the end), with_u (pairs with a\n"
             "# finite u_pair_end), mean_abs_u_pair (their mean |u_pair_end|), abs_u_polar (the polarised lone\n"
             "# cell), ratio = mean_abs_u_pair / abs_u_polar\n");
  fprintf(f, "# Pe rung pairs same_way with_u mean_abs_u_pair abs_u_polar ratio\n");
  for (int i = 0; i < nr; i++) {
    if (R[i].kind != KIND_PAIR) continue;
    int first = 1;
    for (int j = 0; j < i && first; j++)
      if (same_group(&R[j], KIND_PAIR, &R[i])) first = 0;
    if (!first) continue;
    int np = 0, same = 0, nu = 0;
    double su = 0;
    for (int j = i; j < nr; j++)
      if (same_group(&R[j], KIND_PAIR, &R[i])) {
        np++;
        same += !strncmp(R[j].s->s[1], "same_", 5);
        if (isfinite(R[j].s->v[3])) su += fabs(R[j].s->v[3]), nu++;
      }
    const run *b = lone(R, nr, KIND_POLAR, &R[i]);
    double mu = nu ? su / nu : NAN, up = b ? fabs(b->s->v[0]) : NAN;
    fprintf(f, "%g %s %d %d %d %.6e %.6e %.4g\n", R[i].Pe, R[i].rung, np, same, nu, mu, up, ratio_abs(mu, up));
  }
  int bad = ferror(f);
  if (fclose(f) || bad || rename(tmp, argv[2])) {
    remove(tmp);
    return fprintf(stderr, "fig6_pairs: cannot write %s\n", argv[2]), 1;
  }
  return 0;
}
