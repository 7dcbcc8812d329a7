#include "sim.h"

#include <gsl/gsl_poly.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_legendre.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contour.h"
#include "fe.h"
#include "params.h"
#include "step.h"
#include "pf_util.h"

/* ---- initial cells ---- */

static double cell_z(const scene *sc, int k)
{
  if (sc->cell.count == 1) return sc->cell.center;
  return sc->cell.center + (k == 0 ? -0.5 : 0.5) * sc->cell.spacing;
}

/* Signed distance to cell k, positive inside. */
static double cell_dist(const scene *sc, int k, const double *x)
{
  double z = x[0] - cell_z(sc, k);
  if (sc->cell.shape == SCENE_SPHERE) return sc->cell.radius - hypot(z, x[1]);
  double a = 0.5 * sc->cell.height, b = 0.5 * sc->cell.length - a;
  double dz = fabs(z) > b ? fabs(z) - b : 0.0;
  return a - hypot(dz, x[1]);
}

static double phi_init(const double *x, void *ctx)
{
  const scene *sc = ctx;
  double d = -INFINITY;
  for (int k = 0; k < sc->cell.count; k++) d = fmax(d, cell_dist(sc, k, x));
  return 0.5 * (1 + tanh(d / (sqrt(2.0) * sc->model.eps)));
}

/* Initial concentration at the P2 nodes.  Noise: c0 + width (U - 1/2), seeded; U is drawn per
 * node in node order (noise_length = 0), or on the lattice z = k l, rho = j l (l = noise_length)
 * and interpolated bilinearly, so that the field does not depend on the mesh.  The lattice
 * columns are drawn in the order k = 0, 1, -1, 2, -2, ... (columns outside the channel drawn and
 * discarded), so a longer channel of the same radius sees the same field around the cell.  The
 * values stay in the same range; the variance is smaller between lattice points. */
static int concentration_init(const scene *sc, const mesh *m, double *c)
{
  int n = fe_ndof(m, FE_P2), st = PF_OK;
  gsl_rng *r = NULL;
  double *lat = NULL, ell = sc->init.noise_length;
  int kmin = 0, nz = 0, nr = 0;
  if (sc->init.concentration == SCENE_INIT_NOISE) {
    PF_CHECK((r = gsl_rng_alloc(gsl_rng_mt19937)) != NULL, PF_ERR_MEM, "gsl_rng_alloc failed");
    gsl_rng_set(r, (unsigned long)sc->init.seed);
    if (ell > 0) {
      double half = 0.5 * sc->domain.length;
      double rmax = sc->domain.radius + fabs(tan(sc->domain.slant_deg * PF_PI / 180)) * half;
      kmin = (int)floor(-half / ell) - 1;
      int kmax = (int)ceil(half / ell) + 1;
      nz = kmax - kmin + 1;
      nr = (int)ceil(rmax / ell) + 2;
      PF_ALLOC(lat, (size_t)nz * (size_t)nr);
      for (int a = 0; a <= (kmax > -kmin ? kmax : -kmin); a++)
        for (int sgn = 1; sgn >= (a ? -1 : 1); sgn -= 2) {
          int k = sgn * a;
          for (int j = 0; j < nr; j++) {
            double u = gsl_rng_uniform(r);
            if (k >= kmin && k <= kmax) lat[(size_t)(k - kmin) * nr + j] = u;
          }
        }
    }
  }
  for (int i = 0; i < n; i++) {
    double x[2];
    fe_dof_coord(m, FE_P2, i, x);
    if (sc->init.concentration == SCENE_INIT_NOISE) {
      double u;
      if (lat) {
        double fz = x[0] / ell - kmin, fr = x[1] / ell;
        int iz = (int)floor(fz), ir = (int)floor(fr);
        if (iz < 0) iz = 0;
        if (iz > nz - 2) iz = nz - 2;
        if (ir < 0) ir = 0;
        if (ir > nr - 2) ir = nr - 2;
        double a = fz - iz, b = fr - ir;
        const double *L0 = lat + (size_t)iz * nr + ir, *L1 = L0 + nr;
        u = (1 - a) * ((1 - b) * L0[0] + b * L0[1]) + a * ((1 - b) * L1[0] + b * L1[1]);
      } else {
        u = gsl_rng_uniform(r);
      }
      c[i] = sc->init.c0 + sc->init.width * (u - 0.5);
    } else if (sc->init.concentration == SCENE_INIT_MODE) {
      /* nearest cell centre; theta measured from +z */
      int k = 0;
      if (sc->cell.count == 2 && fabs(x[0] - cell_z(sc, 1)) < fabs(x[0] - cell_z(sc, 0))) k = 1;
      double dz = x[0] - cell_z(sc, k), r0 = hypot(dz, x[1]), ct = r0 > 0 ? dz / r0 : 1.0;
      c[i] = sc->init.c0 + sc->init.amplitude * gsl_sf_legendre_Pl(sc->init.mode, ct);
    } else {
      c[i] = sc->init.c0;
    }
  }
done:
  free(lat);
  if (r) gsl_rng_free(r);
  return st;
}

