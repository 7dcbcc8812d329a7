/* fields: the discrete state on one mesh: the P2 fields phi, mu, u = (u_z, u_rho),
 * v = (v_z, v_rho) (the extended velocity) and c, and the P1 pressure p.
 * Invariants: F->m is owned by F; every P2 array has fe_ndof(F->m, FE_P2) values in pfcell's dof
 * order (vertices, then edge midpoints), p has F->m->nv values.  On remeshing (fields_transfer)
 * the mesh and every array are replaced together, so they always belong to the same mesh. */
#ifndef PF_FIELDS_H
#define PF_FIELDS_H

#include "adapt.h"
#include "io_h5.h"
#include "mesh.h"

/* FIELD_NOUT fields are the state written to the field series; the four after them are the
 * history of the two-step scheme (numerics.time_scheme = bdf2, step.h): phi, c, v_z, v_rho of
 * the step before the state.  hist = 0: none is valid; 1: phi and c (after the first step: the
 * initial velocity is not a solved one); 2: all four.  Checkpoints keep the valid ones. */
enum {
  FIELD_PHI, FIELD_MU, FIELD_UZ, FIELD_UR, FIELD_VZ, FIELD_VR, FIELD_C, FIELD_NOUT,
  FIELD_PHI_PREV = FIELD_NOUT, FIELD_C_PREV, FIELD_VZ_PREV, FIELD_VR_PREV, FIELD_NP2
};

typedef struct {
  mesh *m;
  double *f[FIELD_NP2];
  double *p;
  int hist; /* 0, 1 or 2: how many *_PREV pairs hold the step before the state (above) */
} fields;

/* Zero fields on m.  On success *out owns m; on failure the caller still does. */
int fields_create(mesh *m, fields **out);
void fields_destroy(fields **F);
/* Name of field k as written to HDF5 ("phi", "mu", "u_z", "u_rho", "v_z", "v_rho", "c",
 * "phi_prev", "c_prev", "v_z_prev", "v_rho_prev"; k = FIELD_NP2: "p"). */
const char *fields_name(int k);

/* What a remesh did: sizes, the sharp cell volume V = vol(phi > 1/2) and the surface mass
 * 2 pi int |grad phi|* c rho before and after the transfer, the same mass of the bdf2 history
 * (phi_prev, c_prev; 0 when hist = 0), and its cost. */
typedef struct {
  int nt_old, nt_new;
  double V_old, V_new, m_old, m_new, mp_old, mp_new;
  double t_build, t_transfer;
} fields_report;

/* Rebuild the mesh around the phi = 1/2 contour (adapt_rebuild) and move every field to it by
 * nodal interpolation.  grad_cut as in |grad phi|* (for the surface mass of the report). */
int fields_transfer(fields *F, const mesh *macro, const adapt_params *p, double grad_cut, fields_report *rep);

/* The fields and time t as the next step of the open writer w (io_h5.h; the FIELD_NOUT state
 * fields and p); fields_write makes a new file pair holding just that step with the valid history
 * fields as well (checkpoints), and fields_read rebuilds the fields and hist from step 0 of such
 * a file. */
int fields_append(const fields *F, double t, io_h5 *w);
int fields_write(const fields *F, double t, const char *h5path, const char *xdmfpath);
int fields_read(const char *h5path, double *t, fields **out);

#endif
