#include "step.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contour.h"
#include "fe.h"
#include "guard.h"
#include "params.h"
#include "pf_util.h"
#include "surface_force.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* Run call and add its wall-clock seconds to S->tm.slot. */
#define TIMED(slot, call)                 \
  do {                                    \
    double t0_ = pf_time();               \
    PF_TRY(call);                         \
    S->tm.slot += pf_time() - t0_;        \
  } while (0)

static int stokes_on(const sim *S) { return S->sc.model.flow == SCENE_FLOW_STOKES; }

/* The time step of the sub-steps: numerics.dt, or dt / start_substeps in the start-up. */
static double sub_dt(const sim *S) { return S->dt_sub > 0 ? S->dt_sub : S->sc.numerics.dt; }

/* Factorisations and Krylov iterations of the step (numerics.solver = reuse). */
static void count_solve(sim *S, const asm_solve_info *li)
{
  S->tm.factorisations += li->factored;
  S->tm.krylov_its += li->its;
}

/* A copy of phi^{n-1}: the geometry of steps 2 and 4. */
static int phi_previous(const sim *S, double **out)
{
  int st = PF_OK, n2 = fe_ndof(S->F->m, FE_P2);
  PF_ALLOC(*out, n2);
  memcpy(*out, S->F->f[FIELD_PHI], sizeof(double) * (size_t)n2);
done:
  return st;
}

/* The surface force of step 2 on the geometry phi (phi^{n-1}; bdf2: phi^n), the concentration c
 * (c^{n-1}; bdf2: extrapolated) and mu^n. */
static sforce_ctx surface_force(const sim *S, const double *phi, const double *c, int capillary)
{
  const scene *sc = &S->sc;
  return sforce_context(S->F->m, phi, S->F->f[FIELD_MU], c, sc->model.Pe, sc->model.grad_cut,
                        sc->model.surface == SCENE_SURFACE_ACTIVE, capillary);
}

/* The per-cell volume correction on phi_old (docs/decisions.md 18): corr[t] = (beta/dt)
 * (V0_k - V_k) for the cell k whose region (cells.h) holds triangle t, V_k its sharp volume,
 * V0_k its initial one, while the cells are the scene's (cell.count of them, count > 1).
 * *corr stays NULL with one cell (the global correction, unchanged) and while the cells are
 * merged or split: then the global one, with V0 the sum. */
static int cell_corrections(const sim *S, const ch_params *P, const double *phi_old, double **corr)
{
  int st = PF_OK;
  const mesh *m = S->F->m;
  cells *C = NULL;
  double V[SIM_MAX_CELLS], ck[SIM_MAX_CELLS];
  *corr = NULL;
  if (S->sc.cell.count < 2 || P->beta == 0) return PF_OK;
  PF_TRY(cells_find(m, phi_old, &C));
  if (C->n != S->sc.cell.count) goto done;
  contour_volume_split(m, phi_old, 0.5, C->tri, C->n, V);
  for (int k = 0; k < C->n; k++) {
    ch_params Q = *P;
    Q.V0 = S->V0_cell[k], Q.V = V[k];
    ck[k] = ch_volume_correction(&Q);
  }
  PF_ALLOC(*corr, m->nt);
  for (int t = 0; t < m->nt; t++) (*corr)[t] = C->tri[t] >= 0 ? ck[C->tri[t]] : 0;
done:
  cells_destroy(&C);
  return st;
}

/* 1. (phi^n, mu^n) from phi^{n-1} (and phi^{n-2}: BDF2, else phi_old2 NULL), advected by
 * (vz, vr) (frozen interface: unchanged). */
static int cahn_hilliard(sim *S, const double *phi_old, const double *phi_old2, const double *vz, const double *vr)
{
  if (S->sc.model.interface != SCENE_INTERFACE_CH) return PF_OK;
  int st = PF_OK;
  fields *F = S->F;
  double *corr = NULL;
  ch_params P;
  params_ch(&S->sc, S->V0, &P);
  P.dt = sub_dt(S);
  P.V = contour_volume(F->m, phi_old, 0.5);
  PF_TRY(cell_corrections(S, &P, phi_old, &corr));
  P.corr_tri = corr;
  int adv = stokes_on(S);
  st = ch_step(S->chs, &P, phi_old, phi_old2, adv ? vz : NULL, adv ? vr : NULL, F->f[FIELD_PHI], F->f[FIELD_MU]);
  count_solve(S, ch_last_solve(S->chs));
done:
  free(corr);
  return st;
}

