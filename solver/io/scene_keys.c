/* scene_keys: the table of every section.key (scene_keys.h): type, place in the struct, range,
 * default and meaning.  Adding a key is one line here and its field in struct scene. */
#include "scene_keys.h"

#include <limits.h>
#include <math.h>


static const char *const W_SHAPE[] = {"cigar", "sphere", NULL};
static const char *const W_FLOW[] = {"stokes", "off", NULL};
static const char *const W_INTERFACE[] = {"cahn-hilliard", "frozen", NULL};
static const char *const W_SURFACE[] = {"active", "passive", "off", NULL};
static const char *const W_SWITCH[] = {"off", "on", NULL};
static const char *const W_COUPLING[] = {"split", "monolithic", NULL};
static const char *const W_LAPLACIAN[] = {"planar", "axisymmetric", NULL};
const char *const scene_ends_words[] = {"open", "inflow", "pressure", "closed", NULL};
static const char *const W_WALLPHI[] = {"dirichlet", "overdetermined", "natural", NULL};
static const char *const W_WALLV[] = {"noslip", "normal", "free", NULL};
static const char *const W_CONC[] = {"noise", "mode", "uniform", NULL};
static const char *const W_MASSCORR[] = {"restoring", "paper", NULL};
static const char *const W_ORDER[] = {"default", "amd", "metis", "cholmod", NULL};
static const char *const W_SOLVER[] = {"direct", "reuse", NULL};
static const char *const W_MEMORY[] = {"retain", "system", NULL};
static const char *const W_CHOL[] = {"simplicial", "supernodal", "auto", NULL};
static const char *const W_QUAD[] = {"collapsed", "symmetric", NULL};
static const char *const W_STOKES[] = {"lu", "block", NULL};
static const char *const W_CAPSTAB[] = {"increment", "full", NULL};
static const char *const W_TIME[] = {"euler", "bdf2", NULL};
static const char *const W_REMESH[] = {"interpolate", "conserve", NULL};
static const char *const W_FRICTION[] = {"exact", "sampled", NULL};
static const char *const W_GUARD[] = {"off", "warn", "stop", NULL};
static const char *const W_GUARD_AUTO[] = {"off", "warn", "stop", "auto", NULL};
static const char *const W_GUARD_END[] = {"off", "warn", "stop", "end", NULL};

#define OFF(m) offsetof(scene, m)
#define REAL(sec, key, m, lo, hi, lo_open, hi_open, def, doc) \
  {sec, key, T_REAL, OFF(m), lo, hi, lo_open, hi_open, NULL, def, 0, doc}
#define POS(sec, key, m, def, doc) REAL(sec, key, m, 0, INFINITY, 1, 0, def, doc)
#define NONNEG(sec, key, m, def, doc) REAL(sec, key, m, 0, INFINITY, 0, 0, def, doc)
#define ANY(sec, key, m, def, doc) REAL(sec, key, m, -INFINITY, INFINITY, 0, 0, def, doc)
#define INT(sec, key, m, lo, hi, def, doc) {sec, key, T_INT, OFF(m), lo, hi, 0, 0, NULL, def, 0, doc}
#define CHOICE(sec, key, m, words, def, doc) \
  {sec, key, T_CHOICE, OFF(m), 0, 0, 0, 0, words, def, 0, doc}
#define ETA(sec, key, m, flag, doc) {sec, key, T_ETA, OFF(m), 0, INFINITY, 1, 0, NULL, 1, OFF(flag), doc}

