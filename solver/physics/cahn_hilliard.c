#include "cahn_hilliard.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

#define NL 12 /* phi 0..5, mu 6..11 */

struct ch {
  const mesh *m;
  asm_lu *L;
  double t_assemble;
};

double ch_volume_correction(const ch_params *P) { return P->beta / P->dt * (P->V0 - P->V); }

int ch_wall_impose(const ch_params *P, const mesh *m, asm_system *sys, int off, double *b)
{
  int st = PF_OK, n2 = fe_ndof(m, FE_P2), nd = 0, *idx = NULL, *row = NULL;
  double *val = NULL;
  char *mark = NULL;
  if (P->wall == CH_WALL_NATURAL) return PF_OK;
  PF_CALLOC(mark, n2);
  for (int e = 0; e < m->ne; e++)
    if (m->elabel[e] == MESH_WALL) {
      int d[3];
      fe_edge_dofs(m, e, d);
      mark[d[0]] = mark[d[1]] = mark[d[2]] = 1;
    }
  PF_ALLOC(idx, n2);
  PF_ALLOC(row, n2);
  PF_ALLOC(val, n2);
  for (int i = 0; i < n2; i++)
    if (mark[i]) idx[nd] = off + i, row[nd] = off + n2 + i, val[nd++] = P->wall_value;
  /* with M = 0 the phi rows do not see mu, so the wall nodes' mu would be left undetermined:
   * phi = wall_value then takes the phi rows (as for the overdetermined condition) */
  if (P->wall == CH_WALL_OVERDETERMINED || P->M == 0)
    PF_TRY(asm_dirichlet(sys, nd, idx, val, b));
  else
    PF_TRY(asm_constrain_rows(sys, nd, row, idx, val, b));
done:
  free(mark);
  free(idx);
  free(row);
  free(val);
  return st;
}

double ch_W(double p) { return p * p * (1 - p) * (1 - p); }
double ch_dW(double p) { return 2 * p * (1 - p) * (1 - 2 * p); }
double ch_d2W(double p) { return 2 * (1 - 6 * p + 6 * p * p); }

void ch_params_default(ch_params *P)
{
  memset(P, 0, sizeof *P);
  P->M = 1e-3;
  P->eps = 0.02;
  P->beta = 0.01;
  P->dt = 0.01;
  P->planar_mu = 1;
  P->wall = CH_WALL_DIRICHLET;
}

int ch_create(const mesh *m, lin_ordering ord, ch **out)
{
  int st = PF_OK;
  ch *c = NULL;
  const fe_order order[2] = {FE_P2, FE_P2};
  *out = NULL;
  PF_CALLOC(c, 1);
  c->m = m;
  /* structurally symmetric: the symmetric strategy takes 0.55 x the time of the automatic choice */
  PF_TRY(asm_lu_create(m, 2, order, ord, 1, &c->L));
  *out = c;
  c = NULL;
done:
  ch_destroy(&c);
  return st;
}

void ch_destroy(ch **c)
{
  if (!c || !*c) return;
  asm_lu_destroy(&(*c)->L);
  free(*c);
  *c = NULL;
}