/* numerics.capillary_stab and marangoni_stab with c: theta dt Pe, dt the (sub-)step's; the
 * increment form's old velocity is u^{n-1}, the fields' u until the solve. */
static void capstab_params(const sim *S, const double *c, stokes_params *P)
{
  const scene *sc = &S->sc;
  if ((sc->numerics.capillary_stab <= 0 && sc->numerics.marangoni_stab <= 0) || sc->model.surface == SCENE_SURFACE_OFF)
    return;
  P->capstab.coef = sc->numerics.capillary_stab * S->dt_sub * sc->model.Pe;
  if (sc->model.surface == SCENE_SURFACE_ACTIVE) P->capstab.mcoef = sc->numerics.marangoni_stab * S->dt_sub * sc->model.Pe;
  P->capstab.c = sc->model.surface == SCENE_SURFACE_ACTIVE ? c : NULL;
  if (sc->numerics.capillary_stab_form == SCENE_CAPSTAB_INCREMENT) {
    P->capstab.u_old_z = S->F->f[FIELD_UZ];
    P->capstab.u_old_rho = S->F->f[FIELD_UR];
  }
}

/* 2a. The Stokes matrix on the geometry phi, factorised unless the solver reuses factors: it
 * does not depend on mu^n (with capillary_stab it depends on c, which step 1 leaves as it is), so
 * it may run beside step 1 (split_euler). */
static int stokes_matrix(sim *S, const double *phi, const double *c, int factor)
{
  int st = PF_OK;
  stokes_params P;
  params_stokes(&S->sc, &P);
  capstab_params(S, c, &P);
  PF_TRY(stokes_assemble_matrix(S->st, &P, phi));
  if (factor && P.reuse.max_its == 0) PF_TRY(stokes_factor(S->st));
done:
  return st;
}

/* 2b. (u^n, p^n) with the surface force of c and mu^n on the geometry phi, on the matrix of 2a. */
static int stokes_rhs_solve(sim *S, const double *phi, const double *c)
{
  int st = PF_OK;
  fields *F = S->F;
  stokes_params P;
  params_stokes(&S->sc, &P);
  sforce_ctx fc = surface_force(S, phi, c, 1);
  if (S->sc.model.surface != SCENE_SURFACE_OFF) {
    P.force = sforce_eval;
    P.force_ctx = &fc;
  }
  PF_TRY(stokes_assemble_rhs(S->st, &P));
  PF_TRY(stokes_solve(S->st, F->f[FIELD_UZ], F->f[FIELD_UR], F->p));
  count_solve(S, stokes_last_solve(S->st));
  const stokes_timing *tm = stokes_timings(S->st);
  S->tm.stokes_assemble += tm->assemble;
  S->tm.stokes_factor += tm->symbolic + tm->numeric;
  S->tm.stokes_solve += tm->solve;
done:
  return st;
}

/* 2. (u^n, p^n) on the geometry phi with the surface force of c and mu^n (split: phi^{n-1},
 * c^{n-1}). */
static int stokes_flow(sim *S, const double *phi, const double *c)
{
  int st = PF_OK;
  if (!stokes_on(S)) return PF_OK;
  PF_TRY(stokes_matrix(S, phi, c, 0));
  PF_TRY(stokes_rhs_solve(S, phi, c));
done:
  return st;
}

/* 1 + 2 as one system: (phi^n, mu^n, u^n, p^n). */
static int coupled_flow(sim *S, const double *phi_old)
{
  int st = PF_OK;
  const scene *sc = &S->sc;
  double *corr = NULL;
  ch_params CP;
  params_ch(sc, S->V0, &CP);
  CP.dt = sub_dt(S);
  CP.V = contour_volume(S->F->m, phi_old, 0.5);
  PF_TRY(cell_corrections(S, &CP, phi_old, &corr));
  CP.corr_tri = corr;
  stokes_params SP;
  params_stokes(sc, &SP);
  sforce_ctx fc = surface_force(S, phi_old, S->F->f[FIELD_C], 0); /* Marangoni only: the capillary force is implicit */
  int active = sc->model.surface == SCENE_SURFACE_ACTIVE;
  if (active) {
    SP.force = sforce_eval;
    SP.force_ctx = &fc;
  }
  double Pe = sc->model.surface == SCENE_SURFACE_OFF ? 0.0 : sc->model.Pe;
  st = coupled_step(S->cp, &CP, &SP, Pe, active, phi_old, S->F);
  count_solve(S, coupled_last_solve(S->cp));
done:
  free(corr);
  return st;
}

