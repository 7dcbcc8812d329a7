/* io_h5: a time series of meshes and P1/P2 fields in one HDF5 file, described by an XDMF (v3)
 * file that ParaView opens directly (docs/hdf5_layout.md gives the layout precisely).
 *
 * The mesh may change from step to step (adaptive refinement), so every step is a group
 * /step_NNNNNN with its own geometry: the P2 nodes in pfcell's dof order (vertices 0..nv-1,
 * then the midpoint of edge e as node nv + e), the 6-node triangles in XDMF/VTK order
 * (v0, v1, v2, mid(v0,v1), mid(v1,v2), mid(v2,v0)), one node array per field (a P1 field
 * is written at the P2 nodes with midpoint = mean of the two end values), and the raw mesh
 * (vertices, triangles, channel geometry) from which mesh_create rebuilds it exactly.
 *
 * The XDMF file is rewritten completely after each step, atomically (temporary file, then
 * rename), and only after the step's HDF5 data were flushed, so it never references data that
 * are not in the file.  HDF5 errors become PF_ERR_IO with the path and dataset in the message;
 * HDF5's own error printing is silenced inside these routines (and restored on return).
 */
#ifndef PF_IO_H5_H
#define PF_IO_H5_H

#include "fe.h"
#include "mesh.h"

#define IO_H5_NAME_MAX 64 /* field names: 1..63 characters of [A-Za-z0-9_] */

typedef struct io_h5 io_h5;

/* Create (truncate) the HDF5 file and the XDMF file.  Both must lie in the same directory
 * (same directory prefix): the XDMF refers to the HDF5 file by its base name. */
int io_h5_create(const char *h5path, const char *xdmfpath, io_h5 **out);
/* Reopen a file written by io_h5 to continue a run restarted from a checkpoint at time t_keep:
 * keep steps 0 .. k-1, where step k is the first with time > t_keep (in a run's increasing
 * times: the steps with time <= t_keep), unlink steps k, k+1, ... (their file space is not
 * reclaimed), rewrite the XDMF file for the kept steps, and return a writer whose next step
 * is number k.  A missing h5path is created as by io_h5_create.  On failure neither file has
 * been changed, except that the XDMF may already list only the kept steps. */
int io_h5_open_append(const char *h5path, const char *xdmfpath, double t_keep, io_h5 **out);
/* Append step number io_h5_nsteps_written(w): mesh m and nfield fields, field f named
 * names[f], of order orders[f], with fe_ndof(m, orders[f]) values data[f] in pfcell's dof
 * order.  The names may differ from step to step. */
int io_h5_write_step(io_h5 *w, double time, const mesh *m, int nfield, const char *const *names,
                     const fe_order *orders, const double *const *data);
int io_h5_nsteps_written(const io_h5 *w);
/* Close both files and free the writer; *w = NULL.  Accepts w == NULL and *w == NULL. */
int io_h5_close(io_h5 **w);

/* Readers (each opens and closes the file; for tests and restarts).  They read layouts 1 and 2. */
int io_h5_nsteps(const char *h5path, int *nstep);
/* Time and mesh of a step, rebuilt with mesh_create from the stored vertices, triangles and
 * channel geometry (identical numbering of vertices and triangles). */
int io_h5_read_mesh(const char *h5path, int step, double *time, mesh **out);
/* Field `name` of a step in the space of order k on m, the mesh io_h5_read_mesh returned for
 * that step: u has fe_ndof(m, k) entries.  The values are placed through the stored tri6
 * connectivity, so they are right even if m numbers its edges differently from the writer.
 * k = FE_P1 takes the vertex values (the P1 interpolant of a P2 field). */
int io_h5_read_field(const char *h5path, int step, const char *name, const mesh *m, fe_order k, double *u);
/* *has = 1 if step `step` of h5path holds field `name`, else 0. */
int io_h5_has_field(const char *h5path, int step, const char *name, int *has);
/* Any 1-D or 2-D numeric dataset, e.g. "/step_000002/tri6", converted to double: rows x cols
 * (cols = 1 for 1-D) row-major values in *out, to be freed with free(). */
int io_h5_read_array(const char *h5path, const char *dset, int *rows, int *cols, double **out);
/* Add or replace dataset dset (e.g. "/state/scalars"; missing groups on its path are created)
 * in the existing file h5path, which no writer may have open: rows x cols row-major float64
 * values (a 1-D dataset of rows values when cols = 1), as io_h5_read_array reads them back.
 * dset must not lie in a step group; an existing object there must be a dataset. */
int io_h5_write_array(const char *h5path, const char *dset, int rows, int cols, const double *data);

#endif
