#include "fe.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdatomic.h>
#include <string.h>

#include "pf_util.h"

void fe_gauss_line(int m, double *s, double *w)
{
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc((size_t)m);
  for (int i = 0; i < m; i++) gsl_integration_glfixed_point(0.0, 1.0, (size_t)i, s + i, w + i, t);
  gsl_integration_glfixed_table_free(t);
}

/* Map the unit square (a, b) to the triangle: x = a (1 - b), y = b, dx dy = (1 - b) da db.
 * A degree-d polynomial in (x, y) becomes degree d in a and d + 1 in b, so m Gauss points per
 * direction integrate degree 2m - 2 exactly. */
static void build_collapsed(int m, fe_quad *q)
{
  double s[8], w[8];
  fe_gauss_line(m, s, w);
  q->n = m * m;
  q->degree = 2 * m - 2;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) {
      int k = i * m + j;
      q->xi[k] = s[i] * (1.0 - s[j]);
      q->eta[k] = s[j];
      q->w[k] = w[i] * w[j] * (1.0 - s[j]);
    }
}

/* The collapsed rules and, for each, the reference P1 and P2 values and the P2 gradients at its
 * points: the same for every triangle, so fe_elem_eval looks them up instead of evaluating the
 * basis per triangle (bitwise the values fe_basis and fe_basis_grad give). */
static fe_quad rules[9 + 4]; /* 1..8: collapsed, m points per direction; 9..12: symmetric (below) */
/* set (release) once rule m and its tables are complete: a reader that sees it (acquire) sees
 * them, so only the first use of a rule takes the lock (once per triangle and assembly before;
 * no measurable cost either way, notes/2026-12-24-performance-9.md) */
static atomic_int ready[9 + 4];
static double ref_p1[9 + 4][FE_MAXQ][3], ref_p2[9 + 4][FE_MAXQ][6], ref_g2[9 + 4][FE_MAXQ][6][2];

/* The symmetric rules of Dunavant (1985, Int. J. Numer. Meth. Eng. 21, 1129-1148) of degree 2, 4,
 * 6 and 8 with 3, 6, 12 and 16 points (against 4, 9, 16 and 25 for the collapsed rules of the
 * same degree), all points inside, all weights positive.  Each orbit: weight (of the unit
 * triangle's area 1/2 taken as 1) and barycentric coordinates (a, b, 1 - a - b); a = b gives the
 * three points of a median, a = b = 1/3 the centroid, otherwise six permutations. */
typedef struct {
  double w, a, b;
} sym_orbit;
static const sym_orbit sym2[] = {{1.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0}};
static const sym_orbit sym4[] = {{0.223381589678011, 0.445948490915965, 0.445948490915965},
                                 {0.109951743655322, 0.091576213509771, 0.091576213509771}};
static const sym_orbit sym6[] = {{0.116786275726379, 0.249286745170910, 0.249286745170910},
                                 {0.050844906370207, 0.063089014491502, 0.063089014491502},
                                 {0.082851075618374, 0.053145049844817, 0.310352451033784}};
static const sym_orbit sym8[] = {{0.144315607677787, 1.0 / 3.0, 1.0 / 3.0},
                                 {0.095091634267285, 0.459292588292723, 0.459292588292723},
                                 {0.103217370534718, 0.170569307751760, 0.170569307751760},
                                 {0.032458497623198, 0.050547228317031, 0.050547228317031},
                                 {0.027230314174435, 0.008394777409958, 0.263112829634638}};

static void build_symmetric(int k, fe_quad *q)
{
  static const sym_orbit *const orb[4] = {sym2, sym4, sym6, sym8};
  static const int norb[4] = {1, 2, 3, 5};
  int n = 0;
  for (int o = 0; o < norb[k]; o++) {
    double w = orb[k][o].w / 2, a = orb[k][o].a, b = orb[k][o].b, c = 1 - a - b, p[6][2];
    int np;
    if (a == b && fabs(a - 1.0 / 3.0) < 1e-15) np = 1, p[0][0] = a, p[0][1] = b; /* the centroid */
    else if (a == b) {
      np = 3;
      p[0][0] = a, p[0][1] = a;
      p[1][0] = a, p[1][1] = c;
      p[2][0] = c, p[2][1] = a;
    } else {
      np = 6;
      const double v[3] = {a, b, c};
      for (int i = 0, j = 0; i < 3; i++)
        for (int l = 0; l < 3; l++)
          if (l != i) p[j][0] = v[i], p[j][1] = v[l], j++;
    }
    for (int i = 0; i < np; i++, n++) q->xi[n] = p[i][0], q->eta[n] = p[i][1], q->w[n] = w;
  }
  q->n = n;
  q->degree = 2 * (k + 1);
}

