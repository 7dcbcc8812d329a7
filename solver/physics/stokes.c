#include "stokes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pf_util.h"
#include "saddle.h"
#include "surface_force.h"

#define NL 15 /* local unknowns: u_z 0..5, u_rho 6..11, p 12..14 */

struct stokes {
  const mesh *m;
  asm_lu *L;
  int *dir_idx;
  double *dir_val;
  int ndir, pin_pressure;
  asm_lift lift; /* the Dirichlet elimination of the last matrix, applied to its right-hand side */
  double t_matrix;
  stokes_timing tm;
  /* stokes_solver = block (saddle.h): settings of the last assembly, the 1/eta-weighted lumped
   * pressure mass (inverted to D), the factor's state, the last solve's iterations */
  struct {
    int on, refactor_its, last_its, failed, fresh;
    double tol, t_fresh;
    saddle *sd;
    double *D;
    char *pinned;
  } blk;
  /* capstab's increment form: the stabilisation applied to u_old, summed with the matrix (the
   * same element matrices) and added by stokes_assemble_rhs; has_cap_rhs: the last matrix had it */
  double *cap_rhs;
  int has_cap_rhs;
  /* the parts of each element matrix that depend on the mesh alone (stokes_assemble_matrix): the
   * friction's u_z block (36 values per triangle) and the pressure coupling B (36: 12 velocity
   * rows x 3 pressure columns; B' is the same numbers), computed at the first assembly on this
   * mesh with the same arithmetic, so every later matrix is bitwise the one computed in full;
   * kept for the friction parameters it was made with */
  struct {
    double *v;
    int ready;
    double fric_left, fric_right, fric_layer;
    int fric_sampled;
  } stat;
};

#define STAT_PER_ELEM 72

/* FGMRES cycle length and iteration limit of the block solve: a fresh factor takes about 26
 * iterations to tol 1e-6 and 40 to 1e-9 (bench/bench_stokes_schur.c) */
#define BLOCK_RESTART 60
#define BLOCK_MAX_ITS 300

void stokes_params_default(stokes_params *P)
{
  memset(P, 0, sizeof *P);
  P->eta_in = P->eta_out_left = P->eta_out_right = 1.0;
  P->nu = 1.0;
  P->grad_cut = 1e-4;
  P->fric_layer = 0.05;
  P->bc[MESH_AXIS].type = STOKES_BC_AXIS;
  P->bc[MESH_WALL].type = STOKES_BC_NOSLIP;
  P->bc[MESH_LEFT].type = STOKES_BC_OPEN;
  P->bc[MESH_RIGHT].type = STOKES_BC_OPEN;
}

int stokes_create(const mesh *m, lin_ordering ord, stokes **out)
{
  int st = PF_OK;
  stokes *S = NULL;
  const fe_order order[3] = {FE_P2, FE_P2, FE_P1};
  *out = NULL;
  PF_CALLOC(S, 1);
  S->m = m;
  PF_TRY(asm_lu_create(m, 3, order, ord, 1, &S->L));
  PF_ALLOC(S->dir_idx, 2 * fe_ndof(m, FE_P2) + 1);
  PF_ALLOC(S->dir_val, 2 * fe_ndof(m, FE_P2) + 1);
  *out = S;
  S = NULL;
done:
  stokes_destroy(&S);
  return st;
}

void stokes_destroy(stokes **S)
{
  if (!S || !*S) return;
  asm_lu_destroy(&(*S)->L);
  asm_lift_free(&(*S)->lift);
  saddle_destroy(&(*S)->blk.sd);
  free((*S)->blk.D);
  free((*S)->blk.pinned);
  free((*S)->cap_rhs);
  free((*S)->stat.v);
  free((*S)->dir_idx);
  free((*S)->dir_val);
  free(*S);
  *S = NULL;
}

static double viscosity(const stokes_params *P, const mesh *m, const double *x, double phi)
{
  if (P->eta_fn) return P->eta_fn(x, phi, P->eta_ctx);
  double s = (x[0] - m->geo.z0) / (m->geo.z1 - m->geo.z0);
  double eta0 = P->eta_out_left + s * (P->eta_out_right - P->eta_out_left);
  return (1.0 - phi) * eta0 + phi * P->eta_in;
}

