#include "guard.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cells.h"
#include "contour.h"
#include "fe.h"
#include "pf_util.h"

static const char *const NAMES[GUARD_N] = {"finite", "volume", "mass", "courant", "cells", "axis", "c_negative",
                                           "opening"};

const char *guard_name(guard_kind k) { return k >= 0 && k < GUARD_N ? NAMES[k] : NULL; }

int guard_lookup(const char *name)
{
  for (int k = 0; k < GUARD_N; k++)
    if (strcmp(NAMES[k], name) == 0) return k;
  return -1;
}

void guard_describe(const guard_event *ev, char *buf, size_t n)
{
  double x = ev->value, h = ev->threshold;
  switch (ev->kind) {
  case GUARD_FINITE: snprintf(buf, n, "%.0f non-finite values in the fields", x); break;
  case GUARD_VOLUME: snprintf(buf, n, "|V/V0 - 1| = %.4g > %.4g (guards.volume)", x, h); break;
  case GUARD_MASS: snprintf(buf, n, "|m/m0 - 1| = %.4g > %.4g (guards.mass)", x, h); break;
  case GUARD_COURANT:
    snprintf(buf, n, "interface Courant number max |v| dt / h_int = %.4g > %.4g (guards.courant)", x, h);
    break;
  case GUARD_CELLS: snprintf(buf, n, "%.0f cells (components of phi > 1/2) where the scene has %.0f", x, h); break;
  case GUARD_AXIS: snprintf(buf, n, "%.0f cell(s) no longer touch the axis (pinched to a ring)", x); break;
  case GUARD_C_NEGATIVE: snprintf(buf, n, "min c = %.4g < -%.4g (guards.c_negative)", -x, h); break;
  case GUARD_OPENING:
    snprintf(buf, n, "the cell's end on the axis is %.4g from the channel's end, < %.4g (guards.opening)", x, h);
    break;
  default: snprintf(buf, n, "unknown guard"); break;
  }
}

int guard_trips(guard_kind k, double x, double h)
{
  if (k == GUARD_CELLS) return x != h;
  if (k == GUARD_OPENING) return x < h;
  return x > h;
}

/* Non-finite values in the P2 fields and in p. */
static double count_nonfinite(const fields *F)
{
  long bad = 0;
  int n2 = fe_ndof(F->m, FE_P2);
  for (int k = 0; k < FIELD_NP2; k++)
    for (int i = 0; i < n2; i++) bad += !isfinite(F->f[k][i]);
  for (int i = 0; i < F->m->nv; i++) bad += !isfinite(F->p[i]);
  return (double)bad;
}

/* max |v| and -min c over the band nodes 0.05 < phi < 0.95. */
static void band_extrema(const sim *S, double *vmax_out, double *cneg)
{
  const fields *F = S->F;
  const double *phi = F->f[FIELD_PHI], *vz = F->f[FIELD_VZ], *vr = F->f[FIELD_VR], *c = F->f[FIELD_C];
  double vmax = 0, cmin = 0;
  int n2 = fe_ndof(F->m, FE_P2);
  for (int i = 0; i < n2; i++) {
    if (!(phi[i] > 0.05 && phi[i] < 0.95)) continue;
    vmax = fmax(vmax, hypot(vz[i], vr[i]));
    cmin = fmin(cmin, c[i]);
  }
  *vmax_out = vmax;
  *cneg = -cmin;
}

double guard_band_speed(const sim *S)
{
  double vmax, cneg;
  band_extrema(S, &vmax, &cneg);
  return vmax;
}

/* max |v| dt / h_int and -min c over the band.  dt is numerics.dt, or with adaptive sub-steps
 * (numerics.substep_courant) the last step's sub-step, the step the interface was moved by. */
static void band_values(const sim *S, double *courant, double *cneg)
{
  double vmax, dt = S->sc.numerics.dt;
  band_extrema(S, &vmax, cneg);
  if (S->sc.numerics.substep_courant > 0 && S->nsub > 0) dt /= S->nsub;
  *courant = vmax * dt / S->sc.numerics.h_int;
}