/* ---- solver objects, rebuilt with the mesh ---- */

/* mu of a frozen interface: one Cahn-Hilliard solve with M = 0 and no advection returns
 * phi unchanged and mu = -eps Lap phi + W'(phi) / eps. */
static int frozen_mu(sim *S)
{
  int st = PF_OK;
  double *tmp = NULL;
  ch_params P;
  params_ch(&S->sc, S->V0, &P);
  P.M = 0;
  P.beta = 0;
  PF_ALLOC(tmp, fe_ndof(S->F->m, FE_P2));
  PF_TRY(ch_step(S->chs, &P, S->F->f[FIELD_PHI], NULL, NULL, NULL, tmp, S->F->f[FIELD_MU]));
done:
  free(tmp);
  return st;
}

int sim_solvers_rebuild(sim *S)
{
  int st = PF_OK;
  stokes_destroy(&S->st);
  ch_destroy(&S->chs);
  ext_destroy(&S->ex);
  conc_destroy(&S->cc);
  coupled_destroy(&S->cp);
  const mesh *m = S->F->m;
  const scene *sc = &S->sc;
  lin_ordering ord = params_ordering(sc);
  PF_TRY(ch_create(m, ord, &S->chs));
  if (sc->model.coupling == SCENE_COUPLING_MONOLITHIC) PF_TRY(coupled_create(m, ord, &S->cp));
  if (sc->model.extension == SCENE_ON && sc->model.flow == SCENE_FLOW_STOKES) PF_TRY(ext_create(m, &S->ex));
  if (sc->model.surface == SCENE_SURFACE_ACTIVE) PF_TRY(conc_create(m, ord, &S->cc));
  if (sc->model.flow == SCENE_FLOW_STOKES) PF_TRY(stokes_create(m, ord, &S->st));
  if (S->sc.model.interface == SCENE_INTERFACE_FROZEN) PF_TRY(frozen_mu(S));
done:
  return st;
}

/* ---- create / destroy ---- */

void sim_destroy(sim **S)
{
  if (!S || !*S) return;
  mesh_destroy(&(*S)->macro);
  fields_destroy(&(*S)->F);
  stokes_destroy(&(*S)->st);
  ch_destroy(&(*S)->chs);
  ext_destroy(&(*S)->ex);
  conc_destroy(&(*S)->cc);
  coupled_destroy(&(*S)->cp);
  free(*S);
  *S = NULL;
}

