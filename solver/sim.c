#include "sim.h"

#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_legendre.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contour.h"
#include "fe.h"
#include "pf_util.h"

static const char *NAMES[SIM_NP2] = {"phi", "mu", "u_z", "u_rho", "v_z", "v_rho", "c"};
const char *sim_field_name(int k) { return k >= 0 && k < SIM_NP2 ? NAMES[k] : "p"; }

double sim_sigma(double c) { return 2 * c * c / (c * c + 1); }
double sim_dsigma(double c) { return 4 * c / ((c * c + 1) * (c * c + 1)); }

/* ---- initial cells ---- */

typedef struct { const scene *sc; } cells;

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

static lin_ordering ordering(const scene *sc)
{
  switch (sc->numerics.ordering) {
  case SCENE_ORDER_AMD: return LIN_ORDER_AMD;
  case SCENE_ORDER_METIS: return LIN_ORDER_METIS;
  case SCENE_ORDER_CHOLMOD: return LIN_ORDER_CHOLMOD;
  default: return LIN_ORDER_DEFAULT;
  }
}

static void ch_params_from(const sim *S, ch_params *P)
{
  const scene *sc = &S->sc;
  ch_params_default(P);
  P->M = sc->model.M;
  P->eps = sc->model.eps;
  P->beta = sc->model.beta;
  P->dt = sc->numerics.dt;
  P->planar_mu = sc->model.mu_laplacian == SCENE_LAPLACIAN_PLANAR;
  P->V0 = S->V0;
  P->wall = sc->boundary.wall_phi == SCENE_WALLPHI_DIRICHLET        ? CH_WALL_DIRICHLET
            : sc->boundary.wall_phi == SCENE_WALLPHI_OVERDETERMINED ? CH_WALL_OVERDETERMINED
                                                                    : CH_WALL_NATURAL;
  P->wall_value = 0;
}

/* mu of a frozen interface: one Cahn-Hilliard solve with M = 0 and no advection returns
 * phi unchanged and mu = -eps Lap phi + W'(phi) / eps. */
static int frozen_mu(sim *S)
{
  int st = PF_OK;
  double *tmp = NULL;
  ch_params P;
  ch_params_from(S, &P);
  P.M = 0;
  P.beta = 0;
  PF_ALLOC(tmp, fe_ndof(S->m, FE_P2));
  PF_TRY(ch_step(S->chs, &P, S->f[SIM_PHI], NULL, NULL, tmp, S->f[SIM_MU]));
done:
  free(tmp);
  return st;
}

static int solvers_create(sim *S)
{
  int st = PF_OK;
  stokes_destroy(&S->st);
  ch_destroy(&S->chs);
  ext_destroy(&S->ex);
  conc_destroy(&S->cc);
  coupled_destroy(&S->cp);
  PF_TRY(ch_create(S->m, ordering(&S->sc), &S->chs));
  if (S->sc.model.coupling == SCENE_COUPLING_MONOLITHIC) PF_TRY(coupled_create(S->m, ordering(&S->sc), &S->cp));
  if (S->sc.model.extension == SCENE_ON && S->sc.model.flow == SCENE_FLOW_STOKES) PF_TRY(ext_create(S->m, &S->ex));
  if (S->sc.model.surface == SCENE_SURFACE_ACTIVE) PF_TRY(conc_create(S->m, ordering(&S->sc), &S->cc));
  if (S->sc.model.flow == SCENE_FLOW_STOKES) PF_TRY(stokes_create(S->m, ordering(&S->sc), &S->st));
  if (S->sc.model.interface == SCENE_INTERFACE_FROZEN) PF_TRY(frozen_mu(S));
done:
  return st;
}

/* ---- Stokes set-up ---- */



/* f = Pe (3 sqrt 2 sigma(c) mu grad phi + |grad phi|* sigma'(c) P grad c): the capillary
 * (normal) force and, for the active surface, the Marangoni (tangential) force; sigma = 1 and
 * no Marangoni force for a passive droplet. */
