#include "coupled.h"

#include <stdlib.h>
#include <string.h>

#include "pf_util.h"
#include "surface_force.h"

#define NS 15 /* Stokes block: u_z 0..5, u_rho 6..11, p 12..14 */
#define NC 12 /* Cahn-Hilliard block: phi 15..20, mu 21..26 */
#define NL (NS + NC)

struct coupled {
  const mesh *m;
  asm_lu *L;
  int *idx;
  double *val;
};

int coupled_create(const mesh *m, lin_ordering ord, coupled **out)
{
  int st = PF_OK;
  coupled *c = NULL;
  const fe_order order[5] = {FE_P2, FE_P2, FE_P1, FE_P2, FE_P2};
  *out = NULL;
  PF_CALLOC(c, 1);
  c->m = m;
  PF_TRY(asm_lu_create(m, 5, order, ord, 1, &c->L));
  PF_ALLOC(c->idx, 3 * fe_ndof(m, FE_P2) + 1);
  PF_ALLOC(c->val, 3 * fe_ndof(m, FE_P2) + 1);
  *out = c;
  c = NULL;
done:
  coupled_destroy(&c);
  return st;
}

void coupled_destroy(coupled **c)
{
  if (!c || !*c) return;
  asm_lu_destroy(&(*c)->L);
  free((*c)->idx);
  free((*c)->val);
  free(*c);
  *c = NULL;
}

/* The coupling blocks at one quadrature point. */
static void coupling(const ch_params *CP, const fe_elem *E, int q, const double *po, double cap, double *K)
{
  double g[2], w = E->w[q], wm = CP->planar_mu ? E->wp[q] : E->w[q];
  fe_eval_grad(E, FE_P2, po, q, g);
  for (int i = 0; i < 6; i++) {
    double Ni = E->p2[q][i];
    for (int j = 0; j < 6; j++) {
      double Nj = E->p2[q][j];
      /* phi row i, velocity columns: (u . grad phi^{n-1}) psi */
      K[(NS + i) * NL + j] += wm * Nj * g[0] * Ni;
      K[(NS + i) * NL + 6 + j] += wm * Nj * g[1] * Ni;
      /* velocity rows, mu columns: - cap mu grad phi^{n-1} . w */
      K[i * NL + NS + 6 + j] -= w * cap * Nj * g[0] * Ni;
      K[(6 + i) * NL + NS + 6 + j] -= w * cap * Nj * g[1] * Ni;
    }
  }
}

int coupled_step(coupled *c, const ch_params *CP, const stokes_params *SP, double Pe, int active,
                 const double *phi_old, fields *fl)
{
  int st = PF_OK;
  const mesh *m = c->m;
  const fe_quad *q = fe_quad_degree(8);
  int n2 = fe_ndof(m, FE_P2), n1 = m->nv, off_phi = 2 * n2 + n1, nd = 0, g[NL], d[6];
  double K[NL * NL], Ks[NS * NS], Fs[NS], Kc[NC * NC], Fc[NC], F[NL], po[6], cl[6];
  fe_elem E;
  double corr = ch_volume_correction(CP);
  asm_zero(c->L->sys);
  memset(c->L->b, 0, sizeof(double) * (size_t)c->L->sys->n);
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) po[i] = phi_old[d[i]], cl[i] = fl->f[FIELD_C][d[i]];
    stokes_element(SP, m, &E, po, Ks, Fs);
    ch_element(CP, &E, po, NULL, NULL, NULL, CP->corr_tri ? CP->corr_tri[t] : corr, Kc, Fc);
    memset(K, 0, sizeof K);
    for (int i = 0; i < NS; i++) {
      memcpy(K + i * NL, Ks + i * NS, sizeof(double) * NS);
      F[i] = Fs[i];
    }
    for (int i = 0; i < NC; i++) {
      memcpy(K + (NS + i) * NL + NS, Kc + i * NC, sizeof(double) * NC);
      F[NS + i] = Fc[i];
    }
    for (int k = 0; k < E.nq; k++) {
      double s = active ? sforce_sigma(fe_eval(&E, FE_P2, cl, k)) : 1.0;
      coupling(CP, &E, k, po, sforce_capillary(Pe, s), K);
    }
    asm_add(c->L->sys, t, K);
    asm_local_dofs(c->L->sys, t, g);
    for (int i = 0; i < NL; i++) c->L->b[g[i]] += F[i];
  }
  PF_TRY(stokes_boundary(m, SP, c->L->b, c->idx, c->val, &nd));
  int pin = nd > 0 && c->idx[nd - 1] == 2 * n2;
  PF_TRY(asm_dirichlet(c->L->sys, nd, c->idx, c->val, c->L->b));
  PF_TRY(ch_wall_impose(CP, m, c->L->sys, off_phi, c->L->b));
  asm_lu_set_reuse(c->L, &SP->reuse);
  PF_TRY(asm_lu_solve(c->L, "coupled_step"));
  if (pin) stokes_pressure_zero_mean(m, c->L->x + 2 * n2);
  memcpy(fl->f[FIELD_UZ], c->L->x, sizeof(double) * (size_t)n2);
  memcpy(fl->f[FIELD_UR], c->L->x + n2, sizeof(double) * (size_t)n2);
  memcpy(fl->p, c->L->x + 2 * n2, sizeof(double) * (size_t)n1);
  memcpy(fl->f[FIELD_PHI], c->L->x + off_phi, sizeof(double) * (size_t)n2);
  memcpy(fl->f[FIELD_MU], c->L->x + off_phi + n2, sizeof(double) * (size_t)n2);
done:
  return st;
}

const asm_solve_info *coupled_last_solve(const coupled *c) { return &c->L->last; }
const lin_stats *coupled_lin_stats(const coupled *c) { return lin_lu_stats(c->L->lu); }