int guard_measure(const sim *S, guard_values *g)
{
  int st = PF_OK, ncell = 0, noff = 0;
  const scene *sc = &S->sc;
  const fields *F = S->F;
  int active = sc->model.surface == SCENE_SURFACE_ACTIVE;
  memset(g, 0, sizeof *g);
  g->value[GUARD_FINITE] = count_nonfinite(F);
  /* no cell (cell.count = 0): V0 = m0 = 0, nothing to drift */
  g->value[GUARD_VOLUME] = S->V0 > 0 ? fabs(contour_volume(F->m, F->f[FIELD_PHI], 0.5) / S->V0 - 1) : 0;
  g->value[GUARD_MASS] =
      active && S->m0 > 0 ? fabs(fe_surface_mass(F->m, F->f[FIELD_PHI], F->f[FIELD_C], sc->model.grad_cut) / S->m0 - 1) : 0;
  band_values(S, &g->value[GUARD_COURANT], &g->value[GUARD_C_NEGATIVE]);
  if (!active) g->value[GUARD_C_NEGATIVE] = 0;
  PF_TRY(cells_count(F->m, F->f[FIELD_PHI], &ncell, &noff));
  g->value[GUARD_CELLS] = ncell;
  g->value[GUARD_AXIS] = noff;
  double zl, zr, half = 0.5 * sc->domain.length;
  sim_axis_extent(S, &zl, &zr);
  int have_ends = sc->cell.count > 0 && isfinite(zl) && isfinite(zr);
  g->value[GUARD_OPENING] = have_ends ? fmin(zl + half, half - zr) : INFINITY;
  static const int opening[] = {SCENE_GUARD_OFF, SCENE_GUARD_WARN, SCENE_GUARD_STOP, SCENE_GUARD_END};
  const scene_guard_action topo = sc->guards.topology_action == SCENE_GUARD_AUTO
                                      ? (sc->cell.count == 1 ? SCENE_GUARD_STOP : SCENE_GUARD_WARN)
                                      : sc->guards.topology_action;
  const double h[GUARD_N] = {0, sc->guards.volume, sc->guards.mass, sc->guards.courant, sc->cell.count, 0,
                             sc->guards.c_negative, sc->guards.opening};
  const int a[GUARD_N] = {sc->guards.finite_action, sc->guards.volume_action, sc->guards.mass_action,
                          sc->guards.courant_action, topo, topo, sc->guards.c_negative_action,
                          opening[sc->guards.opening_action]};
  for (int k = 0; k < GUARD_N; k++) {
    g->threshold[k] = h[k];
    g->action[k] = a[k];
    g->applies[k] = (k != GUARD_MASS && k != GUARD_C_NEGATIVE) || active;
  }
  g->applies[GUARD_OPENING] = have_ends;
done:
  return st;
}

int guard_check(const sim *S, guard_state *gs, guard_event *ev, int *nev, guard_values *out)
{
  int st = PF_OK;
  guard_values g;
  *nev = 0;
  PF_TRY(guard_measure(S, &g));
  static const int order[3] = {SCENE_GUARD_STOP, SCENE_GUARD_END, SCENE_GUARD_WARN};
  for (int pass = 0; pass < 3; pass++) /* stops first, then ends, then warnings */
    for (int k = 0; k < GUARD_N; k++) {
      int want = order[pass];
      if (!g.applies[k] || g.action[k] != want || !guard_trips(k, g.value[k], g.threshold[k])) continue;
      if (want == SCENE_GUARD_WARN && gs->warned[k]) continue;
      if (want == SCENE_GUARD_WARN) gs->warned[k] = 1;
      ev[(*nev)++] = (guard_event){k, want, S->step, S->t, g.value[k], g.threshold[k]};
    }
  if (out) *out = g;
done:
  return st;
}
