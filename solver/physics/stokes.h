/* stokes: axisymmetric Stokes flow with variable viscosity, Boussinesq-Scriven surface
 * viscosity on a diffuse interface and wall friction; Taylor-Hood P2/P1.
 *
 * Strong form (docs/model.md, paper eq. NS 1 phase-field), in the meridian plane (z, rho):
 *   -div(eta (grad u + grad u^T)) + grad p - div(|grad phi|* S_visc(u)) + chi k(z) u_z e_z = f,
 *   div u = 0,
 *   S_visc = (1 - nu) P (P : grad u) + nu P (grad u + grad u^T) P,   P = I - n n,  n = grad phi / |grad phi|,
 * with the axisymmetric (3D) operators: (grad u)_phiphi = u_rho / rho, P_phiphi = 1,
 * div u = d_z u_z + d_rho u_rho + u_rho / rho.
 *
 * Weak form, every integral with the weight rho (fe.h), D(u) = sym grad u with the hoop entry:
 *   int 2 eta D(u):D(w) + |grad phi|* [(1 - nu) (P:D(u)) (P:D(w)) + 2 nu tr(P D(u) P D(w))]
 *     + chi k u_z w_z - p div w  =  int f.w + int_{Gamma_N} t.w ds,
 *   -int q div u = 0.
 * Unknowns: [u_z (P2) | u_rho (P2) | p (P1)].  |grad phi|* = |grad phi| where it exceeds
 * grad_cut (1e-4 in the paper), else 0.
 * Friction (paper, frictiotaxis): on the axial component only; chi = 1 within normal distance
 * fric_layer of the wall line rho = R(z), k(z) linear from the left to the right end.  The
 * layer is integrated exactly: each triangle is clipped by the layer's straight inner boundary
 * and the term k rho u_z w_z is integrated on the clipped part by sub-triangles (decisions 19).
 *
 * Boundary conditions per mesh label (mesh.h):
 *   NOSLIP    u = 0                                   (walls)
 *   AXIS      u_rho = 0, natural for u_z              (symmetry axis; the rho weight kills the rest)
 *   OPEN      traction sigma n = -value n             (stress-free when value = 0)
 *   PRESSURE  same as OPEN with value = the end pressure (barotaxis)
 *   PARALLEL  u_rho = 0 and normal stress -value      (parallel in/outflow; Poiseuille exact)
 *   INFLOW    u_z = 2 value (1 - (rho / R(z))^2), u_rho = 0: Poiseuille with mean speed value
 *   VELOCITY  u = fn(x)                               (manufactured solutions)
 *   TRACTION  sigma n = fn(x)                         (manufactured solutions)
 * Where two Dirichlet labels meet, the one applied later wins: axis, left, right, wall.
 * With no boundary that fixes the pressure level, p is pinned at vertex 0 and then shifted to
 * zero mean.
 */
#ifndef PF_STOKES_H
#define PF_STOKES_H

#include "asm.h"
#include "fe.h"
#include "lin.h"

typedef enum {
  STOKES_BC_NONE = 0, STOKES_BC_NOSLIP, STOKES_BC_AXIS, STOKES_BC_OPEN, STOKES_BC_PRESSURE,
  STOKES_BC_PARALLEL, STOKES_BC_INFLOW, STOKES_BC_VELOCITY, STOKES_BC_TRACTION
} stokes_bc_type;

typedef struct {
  stokes_bc_type type;
  double value;                                         /* end pressure or mean inflow speed */
  void (*fn)(const double *x, double *out, void *ctx);  /* VELOCITY or TRACTION: (z, rho) components */
  void *ctx;
} stokes_bc;