void sim_surface_force(const fe_elem *E, int q, double *f, void *vctx)
{
  sim_force_ctx *ctx = vctx;
  if (ctx->t != E->t) {
    int d[6];
    fe_dofs(ctx->m, FE_P2, E->t, d);
    for (int i = 0; i < 6; i++) ctx->pl[i] = ctx->phi[d[i]], ctx->ml[i] = ctx->mu[d[i]], ctx->cl[i] = ctx->c[d[i]];
    ctx->t = E->t;
  }
  double g[2], mu = fe_eval(E, FE_P2, ctx->ml, q);
  fe_eval_grad(E, FE_P2, ctx->pl, q, g);
  int active = ctx->surface == SCENE_SURFACE_ACTIVE;
  double cq = active ? fe_eval(E, FE_P2, ctx->cl, q) : 1.0, sigma = active ? sim_sigma(cq) : 1.0;
  double a = ctx->capillary ? ctx->Pe * 3 * sqrt(2.0) * sigma * mu : 0.0;
  f[0] = a * g[0];
  f[1] = a * g[1];
  double ng = hypot(g[0], g[1]);
  if (active && ng > ctx->grad_cut) {
    double gc[2], n[2] = {g[0] / ng, g[1] / ng};
    fe_eval_grad(E, FE_P2, ctx->cl, q, gc);
    double nc = n[0] * gc[0] + n[1] * gc[1], b = ctx->Pe * ng * sim_dsigma(cq);
    f[0] += b * (gc[0] - nc * n[0]);
    f[1] += b * (gc[1] - nc * n[1]);
  }
}

void sim_stokes_params(const scene *sc, stokes_params *P)
{
  stokes_params_default(P);
  P->eta_in = sc->model.eta_in;
  P->eta_out_left = sc->model.eta_out_left;
  P->eta_out_right = sc->model.eta_out_right;
  P->nu = sc->model.nu;
  P->grad_cut = sc->model.grad_cut;
  P->fric_left = sc->model.friction_left;
  P->fric_right = sc->model.friction_right;
  P->fric_layer = sc->model.friction_layer;
  /* channel ends: parallel flow with the given normal stress (0: open), or Poiseuille inflow */
  P->bc[MESH_LEFT] = (stokes_bc){STOKES_BC_PARALLEL, 0, NULL, NULL};
  P->bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0, NULL, NULL};
  if (sc->boundary.ends == SCENE_ENDS_INFLOW) P->bc[MESH_LEFT] = (stokes_bc){STOKES_BC_INFLOW, sc->boundary.u_in, NULL, NULL};
  if (sc->boundary.ends == SCENE_ENDS_CLOSED) {
    P->bc[MESH_LEFT] = (stokes_bc){STOKES_BC_NOSLIP, 0, NULL, NULL};
    P->bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_NOSLIP, 0, NULL, NULL};
  }
  if (sc->boundary.ends == SCENE_ENDS_PRESSURE) {
    P->bc[MESH_LEFT].value = sc->boundary.p_left;
    P->bc[MESH_RIGHT].value = sc->boundary.p_right;
  }
}

/* ---- create / destroy ---- */

void sim_destroy(sim **S)
{
  if (!S || !*S) return;
  mesh_destroy(&(*S)->macro);
  mesh_destroy(&(*S)->m);
  for (int k = 0; k < SIM_NP2; k++) free((*S)->f[k]);
  free((*S)->p);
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
  PF_CHECK(sc->model.coupling == SCENE_COUPLING_SPLIT ||
               (sc->model.interface == SCENE_INTERFACE_CH && sc->model.flow == SCENE_FLOW_STOKES),
           PF_ERR_INPUT, "model.coupling = monolithic couples Cahn-Hilliard and Stokes: it needs "
           "model.interface = cahn-hilliard and model.flow = stokes");
done:
  return st;
}