static int check_supported(const scene *sc)
{
  int st = PF_OK;
  /* the mode start is centred on cell.center: the relaxation must not move the cell */
  PF_CHECK(sc->init.relax_time == 0 ||
               ((sc->boundary.ends == SCENE_ENDS_OPEN || sc->boundary.ends == SCENE_ENDS_CLOSED) &&
                sc->domain.slant_deg == 0 && sc->cell.count == 1 && sc->model.friction_left == sc->model.friction_right &&
                sc->model.eta_out_left == sc->model.eta_out_right),
           PF_ERR_INPUT, "init.relax_time = %g: the relaxation needs a channel that does not move the droplet (one cell, "
           "boundary.ends open or closed, domain.slant_deg = 0, no friction or viscosity gradient)", sc->init.relax_time);
  PF_CHECK(sc->model.coupling == SCENE_COUPLING_SPLIT ||
               (sc->model.interface == SCENE_INTERFACE_CH && sc->model.flow == SCENE_FLOW_STOKES),
           PF_ERR_INPUT, "model.coupling = monolithic couples Cahn-Hilliard and Stokes: it needs "
           "model.interface = cahn-hilliard and model.flow = stokes");
done:
  return st;
}

/* V0_cell: one cell's is V0; several cells' are their sharp volumes, which must be cell.count;
 * no cell (count 0): none. */
static int initial_cell_volumes(sim *S)
{
  int st = PF_OK, count = S->sc.cell.count;
  cells *C = NULL;
  PF_CHECK(count >= 0 && count <= SIM_MAX_CELLS, PF_ERR_INPUT, "cell.count = %d: need 0 to %d", count, SIM_MAX_CELLS);
  S->V0_cell[0] = S->V0;
  if (count <= 1) return PF_OK;
  PF_TRY(cells_find(S->F->m, S->F->f[FIELD_PHI], &C));
  PF_CHECK(C->n == count, PF_ERR_INPUT, "the initial phase field has %d cells (components of phi > 1/2), "
           "cell.count = %d: the cells touch (cell.spacing)", C->n, count);
  contour_volume_split(S->F->m, S->F->f[FIELD_PHI], 0.5, C->tri, C->n, S->V0_cell);
done:
  cells_destroy(&C);
  return st;
}

int sim_create(const scene *sc, sim **out)
{
  int st = PF_OK;
  sim *S = NULL;
  mesh *m = NULL;
  *out = NULL;
  PF_TRY(scene_validate(sc));
  PF_TRY(check_supported(sc));
  /* process-wide, before the first large allocation; glibc only (elsewhere a no-op) */
  pf_memory_retain(sc->numerics.memory == SCENE_MEMORY_RETAIN);
  fe_quad_set_family(sc->numerics.quadrature == SCENE_QUAD_SYMMETRIC ? FE_QUAD_SYMMETRIC : FE_QUAD_COLLAPSED);
  PF_CALLOC(S, 1);
  S->sc = *sc;
  params_adapt(sc, &S->ap);
  mesh_channel geo = {-0.5 * sc->domain.length, 0.5 * sc->domain.length, sc->domain.radius, sc->domain.slant_deg};
  PF_TRY(adapt_macro(&geo, sc->numerics.h_bulk, &S->macro));
  adapt_interface itf = {NULL, phi_init, (void *)&S->sc};
  PF_TRY(adapt_build(S->macro, &itf, &S->ap, &m));
  PF_TRY(fields_create(m, &S->F));
  m = NULL;
  double *phi = S->F->f[FIELD_PHI], *c = S->F->f[FIELD_C];
  fe_interpolate(S->F->m, FE_P2, phi_init, (void *)&S->sc, phi);
  PF_TRY(concentration_init(sc, S->F->m, c));
  S->V0 = contour_volume(S->F->m, phi, 0.5);
  S->m0 = fe_surface_mass(S->F->m, phi, c, sc->model.grad_cut);
  PF_TRY(initial_cell_volumes(S));
  PF_TRY(sim_solvers_rebuild(S));
  *out = S;
  S = NULL;
done:
  mesh_destroy(&m);
  sim_destroy(&S);
  return st;
}