static const fe_quad *rule_built(int m)
{
  if (atomic_load_explicit(&ready[m], memory_order_acquire)) return &rules[m];
  /* built once, on first use; the step may assemble on two threads at once (solver/step/step.c) */
#ifdef _OPENMP
#pragma omp critical(fe_quad_rules)
#endif
  if (!atomic_load_explicit(&ready[m], memory_order_relaxed)) {
    if (m <= 8) build_collapsed(m, &rules[m]);
    else build_symmetric(m - 9, &rules[m]);
    for (int i = 0; i < rules[m].n; i++) {
      fe_basis(FE_P1, rules[m].xi[i], rules[m].eta[i], ref_p1[m][i]);
      fe_basis(FE_P2, rules[m].xi[i], rules[m].eta[i], ref_p2[m][i]);
      fe_basis_grad(FE_P2, rules[m].xi[i], rules[m].eta[i], ref_g2[m][i]);
    }
    atomic_store_explicit(&ready[m], 1, memory_order_release);
  }
  return &rules[m];
}

const fe_quad *fe_quad_collapsed(int m) { return rule_built(m < 1 ? 1 : m > 8 ? 8 : m); }

const fe_quad *fe_quad_symmetric(int degree)
{
  int k = degree <= 2 ? 0 : (degree - 1) / 2; /* 2 -> 0, 3..4 -> 1, 5..6 -> 2, 7..8 -> 3 */
  return k <= 3 ? rule_built(9 + k) : NULL;
}

static atomic_int family; /* fe_quad_family: FE_QUAD_COLLAPSED (0) or FE_QUAD_SYMMETRIC */
void fe_quad_set_family(fe_quad_family f) { atomic_store(&family, (int)f); }
fe_quad_family fe_quad_get_family(void) { return (fe_quad_family)atomic_load(&family); }

/* The index of q among the tabulated rules (by its address), or -1 for a rule built elsewhere. */
static int rule_index(const fe_quad *q)
{
  for (int m = 1; m <= 12; m++)
    if (q == &rules[m]) return atomic_load_explicit(&ready[m], memory_order_acquire) ? m : -1;
  return -1;
}

const fe_quad *fe_quad_degree(int degree)
{
  if (atomic_load(&family) == FE_QUAD_SYMMETRIC && degree <= 8) return fe_quad_symmetric(degree);
  int m = (degree + 3) / 2;
  return fe_quad_collapsed(m < 1 ? 1 : m);
}

int fe_ndof_local(fe_order k) { return k == FE_P1 ? 3 : 6; }
int fe_ndof(const mesh *m, fe_order k) { return k == FE_P1 ? m->nv : m->nv + m->ne; }

void fe_edge_dofs(const mesh *m, int e, int dofs[3])
{
  dofs[0] = m->ev[2 * e];
  dofs[1] = m->ev[2 * e + 1];
  dofs[2] = m->nv + e;
}

void fe_dofs(const mesh *m, fe_order k, int t, int *dofs)
{
  for (int i = 0; i < 3; i++) dofs[i] = m->tv[3 * t + i];
  if (k == FE_P2)
    for (int i = 0; i < 3; i++) dofs[3 + i] = m->nv + m->te[3 * t + i];
}

void fe_dof_coord(const mesh *m, fe_order k, int i, double *x)
{
  (void)k;
  if (i < m->nv) {
    x[0] = m->x[2 * i];
    x[1] = m->x[2 * i + 1];
  } else {
    const int *e = m->ev + 2 * (i - m->nv);
    x[0] = 0.5 * (m->x[2 * e[0]] + m->x[2 * e[1]]);
    x[1] = 0.5 * (m->x[2 * e[0] + 1] + m->x[2 * e[1] + 1]);
  }
}

void fe_basis(fe_order k, double xi, double eta, double *v)
{
  double l0 = 1.0 - xi - eta, l1 = xi, l2 = eta;
  if (k == FE_P1) {
    v[0] = l0; v[1] = l1; v[2] = l2;
    return;
  }
  v[0] = l0 * (2 * l0 - 1);
  v[1] = l1 * (2 * l1 - 1);
  v[2] = l2 * (2 * l2 - 1);
  v[3] = 4 * l1 * l2;
  v[4] = 4 * l2 * l0;
  v[5] = 4 * l0 * l1;
}