int sim_create(const scene *sc, sim **out)
{
  int st = PF_OK;
  sim *S = NULL;
  *out = NULL;
  PF_TRY(scene_validate(sc));
  PF_TRY(check_supported(sc));
  PF_CALLOC(S, 1);
  S->sc = *sc;
  adapt_params_default(&S->ap);
  S->ap.h_int = sc->numerics.h_int;
  S->ap.h_bulk = sc->numerics.h_bulk;
  S->ap.eps = sc->model.eps;
  S->ap.margin = sc->numerics.adapt_margin;
  mesh_channel geo = {-0.5 * sc->domain.length, 0.5 * sc->domain.length, sc->domain.radius, sc->domain.slant_deg};
  PF_TRY(adapt_macro(&geo, sc->numerics.h_bulk, &S->macro));
  adapt_interface itf = {NULL, phi_init, (void *)&S->sc};
  PF_TRY(adapt_build(S->macro, &itf, &S->ap, &S->m));
  int n2 = fe_ndof(S->m, FE_P2);
  for (int k = 0; k < SIM_NP2; k++) PF_CALLOC(S->f[k], n2);
  PF_CALLOC(S->p, S->m->nv);
  fe_interpolate(S->m, FE_P2, phi_init, (void *)&S->sc, S->f[SIM_PHI]);
  PF_TRY(concentration_init(sc, S->m, S->f[SIM_C]));
  S->V0 = contour_volume(S->m, S->f[SIM_PHI], 0.5);
  S->m0 = fe_surface_mass(S->m, S->f[SIM_PHI], S->f[SIM_C], sc->model.grad_cut);
  PF_TRY(solvers_create(S));
  *out = S;
  S = NULL;
done:
  sim_destroy(&S);
  return st;
}

int sim_set_state(sim *S, mesh *m, double **f, double *p, double t, long step, double V0, double m0, long last_adapt)
{
  mesh_destroy(&S->m);
  S->m = m;
  for (int k = 0; k < SIM_NP2; k++) {
    free(S->f[k]);
    S->f[k] = f[k];
  }
  free(S->p);
  S->p = p;
  S->t = t;
  S->step = step;
  S->V0 = V0;
  S->m0 = m0;
  S->last_adapt = last_adapt;
  return solvers_create(S);
}

/* ---- the time step ---- */

static int remesh(sim *S)
{
  int st = PF_OK;
  mesh *mn = NULL;
  double *p1[1] = {S->p};
  PF_TRY(adapt_remesh(S->macro, S->m, &S->ap, S->sc.model.grad_cut, SIM_NP2, S->f, 1, p1, SIM_C, &mn, &S->last_remesh));
  S->p = p1[0];
  mesh_destroy(&S->m);
  S->m = mn;
  S->last_adapt = S->step;
  S->nremesh++;
  PF_TRY(solvers_create(S));
done:
  return st;
}