int sim_relax(sim *S, volatile sig_atomic_t *stop, int *stopped)
{
  int st = PF_OK;
  double T = S->sc.init.relax_time;
  *stopped = 0;
  if (T <= 0) return PF_OK;
  scene_surface surface = S->sc.model.surface;
  long n = lround(T / S->sc.numerics.dt);
  int n2 = fe_ndof(S->F->m, FE_P2);
  for (int i = 0; i < n2; i++) S->F->f[FIELD_C][i] = S->sc.init.c0;
  S->sc.model.surface = SCENE_SURFACE_PASSIVE;
  PF_TRY(sim_solvers_rebuild(S));
  for (long k = 0; k < n; k++) {
    if (stop && *stop) {
      *stopped = 1;
      goto done;
    }
    PF_TRY(step_advance(S));
    n2 = fe_ndof(S->F->m, FE_P2);
    for (int i = 0; i < n2; i++)
      PF_CHECK(isfinite(S->F->f[FIELD_PHI][i]) && isfinite(S->F->f[FIELD_UZ][i]), PF_ERR_NUMERIC,
               "init.relax_time: the passive relaxation has non-finite phi or u at step %ld (t = %g before t = 0)",
               k + 1, S->t);
  }
  S->sc.model.surface = surface;
  S->t = 0;
  S->step = 0;
  S->last_adapt = 0;
  S->F->hist = 0; /* bdf2 starts anew */
  PF_TRY(concentration_init(&S->sc, S->F->m, S->F->f[FIELD_C]));
  S->m0 = fe_surface_mass(S->F->m, S->F->f[FIELD_PHI], S->F->f[FIELD_C], S->sc.model.grad_cut);
  PF_TRY(sim_solvers_rebuild(S));
done:
  S->sc.model.surface = surface;
  return st;
}

int sim_set_state(sim *S, fields *F, const sim_history *h)
{
  fields_destroy(&S->F);
  S->F = F;
  S->t = h->t;
  S->step = h->step;
  S->V0 = h->V0;
  S->m0 = h->m0;
  S->last_adapt = h->last_adapt;
  S->nremesh = h->nremesh;
  return sim_solvers_rebuild(S);
}

sim_history sim_get_history(const sim *S)
{
  return (sim_history){S->t, S->step, S->V0, S->m0, S->last_adapt, S->nremesh};
}

/* ---- observables ---- */

/* The phi = 1/2 crossings on the axis: leftmost and rightmost, with u_z and c there. */
typedef struct { double z_left, z_right, u_left, u_right, c_left, c_right; } ends;

/* o[k] = the ends of the crossings on the axis edges e with edge[e] = k (edge NULL: all in o[0]). */
static void axis_ends(const sim *S, const int *edge, int n, ends *o)
{
  const mesh *m = S->F->m;
  const double *phi = S->F->f[FIELD_PHI];
  for (int k = 0; k < n; k++) o[k].z_left = INFINITY, o[k].z_right = -INFINITY;
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != MESH_AXIS) continue;
    ends *w = o + (edge ? edge[e] : 0);
    if (w < o || w >= o + n) continue;
    int d[3];
    fe_edge_dofs(m, e, d);
    int a = d[0], b = d[1], mid = d[2];
    double fa = phi[a] - 0.5, fb = phi[b] - 0.5, fm = phi[mid] - 0.5;
    /* f(s) = fa (1-s)(1-2s) + fb s(2s-1) + fm 4s(1-s) = A s^2 + B s + C */
    double A = 2 * fa + 2 * fb - 4 * fm, B = -3 * fa - fb + 4 * fm, C = fa;
    double roots[2];
    int nr = gsl_poly_solve_quadratic(fabs(A) < 1e-14 ? 0 : A, B, C, roots, roots + 1); /* A ~ 0: linear */
    for (int k = 0; k < nr; k++) {
      double s = roots[k];
      if (s < 0 || s > 1) continue;
      double z = m->x[2 * a] + s * (m->x[2 * b] - m->x[2 * a]);
      double N[3] = {(1 - s) * (1 - 2 * s), s * (2 * s - 1), 4 * s * (1 - s)};
      double uz = N[0] * S->F->f[FIELD_UZ][a] + N[1] * S->F->f[FIELD_UZ][b] + N[2] * S->F->f[FIELD_UZ][mid];
      double c = N[0] * S->F->f[FIELD_C][a] + N[1] * S->F->f[FIELD_C][b] + N[2] * S->F->f[FIELD_C][mid];
      if (z < w->z_left) w->z_left = z, w->u_left = uz, w->c_left = c;
      if (z > w->z_right) w->z_right = z, w->u_right = uz, w->c_right = c;
    }
  }
  for (int k = 0; k < n; k++)
    if (!isfinite(o[k].z_left)) o[k].z_left = o[k].z_right = o[k].u_left = o[k].u_right = o[k].c_left = o[k].c_right = NAN;
}

