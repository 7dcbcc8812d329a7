/* vcommon: small helpers shared by the verification programs: output tables written
 * atomically (temporary file, then rename), observed orders, and assertion bookkeeping.
 * Each program prints its table and "N passed, N failed" and exits non-zero on failure. */
#ifndef PF_VCOMMON_H
#define PF_VCOMMON_H

#include <stdio.h>

#include "mesh.h"

typedef struct {
  FILE *f;
  char path[1024], tmp[1040];
} vc_table;

/* Create directory dir (and parents). Returns 0 on success. */
int vc_mkdir_p(const char *dir);
/* Open dir/name for writing through a temporary file; header lines are written by the caller. */
int vc_table_open(vc_table *t, const char *dir, const char *name);
/* Flush, close and rename into place.  Returns 0 on success. */
int vc_table_close(vc_table *t);
/* Observed order from errors e0 (mesh size h0) to e1 (h1). */
double vc_rate(double e0, double e1, double h0, double h1);

/* Assertion counters. */
void vc_expect(int ok, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Print the summary line and return the process exit status. */
int vc_finish(const char *name);
/* Die with the recorded pf_status message when st != 0. */
void vc_die_on(int st, const char *what);

/* Move the interior vertices of a structured channel mesh (mesh_create_channel with nr radial
 * cells, square size h) by a fixed pattern of 0.15 h (z) and 0.1 h (rho) alternating from
 * vertex to vertex.  The same pattern at every level keeps error constants comparable, and
 * breaking the symmetry of the structured mesh removes its superconvergence, which would
 * otherwise hide asymptotic orders.  Vertices on the lines z = +-zkeep keep their z (so a
 * kink of the exact solution there stays on mesh edges); boundary vertices stay put. */
void vc_perturb_structured(mesh *m, int nr, double h, double zkeep);

/* Parse "--out DIR" and "--levels N" style options; unknown options are an error. */
typedef struct {
  const char *out;
  int levels;
  int flags; /* bit set of switches given in the program's list */
} vc_opts;
/* switches: NULL-terminated list of flag names (e.g. "--surface"); bit k set when given. */
void vc_parse(int argc, char **argv, vc_opts *o, const char *const *switches, const char *usage);

#endif