/* Friction coefficient k(z), linear from the left end to the right end of the channel. */
static double friction(const stokes_params *P, const mesh *m, double z)
{
  double s = (z - m->geo.z0) / (m->geo.z1 - m->geo.z0);
  return P->fric_left + s * (P->fric_right - P->fric_left);
}

/* g = d - (normal distance to the wall line rho = R(z)), affine in (z, rho): the friction
 * layer is g >= 0 (decisions 19: thickness measured normal to the wall, cos of the slant). */
static double layer_g(const stokes_params *P, const mesh *m, const double *x)
{
  double ca = cos(m->geo.slant_deg * PF_PI / 180.0);
  return P->fric_layer - (mesh_wall_radius(&m->geo, x[0]) - x[1]) * ca;
}

/* int chi_wall k(z) u_z w_z rho dA on triangle t, added to the u_z block of K (friction acts on
 * the axial component only, paper: f = -chi k (u . e_z) e_z).  The layer boundary is a straight
 * line, so the triangle's part in the layer is a polygon (fe_clip_reference); a degree-6 rule on
 * each of its sub-triangles integrates k rho phi_i phi_j (degree 1 + 1 + 4) exactly.  fric_sampled:
 * chi_wall sampled at the points of Ea, the element's assembly rule (model.friction_rule; with the
 * layer measured normal to the wall, so that in a straight channel it is the rule before
 * decisions 19, which took R(z) - rho <= d). */
static void friction_matrix(const stokes_params *P, const mesh *m, const fe_elem *Ea, double *K)
{
  if (P->fric_left == 0 && P->fric_right == 0) return;
  if (P->fric_sampled) { /* the rule before decisions 19: chi_wall at the assembly's points */
    for (int k = 0; k < Ea->nq; k++) {
      if (layer_g(P, m, Ea->x[k]) < 0) continue;
      double wk = Ea->w[k] * friction(P, m, Ea->x[k][0]);
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) K[i * NL + j] += wk * Ea->p2[k][i] * Ea->p2[k][j];
    }
    return;
  }
  int t = Ea->t;
  double g[3], poly[4][2];
  for (int i = 0; i < 3; i++) g[i] = layer_g(P, m, m->x + 2 * m->tv[3 * t + i]);
  int n = fe_clip_reference(g, poly);
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  for (int s = 1; s + 1 < n; s++) {
    const double sub[3][2] = {{poly[0][0], poly[0][1]}, {poly[s][0], poly[s][1]}, {poly[s + 1][0], poly[s + 1][1]}};
    fe_elem_eval_sub(m, t, q, sub, &E);
    for (int k = 0; k < E.nq; k++) {
      double wk = E.w[k] * friction(P, m, E.x[k][0]);
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) K[i * NL + j] += wk * E.p2[k][i] * E.p2[k][j];
    }
  }
}

/* Element matrix of the bulk Stokes operator, friction and surface viscosity.  The velocity
 * block (12 x 12) is symmetric: its upper triangle is summed over the quadrature points and
 * copied to the lower one at the end. */
/* The capillary stabilisation's element matrix (stokes_params.capstab) added into the velocity
 * block of K (upper triangle; element_matrix mirrors it): at each point with |grad phi| above
 * grad_cut, coef sigma(c) w |grad phi| [ (P g_i).(P g_j) delta_cc' + (phi_i / rho)(phi_j / rho) for
 * c = c' = rho ]. */