/* s[k] = int phi u_z rho dA over the triangles t with tri[t] = k (tri NULL: all in s[0]). */
static void phi_uz(const sim *S, const int *tri, int n, double *s)
{
  const mesh *m = S->F->m;
  const fe_quad *q = fe_quad_degree(4);
  fe_elem E;
  int d[6];
  double pl[6], ul[6];
  for (int k = 0; k < n; k++) s[k] = 0;
  for (int t = 0; t < m->nt; t++) {
    int k = tri ? tri[t] : 0;
    if (k < 0 || k >= n) continue;
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = S->F->f[FIELD_PHI][d[i]], ul[i] = S->F->f[FIELD_UZ][d[i]];
    fe_elem_eval(m, t, q, &E);
    for (int j = 0; j < E.nq; j++) s[k] += E.w[j] * fe_eval(&E, FE_P2, pl, j) * fe_eval(&E, FE_P2, ul, j);
  }
}

void sim_axis_extent(const sim *S, double *z_left, double *z_right)
{
  ends w;
  axis_ends(S, NULL, 1, &w);
  *z_left = w.z_left, *z_right = w.z_right;
}

int sim_observe(const sim *S, sim_obs *o)
{
  const mesh *m = S->F->m;
  double s;
  ends w;
  memset(o, 0, sizeof *o);
  o->t = S->t;
  o->V = contour_volume(m, S->F->f[FIELD_PHI], 0.5);
  /* no cell (cell.count = 0): V0 = m0 = 0, and the ratios are NaN */
  o->V_rel = S->V0 > 0 ? o->V / S->V0 : NAN;
  o->m_rel = S->m0 > 0 ? fe_surface_mass(m, S->F->f[FIELD_PHI], S->F->f[FIELD_C], S->sc.model.grad_cut) / S->m0 : NAN;
  phi_uz(S, NULL, 1, &s);
  o->u_cell = S->V0 > 0 ? 2 * PF_PI * s / S->V0 : NAN;
  axis_ends(S, NULL, 1, &w);
  o->z_left = w.z_left, o->z_right = w.z_right, o->u_left = w.u_left, o->u_right = w.u_right;
  o->c_left = w.c_left, o->c_right = w.c_right;
  o->ndof = S->st ? stokes_ndof(S->st) : 2 * fe_ndof(m, FE_P2) + m->nv;
  return PF_OK;
}

int sim_observe_cells(const sim *S, const cells *C, sim_cell_obs *o)
{
  int st = PF_OK, n = C->n, scene_cells = n == S->sc.cell.count;
  double *V = NULL, *s = NULL;
  ends *w = NULL;
  PF_ALLOC(V, n + 1);
  PF_ALLOC(s, n + 1);
  PF_ALLOC(w, n + 1);
  contour_volume_split(S->F->m, S->F->f[FIELD_PHI], 0.5, C->tri, n, V);
  phi_uz(S, C->tri, n, s);
  axis_ends(S, C->edge, n, w);
  for (int k = 0; k < n; k++) {
    double ref = scene_cells ? S->V0_cell[k] : V[k];
    o[k] = (sim_cell_obs){V[k], scene_cells ? V[k] / S->V0_cell[k] : NAN, 2 * PF_PI * s[k] / ref,
                          w[k].z_left, w[k].z_right, w[k].u_left, w[k].u_right, w[k].c_left, w[k].c_right,
                          C->axis[k]};
  }
done:
  free(V);
  free(s);
  free(w);
  return st;
}
