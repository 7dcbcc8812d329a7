/* scene: the parameters of one run, read from an INI scene file plus command-line overrides.
 *
 *   scene s;
 *   PF_TRY(scene_load("data/scenes/default.ini", &s));    // Table I defaults, then the file
 *   PF_TRY(scene_override(&s, "model.Pe=20"));            // "section.key=value", in order
 *   PF_TRY(scene_validate(&s));                           // ranges and consistency
 *   PF_TRY(scene_write(&s, f));                           // fully resolved; re-loads to s
 *
 * Every key, its range and its meaning is in docs/scenes.md (and in the comments scene_write
 * emits).  A scene is a plain value: no allocation, copy it with `=`.
 *
 * Errors are PF_ERR_INPUT with ONE message naming where the value came from ("FILE:LINE" or
 * "command line"), the section.key, the offending value and what is allowed; PF_ERR_IO when a
 * file cannot be read or written; PF_ERR_ARG for NULL arguments.  scene_load and
 * scene_override check syntax and the range of each value as it is set; the checks that
 * involve several keys (the cell fits in the channel, h_int against eps, ...) are in
 * scene_validate, so that an override can still repair them.  After a failed scene_load or
 * scene_override, *s holds what was set before the error.  Sections, keys and choice words
 * are case-insensitive; a key given twice in one file is an error (command-line overrides
 * simply apply in order).
 *
 * Conventions the solver must follow (documented here because the scene defines them):
 *  - z in [-length/2, length/2]; wall radius R(z) = radius + tan(slant_deg) z (mesh.h).
 *  - count = 2: the cells are centred at center -/+ spacing/2.
 *  - cigar: cylinder of radius height/2 with hemispherical caps, total length `length`.
 *  - eta_out_left / eta_out_right: exterior viscosity eta_0 at z = -length/2 / +length/2,
 *    linear in between.  Unless set explicitly each equals eta_out (then there is no gradient);
 *    the fields always hold the resolved values, the *_set flags say which were explicit.
 *    Change eta_out through scene_override so the unset sides follow it.
 *  - friction k(z) linear from friction_left to friction_right, within friction_layer of the
 *    wall.
 *  - init: noise: c = c0 + width (U - 1/2), U uniform in [0, 1) from `seed`;
 *    mode: c = c0 + amplitude P_mode(cos theta), theta the angle from the +z axis about the
 *    cell centre (mode 1, amplitude > 0: more myosin at the right end); uniform: c = c0.
 */
#ifndef PF_SCENE_H
#define PF_SCENE_H

#include <stdio.h>

typedef enum { SCENE_CIGAR, SCENE_SPHERE } scene_shape;
typedef enum { SCENE_FLOW_STOKES, SCENE_FLOW_OFF } scene_flow;
typedef enum { SCENE_INTERFACE_CH, SCENE_INTERFACE_FROZEN } scene_interface;
typedef enum { SCENE_SURFACE_ACTIVE, SCENE_SURFACE_PASSIVE, SCENE_SURFACE_OFF } scene_surface;
typedef enum { SCENE_OFF, SCENE_ON } scene_switch;
typedef enum { SCENE_COUPLING_SPLIT, SCENE_COUPLING_MONOLITHIC } scene_coupling;
typedef enum { SCENE_LAPLACIAN_PLANAR, SCENE_LAPLACIAN_AXI } scene_laplacian;
typedef enum { SCENE_ENDS_OPEN, SCENE_ENDS_INFLOW, SCENE_ENDS_PRESSURE, SCENE_ENDS_CLOSED } scene_ends;
typedef enum { SCENE_WALLPHI_DIRICHLET, SCENE_WALLPHI_OVERDETERMINED, SCENE_WALLPHI_NATURAL } scene_wall_phi;
typedef enum { SCENE_WALLV_NOSLIP, SCENE_WALLV_NORMAL, SCENE_WALLV_FREE } scene_wall_v;
typedef enum { SCENE_INIT_NOISE, SCENE_INIT_MODE, SCENE_INIT_UNIFORM } scene_init_c;
typedef enum { SCENE_MASSCORR_RESTORING, SCENE_MASSCORR_PAPER } scene_masscorr;
typedef enum { SCENE_ORDER_DEFAULT, SCENE_ORDER_AMD, SCENE_ORDER_METIS, SCENE_ORDER_CHOLMOD } scene_ordering;
typedef enum { SCENE_SOLVER_DIRECT, SCENE_SOLVER_REUSE } scene_solver;
typedef enum { SCENE_MEMORY_RETAIN, SCENE_MEMORY_SYSTEM } scene_memory;
typedef enum { SCENE_CHOL_SIMPLICIAL, SCENE_CHOL_SUPERNODAL, SCENE_CHOL_AUTO } scene_cholesky;
typedef enum { SCENE_QUAD_COLLAPSED, SCENE_QUAD_SYMMETRIC } scene_quadrature;
typedef enum { SCENE_STOKES_LU, SCENE_STOKES_BLOCK } scene_stokes_solver;
typedef enum { SCENE_CAPSTAB_INCREMENT, SCENE_CAPSTAB_FULL } scene_capstab_form;
typedef enum { SCENE_TIME_EULER, SCENE_TIME_BDF2 } scene_time_scheme;
typedef enum { SCENE_REMESH_INTERPOLATE, SCENE_REMESH_CONSERVE } scene_remesh_mass;
typedef enum { SCENE_FRICTION_EXACT, SCENE_FRICTION_SAMPLED } scene_friction_rule;
/* What a guard (guard.h) does when it trips; auto (topology only): stop with one cell, warn with two. */
typedef enum { SCENE_GUARD_OFF, SCENE_GUARD_WARN, SCENE_GUARD_STOP, SCENE_GUARD_AUTO, SCENE_GUARD_END } scene_guard_action;
/* What the opening guard does (its words: off, warn, stop, end); end: the run ends as finished at
 * the first table row at which it trips (guard.h).  The first three equal SCENE_GUARD_*. */