int sim_step(sim *S)
{
  int st = PF_OK;
  const scene *sc = &S->sc;
  const mesh *m = S->m;
  int n2 = fe_ndof(m, FE_P2);
  double *phi_old = NULL, t0 = pf_time(), t1;
  PF_ALLOC(phi_old, n2);
  memcpy(phi_old, S->f[SIM_PHI], sizeof(double) * (size_t)n2);
  memset(&S->tm, 0, sizeof S->tm);

  /* 1 + 2 together (coupling = monolithic) */
  if (S->cp) {
    ch_params CP;
    ch_params_from(S, &CP);
    CP.V = contour_volume(m, phi_old, 0.5);
    stokes_params SP;
    sim_stokes_params(sc, &SP);
    sim_force_ctx fc = {.m = m, .phi = phi_old, .mu = S->f[SIM_MU], .c = S->f[SIM_C], .Pe = sc->model.Pe,
                        .grad_cut = sc->model.grad_cut, .surface = sc->model.surface, .capillary = 0, .t = -1};
    if (sc->model.surface == SCENE_SURFACE_ACTIVE) {
      SP.force = sim_surface_force; /* Marangoni only: capillary = 0 */
      SP.force_ctx = &fc;
    }
    double Pe = sc->model.surface == SCENE_SURFACE_OFF ? 0.0 : sc->model.Pe;
    PF_TRY(coupled_step(S->cp, &CP, &SP, Pe, S->f[SIM_C], sc->model.surface == SCENE_SURFACE_ACTIVE ? sim_sigma : NULL,
                        phi_old, S->f[SIM_UZ], S->f[SIM_UR], S->p, S->f[SIM_PHI], S->f[SIM_MU]));
  }
  /* 1. Cahn-Hilliard */
  if (!S->cp && sc->model.interface == SCENE_INTERFACE_CH) {
    ch_params P;
    ch_params_from(S, &P);
    P.V = contour_volume(m, phi_old, 0.5);
    int adv = sc->model.flow == SCENE_FLOW_STOKES;
    PF_TRY(ch_step(S->chs, &P, phi_old, adv ? S->f[SIM_VZ] : NULL, adv ? S->f[SIM_VR] : NULL, S->f[SIM_PHI],
                   S->f[SIM_MU]));
  }
  t1 = pf_time();
  S->tm.ch = t1 - t0;

  /* 2. Stokes with geometry phi^{n-1}, c^{n-1} and mu^n */
  if (!S->cp && sc->model.flow == SCENE_FLOW_STOKES) {
    stokes_params P;
    sim_stokes_params(sc, &P);
    sim_force_ctx fc = {.m = m, .phi = phi_old, .mu = S->f[SIM_MU], .c = S->f[SIM_C], .Pe = sc->model.Pe,
                        .grad_cut = sc->model.grad_cut, .surface = sc->model.surface, .capillary = 1, .t = -1};
    if (sc->model.surface != SCENE_SURFACE_OFF) {
      P.force = sim_surface_force;
      P.force_ctx = &fc;
    }
    PF_TRY(stokes_assemble(S->st, &P, phi_old));
    PF_TRY(stokes_solve(S->st, S->f[SIM_UZ], S->f[SIM_UR], S->p));
    const stokes_timing *tm = stokes_timings(S->st);
    S->tm.stokes_assemble = tm->assemble;
    S->tm.stokes_factor = tm->symbolic + tm->numeric;
    S->tm.stokes_solve = tm->solve;
  }

  /* 3. extension v^n from phi^n and u^n (off: v = u) */
  t1 = pf_time();
  if (S->ex) {
    ext_params P;
    ext_params_default(&P);
    P.grad_cut = sc->model.grad_cut;
    P.d_floor = sc->model.diffusion_floor;
    P.wall = sc->boundary.wall_v == SCENE_WALLV_NORMAL ? EXT_WALL_NORMAL
             : sc->boundary.wall_v == SCENE_WALLV_FREE ? EXT_WALL_FREE
                                                       : EXT_WALL_NOSLIP;
    PF_TRY(ext_solve(S->ex, &P, S->f[SIM_PHI], S->f[SIM_UZ], S->f[SIM_UR], S->f[SIM_VZ], S->f[SIM_VR]));
  } else {
    memcpy(S->f[SIM_VZ], S->f[SIM_UZ], sizeof(double) * (size_t)n2);
    memcpy(S->f[SIM_VR], S->f[SIM_UR], sizeof(double) * (size_t)n2);
  }
  S->tm.extension = pf_time() - t1;

  /* 4. concentration c^n with phi^{n-1}, phi^n, v^n */
  t1 = pf_time();
  if (S->cc) {
    conc_params P;
    conc_params_default(&P);
    P.dt = sc->numerics.dt;
    P.grad_cut = sc->model.grad_cut;
    P.d_floor = sc->model.diffusion_floor;
    P.alpha = sc->model.alpha;
    P.correction = sc->model.mass_correction == SCENE_MASSCORR_PAPER ? CONC_CORR_PAPER : CONC_CORR_RESTORING;
    P.m0 = S->m0;
    P.m_prev = fe_surface_mass(m, phi_old, S->f[SIM_C], sc->model.grad_cut);
    int adv = sc->model.flow == SCENE_FLOW_STOKES;
    PF_TRY(conc_step(S->cc, &P, phi_old, S->f[SIM_PHI], S->f[SIM_C], adv ? S->f[SIM_VZ] : NULL,
                     adv ? S->f[SIM_VR] : NULL, S->f[SIM_C]));
  }
  S->tm.concentration = pf_time() - t1;

  S->t = sc->numerics.dt * (double)(S->step + 1);
  S->step++;

  /* adapt */
  if (sc->model.interface == SCENE_INTERFACE_CH && !S->fixed_mesh &&
      (S->step - S->last_adapt >= sc->numerics.adapt_interval || adapt_needed(S->m, S->f[SIM_PHI], &S->ap))) {
    double ta = pf_time();
    PF_TRY(remesh(S));
    S->tm.adapt = pf_time() - ta;
  }
  S->tm.total = pf_time() - t0;
done:
  free(phi_old);
  return st;
}