static void capstab_matrix(const stokes_params *P, const fe_elem *E, const double *phil, const double *cl, double *K)
{
  for (int q = 0; q < E->nq; q++) {
    double gphi[2];
    fe_eval_grad(E, FE_P2, phil, q, gphi);
    double ng = sqrt(gphi[0] * gphi[0] + gphi[1] * gphi[1]);
    if (ng <= P->grad_cut) continue;
    double cq = cl ? fe_eval(E, FE_P2, cl, q) : 1.0, n[2] = {gphi[0] / ng, gphi[1] / ng};
    double sig = cl ? sforce_sigma(cq) : 1.0;
    double wc = P->capstab.coef * sig * E->w[q] * ng, rho = E->x[q][1], pg[6][2];
    double wm = cl ? P->capstab.mcoef * cq * sforce_dsigma(cq) * E->w[q] * ng : 0.0;
    for (int i = 0; i < 6; i++) {
      const double *g = E->dp2[q][i];
      double gn = g[0] * n[0] + g[1] * n[1];
      pg[i][0] = g[0] - gn * n[0];
      pg[i][1] = g[1] - gn * n[1];
    }
    for (int i = 0; i < 6; i++)
      for (int j = i; j < 6; j++) {
        double a = wc * (pg[i][0] * pg[j][0] + pg[i][1] * pg[j][1]);
        K[i * NL + j] += a;
        K[(6 + i) * NL + 6 + j] += a + wc * E->p2[q][i] * E->p2[q][j] / (rho * rho);
      }
    if (wm == 0) continue;
    double dv[12]; /* div_s of each basis function: (P g)_c, plus the hoop phi / rho for rho */
    for (int i = 0; i < 6; i++) dv[i] = pg[i][0], dv[6 + i] = pg[i][1] + E->p2[q][i] / rho;
    for (int a = 0; a < 12; a++)
      for (int b = a; b < 12; b++) K[a * NL + b] += wm * dv[a] * dv[b];
  }
}

/* Ml (may be NULL): the block solver's 1/eta-weighted lumped pressure mass of the element; Ks (may
 * be NULL): the capillary stabilisation's part of K on its own, full (both triangles). */
/* stat (may be NULL): the element's 72 mesh-only values (struct stokes, stat): stat_ready 1: taken
 * from it instead of computed; 0: computed and stored into it. */
