/* Run manifests and the state of their output directories (reproduce/ensemble.c, the figure
 * drivers).  README "Ensembles", docs/decisions.md 16.
 *
 * A manifest is a text file, one run per line:
 *
 *   # comment
 *   engine PROGRAM [ARG ...]            optional, once, before the runs (default: pfcell)
 *   NAME SCENE OUT_DIR [section.key=value ...]
 *
 * fields separated by blanks (no quoting: paths and values hold no blanks), NAME of letters,
 * digits and ._- (unique), OUT_DIR unique.  The engine is a program with the command line of
 * `pfcell run`: ENGINE [ARG ...] run SCENE [key=value ...] --out DIR [--restart DIR/checkpoint.h5]
 * --quiet, the ARGs those of the engine line (at most ENS_MAXENGARG; the figure driver's
 * `engine figure --figure reproduce/figures/fig2.ini`).
 *
 * A run's identity is ens_scene_hash of its fully resolved scene: the section and key lines of
 * scene_write (the comments, which name the source file and document the keys, are not part of
 * it).  An output directory whose scene.ini resolves to another hash is never reused. */
#ifndef PF_ENSEMBLE_H
#define PF_ENSEMBLE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "scene.h"

enum { ENS_MAXOVER = 32, ENS_PATH = 512, ENS_MAXENGARG = 4 };

typedef struct {
  char name[64], scene[ENS_PATH], out[ENS_PATH];
  char over[ENS_MAXOVER][200];
  int nover, line;
  scene sc;      /* resolved: scene file and overrides */
  uint64_t hash; /* ens_scene_hash(&sc) */
  long n_end;    /* steps to t_end */
} ens_run;

typedef struct {
  char path[ENS_PATH], engine[ENS_PATH], engine_arg[ENS_MAXENGARG][ENS_PATH];
  int nengine_arg;
  ens_run *run;
  int n;
} ens_manifest;

/* Read and resolve a manifest (every scene loaded and validated).  On failure returns -1 with
 * "FILE:LINE: what is wrong" in err. */
int ens_manifest_read(const char *path, ens_manifest *M, char *err, size_t n);
void ens_manifest_free(ens_manifest *M);
/* Write one manifest line for a run (the figure drivers); over[0..nover) are key=value texts. */
void ens_manifest_line(FILE *f, const char *name, const char *scene, const char *out, const char *const *over,
                       int nover);

/* FNV-1a 64 of the section and key lines of scene_write(sc). */
uint64_t ens_scene_hash(const scene *sc);

/* What is in a run's output directory. */
typedef enum {
  ENS_FRESH,    /* nothing to continue: start (a directory without a checkpoint starts over) */
  ENS_RESUME,   /* interrupted (or killed): continue from OUT/checkpoint.h5 */
  ENS_DONE,     /* run_status.txt says finished and timeseries.dat reaches t_end */
  ENS_FAILED,   /* stopped by a guard, or an error: not rerun (remove the directory to rerun) */
  ENS_MISMATCH  /* OUT/scene.ini is another scene: refused */
} ens_state;

/* The state of r's directory; why gets a one-line explanation (the step of the checkpoint,
 * the status line, the first differing key). */
ens_state ens_run_state(const ens_run *r, char *why, size_t n);
const char *ens_state_name(ens_state s);

/* Columns of OUT/timeseries.dat by name (its '# step t ...' header): v[k] holds the column
 * want[k] (k < ENS_MAXSER), n rows.  Returns 0, or -1 with the reason in err (no file, no
 * header, a missing column, no rows). */
enum { ENS_MAXSER = 16 };
typedef struct { double *v[ENS_MAXSER]; int ncol; long n, cap; } ens_series;
int ens_series_read(const char *out, const char *const *want, int nwant, ens_series *s, char *err, size_t n);
/* The same for any table at PATH whose header is '# FIRST ...' (timing.dat: '# step_from ...'). */
int ens_table_read(const char *path, const char *first, const char *const *want, int nwant, ens_series *s, char *err,
                   size_t n);
void ens_series_free(ens_series *s);

/* P(X >= k) for X ~ Binomial(left + right, 1/2), k = max(left, right): the chance of at least
 * this bias towards the majority's side without guidance (1 with no runs); *two_sided: towards
 * either side. */
double ens_binomial_p(int left, int right, double *two_sided);

/* The leading numbers of a table row into v[0..max): returns how many. */
int ens_row_numbers(const char *line, double *v, int max);

/* The last data row of OUT/timeseries.dat: step, t, and the mean step_seconds of its rows
 * after step 0 (0 when none).  Returns the number of data rows (0: none or no file). */
typedef struct { long step, rows; double t, secs_per_step; } ens_progress;
long ens_read_progress(const char *out, ens_progress *p);

#endif
