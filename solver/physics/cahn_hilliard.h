/* cahn_hilliard: one linear semi-implicit step of the convective Cahn-Hilliard equation
 * (paper eq. CH-1, CH-2 and appendix "Time Discretization"):
 *
 *   (phi^n - phi^{n-1}) / dt + v . grad phi^n - div(M grad mu^n) = (beta / dt) |grad phi^{n-1}| (V0 - V) + f_phi,
 *   mu^n = -eps Lap_axi phi^n + (W'(phi^{n-1}) + W''(phi^{n-1}) (phi^n - phi^{n-1})) / eps + f_mu,
 *   W = phi^2 (1 - phi)^2,
 * with v the advecting velocity (the extended velocity v^{n-1}, or u when the extension is off),
 * V the sharp volume of phi^{n-1} and V0 the target volume (the explicit volume correction);
 * with several cells each cell's region has its own V0 and V (corr_tri, docs/decisions.md 18).
 * Lap_axi is the axisymmetric (3D) Laplacian, so mu carries the 3D curvature.
 *
 * Weak form, P2 x P2, tested with psi (phi row) and chi (mu row):
 *   int [(phi / dt) psi + (v . grad phi) psi + M grad mu . grad psi] dm
 *       = int [phi^{n-1} / dt + (beta / dt) |grad phi^{n-1}| (V0 - V) + f_phi] psi dm,
 *   int [mu chi - eps grad phi . grad chi - W''(phi^{n-1}) phi chi / eps] rho
 *       = int [(W'(phi^{n-1}) - W''(phi^{n-1}) phi^{n-1}) / eps + f_mu] chi rho,
 * where dm = rho dA for the axisymmetric div(M grad mu) and dm = dA for the planar one (the
 * paper's choice, docs/model.md): the phi equation is then the pointwise equation
 * phi_t + v . grad phi = M (d_zz + d_rr) mu tested in the plane, so the planar operator is
 * symmetric and conserves int phi dA.
 * Boundary conditions: no flux of mu and n . grad phi = 0 (natural) on every boundary, except on
 * the wall (wall, below):
 *  - CH_WALL_DIRICHLET: phi = wall_value on the wall (no adhesion, phi = 0) in the variational
 *    way: phi is fixed, so its variations vanish there and the mu equation is only tested with
 *    chi = 0 on the wall; the wall nodes' mu rows give way to phi = wall_value, while their phi
 *    rows (no flux of mu, mass conservation) stay.  n . grad phi is free; mu on the wall is fixed
 *    by the mass balance.  With M = 0 (a frozen interface's mu) the mass balance does not see mu,
 *    and phi = wall_value takes the phi rows instead.
 *  - CH_WALL_OVERDETERMINED: the paper's printed pair "phi = 0, n . grad phi = 0": the phi rows give
 *    way to phi = wall_value (no flux of mu is lost there) and the mu rows keep the natural
 *    n . grad phi = 0, which the cut tanh tail cannot satisfy; the mismatch becomes a layer of mu
 *    on the wall that pushes the interface away (docs/decisions.md, 1).
 *  - CH_WALL_NATURAL: the natural conditions only (a 90 degree contact angle if the cell touches).
 */
#ifndef PF_CAHN_HILLIARD_H
#define PF_CAHN_HILLIARD_H

#include "asm.h"
#include "lin.h"

enum { CH_WALL_NATURAL = 0, CH_WALL_DIRICHLET = 1, CH_WALL_OVERDETERMINED = 2 };

typedef struct {
  double M, eps, beta, dt;
  int planar_mu;       /* 1: planar div(M grad mu) (paper), 0: axisymmetric */
  double V0, V;        /* target and current sharp volume (volume correction) */
  /* per cell (several cells, cells.h): the correction (beta/dt) (V0_k - V_k) of the cell whose
   * region holds triangle t, in place of the global one; NULL: the global (beta/dt) (V0 - V) */
  const double *corr_tri;
  int wall;            /* CH_WALL_DIRICHLET (default), CH_WALL_OVERDETERMINED, CH_WALL_NATURAL */
  double wall_value;
  /* manufactured sources f_phi, f_mu at (z, rho) (may be NULL) */
  void (*source)(const double *x, double *f, void *ctx);
  void *source_ctx;
  asm_reuse reuse; /* factor reuse of the solve (asm.h); zero: factorise every time */
} ch_params;

typedef struct ch ch;

void ch_params_default(ch_params *P);
int ch_create(const mesh *m, lin_ordering ord, ch **out);
void ch_destroy(ch **c);
/* One step from phi_old with advecting velocity (vz, vr) (both NULL: none).  phi_old2 NULL: the
 * backward Euler step above; otherwise phi^{n-2}, and the step is BDF2 (the two-step scheme of
 * docs/time-stepping.md): phi_t ~ (3 phi^n - 4 phi^{n-1} + phi^{n-2}) / (2 dt), with W' linearised
 * at phi* = 2 phi^{n-1} - phi^{n-2} instead of phi^{n-1}. */
int ch_step(ch *c, const ch_params *P, const double *phi_old, const double *phi_old2, const double *vz,
            const double *vr, double *phi, double *mu);
const lin_stats *ch_lin_stats(const ch *c);
/* The last solve: iterations, factorisation, seconds (asm.h). */
const asm_solve_info *ch_last_solve(const ch *c);
double ch_assemble_seconds(const ch *c);

/* Building blocks for the coupled step: the 12 x 12 element matrix and load [phi 0..5 | mu 6..11]
 * (local phi^{n-1} values po, phi^{n-2} values po2 or NULL (BDF2 or backward Euler, ch_step),
 * local advecting velocity or NULL, corr = ch_volume_correction). */
void ch_element(const ch_params *P, const fe_elem *E, const double *po, const double *po2, const double *vz,
                const double *vr, double corr, double *K, double *F);
double ch_volume_correction(const ch_params *P);
/* Impose P->wall on an assembled system whose phi unknowns start at off and mu unknowns at
 * off + n2 (n2 P2 nodes): the wall nodes of m get phi = wall_value, replacing their mu rows
 * (CH_WALL_DIRICHLET) or their phi rows (CH_WALL_OVERDETERMINED, and CH_WALL_DIRICHLET with M = 0);
 * CH_WALL_NATURAL does nothing.  Other Dirichlet rows of sys may be imposed before or after. */
int ch_wall_impose(const ch_params *P, const mesh *m, asm_system *sys, int off, double *b);

/* Double well and its derivatives. */
double ch_W(double phi);
double ch_dW(double phi);
double ch_d2W(double phi);

#endif