static void element_matrix(const stokes_params *P, const mesh *m, const fe_elem *E, const double *phil, double *K,
                           double *Ml, double *Ks, double *stat, int stat_ready)
{
  memset(K, 0, sizeof(double) * NL * NL);
  if (Ml) Ml[0] = Ml[1] = Ml[2] = 0;
  int mesh_terms = !(stat && stat_ready); /* friction and B computed here, not taken from stat */
  if (mesh_terms) friction_matrix(P, m, E, K);
  else
    for (int i = 0; i < 6; i++) memcpy(K + i * NL, stat + 6 * i, sizeof(double) * 6);
  if (stat && !stat_ready)
    for (int i = 0; i < 6; i++) memcpy(stat + 6 * i, K + i * NL, sizeof(double) * 6);
  for (int q = 0; q < E->nq; q++) {
    double w = E->w[q], rho = E->x[q][1];
    double ph = phil ? fe_eval(E, FE_P2, phil, q) : 0.0;
    double eta = viscosity(P, m, E->x[q], ph), c = w * eta, h[6];
    if (Ml) /* the lumped pressure mass weighted with 1 / eta (the block solver's Schur complement) */
      for (int l = 0; l < 3; l++) Ml[l] += w * E->p1[q][l] / eta;
    for (int i = 0; i < 6; i++) h[i] = E->p2[q][i] / rho;
    for (int i = 0; i < 6; i++) {
      const double *gi = E->dp2[q][i];
      double *Kz = K + i * NL, *Kr = K + (6 + i) * NL + 6;
      for (int j = i; j < 6; j++) {
        const double *gj = E->dp2[q][j];
        Kz[j] += c * (2 * gi[0] * gj[0] + gi[1] * gj[1]);
        Kr[j] += c * (2 * gi[1] * gj[1] + gi[0] * gj[0] + 2 * h[i] * h[j]);
      }
      for (int j = 0; j < 6; j++) Kz[6 + j] += c * gi[1] * E->dp2[q][j][0];
      for (int l = 0; mesh_terms && l < 3; l++) {
        double pl = E->p1[q][l];
        double bz = -w * pl * gi[0], br = -w * pl * (gi[1] + h[i]);
        K[i * NL + 12 + l] += bz;
        K[(6 + i) * NL + 12 + l] += br;
        K[(12 + l) * NL + i] += bz;
        K[(12 + l) * NL + 6 + i] += br;
      }
    }
    if (!phil) continue;
    double gphi[2];
    fe_eval_grad(E, FE_P2, phil, q, gphi);
    double ng = sqrt(gphi[0] * gphi[0] + gphi[1] * gphi[1]);
    if (ng <= P->grad_cut) continue;
    /* In the meridional plane the tangential projector is rank one, I - n n' = t t' with
     * t = (-n_rho, n_z), so P D P = (t' D t) t t' for the in-plane symmetric gradient D of a basis
     * function, and with s = t' D t and h its hoop entry (P_phiphi = 1):
     *   P : D = s + h,   (P D P) : D' + h h' = s s' + h h'.
     * For phi_i e_z, s = t_z (t . grad phi_i); for phi_i e_rho, s = t_rho (t . grad phi_i). */
    double tz = -gphi[1] / ng, tr = gphi[0] / ng, sv[12], hv[12], ev[12];
    for (int i = 0; i < 6; i++) {
      const double *g = E->dp2[q][i];
      double tg = tz * g[0] + tr * g[1];
      sv[i] = tz * tg;
      hv[i] = 0;
      sv[6 + i] = tr * tg;
      hv[6 + i] = E->p2[q][i] / rho;
    }
    for (int a = 0; a < 12; a++) ev[a] = sv[a] + hv[a];
    double ws = w * ng, wt = ws * (1 - P->nu), wp = 2 * ws * P->nu;
    for (int a = 0; a < 12; a++) {
      double ta = wt * ev[a], pa = wp * sv[a], ha = wp * hv[a];
      double *Ka = K + a * NL;
      for (int b = a; b < 12; b++) Ka[b] += ta * ev[b] + pa * sv[b] + ha * hv[b];
    }
  }
  if (Ks) memset(Ks, 0, sizeof(double) * NL * NL);
  if (phil && (P->capstab.coef > 0 || P->capstab.mcoef != 0)) {
    double cl[6], Kc[NL * NL];
    if (P->capstab.c) {
      int d[6];
      fe_dofs(m, FE_P2, E->t, d);
      for (int i = 0; i < 6; i++) cl[i] = P->capstab.c[d[i]];
    }
    double *T = Ks ? Ks : Kc;
    if (!Ks) memset(Kc, 0, sizeof Kc);
    capstab_matrix(P, E, phil, P->capstab.c ? cl : NULL, T);
    for (int a = 0; a < 12; a++)
      for (int b = a; b < 12; b++) K[a * NL + b] += T[a * NL + b];
    if (Ks)
      for (int a = 0; a < 12; a++)
        for (int b = a + 1; b < 12; b++) Ks[b * NL + a] = Ks[a * NL + b];
  }
  for (int a = 0; a < 12; a++)
    for (int b = a + 1; b < 12; b++) K[b * NL + a] = K[a * NL + b];
  if (!stat) return;
  double *B = stat + 36; /* B[3 a + l] = K[a][12 + l] = K[12 + l][a] */
  for (int a = 0; a < 12; a++)
    for (int l = 0; l < 3; l++) {
      if (stat_ready) K[a * NL + 12 + l] = K[(12 + l) * NL + a] = B[3 * a + l];
      else B[3 * a + l] = K[a * NL + 12 + l];
    }
}

static void element_rhs(const stokes_params *P, const fe_elem *E, double *F)
{
  memset(F, 0, sizeof(double) * NL);
  if (!P->force) return;
  for (int q = 0; q < E->nq; q++) {
    double f[2];
    P->force(E, q, f, P->force_ctx);
    for (int i = 0; i < 6; i++) {
      F[i] += E->w[q] * f[0] * E->p2[q][i];
      F[6 + i] += E->w[q] * f[1] * E->p2[q][i];
    }
  }
}

/* Outward unit normal of a boundary edge of an end (left/right); walls and axis are not
 * traction boundaries in the channel scenes, so the normal comes from the edge direction and
 * the adjacent vertex orientation is not needed: for label-free manufactured cases the caller
 * gives the traction vector itself. */
static void end_normal(int label, double *n)
{
  n[0] = label == MESH_LEFT ? -1.0 : 1.0;
  n[1] = 0.0;
}