/* 3a. The extension operator on phi^n and its factorisations (no u needed). */
static int extend_prepare(sim *S)
{
  if (!S->ex) return PF_OK;
  ext_params P;
  params_ext(&S->sc, &P);
  return ext_prepare(S->ex, &P, S->F->f[FIELD_PHI]);
}

/* 3b. v^n from phi^n and u^n on the operator of 3a (extension off: v^n = u^n). */
static int extend_finish(sim *S)
{
  fields *F = S->F;
  if (!S->ex) {
    size_t bytes = sizeof(double) * (size_t)fe_ndof(F->m, FE_P2);
    memcpy(F->f[FIELD_VZ], F->f[FIELD_UZ], bytes);
    memcpy(F->f[FIELD_VR], F->f[FIELD_UR], bytes);
    return PF_OK;
  }
  ext_params P;
  params_ext(&S->sc, &P);
  return ext_finish(S->ex, &P, F->f[FIELD_PHI], F->f[FIELD_UZ], F->f[FIELD_UR], F->f[FIELD_VZ], F->f[FIELD_VR]);
}

/* 3. v^n from phi^n and u^n in one assembly loop (extension off: v^n = u^n). */
static int extend(sim *S)
{
  fields *F = S->F;
  if (!S->ex) return extend_finish(S);
  ext_params P;
  params_ext(&S->sc, &P);
  return ext_solve(S->ex, &P, F->f[FIELD_PHI], F->f[FIELD_UZ], F->f[FIELD_UR], F->f[FIELD_VZ], F->f[FIELD_VR]);
}

/* 4. c^n on phi^{n-1}, phi^n, advected by v^n (surface active only); BDF2 with phi^{n-2}, c^{n-2}
 * when phi_old2 is not NULL. */
static int concentration(sim *S, const double *phi_old, const double *phi_old2, const double *c_old2)
{
  if (!S->cc) return PF_OK;
  fields *F = S->F;
  conc_params P;
  params_conc(&S->sc, S->m0, &P);
  P.dt = sub_dt(S);
  P.m_prev = fe_surface_mass(F->m, phi_old, F->f[FIELD_C], S->sc.model.grad_cut);
  int adv = stokes_on(S);
  int st = conc_step(S->cc, &P, phi_old2, phi_old, F->f[FIELD_PHI], c_old2, F->f[FIELD_C], adv ? F->f[FIELD_VZ] : NULL,
                     adv ? F->f[FIELD_VR] : NULL, F->f[FIELD_C]);
  count_solve(S, conc_last_solve(S->cc));
  return st;
}

/* The Cahn-Hilliard section of ch_beside_stokes_matrix, and with two threads the extension
 * operator on phi^n after it. */
static void ch_section(sim *S, const double *phi_old, int two, int *st)
{
  fields *F = S->F;
  double t0 = pf_time();
  *st = cahn_hilliard(S, phi_old, NULL, F->f[FIELD_VZ], F->f[FIELD_VR]);
  double t1 = pf_time();
  S->tm.ch += t1 - t0;
  if (*st == PF_OK && two) *st = extend_prepare(S); /* the operator on phi^n, while Stokes factorises */
  S->tm.extension += pf_time() - t1;
}

/* Steps 1 and 3a beside 2a: the Stokes matrix of the split step lives on phi^{n-1}, so its
 * assembly and factorisation need nothing from Cahn-Hilliard, whose mu^n only the force of 2b
 * needs; the extension operator (3a) needs only phi^n.  With two threads (OpenMP: OMP_NUM_THREADS,
 * default every core) Cahn-Hilliard and then 3a run beside 2a;
 * each runs on one thread in the order of the serial code, so the results are bitwise those of
 * one thread.  Their phase timings then overlap (timing.dat: the total is the wall clock). */
static int ch_beside_stokes_matrix(sim *S, const double *phi_old, int *ext_prepared)
{
  int st_ch = PF_OK, st_st = PF_OK, two = 0;
#ifdef _OPENMP
  two = omp_get_max_threads() >= 2 && stokes_on(S);
#endif
  /* one thread: the extension keeps its single assembly loop (ext_solve) after Stokes */
  *ext_prepared = two;
  if (!two) { /* no OpenMP region at all: CHOLMOD's supernodal factorisation runs some 20 times
                 slower inside even an inactive one (measured: 5 s against 0.25 s) */
    ch_section(S, phi_old, 0, &st_ch);
    if (st_ch == PF_OK && stokes_on(S)) st_st = stokes_matrix(S, phi_old, S->F->f[FIELD_C], 1);
    return st_ch != PF_OK ? st_ch : st_st;
  }
#ifdef _OPENMP
#pragma omp parallel sections num_threads(2)
#endif
  {
#ifdef _OPENMP
#pragma omp section
#endif
    ch_section(S, phi_old, 1, &st_ch);
#ifdef _OPENMP
#pragma omp section
#endif
    st_st = stokes_matrix(S, phi_old, S->F->f[FIELD_C], 1);
  }
  return st_ch != PF_OK ? st_ch : st_st;
}