typedef enum { SCENE_OPENING_OFF, SCENE_OPENING_WARN, SCENE_OPENING_STOP, SCENE_OPENING_END } scene_opening_action;

#define SCENE_NKEYS 87        /* number of section.key entries (scene.c checks it) */
#define SCENE_SOURCE_MAX 512  /* stored length of the scene file path (for messages) */

typedef struct {
  struct {
    double length, radius, slant_deg;
  } domain;
  struct {
    scene_shape shape;
    double length, height, radius, center;
    int count;
    double spacing;
  } cell;
  struct {
    scene_flow flow;
    scene_interface interface;
    scene_surface surface;
    scene_switch extension;
    scene_coupling coupling;
    scene_laplacian mu_laplacian;
    scene_masscorr mass_correction;
    double Pe, nu, eta_in, eta_out, eta_out_left, eta_out_right;
    int eta_out_left_set, eta_out_right_set;  /* explicit in the file or command line */
    double friction_left, friction_right, friction_layer;
    int friction_rule; /* scene_friction_rule */
    double M, eps, beta, alpha, grad_cut, diffusion_floor;
  } model;
  struct {
    scene_ends ends;
    scene_wall_phi wall_phi;
    scene_wall_v wall_v;
    double u_in, p_left, p_right;
  } boundary;
  struct {
    scene_init_c concentration;
    double c0, width;
    int mode;
    double amplitude;
    int seed;
    double noise_length;
    double relax_time;
  } init;
  struct {
    double dt, t_end, h_int, h_bulk;
    int adapt_interval;
    double adapt_margin;
    scene_remesh_mass remesh_mass; /* c after a remesh: interpolated, or scaled to the old surface mass */
    scene_ordering ordering;
    scene_solver solver;
    scene_memory memory; /* the allocator's policy (pf_memory_retain), applied by sim_create */
    scene_cholesky cholesky; /* the extension's CHOLMOD factorisations (lin_chol_set_method) */
    scene_quadrature quadrature; /* the assemblies' triangle rules (fe_quad_set_family), set by sim_create */
    scene_time_scheme time_scheme;
    double start_time; /* steps beginning before it are split into start_substeps sub-steps */
    int start_substeps;
    double substep_courant; /* > 0: each step split so that max |v| dt_sub / h_int <= it (0: off) */
    int max_substeps;       /* at most this many such sub-steps per step */
    double krylov_tol;
    int krylov_max_its;
    scene_stokes_solver stokes_solver; /* lu: UMFPACK; block: FGMRES, block preconditioner (saddle.h) */
    double stokes_tol;
    int stokes_refactor_its;
    double capillary_stab;      /* theta of the semi-implicit surface tension (0: off) */
    scene_capstab_form capillary_stab_form;
    double marangoni_stab; /* theta_M of the semi-implicit Marangoni force (0: off) */
  } numerics;
  struct {
    double table_interval, field_interval, checkpoint_interval;
  } output;
  struct {
    double volume, mass, courant, c_negative, opening; /* thresholds (guard.h) */
    scene_guard_action volume_action, mass_action, finite_action, courant_action, topology_action,
        c_negative_action;
    scene_opening_action opening_action;
  } guards;
  /* Provenance, for messages only (not part of the scene's value): the file last loaded and,
   * per key in docs order, the line that set it (0: default, -1: command line). */
  char source[SCENE_SOURCE_MAX];
  int line[SCENE_NKEYS];
} scene;

/* *s = the paper's Table I defaults (docs/scenes.md). */
int scene_defaults(scene *s);
/* *s = defaults, then the keys of the INI file at path. */
int scene_load(const char *path, scene *s);
/* Apply one "section.key=value" assignment (from the command line). */
int scene_override(scene *s, const char *assignment);
/* Every value in range and the values consistent with each other. */
int scene_validate(const scene *s);
/* The fully resolved scene as INI: every key, each with a comment giving its meaning and
 * range.  scene_load of the output gives back s (all values; provenance aside). */
int scene_write(const scene *s, FILE *f);
/* The scene-file word of an end condition ("open", "inflow", "pressure", "closed"). */
const char *scene_ends_name(scene_ends e);
/* The first key (in docs order) whose value differs between a and b, skipping the keys named
 * "section.key" in skip (NULL-terminated list, or NULL): its index, and in buf (n bytes)
 * "section.key = <a's value> against <b's value>"; -1 (and an empty buf) when none differs.
 * Values compare as resolved numbers (an eta given as eta_out equals the number it stands for). */
int scene_first_difference(const scene *a, const scene *b, const char *const *skip, char *buf, size_t n);

#endif
