#include "concentration.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

struct conc {
  const mesh *m;
  asm_lu *L;
  double *g; /* int |grad phi^n|* N_i rho / dt: the correction's right-hand side per unit source */
};

void conc_params_default(conc_params *P)
{
  memset(P, 0, sizeof *P);
  P->dt = 0.01;
  P->grad_cut = 1e-4;
  P->d_floor = 0.1;
  P->alpha = 0.25;
}

int conc_create(const mesh *m, lin_ordering ord, conc **out)
{
  int st = PF_OK;
  conc *c = NULL;
  const fe_order order[1] = {FE_P2};
  *out = NULL;
  PF_CALLOC(c, 1);
  c->m = m;
  PF_TRY(asm_lu_create(m, 1, order, ord, 1, &c->L)); /* structurally symmetric */
  PF_ALLOC(c->g, c->L->sys->n);
  *out = c;
  c = NULL;
done:
  conc_destroy(&c);
  return st;
}

void conc_destroy(conc **c)
{
  if (!c || !*c) return;
  asm_lu_destroy(&(*c)->L);
  free((*c)->g);
  free(*c);
  *c = NULL;
}

static double gradnorm_star(const fe_elem *E, const double *pl, int k, double cut)
{
  double g[2];
  fe_eval_grad(E, FE_P2, pl, k, g);
  double ng = sqrt(g[0] * g[0] + g[1] * g[1]);
  return ng > cut ? ng : 0.0;
}

int conc_step(conc *c, const conc_params *P, const double *phi_old2, const double *phi_old, const double *phi,
              const double *c_old2, const double *c_old, const double *vz, const double *vr, double *c_new)
{
  int st = PF_OK;
  const mesh *m = c->m;
  const fe_quad *q = fe_quad_degree(6);
  int n = c->L->sys->n, d[6];
  double K[36], F[6], G[6], po[6], pn[6], cl[6], p2[6], c2[6], zl[6], rl[6];
  int bdf2 = phi_old2 && c_old2;
  double a0 = bdf2 ? 1.5 : 1.0; /* BDF2: (3 q^n - 4 q^{n-1} + q^{n-2}) / (2 dt), q = |grad phi|* c */
  fe_elem E;
  PF_CHECK(P->dt > 0, PF_ERR_ARG, "conc_step: dt = %g", P->dt);
  /* one loop: the matrix, the right-hand side without the correction, the correction's
   * right-hand side per unit source (c->g) and the area A^n = int |grad phi^n|* rho that sets the
   * source; the source is added after the loop */
  double A = 0;
  asm_zero(c->L->sys);
  memset(c->L->b, 0, sizeof(double) * (size_t)n);
  memset(c->g, 0, sizeof(double) * (size_t)n);
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) {
      po[i] = phi_old[d[i]], pn[i] = phi[d[i]], cl[i] = c_old[d[i]];
      if (bdf2) p2[i] = phi_old2[d[i]], c2[i] = c_old2[d[i]];
      zl[i] = vz ? vz[d[i]] : 0;
      rl[i] = vr ? vr[d[i]] : 0;
    }
    memset(K, 0, sizeof K);
    memset(F, 0, sizeof F);
    memset(G, 0, sizeof G);
    for (int k = 0; k < E.nq; k++) {
      double w = E.w[k], gn = gradnorm_star(&E, pn, k, P->grad_cut), go = gradnorm_star(&E, po, k, P->grad_cut);
      double D = fmax(gn, P->d_floor), v[2] = {fe_eval(&E, FE_P2, zl, k), fe_eval(&E, FE_P2, rl, k)};
      double hist = go * fe_eval(&E, FE_P2, cl, k);
      if (bdf2) hist = 2 * hist - 0.5 * gradnorm_star(&E, p2, k, P->grad_cut) * fe_eval(&E, FE_P2, c2, k);
      A += w * gn;
      double cm = w * a0 * gn / P->dt, ca = w * gn, cd = w * D; /* per point: mass/dt, advection, diffusion */
      double ch = w * hist / P->dt, cg = w * gn / P->dt;
      for (int i = 0; i < 6; i++) {
        const double *gi = E.dp2[k][i];
        double ti = cm * E.p2[k][i] - ca * (v[0] * gi[0] + v[1] * gi[1]);
        for (int j = 0; j < 6; j++) {
          const double *gj = E.dp2[k][j];
          K[i * 6 + j] += ti * E.p2[k][j] + cd * (gi[0] * gj[0] + gi[1] * gj[1]);
        }
        F[i] += ch * E.p2[k][i];
        G[i] += cg * E.p2[k][i];
      }
    }
    asm_add(c->L->sys, t, K);
    for (int i = 0; i < 6; i++) c->L->b[d[i]] += F[i], c->g[d[i]] += G[i];
  }
  double s = 0; /* source density per unit |grad phi|*, times dt */
  if (P->alpha != 0 && A > 0) {
    if (P->correction == CONC_CORR_RESTORING) s = P->alpha * (P->m0 - P->m_prev) / (2 * PF_PI * A);
    else s = P->alpha * (P->m_prev - P->m0);
  }
  s *= a0; /* BDF2: the correction removes the same mass per step as in backward Euler (concentration.h) */
  if (s != 0)
    for (int i = 0; i < n; i++) c->L->b[i] += s * c->g[i];
  asm_lu_set_reuse(c->L, &P->reuse);
  PF_TRY(asm_lu_solve(c->L, "conc_step"));
  memcpy(c_new, c->L->x, sizeof(double) * (size_t)n);
done:
  return st;
}

const asm_solve_info *conc_last_solve(const conc *c) { return &c->L->last; }
const lin_stats *conc_lin_stats(const conc *c) { return lin_lu_stats(c->L->lu); }