typedef struct {
  /* viscosity eta(phi) = (1 - phi) eta_0(z) + phi eta_in, eta_0 linear from left to right end;
   * eta_fn, when set, replaces it. */
  double eta_in, eta_out_left, eta_out_right;
  double (*eta_fn)(const double *x, double phi, void *ctx);
  void *eta_ctx;
  /* surface viscosity (used when a phase field is given) */
  double nu, grad_cut;
  /* wall friction on u_z: k(z) linear from fric_left to fric_right, acting within (normal)
   * distance fric_layer of the wall */
  double fric_left, fric_right, fric_layer;
  int fric_sampled; /* 1: chi_wall sampled at the assembly's quadrature points, not integrated exactly */
  /* body force per unit volume at quadrature point q of element E (may be NULL) */
  void (*force)(const fe_elem *E, int q, double *f, void *ctx);
  void *force_ctx;
  stokes_bc bc[MESH_NLABEL];
  asm_reuse reuse; /* factor reuse of the solve (asm.h); zero: factorise every time */
  /* block: FGMRES with the block preconditioner of saddle.h instead of the LU (reuse then does
   * not apply); tol its relative true residual; the velocity block is factorised anew when the
   * previous solve took more than refactor_its iterations (or failed) */
  struct { int on; double tol; int refactor_its; } block;
  /* The semi-implicit surface tension (numerics.capillary_stab; Hysing 2006, Baensch 2001): the
   * operator gets coef sigma(c) int |grad phi| (grad u P) : (grad v P) rho dA, P = I - n n the
   * tangential projection (hoop entry 1), i.e. the curvature force of the interface moved by
   * dt u^n: coef = theta dt Pe.  sigma(c) from c (NULL: sigma = 1).  u_old (increment form):
   * the same operator applied to (u_old_z, u_old_rho) goes to the right-hand side, so that only
   * the change u^n - u_old is penalised (second order in dt); stokes_assemble_matrix forms that
   * product from its own element matrices and stokes_assemble_rhs adds it.  coef 0: off. */
  /* mcoef: the Marangoni counterpart (numerics.marangoni_stab): the force Pe sigma'(c) grad_s c of
   * the concentration predicted at the end of the step, c - dt c div_s u^n, adds
   * mcoef c sigma'(c) int |grad phi| div_s u div_s v rho dA (a surface dilatational viscosity),
   * mcoef = theta_M dt Pe; it needs c. */
  struct { double coef, mcoef; const double *c, *u_old_z, *u_old_rho; } capstab;
} stokes_params;

typedef struct {
  double assemble, symbolic, numeric, solve; /* seconds in the last assemble / solve */
} stokes_timing;

typedef struct stokes stokes;

/* Defaults: eta = 1, nu = 1, grad_cut = 1e-4, no friction, no force; walls no-slip, axis
 * symmetry, open (stress-free) ends. */
void stokes_params_default(stokes_params *P);
int stokes_create(const mesh *m, lin_ordering ord, stokes **out);
void stokes_destroy(stokes **S);
/* Assemble matrix and right-hand side; phi (P2 coefficients) may be NULL (no interface). */
int stokes_assemble(stokes *S, const stokes_params *P, const double *phi);
/* stokes_assemble in two halves, bitwise the same system: the matrix (viscosity, friction,
 * surface viscosity on phi; the Dirichlet rows and columns) and then the right-hand side of
 * P->force, the tractions and the Dirichlet values, with the same P but for its force, which the
 * matrix half does not read.  Between them the matrix can be factorised (stokes_factor) while
 * the force is not known yet (solver/step/step.c runs it beside Cahn-Hilliard). */
int stokes_assemble_matrix(stokes *S, const stokes_params *P, const double *phi);
int stokes_assemble_rhs(stokes *S, const stokes_params *P);
/* Factorise the assembled matrix now; the next stokes_solve only solves (block: factorise the
 * velocity block if the policy of stokes_params.block asks for it). */
int stokes_factor(stokes *S);
/* Factor (symbolic analysis reused while the mesh is unchanged) and solve.  block: u_z, u_rho, p
 * on entry are the first guess of the Krylov solve (the last solution; zeros will do), so the
 * result depends on them and on the age of the factor to within block.tol: a restart from a
 * checkpoint (which keeps u and p but no factor) continues to within that, not bit for bit. */
int stokes_solve(stokes *S, double *u_z, double *u_rho, double *p);
const stokes_timing *stokes_timings(const stokes *S);
/* The last solve: iterations, factorisation, seconds (asm.h). */
const asm_solve_info *stokes_last_solve(const stokes *S);
const asm_system *stokes_system(const stokes *S);
const double *stokes_rhs(const stokes *S);
int stokes_ndof(const stokes *S);

/* Building blocks for systems that contain this one (the coupled Cahn-Hilliard-Stokes step):
 * the 15 x 15 element matrix and load vector in the local order [u_z 0..5 | u_rho 6..11 | p 12..14]
 * (phil: local phi values or NULL); the boundary terms added to b (velocity rows u_z at i,
 * u_rho at n2 + i) and the Dirichlet list in the same numbering, ending with the pressure pin at
 * 2 n2 (vertex 0) when no boundary fixes the pressure level (idx, val hold 2 n2 + 1); and the
 * shift of a P1 pressure to zero mean. */
void stokes_element(const stokes_params *P, const mesh *m, const fe_elem *E, const double *phil, double *K, double *F);
/* b NULL: the Dirichlet values only. */
int stokes_boundary(const mesh *m, const stokes_params *P, double *b, int *idx, double *val, int *nd);
void stokes_pressure_zero_mean(const mesh *m, double *p);

/* The viscosity eta(x, phi) the assembly uses (stokes_params above), for tests and outputs. */
double stokes_viscosity(const stokes_params *P, const mesh *m, const double *x, double phi);

/* ||div u||_{L2} and ||grad u||_{L2} (axisymmetric, with hoop terms) of a P2 velocity. */
void stokes_div_norm(const mesh *m, const double *u_z, const double *u_rho, double *div_l2, double *grad_l2);

#endif