void ch_element(const ch_params *P, const fe_elem *E, const double *po, const double *po2, const double *vz,
                const double *vr, double corr, double *K, double *F)
{
  /* BDF1: phi_t ~ (phi - po) / dt, W' linearised at po; BDF2: phi_t ~ (3 phi - 4 po + po2) / (2 dt),
   * W' linearised at the extrapolation 2 po - po2 */
  double a0 = po2 ? 1.5 : 1.0;
  memset(K, 0, sizeof(double) * NL * NL);
  memset(F, 0, sizeof(double) * NL);
  for (int q = 0; q < E->nq; q++) {
    double w = E->w[q], wm = P->planar_mu ? E->wp[q] : E->w[q];
    double pq = fe_eval(E, FE_P2, po, q), g[2], v[2] = {0, 0}, f[2] = {0, 0};
    double p2q = po2 ? fe_eval(E, FE_P2, po2, q) : pq, hist = po2 ? 2 * pq - 0.5 * p2q : pq;
    double pl = po2 ? 2 * pq - p2q : pq;
    fe_eval_grad(E, FE_P2, po, q, g);
    if (vz) v[0] = fe_eval(E, FE_P2, vz, q), v[1] = fe_eval(E, FE_P2, vr, q);
    if (P->source) P->source(E->x[q], f, P->source_ctx);
    double d2 = ch_d2W(pl), rhs_phi = hist / P->dt + corr * sqrt(g[0] * g[0] + g[1] * g[1]) + f[0];
    double rhs_mu = (ch_dW(pl) - d2 * pl) / P->eps + f[1];
    /* per point: the mass/dt, mobility, gradient-energy and W'' coefficients and v . grad N_j */
    double cm = wm * a0 / P->dt, cM = wm * P->M, ce = w * P->eps, cd = w * d2 / P->eps, adv[6];
    for (int j = 0; j < 6; j++) adv[j] = wm * (v[0] * E->dp2[q][j][0] + v[1] * E->dp2[q][j][1]);
    for (int i = 0; i < 6; i++) {
      const double *gi = E->dp2[q][i];
      double vi = E->p2[q][i];
      for (int j = 0; j < 6; j++) K[i * NL + j] += (cm * E->p2[q][j] + adv[j]) * vi;
      /* the other three blocks are symmetric: upper triangles here, mirrored below */
      for (int j = i; j < 6; j++) {
        const double *gj = E->dp2[q][j];
        double vv = vi * E->p2[q][j], gg = gi[0] * gj[0] + gi[1] * gj[1];
        K[i * NL + 6 + j] += cM * gg;
        K[(6 + i) * NL + 6 + j] += w * vv;
        K[(6 + i) * NL + j] -= ce * gg + cd * vv;
      }
      F[i] += wm * rhs_phi * vi;
      F[6 + i] += w * rhs_mu * vi;
    }
  }
  for (int i = 0; i < 6; i++)
    for (int j = i + 1; j < 6; j++) {
      K[j * NL + 6 + i] = K[i * NL + 6 + j];
      K[(6 + j) * NL + 6 + i] = K[(6 + i) * NL + 6 + j];
      K[(6 + j) * NL + i] = K[(6 + i) * NL + j];
    }
}

int ch_step(ch *c, const ch_params *P, const double *phi_old, const double *phi_old2, const double *vz,
            const double *vr, double *phi, double *mu)
{
  int st = PF_OK;
  const mesh *m = c->m;
  const fe_quad *q = fe_quad_degree(6);
  int n2 = fe_ndof(m, FE_P2), d[6], g[NL];
  double K[NL * NL], F[NL], po[6], po2[6], lz[6], lr[6];
  fe_elem E;
  double t0 = pf_time(), corr = ch_volume_correction(P);
  PF_CHECK(P->dt > 0 && P->eps > 0 && P->M >= 0, PF_ERR_ARG, "ch_step: dt = %g, eps = %g, M = %g", P->dt, P->eps, P->M);
  asm_zero(c->L->sys);
  memset(c->L->b, 0, sizeof(double) * (size_t)c->L->sys->n);
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) {
      po[i] = phi_old[d[i]];
      if (phi_old2) po2[i] = phi_old2[d[i]];
      if (vz) lz[i] = vz[d[i]], lr[i] = vr[d[i]];
    }
    ch_element(P, &E, po, phi_old2 ? po2 : NULL, vz ? lz : NULL, vz ? lr : NULL, P->corr_tri ? P->corr_tri[t] : corr,
               K, F);
    asm_add(c->L->sys, t, K);
    asm_local_dofs(c->L->sys, t, g);
    for (int i = 0; i < NL; i++) c->L->b[g[i]] += F[i];
  }
  PF_TRY(ch_wall_impose(P, m, c->L->sys, 0, c->L->b));
  c->t_assemble = pf_time() - t0;
  asm_lu_set_reuse(c->L, &P->reuse);
  PF_TRY(asm_lu_solve(c->L, "ch_step"));
  memcpy(phi, c->L->x, sizeof(double) * (size_t)n2);
  memcpy(mu, c->L->x + n2, sizeof(double) * (size_t)n2);
done:
  return st;
}

const asm_solve_info *ch_last_solve(const ch *c) { return &c->L->last; }
const lin_stats *ch_lin_stats(const ch *c) { return lin_lu_stats(c->L->lu); }
double ch_assemble_seconds(const ch *c) { return c->t_assemble; }