/* Natural boundary terms: int t.w rho ds over edges with label `lab`. */
static void boundary_traction(const mesh *m, const stokes_bc *bc, int lab, double *b)
{
  double s[4], ws[4];
  fe_gauss_line(4, s, ws);
  int nv = m->nv, n2 = nv + m->ne;
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != lab) continue;
    int va = m->ev[2 * e], vb = m->ev[2 * e + 1];
    const double *xa = m->x + 2 * va, *xb = m->x + 2 * vb;
    double len = hypot(xb[0] - xa[0], xb[1] - xa[1]);
    int dof[3];
    fe_edge_dofs(m, e, dof);
    for (int q = 0; q < 4; q++) {
      double t = s[q], x[2] = {xa[0] + t * (xb[0] - xa[0]), xa[1] + t * (xb[1] - xa[1])};
      double N[3] = {(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)};
      double tr[2];
      if (bc->type == STOKES_BC_TRACTION) {
        bc->fn(x, tr, bc->ctx);
      } else { /* OPEN / PRESSURE: -p n;  PARALLEL: normal part only, the tangential one is u_rho = 0 */
        double n[2];
        end_normal(lab, n);
        tr[0] = -bc->value * n[0];
        tr[1] = -bc->value * n[1];
      }
      double wq = ws[q] * len * x[1];
      for (int k = 0; k < 3; k++) {
        b[dof[k]] += wq * tr[0] * N[k];
        b[n2 + dof[k]] += wq * tr[1] * N[k];
      }
    }
  }
}

/* Collect Dirichlet values of the velocity: mark[d] = 1 when set (later labels overwrite). */
static void boundary_dirichlet(const mesh *m, const stokes_bc *bc, int lab, char *mark, double *val)
{
  int nv = m->nv, n2 = nv + m->ne;
  int fix_z = bc->type == STOKES_BC_NOSLIP || bc->type == STOKES_BC_INFLOW || bc->type == STOKES_BC_VELOCITY;
  int fix_r = fix_z || bc->type == STOKES_BC_AXIS || bc->type == STOKES_BC_PARALLEL;
  if (!fix_r) return;
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != lab) continue;
    int dof[3];
    fe_edge_dofs(m, e, dof);
    for (int k = 0; k < 3; k++) {
      double x[2], u[2] = {0, 0};
      fe_dof_coord(m, FE_P2, dof[k], x);
      if (bc->type == STOKES_BC_VELOCITY) {
        bc->fn(x, u, bc->ctx);
      } else if (bc->type == STOKES_BC_INFLOW) {
        double r = x[1] / mesh_wall_radius(&m->geo, x[0]);
        u[0] = 2 * bc->value * (1 - r * r);
      }
      if (fix_z) { mark[dof[k]] = 1; val[dof[k]] = u[0]; }
      mark[n2 + dof[k]] = 1;
      val[n2 + dof[k]] = u[1];
    }
  }
}

void stokes_element(const stokes_params *P, const mesh *m, const fe_elem *E, const double *phil, double *K, double *F)
{
  element_matrix(P, m, E, phil, K, NULL, NULL, NULL, 0);
  element_rhs(P, E, F);
}

int stokes_boundary(const mesh *m, const stokes_params *P, double *b, int *idx, double *val, int *nd)
{
  int st = PF_OK, n2 = fe_ndof(m, FE_P2), pressure_fixed = 0;
  char *mark = NULL;
  double *v = NULL;
  static const int order[] = {MESH_AXIS, MESH_LEFT, MESH_RIGHT, MESH_WALL};
  for (int k = 0; k < 4; k++) {
    int lab = order[k];
    stokes_bc_type ty = P->bc[lab].type;
    if (ty == STOKES_BC_OPEN || ty == STOKES_BC_PRESSURE || ty == STOKES_BC_PARALLEL || ty == STOKES_BC_TRACTION) {
      if (b) boundary_traction(m, &P->bc[lab], lab, b);
      pressure_fixed = 1;
    }
  }
  PF_CALLOC(mark, 2 * n2);
  PF_ALLOC(v, 2 * n2);
  for (int k = 0; k < 4; k++) boundary_dirichlet(m, &P->bc[order[k]], order[k], mark, v);
  *nd = 0;
  for (int i = 0; i < 2 * n2; i++)
    if (mark[i]) idx[*nd] = i, val[(*nd)++] = v[i];
  if (!pressure_fixed) idx[*nd] = 2 * n2, val[(*nd)++] = 0.0; /* pressure at vertex 0 */
done:
  free(mark);
  free(v);
  return st;
}