/* ---- observables ---- */

/* phi = 1/2 crossings on the axis: leftmost and rightmost, with u_z and c there. */
static void cell_ends(const sim *S, sim_obs *o)
{
  const mesh *m = S->m;
  const double *phi = S->f[SIM_PHI];
  o->z_left = INFINITY;
  o->z_right = -INFINITY;
  for (int e = 0; e < m->ne; e++) {
    if (m->elabel[e] != MESH_AXIS) continue;
    int a = m->ev[2 * e], b = m->ev[2 * e + 1], mid = m->nv + e;
    double fa = phi[a] - 0.5, fb = phi[b] - 0.5, fm = phi[mid] - 0.5;
    /* f(s) = fa (1-s)(1-2s) + fb s(2s-1) + fm 4s(1-s) = A s^2 + B s + C */
    double A = 2 * fa + 2 * fb - 4 * fm, B = -3 * fa - fb + 4 * fm, C = fa;
    double roots[2];
    int nr = 0;
    if (fabs(A) < 1e-14) {
      if (fabs(B) > 0) roots[nr++] = -C / B;
    } else {
      double D = B * B - 4 * A * C;
      if (D >= 0) {
        double sq = sqrt(D), qq = -0.5 * (B + (B >= 0 ? sq : -sq));
        roots[nr++] = qq / A;
        if (qq != 0) roots[nr++] = C / qq;
      }
    }
    for (int k = 0; k < nr; k++) {
      double s = roots[k];
      if (s < 0 || s > 1) continue;
      double z = m->x[2 * a] + s * (m->x[2 * b] - m->x[2 * a]);
      double N[3] = {(1 - s) * (1 - 2 * s), s * (2 * s - 1), 4 * s * (1 - s)};
      double uz = N[0] * S->f[SIM_UZ][a] + N[1] * S->f[SIM_UZ][b] + N[2] * S->f[SIM_UZ][mid];
      double c = N[0] * S->f[SIM_C][a] + N[1] * S->f[SIM_C][b] + N[2] * S->f[SIM_C][mid];
      if (z < o->z_left) o->z_left = z, o->u_left = uz, o->c_left = c;
      if (z > o->z_right) o->z_right = z, o->u_right = uz, o->c_right = c;
    }
  }
  if (!isfinite(o->z_left)) o->z_left = o->z_right = o->u_left = o->u_right = o->c_left = o->c_right = NAN;
}

int sim_observe(const sim *S, sim_obs *o)
{
  const mesh *m = S->m;
  const fe_quad *q = fe_quad_degree(4);
  fe_elem E;
  int d[6];
  double pl[6], ul[6], s = 0;
  memset(o, 0, sizeof *o);
  o->t = S->t;
  o->V = contour_volume(m, S->f[SIM_PHI], 0.5);
  o->V_rel = o->V / S->V0;
  o->m_rel = fe_surface_mass(m, S->f[SIM_PHI], S->f[SIM_C], S->sc.model.grad_cut) / S->m0;
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int i = 0; i < 6; i++) pl[i] = S->f[SIM_PHI][d[i]], ul[i] = S->f[SIM_UZ][d[i]];
    fe_elem_eval(m, t, q, &E);
    for (int k = 0; k < E.nq; k++) s += E.w[k] * fe_eval(&E, FE_P2, pl, k) * fe_eval(&E, FE_P2, ul, k);
  }
  o->u_cell = 2 * PF_PI * s / S->V0;
  cell_ends(S, o);
  o->ndof = S->st ? stokes_ndof(S->st) : 2 * fe_ndof(m, FE_P2) + m->nv;
  return PF_OK;
}