/* The split step of the paper's appendix (numerics.time_scheme = euler). */
static int split_euler(sim *S)
{
  int st = PF_OK;
  double *phi_old = NULL;
  fields *F = S->F;
  TIMED(ch, phi_previous(S, &phi_old));
  int prepared;
  PF_TRY(ch_beside_stokes_matrix(S, phi_old, &prepared));
  if (stokes_on(S)) PF_TRY(stokes_rhs_solve(S, phi_old, F->f[FIELD_C]));
  if (prepared) TIMED(extension, extend_finish(S));
  else TIMED(extension, extend(S));
  TIMED(concentration, concentration(S, phi_old, NULL, NULL));
done:
  free(phi_old);
  return st;
}

/* 2 a - b into out (n values). */
static void extrapolate(int n, const double *a, const double *b, double *out)
{
  for (int i = 0; i < n; i++) out[i] = 2 * a[i] - b[i];
}

/* The two-step split (numerics.time_scheme = bdf2, docs/time-stepping.md), from the state of step
 * n-1 and the history of step n-2 (F->hist, fields.h).  Without history (the first step) it is
 * one backward Euler step with the same order of sub-steps; with phi and c but no solved velocity
 * of step n-2 (the second step: the initial velocity is not a solved one) v^{n-1} advects phi:
 *   1. phi^n, mu^n by BDF2, advected by v* = 2 v^{n-1} - v^{n-2};
 *   2. u^n on phi^n with mu^n and c* = 2 c^{n-1} - c^{n-2};
 *   3. v^n from phi^n, u^n;
 *   4. c^n by BDF2 on phi^{n-2}, phi^{n-1}, phi^n, advected by v^n;
 * then the state of step n-1 becomes the history. */
static int split_bdf2(sim *S)
{
  int st = PF_OK;
  fields *F = S->F;
  int n2 = fe_ndof(F->m, FE_P2), h = F->hist;
  double *old[4] = {NULL}, *vx[2] = {NULL}, *cx = NULL;
  const int keep[4] = {FIELD_PHI, FIELD_C, FIELD_VZ, FIELD_VR}, prev[4] = {FIELD_PHI_PREV, FIELD_C_PREV,
                                                                           FIELD_VZ_PREV, FIELD_VR_PREV};
  double t0 = pf_time();
  for (int k = 0; k < 4; k++) {
    PF_ALLOC(old[k], n2);
    memcpy(old[k], F->f[keep[k]], sizeof(double) * (size_t)n2);
  }
  PF_ALLOC(vx[0], n2);
  PF_ALLOC(vx[1], n2);
  PF_ALLOC(cx, n2);
  for (int d = 0; d < 2; d++) {
    if (h >= 2) extrapolate(n2, old[2 + d], F->f[prev[2 + d]], vx[d]);
    else memcpy(vx[d], old[2 + d], sizeof(double) * (size_t)n2);
  }
  if (h) extrapolate(n2, old[1], F->f[FIELD_C_PREV], cx);
  else memcpy(cx, old[1], sizeof(double) * (size_t)n2);
  S->tm.ch += pf_time() - t0;
  TIMED(ch, cahn_hilliard(S, old[0], h ? F->f[FIELD_PHI_PREV] : NULL, vx[0], vx[1]));
  PF_TRY(stokes_flow(S, F->f[FIELD_PHI], cx));
  TIMED(extension, extend(S));
  TIMED(concentration, concentration(S, old[0], h ? F->f[FIELD_PHI_PREV] : NULL, h ? F->f[FIELD_C_PREV] : NULL));
  for (int k = 0; k < 4; k++) memcpy(F->f[prev[k]], old[k], sizeof(double) * (size_t)n2);
  F->hist = h < 2 ? h + 1 : 2;
done:
  for (int k = 0; k < 4; k++) free(old[k]);
  free(vx[0]);
  free(vx[1]);
  free(cx);
  return st;
}

int step_split(sim *S) { return S->sc.numerics.time_scheme == SCENE_TIME_BDF2 ? split_bdf2(S) : split_euler(S); }