void stokes_pressure_zero_mean(const mesh *m, double *p)
{
  const fe_quad *q = fe_quad_degree(2);
  fe_elem E;
  double ip = 0, vol = 0, pl[3];
  int d[3];
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P1, t, d);
    for (int i = 0; i < 3; i++) pl[i] = p[d[i]];
    for (int k = 0; k < E.nq; k++) {
      ip += E.w[k] * fe_eval(&E, FE_P1, pl, k);
      vol += E.w[k];
    }
  }
  for (int i = 0; i < m->nv; i++) p[i] -= ip / vol;
}

int stokes_assemble_matrix(stokes *S, const stokes_params *P, const double *phi)
{
  int st = PF_OK;
  asm_lu_set_reuse(S->L, &P->reuse);
  const mesh *m = S->m;
  const fe_quad *q = fe_quad_degree(8);
  int n2 = fe_ndof(m, FE_P2);
  double K[NL * NL], phil[6], Ml[3], Ks[NL * NL];
  fe_elem E;
  double t0 = pf_time();
  asm_zero(S->L->sys);
  S->has_cap_rhs = phi && (P->capstab.coef > 0 || P->capstab.mcoef != 0) && P->capstab.u_old_z;
  if (S->has_cap_rhs && !S->cap_rhs) PF_ALLOC(S->cap_rhs, S->L->sys->n);
  if (S->has_cap_rhs) memset(S->cap_rhs, 0, sizeof(double) * (size_t)S->L->sys->n);
  S->blk.on = P->block.on;
  S->blk.tol = P->block.tol;
  S->blk.refactor_its = P->block.refactor_its;
  if (S->blk.on && !S->blk.D) {
    PF_ALLOC(S->blk.D, m->nv);
    PF_CALLOC(S->blk.pinned, m->nv);
  }
  if (S->blk.on) memset(S->blk.D, 0, sizeof(double) * (size_t)m->nv);
  if (!S->stat.v) PF_ALLOC(S->stat.v, (size_t)STAT_PER_ELEM * (size_t)m->nt);
  if (S->stat.ready && (S->stat.fric_left != P->fric_left || S->stat.fric_right != P->fric_right ||
                        S->stat.fric_layer != P->fric_layer || S->stat.fric_sampled != P->fric_sampled))
    S->stat.ready = 0;
  int ready = S->stat.ready;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    if (phi) {
      int d[6];
      fe_dofs(m, FE_P2, t, d);
      for (int i = 0; i < 6; i++) phil[i] = phi[d[i]];
    }
    element_matrix(P, m, &E, phi ? phil : NULL, K, S->blk.on ? Ml : NULL, S->has_cap_rhs ? Ks : NULL,
                   S->stat.v + (size_t)STAT_PER_ELEM * (size_t)t, ready);
    asm_add(S->L->sys, t, K);
    if (S->has_cap_rhs) { /* the increment form's right-hand side: Ks u_old */
      int g[NL], d[6];
      double uo[12];
      fe_dofs(m, FE_P2, t, d);
      for (int i = 0; i < 6; i++) uo[i] = P->capstab.u_old_z[d[i]], uo[6 + i] = P->capstab.u_old_rho[d[i]];
      asm_local_dofs(S->L->sys, t, g);
      for (int a = 0; a < 12; a++) {
        double s = 0;
        for (int b = 0; b < 12; b++) s += Ks[a * NL + b] * uo[b];
        S->cap_rhs[g[a]] += s;
      }
    }
    if (S->blk.on) {
      int d[3];
      fe_dofs(m, FE_P1, t, d);
      for (int l = 0; l < 3; l++) S->blk.D[d[l]] += Ml[l];
    }
  }
  S->stat.ready = 1;
  S->stat.fric_left = P->fric_left;
  S->stat.fric_right = P->fric_right;
  S->stat.fric_layer = P->fric_layer;
  S->stat.fric_sampled = P->fric_sampled;
  if (S->blk.on)
    for (int i = 0; i < m->nv; i++) S->blk.D[i] = 1.0 / S->blk.D[i];
  PF_TRY(stokes_boundary(m, P, NULL, S->dir_idx, S->dir_val, &S->ndir));
  S->pin_pressure = S->ndir > 0 && S->dir_idx[S->ndir - 1] == 2 * n2;
  PF_TRY(asm_dirichlet_matrix(S->L->sys, S->ndir, S->dir_idx, S->dir_val, &S->lift));
  if (S->blk.on) S->blk.pinned[0] = (char)S->pin_pressure; /* the pinned pressure is vertex 0's */
  S->t_matrix = pf_time() - t0;