const key_info scene_keys[] = {
  POS("domain", "length", domain.length, 12, "channel length; z in [-length/2, length/2]"),
  POS("domain", "radius", domain.radius, 1, "wall radius at z = 0 (the length unit R)"),
  REAL("domain", "slant_deg", domain.slant_deg, -45, 45, 1, 1, 0,
       "wall opening angle in degrees: R(z) = radius + tan(slant_deg) z, wider on the right if > 0"),
  CHOICE("cell", "shape", cell.shape, W_SHAPE, SCENE_CIGAR,
         "initial shape: cigar (cylinder with hemispherical caps) or sphere"),
  POS("cell", "length", cell.length, 3.24, "cigar: total length, caps included"),
  POS("cell", "height", cell.height, 1.84, "cigar: diameter; the caps have radius height/2"),
  POS("cell", "radius", cell.radius, 0.92, "sphere: radius"),
  ANY("cell", "center", cell.center, 0, "z of the cell centre (count = 2: of the pair)"),
  INT("cell", "count", cell.count, 0, 2, 1, "number of cells on the axis (0: none, the channel flow alone)"),
  POS("cell", "spacing", cell.spacing, 4,
      "count = 2: distance of the two centres (cells at center -/+ spacing/2)"),
  CHOICE("model", "flow", model.flow, W_FLOW, SCENE_FLOW_STOKES, "stokes: solve for the flow; off: u = 0"),
  CHOICE("model", "interface", model.interface, W_INTERFACE, SCENE_INTERFACE_CH,
         "cahn-hilliard: evolve phi; frozen: phi stays as initialised"),
  CHOICE("model", "surface", model.surface, W_SURFACE, SCENE_SURFACE_ACTIVE,
         "active: sigma(c) = 2c^2/(c^2+1); passive: sigma = 1 (droplet, c decoupled); off: sigma = 0"),
  CHOICE("model", "extension", model.extension, W_SWITCH, SCENE_ON,
         "on: advect phi and c with the extended velocity v; off: with u"),
  CHOICE("model", "coupling", model.coupling, W_COUPLING, SCENE_COUPLING_SPLIT,
         "split: paper appendix (phi advected by v^{n-1}); monolithic: phi advected by the new u, "
         "Cahn-Hilliard and Stokes solved together"),
  CHOICE("model", "mu_laplacian", model.mu_laplacian, W_LAPLACIAN, SCENE_LAPLACIAN_PLANAR,
         "operator in div(M grad mu): planar (the paper's, volume preserving) or axisymmetric"),
  CHOICE("model", "mass_correction", model.mass_correction, W_MASSCORR, SCENE_MASSCORR_RESTORING,
         "restoring: (alpha/dt)|grad phi|(m0 - m)/A removes a mass error; paper: the printed form"),
  NONNEG("model", "Pe", model.Pe, 25, "Peclet number (active tension against diffusion)"),
  NONNEG("model", "nu", model.nu, 1, "surface viscosity ratio eta_s/eta_b"),
  POS("model", "eta_in", model.eta_in, 1, "viscosity inside the cell, eta_1 R/eta_b"),
  POS("model", "eta_out", model.eta_out, 1, "viscosity outside the cell, eta_0 R/eta_b"),
  ETA("model", "eta_out_left", model.eta_out_left, model.eta_out_left_set,
      "eta_0 at z = -length/2, linear to eta_out_right (viscotaxis); the word eta_out: follow eta_out"),
  ETA("model", "eta_out_right", model.eta_out_right, model.eta_out_right_set,
      "eta_0 at z = +length/2; the word eta_out: follow eta_out"),
  NONNEG("model", "friction_left", model.friction_left, 0, "wall friction k at z = -length/2, linear in z"),
  NONNEG("model", "friction_right", model.friction_right, 0, "wall friction k at z = +length/2"),
  POS("model", "friction_layer", model.friction_layer, 0.05, "friction acts within this distance of the wall"),
  CHOICE("model", "friction_rule", model.friction_rule, W_FRICTION, SCENE_FRICTION_EXACT,
         "exact: the layer integrated exactly on each clipped triangle (decisions 19); sampled: chi_wall "
         "sampled at the quadrature points of the assembly's rule"),
  POS("model", "M", model.M, 1e-3, "Cahn-Hilliard mobility"),
  POS("model", "eps", model.eps, 0.02, "interface thickness epsilon"),
  NONNEG("model", "beta", model.beta, 0.01, "volume correction"),
  NONNEG("model", "alpha", model.alpha, 0.25, "surface mass correction"),
  NONNEG("model", "grad_cut", model.grad_cut, 1e-4, "|grad phi|* = 0 where |grad phi| <= grad_cut"),
  POS("model", "diffusion_floor", model.diffusion_floor, 0.1,
      "lower bound of |grad phi| in the diffusion terms of the c and v equations"),
  CHOICE("boundary", "ends", boundary.ends, scene_ends_words, SCENE_ENDS_OPEN,
         "open: normal stress 0, parallel flow; inflow: Poiseuille inflow of mean speed u_in at the left end; "
         "pressure: p_left and p_right at the ends; closed: no-slip ends (a closed box)"),
  CHOICE("boundary", "wall_phi", boundary.wall_phi, W_WALLPHI, SCENE_WALLPHI_DIRICHLET,
         "phase field on the wall: dirichlet: phi = 0 in place of the mu equation (no flux of mu kept); "
         "overdetermined: phi = 0 in place of the phi equation and n . grad phi = 0 in the mu equation "
         "(the paper's printed pair, repels the cell); natural: n . grad phi = 0 only"),
  CHOICE("boundary", "wall_v", boundary.wall_v, W_WALLV, SCENE_WALLV_FREE,
         "extension velocity v on the wall: noslip: v = 0; normal: v_rho = 0 only; free: natural "
         "(no flux of n . grad v)"),
  ANY("boundary", "u_in", boundary.u_in, 0, "ends = inflow: mean inflow speed at z = -length/2"),
  ANY("boundary", "p_left", boundary.p_left, 0, "ends = pressure: pressure at z = -length/2"),
  ANY("boundary", "p_right", boundary.p_right, 0, "ends = pressure: pressure at z = +length/2"),
  CHOICE("init", "concentration", init.concentration, W_CONC, SCENE_INIT_NOISE,
         "initial c: noise (c0 + width (U - 1/2)), mode (c0 + amplitude P_mode(cos theta)), uniform (c0)"),
  NONNEG("init", "c0", init.c0, 1, "base concentration"),
  NONNEG("init", "width", init.width, 0.1, "noise: c uniform in [c0 - width/2, c0 + width/2)"),
  INT("init", "mode", init.mode, 1, INT_MAX, 1,
      "mode: Legendre index of P_mode(cos theta), theta from the +z axis"),
  ANY("init", "amplitude", init.amplitude, 0.002, "mode: amplitude (|amplitude| <= c0)"),
  INT("init", "seed", init.seed, 0, INT_MAX, 1, "noise: random seed"),
  NONNEG("init", "noise_length", init.noise_length, 0,
         "noise: 0: a value at every P2 node (mesh dependent); > 0: values on a lattice of this spacing, "
         "interpolated bilinearly (the same field on every mesh)"),
  NONNEG("init", "relax_time", init.relax_time, 0,
         "> 0: the cell first relaxes in the channel as a passive droplet (surface = passive, c = c0) for this "
         "time; then the clock starts at t = 0 and c is initialised on the relaxed shape"),
  POS("numerics", "dt", numerics.dt, 0.01, "time step"),
  NONNEG("numerics", "t_end", numerics.t_end, 15, "end time"),
  POS("numerics", "h_int", numerics.h_int, 5.52e-3, "grid size at the interface (0.05 < phi < 0.95)"),
  POS("numerics", "h_bulk", numerics.h_bulk, 0.25, "grid size away from the interface"),
  INT("numerics", "adapt_interval", numerics.adapt_interval, 1, INT_MAX, 10,
      "adapt the mesh every this many steps"),
  NONNEG("numerics", "adapt_margin", numerics.adapt_margin, 2,
         "the fine band reaches this many eps beyond the interface"),
  CHOICE("numerics", "remesh_mass", numerics.remesh_mass, W_REMESH, SCENE_REMESH_INTERPOLATE,
         "c after a remesh: interpolate (nodal transfer) or conserve (the transferred c scaled so that the surface "
         "mass is the one before the remesh)"),
  CHOICE("numerics", "ordering", numerics.ordering, W_ORDER, SCENE_ORDER_DEFAULT,
         "fill-reducing ordering of the sparse factorisations"),
  CHOICE("numerics", "solver", numerics.solver, W_SOLVER, SCENE_SOLVER_DIRECT,
         "linear systems of a step: direct: a new factorisation every step; reuse: FGMRES preconditioned "
         "by the last factorisation, a new one only when that needs more than krylov_max_its iterations"),
  CHOICE("numerics", "memory", numerics.memory, W_MEMORY, SCENE_MEMORY_RETAIN,
         "the allocator's policy for the whole process: retain: freed memory stays mapped, so each step's "
         "factorisations reuse pages instead of faulting in fresh ones (results bitwise the same, peak memory "
         "higher); system: the allocator left as it is"),
  CHOICE("numerics", "cholesky", numerics.cholesky, W_CHOL, SCENE_CHOL_SIMPLICIAL,
         "the extension's two CHOLMOD factorisations: simplicial (2 to 2.6 times faster on these P2 systems), "
         "supernodal, or auto (CHOLMOD's choice: supernodal here, the method before 2026-12-24)"),
  CHOICE("numerics", "quadrature", numerics.quadrature, W_QUAD, SCENE_QUAD_COLLAPSED,
         "the triangle rules of every assembly, for the whole process: collapsed: Gauss-Legendre on the "
         "collapsed square (9, 16, 25 points for degrees 4, 6, 8); symmetric: Dunavant's rules of the "
         "same degree (6, 12, 16 points; collapsed above degree 8)"),
  CHOICE("numerics", "time_scheme", numerics.time_scheme, W_TIME, SCENE_TIME_EULER,
         "euler: the paper's split step (backward Euler, explicit couplings lagged one step); bdf2: "
         "second order (BDF2 for phi and c, extrapolated velocity and concentration; split coupling only)"),
  NONNEG("numerics", "start_time", numerics.start_time, 0,
         "start-up: every step that begins before this time is taken as start_substeps sub-steps"),
  INT("numerics", "start_substeps", numerics.start_substeps, 1, 64, 1,
      "start-up: sub-steps per step (of dt / start_substeps) before start_time; backward Euler ones under "
      "either scheme (bdf2 starts anew after them)"),
  NONNEG("numerics", "substep_courant", numerics.substep_courant, 0,
         "adaptive sub-steps: every step is split into the fewest equal sub-steps (at most max_substeps) "
         "that keep the interface Courant number max |v| dt_sub / h_int of the velocity the step begins with "
         "at or below this; backward Euler sub-steps under either scheme (bdf2 starts anew after them); 0: off "
         "(docs/time-stepping.md 2c)"),
  INT("numerics", "max_substeps", numerics.max_substeps, 1, 64, 1,
      "adaptive sub-steps: the most sub-steps of one step (dt / max_substeps is the smallest sub-step)"),
  POS("numerics", "krylov_tol", numerics.krylov_tol, 1e-8, "solver = reuse: relative residual of each solve"),
  INT("numerics", "krylov_max_its", numerics.krylov_max_its, 1, 200, 8,
      "solver = reuse: iterations before the step factorises anew"),
  CHOICE("numerics", "stokes_solver", numerics.stokes_solver, W_STOKES, SCENE_STOKES_LU,
         "the Stokes system: lu: UMFPACK on the whole saddle-point system (with numerics.solver); block: FGMRES "
         "with a block-triangular preconditioner, the velocity block by CHOLMOD, the Schur complement by the "
         "1/eta-weighted lumped pressure mass (docs/time-stepping.md)"),
  POS("numerics", "stokes_tol", numerics.stokes_tol, 1e-9,
      "stokes_solver = block: relative true residual ||b - K x|| / ||b|| of each solve"),
  INT("numerics", "stokes_refactor_its", numerics.stokes_refactor_its, 1, 1000, 30,
      "stokes_solver = block: the velocity block is factorised anew when the last solve took more iterations"),
  NONNEG("numerics", "capillary_stab", numerics.capillary_stab, 0,
         "semi-implicit surface tension: the Stokes operator gets theta dt Pe sigma(c) int |grad phi| grad u P : grad v P "
         "(the curvature force of the interface moved by dt u; 0: off)"),
  CHOICE("numerics", "capillary_stab_form", numerics.capillary_stab_form, W_CAPSTAB, SCENE_CAPSTAB_INCREMENT,
         "capillary_stab: increment: the term acts on u^n - u^(n-1) (second order in dt); full: on u^n (first order)"),
  NONNEG("numerics", "marangoni_stab", numerics.marangoni_stab, 0,
         "semi-implicit Marangoni force: the Stokes operator gets theta dt Pe c sigma'(c) int |grad phi| div_s u div_s v "
         "(the force of c moved by dt u; capillary_stab_form applies; 0: off)"),
  POS("output", "table_interval", output.table_interval, 0.1, "time between table and profile rows"),
  POS("output", "field_interval", output.field_interval, 1, "time between field snapshots"),
  POS("output", "checkpoint_interval", output.checkpoint_interval, 1, "time between checkpoints"),
  POS("guards", "volume", guards.volume, 0.02, "the volume guard trips when |V/V0 - 1| > volume"),
  CHOICE("guards", "volume_action", guards.volume_action, W_GUARD, SCENE_GUARD_STOP,
         "what the volume guard does: off, warn (once) or stop the run"),
  POS("guards", "mass", guards.mass, 0.02,
      "the surface-mass guard trips when |m/m0 - 1| > mass (surface = active only)"),
  CHOICE("guards", "mass_action", guards.mass_action, W_GUARD, SCENE_GUARD_STOP,
         "what the surface-mass guard does"),
  CHOICE("guards", "finite_action", guards.finite_action, W_GUARD, SCENE_GUARD_STOP,
         "what the guard on non-finite values (NaN, inf) in any field does"),
  POS("guards", "courant", guards.courant, 2,
      "the Courant guard trips when max |v| dt / h_int over the nodes with 0.05 < phi < 0.95 exceeds courant"),
  CHOICE("guards", "courant_action", guards.courant_action, W_GUARD, SCENE_GUARD_STOP,
         "what the Courant guard does"),
  CHOICE("guards", "topology_action", guards.topology_action, W_GUARD_AUTO, SCENE_GUARD_AUTO,
         "what the topology guards (cells: number of components of phi > 1/2 other than cell.count; "
         "axis: a component off the axis) do; auto: stop with one cell, warn with two"),
  POS("guards", "c_negative", guards.c_negative, 1e-6,
      "the concentration guard trips when min c < -c_negative on the nodes with 0.05 < phi < 0.95 "
      "(surface = active only)"),
  CHOICE("guards", "c_negative_action", guards.c_negative_action, W_GUARD, SCENE_GUARD_WARN,
         "what the concentration guard does"),
  NONNEG("guards", "opening", guards.opening, 1,
         "the opening guard trips when a cell's phi = 1/2 crossing on the axis comes within opening of a channel end "
         "(z = -+length/2), checked at the table rows"),
  CHOICE("guards", "opening_action", guards.opening_action, W_GUARD_END, SCENE_OPENING_END,
         "what the opening guard does: off, warn (once), stop (a failure), end (the run ends as finished at that "
         "table row: the cell has reached the channel's end)"),
};
_Static_assert(sizeof scene_keys / sizeof scene_keys[0] == SCENE_NKEYS, "SCENE_NKEYS in scene.h must match the key table");
_Static_assert(sizeof(scene_shape) == sizeof(int), "choice fields are stored as int");

const char *const scene_sections[] = {"domain",   "cell",   "model",  "boundary", "init",
                                       "numerics", "output", "guards", NULL};