int step_monolithic(sim *S)
{
  int st = PF_OK;
  double *phi_old = NULL;
  TIMED(ch, phi_previous(S, &phi_old));
  TIMED(ch, coupled_flow(S, phi_old));
  TIMED(extension, extend(S));
  TIMED(concentration, concentration(S, phi_old, NULL, NULL));
done:
  free(phi_old);
  return st;
}

/* Remesh if the interface nears the edge of its band, or (needed_only = 0) adapt_interval steps
 * after the last remesh. */
static int remesh_if(sim *S, int needed_only)
{
  int st = PF_OK;
  if (S->sc.model.interface != SCENE_INTERFACE_CH || S->fixed_mesh) return PF_OK;
  int due = !needed_only && S->step - S->last_adapt >= S->sc.numerics.adapt_interval;
  if (!due && !adapt_needed(S->F->m, S->F->f[FIELD_PHI], &S->ap)) return PF_OK;
  double t0 = pf_time();
  PF_TRY(fields_transfer(S->F, S->macro, &S->ap, S->sc.model.grad_cut, &S->last_remesh));
  /* numerics.remesh_mass = conserve: the nodal transfer changes the surface mass
   * m = 2 pi int |grad phi|* c rho a little at every remesh (the only change of m the
   * concentration step does not make itself); scaling the new c by m_old / m_new removes it
   * (docs/decisions.md 22).  The bdf2 history c_prev is scaled to its own mass the same way: the
   * bdf2 step conserves (3 m^(n+1) - 4 m^n + m^(n-1)) / 2, so a history mass changed by the
   * transfer would shift every later m by half that change */
  const fields_report *rp = &S->last_remesh;
  if (S->sc.numerics.remesh_mass == SCENE_REMESH_CONSERVE && rp->m_new > 0) {
    double f = rp->m_old / rp->m_new;
    int n2 = fe_ndof(S->F->m, FE_P2);
    for (int i = 0; i < n2; i++) S->F->f[FIELD_C][i] *= f;
    if (S->F->hist && rp->mp_new > 0) {
      double fp = rp->mp_old / rp->mp_new;
      for (int i = 0; i < n2; i++) S->F->f[FIELD_C_PREV][i] *= fp;
    }
  }
  S->last_adapt = S->step;
  S->nremesh++;
  PF_TRY(sim_solvers_rebuild(S));
  S->tm.adapt += pf_time() - t0;
done:
  return st;
}

int step_remesh(sim *S) { return remesh_if(S, 0); }

int step_advance(sim *S)
{
  int st = PF_OK;
  double t0 = pf_time();
  const scene *sc = &S->sc;
  /* the start-up: steps that begin before numerics.start_time are taken as start_substeps
   * sub-steps of dt / start_substeps (the strong initial transient; docs/time-stepping.md) */
  int nsub = S->t < sc->numerics.start_time - 1e-9 * sc->numerics.dt ? sc->numerics.start_substeps : 1;
  int adaptive = sc->numerics.substep_courant > 0;
  if (adaptive) {
    /* adaptive sub-steps (docs/time-stepping.md 2c): the fewest that keep the Courant number of
     * the velocity the step begins with at or below substep_courant, at most max_substeps */
    double C = guard_band_speed(S) * sc->numerics.dt / sc->numerics.h_int;
    double want = ceil(C / sc->numerics.substep_courant - 1e-12);
    int na = want >= sc->numerics.max_substeps ? sc->numerics.max_substeps : want < 1 ? 1 : (int)want;
    if (na > nsub) nsub = na;
  }
  memset(&S->tm, 0, sizeof S->tm);
  S->dt_sub = sc->numerics.dt / nsub;
  S->nsub = nsub;
  int bdf2 = sc->numerics.time_scheme == SCENE_TIME_BDF2;
  for (int k = 0; k < nsub; k++) {
    if (S->cp) PF_TRY(step_monolithic(S));
    else if (bdf2 && nsub > 1) {
      /* bdf2 keeps a constant step: a split step is taken as backward Euler sub-steps, and the
       * next whole step starts the two-step history anew (docs/time-stepping.md 2c) */
      PF_TRY(split_euler(S));
      S->F->hist = 0;
    } else PF_TRY(step_split(S));
    /* the interface may leave its band within a long step: remesh between sub-steps where needed */
    if (adaptive && k + 1 < nsub) PF_TRY(remesh_if(S, 1));
  }
  S->step++;
  S->t = sc->numerics.dt * (double)S->step;
  PF_TRY(step_remesh(S));
  S->tm.total = pf_time() - t0;
done:
  S->dt_sub = 0;
  return st;
}