done:
  return st;
}

int stokes_assemble_rhs(stokes *S, const stokes_params *P)
{
  int st = PF_OK;
  const mesh *m = S->m;
  const fe_quad *q = fe_quad_degree(8);
  int n = S->L->sys->n, g[NL], nd;
  double F[NL];
  fe_elem E;
  double t0 = pf_time();
  memset(S->L->b, 0, sizeof(double) * (size_t)n);
  for (int t = 0; P->force && t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    element_rhs(P, &E, F);
    asm_local_dofs(S->L->sys, t, g);
    for (int i = 0; i < NL; i++) S->L->b[g[i]] += F[i];
  }
  if (S->has_cap_rhs) /* the increment form (stokes_assemble_matrix) */
    for (int i = 0; i < n; i++) S->L->b[i] += S->cap_rhs[i];
  PF_TRY(stokes_boundary(m, P, S->L->b, S->dir_idx, S->dir_val, &nd));
  asm_dirichlet_rhs(&S->lift, S->L->b);
  S->tm.assemble = S->t_matrix + pf_time() - t0;
done:
  return st;
}

int stokes_assemble(stokes *S, const stokes_params *P, const double *phi)
{
  int st = PF_OK;
  PF_TRY(stokes_assemble_matrix(S, P, phi));
  PF_TRY(stokes_assemble_rhs(S, P));
done:
  return st;
}

/* The block solver factorises the velocity block when it has no factor for this mesh, when the
 * last solve failed or took more than refactor_its iterations. */
static int block_needs_factor(const stokes *S)
{
  return !S->blk.sd || !saddle_factored(S->blk.sd) || S->blk.failed || S->blk.last_its > S->blk.refactor_its;
}

static int block_factor(stokes *S)
{
  int st = PF_OK;
  double t0 = pf_time();
  int n2 = fe_ndof(S->m, FE_P2);
  if (!S->blk.sd) PF_TRY(saddle_create(S->L->sys->A, 2 * n2, BLOCK_RESTART, &S->blk.sd));
  PF_TRY(saddle_factor(S->blk.sd, S->L->sys->A));
  S->blk.failed = 0;
  S->blk.last_its = 0;
  S->blk.fresh = 1;
  S->blk.t_fresh = pf_time() - t0;
done:
  return st;
}

int stokes_factor(stokes *S)
{
  if (!S->blk.on) return asm_lu_factor(S->L);
  return block_needs_factor(S) ? block_factor(S) : PF_OK;
}

/* x = K \ b by the block solver (stokes_solver = block): FGMRES from the first guess in L->x
 * (stokes_solve puts the fields' u and p there: the last solution, transferred on a new mesh),
 * with the factor of an earlier step where it still serves; a fresh factor and a second attempt
 * when the first fails; UMFPACK if that fails too (an ill-conditioned system the
 * preconditioner does not reach: counted as a factorisation, never silent). */
