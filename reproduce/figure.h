/* A figure as data (reproduce/figures/figN.ini, read by reproduce/figure.c): its scene, its runs
 * (each a name, a scene and overrides), the times of its snapshots and profiles, the columns of
 * its summary and its gnuplot file.
 *
 *   [figure]
 *   title = Fig. 2                      ; the summary's first comment line
 *   scene = data/scenes/fig2.ini        ; every run's scene unless a level sets scene=FILE
 *   dir = reports/fig2                  ; manifest.txt, summary.dat, the ensemble's tables, PNGs
 *   runs =                              ; the run directories are DIR/RUNS/NAME (empty: DIR/NAME)
 *   snapshots = 1.36 end                ; grid snapshots (snap_, arrows_ and surface_tT.dat)
 *   profiles = 0.5 1.36 3 6 10 end      ; surface profiles surface_tT.dat (those before t_end)
 *   summary = seed direction u_cell_end ...   ; the columns of DIR/summary.dat (figure.c: QUANTITIES)
 *   fit = 2 8                           ; the window of the growth-rate columns (lambda, lambda_*)
 *   times = 1.36,15                     ; ensemble --summary --times (runs.dat, directions.dat)
 *   gnuplot = reproduce/fig2.gp         ; drawn with -e "dir='DIR'"
 *
 *   [levels]                            ; named sets of overrides
 *   caseI = init.seed=1
 *   e04 = model.eps=0.04 numerics.h_int=0.04
 *   inflow = scene=data/scenes/fig4-inflow.ini boundary.u_in=0.1
 *
 *   [runs]                              ; GROUP = LEVELS | LEVELS | ...: the product of the lists,
 *   cases = caseI caseII                ; each run named by its levels joined with '_', its
 *   sweep = plain | e04 e03 | pe20 pe25 ; overrides theirs in that order; a level in brackets,
 *   short = plain | e02 | pe20 | (t10)  ; (t10), adds its overrides but not its name (an end time
 *                                       ; that is raised later keeps the run's directory)
 *
 * Keys, sections and level names are checked: an unknown one, an undefined level, a duplicate
 * run name or a bad time stops with FILE:LINE and what is wrong. */
#ifndef PF_FIGURE_H
#define PF_FIGURE_H

#include <stddef.h>

enum { FIG_MAXRUN = 512, FIG_MAXLEVEL = 128, FIG_MAXOVER = 30, FIG_MAXTIMES = 16, FIG_MAXCOL = 32, FIG_STR = 512 };

typedef struct {
  char name[64], group[64], scene[FIG_STR], out[FIG_STR];
  char over[FIG_MAXOVER][200];
  int nover;
} fig_run;

typedef struct {
  char path[FIG_STR], title[128], scene[FIG_STR], dir[FIG_STR], runs[FIG_STR], times[256], gnuplot[FIG_STR];
  double snap[FIG_MAXTIMES], prof[FIG_MAXTIMES], fit[2]; /* a time of -1: t_end */
  int nsnap, nprof;
  char col[FIG_MAXCOL][48];
  int ncol;
  char level[FIG_MAXLEVEL][48], level_over[FIG_MAXLEVEL][FIG_STR];
  int nlevel;
  fig_run *run;
  int nrun;
} figure;

/* Read a description; dir, scene and the extra overrides (key=value, appended to every run) may
 * replace the file's (NULL: keep).  On failure returns -1 with the message in err. */
int fig_read(const char *path, const char *dir, const char *scene, const char *const *extra, int nextra,
             figure *F, char *err, size_t n);
void fig_free(figure *F);

#endif