void fe_basis_grad(fe_order k, double xi, double eta, double (*g)[2])
{
  /* grad l0 = (-1, -1), grad l1 = (1, 0), grad l2 = (0, 1) */
  static const double dl[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
  double l[3] = {1.0 - xi - eta, xi, eta};
  if (k == FE_P1) {
    for (int i = 0; i < 3; i++) g[i][0] = dl[i][0], g[i][1] = dl[i][1];
    return;
  }
  for (int i = 0; i < 3; i++)
    for (int d = 0; d < 2; d++) g[i][d] = (4 * l[i] - 1) * dl[i][d];
  for (int e = 0; e < 3; e++) {
    int a = (e + 1) % 3, b = (e + 2) % 3;
    for (int d = 0; d < 2; d++) g[3 + e][d] = 4 * (l[a] * dl[b][d] + l[b] * dl[a][d]);
  }
}

/* fe_elem_eval_sub; r >= 0: the reference basis from the tables of collapsed rule r (bitwise the
 * values fe_basis and fe_basis_grad give at its points; with the identity sub-map, which is exact,
 * the points are the rule's own). */
static void elem_eval(const mesh *m, int t, const fe_quad *q, const double sub[3][2], int r, fe_elem *E)
{
  const double *a = m->x + 2 * m->tv[3 * t], *b = m->x + 2 * m->tv[3 * t + 1], *c = m->x + 2 * m->tv[3 * t + 2];
  double J[2][2] = {{b[0] - a[0], c[0] - a[0]}, {b[1] - a[1], c[1] - a[1]}};
  double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  /* Ki = J^{-1}; physical gradients are J^{-T} times reference gradients: grad_d = sum_k Ki[k][d] g_k */
  double Ki[2][2] = {{J[1][1] / det, -J[0][1] / det}, {-J[1][0] / det, J[0][0] / det}};
  /* the sub-triangle's own affine map in reference coordinates: X = s0 + S (xi, eta) */
  double S[2][2] = {{sub[1][0] - sub[0][0], sub[2][0] - sub[0][0]}, {sub[1][1] - sub[0][1], sub[2][1] - sub[0][1]}};
  double dets = fabs(S[0][0] * S[1][1] - S[0][1] * S[1][0]);
  double g1[3][2], g2b[6][2];
  E->t = t;
  E->nq = q->n;
  E->area = 0.5 * fabs(det);
  fe_basis_grad(FE_P1, 0, 0, g1);
  for (int i = 0; i < q->n; i++) {
    double xi = sub[0][0] + S[0][0] * q->xi[i] + S[0][1] * q->eta[i];
    double eta = sub[0][1] + S[1][0] * q->xi[i] + S[1][1] * q->eta[i];
    E->x[i][0] = a[0] + J[0][0] * xi + J[0][1] * eta;
    E->x[i][1] = a[1] + J[1][0] * xi + J[1][1] * eta;
    E->wp[i] = q->w[i] * dets * fabs(det);
    E->w[i] = E->wp[i] * E->x[i][1];
    const double (*g2)[2] = g2b;
    if (r >= 0) {
      memcpy(E->p1[i], ref_p1[r][i], sizeof E->p1[i]);
      memcpy(E->p2[i], ref_p2[r][i], sizeof E->p2[i]);
      g2 = ref_g2[r][i];
    } else {
      fe_basis(FE_P1, xi, eta, E->p1[i]);
      fe_basis(FE_P2, xi, eta, E->p2[i]);
      fe_basis_grad(FE_P2, xi, eta, g2b);
    }
    for (int j = 0; j < 3; j++)
      for (int d = 0; d < 2; d++) E->dp1[i][j][d] = Ki[0][d] * g1[j][0] + Ki[1][d] * g1[j][1];
    for (int j = 0; j < 6; j++)
      for (int d = 0; d < 2; d++) E->dp2[i][j][d] = Ki[0][d] * g2[j][0] + Ki[1][d] * g2[j][1];
  }
}

void fe_elem_eval(const mesh *m, int t, const fe_quad *q, fe_elem *E)
{
  static const double whole[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  elem_eval(m, t, q, whole, rule_index(q), E);
}

void fe_elem_eval_sub(const mesh *m, int t, const fe_quad *q, const double sub[3][2], fe_elem *E)
{
  elem_eval(m, t, q, sub, -1, E);
}

/* Sutherland-Hodgman with one clipping line: walk the edges v_i -> v_{i+1}, keep the vertices
 * with g >= 0 and add the crossing of every edge whose ends lie on opposite sides.  Two kept
 * vertices give a quadrilateral, so the polygon never has more than 4 vertices. */
int fe_clip_reference(const double g[3], double poly[4][2])
{
  static const double v[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  int n = 0;
  for (int i = 0; i < 3; i++) {
    int j = (i + 1) % 3;
    if (g[i] >= 0) poly[n][0] = v[i][0], poly[n][1] = v[i][1], n++;
    if ((g[i] >= 0) != (g[j] >= 0)) {
      double s = g[i] / (g[i] - g[j]);
      poly[n][0] = v[i][0] + s * (v[j][0] - v[i][0]);
      poly[n][1] = v[i][1] + s * (v[j][1] - v[i][1]);
      n++;
    }
  }
  return n;
}

double fe_eval(const fe_elem *E, fe_order k, const double *ul, int q)
{
  double s = 0;
  if (k == FE_P1)
    for (int j = 0; j < 3; j++) s += E->p1[q][j] * ul[j];
  else
    for (int j = 0; j < 6; j++) s += E->p2[q][j] * ul[j];
  return s;
}

void fe_eval_grad(const fe_elem *E, fe_order k, const double *ul, int q, double *g)
{
  g[0] = g[1] = 0;
  int n = fe_ndof_local(k);
  for (int j = 0; j < n; j++) {
    const double *d = k == FE_P1 ? E->dp1[q][j] : E->dp2[q][j];
    g[0] += d[0] * ul[j];
    g[1] += d[1] * ul[j];
  }
}

void fe_interpolate(const mesh *m, fe_order k, double (*f)(const double *x, void *ctx), void *ctx, double *u)
{
  int n = fe_ndof(m, k);
  for (int i = 0; i < n; i++) {
    double x[2];
    fe_dof_coord(m, k, i, x);
    u[i] = f(x, ctx);
  }
}

void fe_error_norms(const mesh *m, fe_order k, const double *u, double (*f)(const double *x, void *ctx),
                    void (*grad)(const double *x, double *g, void *ctx), void *ctx, int deg, double *l2,
                    double *h1)
{
  const fe_quad *q = fe_quad_degree(deg);
  fe_elem E;
  int dofs[6];
  double ul[6], s0 = 0, s1 = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    fe_dofs(m, k, t, dofs);
    for (int j = 0; j < fe_ndof_local(k); j++) ul[j] = u[dofs[j]];
    for (int i = 0; i < E.nq; i++) {
      double d = fe_eval(&E, k, ul, i) - f(E.x[i], ctx);
      s0 += E.w[i] * d * d;
      if (grad) {
        double gh[2], ge[2];
        fe_eval_grad(&E, k, ul, i, gh);
        grad(E.x[i], ge, ctx);
        s1 += E.w[i] * ((gh[0] - ge[0]) * (gh[0] - ge[0]) + (gh[1] - ge[1]) * (gh[1] - ge[1]));
      }
    }
  }
  *l2 = sqrt(s0);
  if (h1) *h1 = sqrt(s1);
}

double fe_surface_mass(const mesh *m, const double *phi, const double *c, double grad_cut)
{
  const fe_quad *q = fe_quad_degree(6);
  fe_elem E;
  int d[6];
  double pl[6], cl[6], s = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = phi[d[i]], cl[i] = c ? c[d[i]] : 1.0;
    fe_elem_eval(m, t, q, &E);
    for (int k = 0; k < E.nq; k++) {
      double g[2];
      fe_eval_grad(&E, FE_P2, pl, k, g);
      double ng = sqrt(g[0] * g[0] + g[1] * g[1]);
      if (ng > grad_cut) s += E.w[k] * ng * fe_eval(&E, FE_P2, cl, k);
    }
  }
  return 2 * PF_PI * s;
}

double fe_integral(const mesh *m, const double *u)
{
  const fe_quad *q = fe_quad_degree(4);
  fe_elem E;
  int d[6];
  double ul[6], s = 0;
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) ul[i] = u[d[i]];
    fe_elem_eval(m, t, q, &E);
    for (int k = 0; k < E.nq; k++) s += E.w[k] * fe_eval(&E, FE_P2, ul, k);
  }
  return 2 * PF_PI * s;
}