static int block_solve(stokes *S)
{
  int st = PF_OK;
  asm_lu *L = S->L;
  double t0 = pf_time(), t_inside = 0; /* t_inside: factorisations within this call */
  L->last = (asm_solve_info){0, 0, 0, 0};
  if (!S->blk.fresh && block_needs_factor(S)) {
    PF_TRY(block_factor(S));
    t_inside = S->blk.t_fresh;
  }
  if (S->blk.fresh) L->last.factored = 1, L->last.t_factor = S->blk.t_fresh; /* here or in stokes_factor */
  S->blk.fresh = 0;
  saddle_set_schur(S->blk.sd, S->blk.D, S->blk.pinned);
  krylov_report rep = {0, 0};
  int its = 0, ok = saddle_solve(S->blk.sd, L->sys->A, L->b, L->x, S->blk.tol, BLOCK_MAX_ITS, &rep) == PF_OK;
  its += rep.its;
  if (!ok && !L->last.factored) { /* an old factor: a fresh one, from the iterate reached */
    pf_error_clear();
    double t1 = pf_time();
    PF_TRY(block_factor(S));
    S->blk.fresh = 0;
    L->last.factored = 1;
    L->last.t_factor += pf_time() - t1;
    t_inside += pf_time() - t1;
    ok = saddle_solve(S->blk.sd, L->sys->A, L->b, L->x, S->blk.tol, BLOCK_MAX_ITS, &rep) == PF_OK;
    its += rep.its;
  }
  if (!ok) { /* the direct solve */
    pf_error_clear();
    double t1 = pf_time();
    PF_TRY(lin_lu_factor(L->lu, L->sys->A));
    L->last.t_factor += pf_time() - t1;
    t_inside += pf_time() - t1;
    L->last.factored++;
    PF_TRY(lin_lu_solve(L->lu, L->sys->A, L->b, L->x));
    S->blk.failed = 1;
  } else {
    S->blk.failed = 0;
  }
  S->blk.last_its = its;
  L->last.its = its;
  L->last.t_solve = pf_time() - t0 - t_inside;
  for (int i = 0; i < L->sys->n; i++)
    PF_CHECK(isfinite(L->x[i]), PF_ERR_NUMERIC, "stokes_solve: non-finite solution at unknown %d", i);
done:
  return st;
}

int stokes_solve(stokes *S, double *u_z, double *u_rho, double *p)
{
  int st = PF_OK;
  const mesh *m = S->m;
  int n2 = fe_ndof(m, FE_P2), n1 = m->nv;
  if (S->blk.on) { /* the first guess: the fields as they stand (a checkpoint keeps them) */
    memcpy(S->L->x, u_z, sizeof(double) * (size_t)n2);
    memcpy(S->L->x + n2, u_rho, sizeof(double) * (size_t)n2);
    memcpy(S->L->x + 2 * n2, p, sizeof(double) * (size_t)n1);
    PF_TRY(block_solve(S));
  }
  else PF_TRY(asm_lu_solve(S->L, "stokes_solve"));
  const lin_stats *ls = S->blk.on ? saddle_stats(S->blk.sd) : lin_lu_stats(S->L->lu);
  const asm_solve_info *li = &S->L->last;
  S->tm.symbolic = li->factored ? ls->t_symbolic : 0;
  S->tm.numeric = li->factored ? li->t_factor - ls->t_symbolic : 0;
  S->tm.solve = li->t_solve;
  if (S->pin_pressure) stokes_pressure_zero_mean(m, S->L->x + 2 * n2);
  memcpy(u_z, S->L->x, sizeof(double) * (size_t)n2);
  memcpy(u_rho, S->L->x + n2, sizeof(double) * (size_t)n2);
  memcpy(p, S->L->x + 2 * n2, sizeof(double) * (size_t)n1);
done:
  return st;
}

const stokes_timing *stokes_timings(const stokes *S) { return &S->tm; }
const asm_solve_info *stokes_last_solve(const stokes *S) { return &S->L->last; }
const asm_system *stokes_system(const stokes *S) { return S->L->sys; }
const double *stokes_rhs(const stokes *S) { return S->L->b; }
int stokes_ndof(const stokes *S) { return S->L->sys->n; }

void stokes_div_norm(const mesh *m, const double *u_z, const double *u_rho, double *div_l2, double *grad_l2)
{
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  int d[6];
  double uz[6], ur[6], sd = 0, sg = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) uz[i] = u_z[d[i]], ur[i] = u_rho[d[i]];
    for (int k = 0; k < E.nq; k++) {
      double gz[2], gr[2], r = E.x[k][1], urq = fe_eval(&E, FE_P2, ur, k);
      fe_eval_grad(&E, FE_P2, uz, k, gz);
      fe_eval_grad(&E, FE_P2, ur, k, gr);
      double div = gz[0] + gr[1] + urq / r;
      sd += E.w[k] * div * div;
      sg += E.w[k] * (gz[0] * gz[0] + gz[1] * gz[1] + gr[0] * gr[0] + gr[1] * gr[1] + urq * urq / (r * r));
    }
  }
  *div_l2 = sqrt(sd);
  *grad_l2 = sqrt(sg);
}

double stokes_viscosity(const stokes_params *P, const mesh *m, const double *x, double phi)
{
  return viscosity(P, m, x, phi);
}
