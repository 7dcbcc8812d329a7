#include "params.h"

asm_reuse params_reuse(const scene *sc)
{
  if (sc->numerics.solver != SCENE_SOLVER_REUSE) return (asm_reuse){0, 0};
  return (asm_reuse){sc->numerics.krylov_max_its, sc->numerics.krylov_tol};
}

lin_ordering params_ordering(const scene *sc)
{
  switch (sc->numerics.ordering) {
  case SCENE_ORDER_AMD: return LIN_ORDER_AMD;
  case SCENE_ORDER_METIS: return LIN_ORDER_METIS;
  case SCENE_ORDER_CHOLMOD: return LIN_ORDER_CHOLMOD;
  default: return LIN_ORDER_DEFAULT;
  }
}

void params_ch(const scene *sc, double V0, ch_params *P)
{
  ch_params_default(P);
  P->M = sc->model.M;
  P->eps = sc->model.eps;
  P->beta = sc->model.beta;
  P->dt = sc->numerics.dt;
  P->planar_mu = sc->model.mu_laplacian == SCENE_LAPLACIAN_PLANAR;
  P->V0 = V0;
  P->wall = sc->boundary.wall_phi == SCENE_WALLPHI_DIRICHLET        ? CH_WALL_DIRICHLET
            : sc->boundary.wall_phi == SCENE_WALLPHI_OVERDETERMINED ? CH_WALL_OVERDETERMINED
                                                                    : CH_WALL_NATURAL;
  P->wall_value = 0;
  P->reuse = params_reuse(sc);
}

/* Channel ends: parallel flow with the given normal stress (0: open, p_left/p_right: pressure),
 * Poiseuille inflow on the left (inflow), or no-slip (closed). */
static void channel_ends(const scene *sc, stokes_params *P)
{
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

void params_stokes(const scene *sc, stokes_params *P)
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
  P->fric_sampled = sc->model.friction_rule == SCENE_FRICTION_SAMPLED;
  P->reuse = params_reuse(sc);
  P->block.on = sc->numerics.stokes_solver == SCENE_STOKES_BLOCK;
  P->block.tol = sc->numerics.stokes_tol;
  P->block.refactor_its = sc->numerics.stokes_refactor_its;
  channel_ends(sc, P);
}

void params_ext(const scene *sc, ext_params *P)
{
  ext_params_default(P);
  P->grad_cut = sc->model.grad_cut;
  P->d_floor = sc->model.diffusion_floor;
  P->chol = sc->numerics.cholesky == SCENE_CHOL_SUPERNODAL ? LIN_CHOL_SUPERNODAL
            : sc->numerics.cholesky == SCENE_CHOL_AUTO     ? LIN_CHOL_AUTO
                                                           : LIN_CHOL_SIMPLICIAL;
  P->wall = sc->boundary.wall_v == SCENE_WALLV_NORMAL ? EXT_WALL_NORMAL
            : sc->boundary.wall_v == SCENE_WALLV_FREE ? EXT_WALL_FREE
                                                      : EXT_WALL_NOSLIP;
}

void params_conc(const scene *sc, double m0, conc_params *P)
{
  conc_params_default(P);
  P->dt = sc->numerics.dt;
  P->grad_cut = sc->model.grad_cut;
  P->d_floor = sc->model.diffusion_floor;
  P->alpha = sc->model.alpha;
  P->correction = sc->model.mass_correction == SCENE_MASSCORR_PAPER ? CONC_CORR_PAPER : CONC_CORR_RESTORING;
  P->m0 = m0;
  P->reuse = params_reuse(sc);
}

void params_adapt(const scene *sc, adapt_params *P)
{
  adapt_params_default(P);
  P->h_int = sc->numerics.h_int;
  P->h_bulk = sc->numerics.h_bulk;
  P->eps = sc->model.eps;
  P->margin = sc->numerics.adapt_margin;
}
