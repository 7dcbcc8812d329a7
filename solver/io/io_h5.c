#include "io_h5.h"

#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pf_util.h"

#define H5_NONE ((hid_t)-1)
/* Layout version (docs/hdf5_layout.md): 1 = step groups in name order; 2 = step groups track
 * link creation order, so the fields can be listed in the order they were written. */
#define IO_H5_VERSION 2
#define IO_H5_MAXSTEP 1000000 /* group names step_NNNNNN */

/* What the XDMF file needs to describe one step already in the HDF5 file. */
typedef struct {
  double time;
  int nt, n2, nfield;
  char (*names)[IO_H5_NAME_MAX];
} io_step;

struct io_h5 {
  char *h5path, *xdmfpath, *tmppath;
  char *xbase; /* base name of h5path, XML-escaped: how the XDMF refers to the HDF5 file */
  hid_t file;
  hid_t gcpl; /* step groups: link creation order tracked and indexed (layout version 2) */
  int nstep, cap;
  io_step *steps; /* [cap], the first nstep are on disk */
};

/* XDMF/VTK slot s of a 6-node triangle holds pfcell's local P2 node XDMF_FROM_LOCAL[s]:
 * pfcell's local 3, 4, 5 are the midpoints of (v1,v2), (v2,v0), (v0,v1); XDMF wants
 * (v0,v1), (v1,v2), (v2,v0) in slots 3, 4, 5. */
static const int XDMF_FROM_LOCAL[6] = {0, 1, 2, 5, 3, 4};

/* ---- HDF5 error handling: silence HDF5's printing, turn its error stack into a message ---- */

typedef struct { H5E_auto2_t fn; void *data; } h5_quiet;

static h5_quiet quiet_begin(void)
{
  h5_quiet q = {NULL, NULL};
  H5Eget_auto2(H5E_DEFAULT, &q.fn, &q.data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  return q;
}

static void quiet_end(h5_quiet q) { H5Eset_auto2(H5E_DEFAULT, q.fn, q.data); }

static herr_t innermost_desc(unsigned n, const H5E_error2_t *e, void *buf)
{
  if (n == 0 && e->desc) snprintf(buf, 256, "%s", e->desc);
  return 0;
}

/* Record PF_ERR_IO with the caller's message and the most specific HDF5 error description
 * (read before any further HDF5 call clears the stack). */
static int h5_error(const char *file, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int h5_error(const char *file, int line, const char *fmt, ...)
{
  char msg[1536], desc[256] = "";
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_desc, desc);
  return pf_error(PF_ERR_IO, file, line, "%s%s%s%s", msg, desc[0] ? " (HDF5: " : "", desc, desc[0] ? ")" : "");
}

/* Like PF_CHECK for an HDF5 call, which returns a negative value on failure. */
#define H5_TRY(call, ...) \
  do { if ((call) < 0) { st = h5_error(__FILE__, __LINE__, __VA_ARGS__); goto done; } } while (0)

/* ---- small HDF5 helpers ---- */

/* Dataset loc/name of H5LT's memory type mt, which it also stores (H5T_NATIVE_DOUBLE, _INT:
 * IEEE F64LE and I32LE, as writer_new checks): rows x cols, or rows when cols = 0. */
static int write_dset(hid_t loc, const char *where, const char *name, hid_t mt, int rows, int cols, const void *buf)
{
  int st = PF_OK;
  const hsize_t dims[2] = {(hsize_t)rows, (hsize_t)cols};
  H5_TRY(H5LTmake_dataset(loc, name, cols ? 2 : 1, dims, mt, buf), "io_h5: cannot write dataset %s/%s", where,
         name);
done:
  return st;
}

/* Scalar attribute `name` of object obj (relative to loc; "." for loc itself).  Not H5LT's
 * H5LTset_attribute_*, which make a one-element array, not a scalar (docs/hdf5_layout.md). */
static int write_attr(hid_t loc, const char *where, const char *obj, const char *name, hid_t ft, hid_t mt,
                      const void *val)
{
  int st = PF_OK;
  hid_t s = H5_NONE, a = H5_NONE;
  H5_TRY(s = H5Screate(H5S_SCALAR), "io_h5: cannot create dataspace for attribute %s %s", where, name);
  H5_TRY(a = H5Acreate_by_name(loc, obj, name, ft, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
         "io_h5: cannot create attribute %s %s", where, name);
  H5_TRY(H5Awrite(a, mt, val), "io_h5: cannot write attribute %s %s", where, name);
done:
  if (a >= 0) H5Aclose(a);
  if (s >= 0) H5Sclose(s);
  return st;
}

static int write_attr_double(hid_t loc, const char *where, const char *obj, const char *name, double v)
{
  return write_attr(loc, where, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
}

static int write_attr_int(hid_t loc, const char *where, const char *obj, const char *name, int v)
{
  return write_attr(loc, where, obj, name, H5T_STD_I32LE, H5T_NATIVE_INT, &v);
}

/* Scalar attribute `name` of object obj (an absolute path in f) as memory type mt. */
static int read_attr(hid_t f, const char *path, const char *obj, const char *name, hid_t mt, void *v)
{
  int st = PF_OK;
  H5_TRY(H5LTget_attribute(f, obj, name, mt, v), "io_h5: cannot read attribute %s:%s %s", path, obj, name);
done:
  return st;
}

static int read_attr_double(hid_t f, const char *path, const char *obj, const char *name, double *v)
{
  return read_attr(f, path, obj, name, H5T_NATIVE_DOUBLE, v);
}

/* The shape *rows x *cols of dataset dset (an absolute path in f, rank 1 or 2; *cols = 1 for rank 1). */
static int dset_shape(hid_t f, const char *path, const char *dset, int *rows, int *cols)
{
  int st = PF_OK, nd = 0;
  hsize_t dims[2] = {0, 1};
  H5_TRY(H5LTget_dataset_ndims(f, dset, &nd), "io_h5: cannot open dataset %s:%s", path, dset);
  PF_CHECK(nd == 1 || nd == 2, PF_ERR_IO, "io_h5: dataset %s:%s has rank %d, expected 1 or 2", path, dset, nd);
  H5_TRY(H5LTget_dataset_info(f, dset, dims, NULL, NULL), "io_h5: cannot get the shape of %s:%s", path, dset);
  PF_CHECK(dims[1] > 0 && dims[0] <= (hsize_t)INT_MAX / dims[1], PF_ERR_IO,
           "io_h5: dataset %s:%s is too large (%llu x %llu)", path, dset, (unsigned long long)dims[0],
           (unsigned long long)dims[1]);
  *rows = (int)dims[0];
  *cols = (int)dims[1];
done:
  return st;
}

/* Dataset dset (an absolute path in f, rank 1 or 2) as memory type mt: *rows x *cols values
 * (*cols = 1 for rank 1) in *out, allocated here. */
static int read_dset(hid_t f, const char *path, const char *dset, hid_t mt, int *rows, int *cols, void **out)
{
  int st = PF_OK, r = 0, c = 0;
  void *buf = NULL;
  *out = NULL;
  PF_TRY(dset_shape(f, path, dset, &r, &c));
  size_t bytes = (size_t)r * (size_t)c * H5Tget_size(mt);
  PF_CHECK((buf = pf_malloc(bytes)) != NULL, PF_ERR_MEM, "out of memory allocating %zu bytes", bytes);
  H5_TRY(H5LTread_dataset(f, dset, mt, buf), "io_h5: cannot read dataset %s:%s", path, dset);
  *rows = r;
  *cols = c;
  *out = buf;
  buf = NULL;
done:
  free(buf);
  return st;
}

static int read_doubles(hid_t f, const char *path, const char *dset, int *rows, int *cols, double **out)
{
  void *p = NULL;
  int st = read_dset(f, path, dset, H5T_NATIVE_DOUBLE, rows, cols, &p);
  *out = p;
  return st;
}

static int read_ints(hid_t f, const char *path, const char *dset, int *rows, int *cols, int **out)
{
  void *p = NULL;
  int st = read_dset(f, path, dset, H5T_NATIVE_INT, rows, cols, &p);
  *out = p;
  return st;
}

static int open_ro(const char *path, hid_t *f)
{
  int st = PF_OK;
  H5_TRY(*f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT), "io_h5: cannot open %s", path);
done:
  return st;
}

/* The number of consecutive groups step_000000, step_000001, ... in f. */
static int count_steps(hid_t f, const char *path, int *nstep)
{
  int st = PF_OK, k = 0;
  htri_t e = 0;
  char gname[32];
  for (; k < IO_H5_MAXSTEP; k++) {
    snprintf(gname, sizeof gname, "step_%06d", k);
    H5_TRY(e = H5Lexists(f, gname, H5P_DEFAULT), "io_h5: cannot look up %s:/%s", path, gname);
    if (!e) break;
  }
  *nstep = k;
done:
  return st;
}

/* ---- strings ---- */

static int str_cat(const char *a, const char *b, char **out)
{
  int st = PF_OK;
  size_t la = strlen(a), lb = strlen(b);
  PF_ALLOC(*out, la + lb + 1);
  memcpy(*out, a, la);
  memcpy(*out + la, b, lb + 1);
done:
  return st;
}

/* Length of the directory prefix of path (up to and including the last '/'). */
static size_t dir_len(const char *path)
{
  const char *s = strrchr(path, '/');
  return s ? (size_t)(s - path) + 1 : 0;
}

/* s with & < > " ' replaced by XML entities. */
static int xml_escape(const char *s, char **out)
{
  int st = PF_OK;
  char *p = NULL;
  PF_ALLOC(*out, 6 * strlen(s) + 1);
  p = *out;
  for (; *s; s++) {
    const char *ent = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;"
                    : *s == '"' ? "&quot;" : *s == '\'' ? "&apos;" : NULL;
    if (ent) p += sprintf(p, "%s", ent);
    else *p++ = *s;
  }
  *p = '\0';
done:
  return st;
}

static int valid_name(const char *s)
{
  size_t n = strlen(s);
  if (n == 0 || n >= IO_H5_NAME_MAX) return 0;
  for (; *s; s++)
    if (!(*s == '_' || (*s >= '0' && *s <= '9') || (*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z'))) return 0;
  return 1;
}

/* ---- the XDMF description ---- */

static void xdmf_item(FILE *fp, const char *dims, const char *type, int prec, const char *xbase, int k,
                      const char *dset)
{
  fprintf(fp, "          <DataItem Dimensions=\"%s\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">"
              "%s:/step_%06d/%s</DataItem>\n", dims, type, prec, xbase, k, dset);
}

static void xdmf_grid(FILE *fp, const char *xbase, int k, const io_step *s)
{
  char dims[64];
  fprintf(fp, "      <Grid Name=\"step_%06d\" GridType=\"Uniform\">\n", k);
  fprintf(fp, "        <Time Value=\"%.15g\"/>\n", s->time);
  fprintf(fp, "        <Topology TopologyType=\"Triangle_6\" NumberOfElements=\"%d\">\n", s->nt);
  snprintf(dims, sizeof dims, "%d 6", s->nt);
  xdmf_item(fp, dims, "Int", 4, xbase, k, "tri6");
  fprintf(fp, "        </Topology>\n        <Geometry GeometryType=\"XY\">\n");
  snprintf(dims, sizeof dims, "%d 2", s->n2);
  xdmf_item(fp, dims, "Float", 8, xbase, k, "nodes");
  fprintf(fp, "        </Geometry>\n");
  snprintf(dims, sizeof dims, "%d", s->n2);
  for (int f = 0; f < s->nfield; f++) {
    fprintf(fp, "        <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", s->names[f]);
    xdmf_item(fp, dims, "Float", 8, xbase, k, s->names[f]);
    fprintf(fp, "        </Attribute>\n");
  }
  fprintf(fp, "      </Grid>\n");
}

/* Rewrite the XDMF file for the steps on disk: write xdmfpath.tmp, close it, rename it. */
static int write_xdmf(const io_h5 *w)
{
  int st = PF_OK, bad = 0;
  FILE *fp = fopen(w->tmppath, "w");
  PF_CHECK(fp, PF_ERR_IO, "io_h5: cannot create %s: %s", w->tmppath, strerror(errno));
  fprintf(fp, "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
              "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
              "  <Domain>\n"
              "    <Grid Name=\"pfcell\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (int k = 0; k < w->nstep; k++) xdmf_grid(fp, w->xbase, k, w->steps + k);
  fprintf(fp, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  bad = ferror(fp) != 0;
  bad |= fflush(fp) != 0;
  bad |= fclose(fp) != 0;
  fp = NULL;
  PF_CHECK(!bad, PF_ERR_IO, "io_h5: error writing %s: %s", w->tmppath, strerror(errno));
  PF_CHECK(rename(w->tmppath, w->xdmfpath) == 0, PF_ERR_IO, "io_h5: cannot rename %s to %s: %s", w->tmppath,
           w->xdmfpath, strerror(errno));
done:
  if (fp) fclose(fp);
  if (st != PF_OK) remove(w->tmppath);
  return st;
}

/* ---- writer ---- */

/* A writer for h5path and xdmfpath without an open file (fn names the caller in messages). */
static int writer_new(const char *fn, const char *h5path, const char *xdmfpath, io_h5 **out)
{
  int st = PF_OK;
  io_h5 *w = NULL;
  PF_CHECK(h5path && xdmfpath && h5path[dir_len(h5path)] && xdmfpath[dir_len(xdmfpath)], PF_ERR_ARG,
           "%s: missing file name (h5 \"%s\", xdmf \"%s\")", fn, h5path ? h5path : "(null)",
           xdmfpath ? xdmfpath : "(null)");
  PF_CHECK(dir_len(h5path) == dir_len(xdmfpath) && strncmp(h5path, xdmfpath, dir_len(h5path)) == 0, PF_ERR_ARG,
           "%s: %s and %s must be in the same directory (the XDMF file names the HDF5 file without "
           "directories)", fn, h5path, xdmfpath);
  PF_CHECK(H5Tequal(H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE) > 0 && H5Tequal(H5T_NATIVE_INT, H5T_STD_I32LE) > 0,
           PF_ERR_IO, "%s: native double and int are not the stored IEEE F64LE and I32LE (docs/hdf5_layout.md)", fn);
  PF_CALLOC(w, 1);
  w->file = w->gcpl = H5_NONE;
  PF_TRY(str_cat(h5path, "", &w->h5path));
  PF_TRY(str_cat(xdmfpath, "", &w->xdmfpath));
  PF_TRY(str_cat(xdmfpath, ".tmp", &w->tmppath));
  PF_TRY(xml_escape(h5path + dir_len(h5path), &w->xbase));
  H5_TRY(w->gcpl = H5Pcreate(H5P_GROUP_CREATE), "io_h5: cannot create a group property list for %s", h5path);
  H5_TRY(H5Pset_link_creation_order(w->gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
         "io_h5: cannot set link creation order for %s", h5path);
  *out = w;
  w = NULL;
done:
  io_h5_close(&w);
  return st;
}

int io_h5_create(const char *h5path, const char *xdmfpath, io_h5 **out)
{
  int st = PF_OK;
  io_h5 *w = NULL;
  h5_quiet q = quiet_begin();
  PF_CHECK(out, PF_ERR_ARG, "io_h5_create: out is NULL");
  *out = NULL;
  PF_TRY(writer_new("io_h5_create", h5path, xdmfpath, &w));
  H5_TRY(w->file = H5Fcreate(h5path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "io_h5: cannot create %s", h5path);
  PF_TRY(write_attr_int(w->file, h5path, ".", "io_h5_version", IO_H5_VERSION));
  H5_TRY(H5Fflush(w->file, H5F_SCOPE_LOCAL), "io_h5: cannot flush %s", h5path);
  PF_TRY(write_xdmf(w));
  *out = w;
  w = NULL;
done:
  io_h5_close(&w);
  quiet_end(q);
  return st;
}

static int check_fields(int nfield, const char *const *names, const fe_order *orders, const double *const *data)
{
  static const char *reserved[] = {"nodes", "tri6", "vertices", "triangles"};
  int st = PF_OK;
  PF_CHECK(nfield >= 0 && (nfield == 0 || (names && orders && data)), PF_ERR_ARG,
           "io_h5_write_step: nfield = %d with NULL names, orders or data", nfield);
  for (int f = 0; f < nfield; f++) {
    PF_CHECK(names[f] && valid_name(names[f]), PF_ERR_ARG,
             "io_h5_write_step: field name \"%s\" must be 1 to %d characters of [A-Za-z0-9_]",
             names[f] ? names[f] : "(null)", IO_H5_NAME_MAX - 1);
    PF_CHECK(orders[f] == FE_P1 || orders[f] == FE_P2, PF_ERR_ARG, "io_h5_write_step: field %s has order %d",
             names[f], (int)orders[f]);
    PF_CHECK(data[f], PF_ERR_ARG, "io_h5_write_step: field %s has no data", names[f]);
    for (size_t r = 0; r < sizeof reserved / sizeof reserved[0]; r++)
      PF_CHECK(strcmp(names[f], reserved[r]) != 0, PF_ERR_ARG, "io_h5_write_step: field name %s is reserved",
               names[f]);
    for (int g = 0; g < f; g++)
      PF_CHECK(strcmp(names[f], names[g]) != 0, PF_ERR_ARG, "io_h5_write_step: field name %s appears twice",
               names[f]);
  }
done:
  return st;
}

/* Make room for record w->nstep. */
static int grow_steps(io_h5 *w)
{
  int st = PF_OK;
  io_step *grown = NULL;
  if (w->nstep == w->cap) {
    int cap = w->cap ? 2 * w->cap : 16;
    PF_ALLOC(grown, cap);
    if (w->nstep) memcpy(grown, w->steps, sizeof *grown * (size_t)w->nstep);
    free(w->steps);
    w->steps = grown;
    w->cap = cap;
  }
done:
  return st;
}

/* Make room for record w->nstep and fill in its field names (committed by w->nstep++). */
static int reserve_step(io_h5 *w, int nfield, const char *const *names)
{
  int st = PF_OK;
  PF_TRY(grow_steps(w));
  io_step *s = w->steps + w->nstep;
  s->nfield = 0;
  PF_ALLOC(s->names, nfield);
  for (int f = 0; f < nfield; f++) snprintf(s->names[f], IO_H5_NAME_MAX, "%s", names[f]);
  s->nfield = nfield;
done:
  return st;
}

/* P2 node coordinates (z, rho) in dof order, and the 6-node triangles in XDMF order. */
static void p2_geometry(const mesh *m, double *nodes, int *tri6)
{
  int d[6];
  for (int i = 0; i < m->nv + m->ne; i++) fe_dof_coord(m, FE_P2, i, nodes + 2 * i);
  for (int t = 0; t < m->nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int s = 0; s < 6; s++) tri6[6 * t + s] = d[XDMF_FROM_LOCAL[s]];
  }
}

/* A P1 field at the P2 nodes: vertex values, and midpoint value = mean of the end values. */
static void p1_at_nodes(const mesh *m, const double *u, double *v)
{
  memcpy(v, u, sizeof *v * (size_t)m->nv);
  for (int e = 0; e < m->ne; e++) {
    int d[3];
    fe_edge_dofs(m, e, d);
    v[d[2]] = 0.5 * (u[d[0]] + u[d[1]]);
  }
}

/* Everything of one step but its fields, into the open group g. */
static int write_step_mesh(hid_t g, const char *where, double time, const mesh *m, const double *nodes,
                           const int *tri6)
{
  int st = PF_OK;
  PF_TRY(write_attr_double(g, where, ".", "time", time));
  PF_TRY(write_attr_double(g, where, ".", "z0", m->geo.z0));
  PF_TRY(write_attr_double(g, where, ".", "z1", m->geo.z1));
  PF_TRY(write_attr_double(g, where, ".", "R", m->geo.R));
  PF_TRY(write_attr_double(g, where, ".", "slant_deg", m->geo.slant_deg));
  PF_TRY(write_dset(g, where, "nodes", H5T_NATIVE_DOUBLE, m->nv + m->ne, 2, nodes));
  PF_TRY(write_dset(g, where, "tri6", H5T_NATIVE_INT, m->nt, 6, tri6));
  PF_TRY(write_dset(g, where, "vertices", H5T_NATIVE_DOUBLE, m->nv, 2, m->x));
  PF_TRY(write_dset(g, where, "triangles", H5T_NATIVE_INT, m->nt, 3, m->tv));
done:
  return st;
}

int io_h5_write_step(io_h5 *w, double time, const mesh *m, int nfield, const char *const *names,
                     const fe_order *orders, const double *const *data)
{
  int st = PF_OK, reserved = 0, n2 = 0;
  char gname[32], where[2048];
  double *nodes = NULL, *val = NULL;
  int *tri6 = NULL;
  hid_t g = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(w && m, PF_ERR_ARG, "io_h5_write_step: NULL writer or mesh");
  PF_CHECK(w->nstep < IO_H5_MAXSTEP, PF_ERR_ARG, "io_h5_write_step: more than %d steps", IO_H5_MAXSTEP);
  PF_CHECK(isfinite(time), PF_ERR_ARG, "io_h5_write_step: time = %g", time);
  PF_TRY(check_fields(nfield, names, orders, data));
  n2 = m->nv + m->ne;
  snprintf(gname, sizeof gname, "step_%06d", w->nstep);
  snprintf(where, sizeof where, "%s:/%s", w->h5path, gname);
  PF_ALLOC(nodes, 2 * n2);
  PF_ALLOC(tri6, 6 * m->nt);
  PF_ALLOC(val, n2);
  PF_TRY(reserve_step(w, nfield, names));
  reserved = 1;
  p2_geometry(m, nodes, tri6);
  H5_TRY(g = H5Gcreate2(w->file, gname, H5P_DEFAULT, w->gcpl, H5P_DEFAULT), "io_h5: cannot create group %s",
         where);
  PF_TRY(write_step_mesh(g, where, time, m, nodes, tri6));
  for (int f = 0; f < nfield; f++) {
    if (orders[f] == FE_P1) p1_at_nodes(m, data[f], val);
    const double *v = orders[f] == FE_P1 ? val : data[f];
    PF_TRY(write_dset(g, where, names[f], H5T_NATIVE_DOUBLE, n2, 0, v));
    PF_TRY(write_attr_int(g, where, names[f], "order", (int)orders[f]));
  }
  H5_TRY(H5Gclose(g), "io_h5: cannot close group %s", where);
  g = H5_NONE;
  H5_TRY(H5Fflush(w->file, H5F_SCOPE_LOCAL), "io_h5: cannot flush %s", w->h5path);
  w->steps[w->nstep].time = time;
  w->steps[w->nstep].nt = m->nt;
  w->steps[w->nstep].n2 = n2;
  w->nstep++; /* the step is on disk: from here on the XDMF may reference it */
  reserved = 0;
  PF_TRY(write_xdmf(w));
done:
  if (g >= 0) H5Gclose(g);
  if (reserved) { /* failed before the commit: drop the partial group and the record */
    if (H5Lexists(w->file, gname, H5P_DEFAULT) > 0) H5Ldelete(w->file, gname, H5P_DEFAULT);
    free(w->steps[w->nstep].names);
    w->steps[w->nstep].names = NULL;
  }
  free(nodes);
  free(tri6);
  free(val);
  quiet_end(q);
  return st;
}

int io_h5_nsteps_written(const io_h5 *w) { return w ? w->nstep : 0; }

int io_h5_close(io_h5 **w)
{
  int st = PF_OK;
  if (!w || !*w) return PF_OK;
  h5_quiet q = quiet_begin();
  io_h5 *p = *w;
  if (p->file >= 0 && H5Fclose(p->file) < 0)
    st = h5_error(__FILE__, __LINE__, "io_h5: cannot close %s", p->h5path);
  if (p->gcpl >= 0) H5Pclose(p->gcpl);
  for (int k = 0; k < p->nstep; k++) free(p->steps[k].names);
  free(p->steps);
  free(p->h5path);
  free(p->xdmfpath);
  free(p->tmppath);
  free(p->xbase);
  free(p);
  *w = NULL;
  quiet_end(q);
  return st;
}

/* ---- restart: reopen a series for appending ---- */

/* The layout version of the open file f: its root attribute io_h5_version, 1 .. IO_H5_VERSION. */
static int read_version(hid_t f, const char *path, int *version)
{
  int st = PF_OK;
  htri_t e = 0;
  H5_TRY(e = H5Aexists(f, "io_h5_version"), "io_h5: cannot look up attribute %s:/ io_h5_version", path);
  PF_CHECK(e > 0, PF_ERR_IO, "io_h5: %s is not an io_h5 file (no root attribute io_h5_version)", path);
  PF_TRY(read_attr(f, path, "/", "io_h5_version", H5T_NATIVE_INT, version));
  PF_CHECK(*version >= 1 && *version <= IO_H5_VERSION, PF_ERR_IO,
           "io_h5: %s has layout version %d; this build reads versions 1 to %d", path, *version, IO_H5_VERSION);
done:
  return st;
}

/* Link j (in order idx) of step group g, at gpath in f: if it is a field (a dataset with an
 * `order` attribute), append its name to s->names, checking that it has s->n2 values. */
static int read_field_name(hid_t f, const char *path, hid_t g, const char *gpath, H5_index_t idx, hsize_t j,
                           io_step *s)
{
  int st = PF_OK, n = 0, c = 0;
  char name[IO_H5_NAME_MAX], dset[128];
  htri_t field = 0;
  ssize_t len = 0;
  hid_t o = H5_NONE;
  H5_TRY(o = H5Oopen_by_idx(g, ".", idx, H5_ITER_INC, j, H5P_DEFAULT), "io_h5: cannot open link %llu of %s:%s",
         (unsigned long long)j, path, gpath);
  H5_TRY(field = H5Aexists(o, "order"), "io_h5: cannot look up attributes in %s:%s", path, gpath);
  if (!field || H5Iget_type(o) != H5I_DATASET) goto done;
  H5_TRY(len = H5Lget_name_by_idx(g, ".", idx, H5_ITER_INC, j, name, sizeof name, H5P_DEFAULT),
         "io_h5: cannot get the name of link %llu of %s:%s", (unsigned long long)j, path, gpath);
  PF_CHECK(len < IO_H5_NAME_MAX && valid_name(name), PF_ERR_IO, "io_h5: %s:%s: bad field name \"%s%s\"", path,
           gpath, name, len < IO_H5_NAME_MAX ? "" : "...");
  snprintf(dset, sizeof dset, "%s/%s", gpath, name);
  PF_TRY(dset_shape(f, path, dset, &n, &c));
  PF_CHECK(n == s->n2 && c == 1, PF_ERR_IO, "io_h5: %s:%s has %d x %d values, expected %d (the nodes)", path,
           dset, n, c, s->n2);
  snprintf(s->names[s->nfield++], IO_H5_NAME_MAX, "%s", name);
done:
  if (o >= 0) H5Oclose(o);
  return st;
}

/* The XDMF record of step k of f: time, nt and n2 (the rows of tri6 and nodes) and the field
 * names, in creation order where the group tracks it (layout 2), else in name order (layout 1). */
static int read_step(hid_t f, const char *path, int k, io_step *s)
{
  int st = PF_OK, c = 0;
  unsigned crt = 0;
  char g[32], dset[64];
  H5G_info_t info;
  hid_t grp = H5_NONE, gcpl = H5_NONE;
  snprintf(g, sizeof g, "/step_%06d", k);
  PF_TRY(read_attr_double(f, path, g, "time", &s->time));
  snprintf(dset, sizeof dset, "%s/tri6", g);
  PF_TRY(dset_shape(f, path, dset, &s->nt, &c));
  PF_CHECK(c == 6, PF_ERR_IO, "io_h5: %s:%s has %d columns, expected 6", path, dset, c);
  snprintf(dset, sizeof dset, "%s/nodes", g);
  PF_TRY(dset_shape(f, path, dset, &s->n2, &c));
  PF_CHECK(c == 2, PF_ERR_IO, "io_h5: %s:%s has %d columns, expected 2", path, dset, c);
  H5_TRY(grp = H5Gopen2(f, g, H5P_DEFAULT), "io_h5: cannot open group %s:%s", path, g);
  H5_TRY(gcpl = H5Gget_create_plist(grp), "io_h5: cannot get the creation properties of %s:%s", path, g);
  H5_TRY(H5Pget_link_creation_order(gcpl, &crt), "io_h5: cannot get the link order of %s:%s", path, g);
  H5_TRY(H5Gget_info(grp, &info), "io_h5: cannot get the links of %s:%s", path, g);
  PF_CHECK(info.nlinks <= INT_MAX, PF_ERR_IO, "io_h5: %s:%s has too many links", path, g);
  PF_ALLOC(s->names, info.nlinks);
  H5_index_t idx = crt & H5P_CRT_ORDER_TRACKED ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  for (hsize_t j = 0; j < info.nlinks; j++) PF_TRY(read_field_name(f, path, grp, g, idx, j, s));
done:
  if (gcpl >= 0) H5Pclose(gcpl);
  if (grp >= 0) H5Gclose(grp);
  return st;
}

/* Steps 0 .. k-1 stay, where step k is the first with time > t_keep; the records of the kept
 * steps are read, the XDMF is rewritten for them, and only then are steps k, k+1, ... unlinked
 * (last first, so the groups stay consecutive), so the XDMF never names a missing step and a
 * failure before the XDMF is written leaves both files as they were. */
int io_h5_open_append(const char *h5path, const char *xdmfpath, double t_keep, io_h5 **out)
{
  int st = PF_OK, version = 0, nold = 0;
  char gname[32];
  io_h5 *w = NULL;
  h5_quiet q = quiet_begin();
  PF_CHECK(out, PF_ERR_ARG, "io_h5_open_append: out is NULL");
  *out = NULL;
  PF_CHECK(!isnan(t_keep), PF_ERR_ARG, "io_h5_open_append: t_keep is NaN");
  if (h5path && access(h5path, F_OK) != 0 && errno == ENOENT) {
    PF_TRY(io_h5_create(h5path, xdmfpath, out));
    goto done;
  }
  PF_TRY(writer_new("io_h5_open_append", h5path, xdmfpath, &w));
  H5_TRY(w->file = H5Fopen(h5path, H5F_ACC_RDWR, H5P_DEFAULT), "io_h5: cannot open %s for appending", h5path);
  PF_TRY(read_version(w->file, h5path, &version));
  PF_TRY(count_steps(w->file, h5path, &nold));
  for (int k = 0; k < nold; k++) {
    double t = 0;
    snprintf(gname, sizeof gname, "/step_%06d", k);
    PF_TRY(read_attr_double(w->file, h5path, gname, "time", &t));
    if (!(t <= t_keep)) break;
    PF_TRY(grow_steps(w));
    io_step *s = w->steps + w->nstep++; /* counted at once, so io_h5_close frees its names */
    memset(s, 0, sizeof *s);
    PF_TRY(read_step(w->file, h5path, k, s));
  }
  PF_TRY(write_xdmf(w));
  for (int k = nold - 1; k >= w->nstep; k--) {
    snprintf(gname, sizeof gname, "step_%06d", k);
    H5_TRY(H5Ldelete(w->file, gname, H5P_DEFAULT), "io_h5: cannot delete %s:/%s", h5path, gname);
  }
  H5_TRY(H5Fflush(w->file, H5F_SCOPE_LOCAL), "io_h5: cannot flush %s", h5path);
  *out = w;
  w = NULL;
done:
  io_h5_close(&w);
  quiet_end(q);
  return st;
}

/* ---- readers ---- */

int io_h5_nsteps(const char *h5path, int *nstep)
{
  int st = PF_OK;
  hid_t f = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(h5path && nstep, PF_ERR_ARG, "io_h5_nsteps: NULL argument");
  *nstep = 0;
  PF_TRY(open_ro(h5path, &f));
  PF_TRY(count_steps(f, h5path, nstep));
done:
  if (f >= 0) H5Fclose(f);
  quiet_end(q);
  return st;
}

int io_h5_read_mesh(const char *h5path, int step, double *time, mesh **out)
{
  int st = PF_OK, nv = 0, nt = 0, c = 0, c3 = 0;
  char g[32], dset[64];
  double *x = NULL;
  int *tv = NULL;
  mesh_channel geo;
  hid_t f = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(out, PF_ERR_ARG, "io_h5_read_mesh: out is NULL");
  *out = NULL;
  PF_CHECK(h5path && step >= 0 && step < IO_H5_MAXSTEP, PF_ERR_ARG, "io_h5_read_mesh: bad file or step %d", step);
  snprintf(g, sizeof g, "/step_%06d", step);
  PF_TRY(open_ro(h5path, &f));
  if (time) PF_TRY(read_attr_double(f, h5path, g, "time", time));
  PF_TRY(read_attr_double(f, h5path, g, "z0", &geo.z0));
  PF_TRY(read_attr_double(f, h5path, g, "z1", &geo.z1));
  PF_TRY(read_attr_double(f, h5path, g, "R", &geo.R));
  PF_TRY(read_attr_double(f, h5path, g, "slant_deg", &geo.slant_deg));
  snprintf(dset, sizeof dset, "%s/vertices", g);
  PF_TRY(read_doubles(f, h5path, dset, &nv, &c, &x));
  PF_CHECK(c == 2, PF_ERR_IO, "io_h5: %s:%s has %d columns, expected 2", h5path, dset, c);
  snprintf(dset, sizeof dset, "%s/triangles", g);
  PF_TRY(read_ints(f, h5path, dset, &nt, &c3, &tv));
  PF_CHECK(c3 == 3, PF_ERR_IO, "io_h5: %s:%s has %d columns, expected 3", h5path, dset, c3);
  for (int i = 0; i < 3 * nt; i++)
    PF_CHECK(tv[i] >= 0 && tv[i] < nv, PF_ERR_IO, "io_h5: %s:%s: vertex %d out of range [0, %d)", h5path, dset,
             tv[i], nv);
  PF_TRY(mesh_create(nv, x, nt, tv, &geo, out));
done:
  if (f >= 0) H5Fclose(f);
  free(x);
  free(tv);
  quiet_end(q);
  return st;
}

int io_h5_read_field(const char *h5path, int step, const char *name, const mesh *m, fe_order k, double *u)
{
  static const int SLOT_OF_LOCAL[6] = {0, 1, 2, 4, 5, 3}; /* inverse of XDMF_FROM_LOCAL */
  int st = PF_OK, n2 = 0, c = 0, nt = 0, c6 = 0, d[6];
  char dset[128], tdset[64];
  double *val = NULL;
  int *tri6 = NULL;
  hid_t f = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(h5path && name && m && u && (k == FE_P1 || k == FE_P2) && step >= 0 && step < IO_H5_MAXSTEP,
           PF_ERR_ARG, "io_h5_read_field: bad argument");
  PF_CHECK(valid_name(name), PF_ERR_ARG, "io_h5_read_field: bad field name \"%s\"", name);
  snprintf(dset, sizeof dset, "/step_%06d/%s", step, name);
  snprintf(tdset, sizeof tdset, "/step_%06d/tri6", step);
  PF_TRY(open_ro(h5path, &f));
  PF_TRY(read_doubles(f, h5path, dset, &n2, &c, &val));
  PF_TRY(read_ints(f, h5path, tdset, &nt, &c6, &tri6));
  PF_CHECK(c == 1 && c6 == 6 && n2 == m->nv + m->ne && nt == m->nt, PF_ERR_ARG,
           "io_h5_read_field: %s:%s (%d x %d values, %d x %d triangles) does not fit the mesh (%d nodes, %d "
           "triangles)", h5path, dset, n2, c, nt, c6, m->nv + m->ne, m->nt);
  memcpy(u, val, sizeof *u * (size_t)m->nv); /* vertices keep their numbers */
  for (int t = 0; k == FE_P2 && t < nt; t++) {
    fe_dofs(m, FE_P2, t, d);
    for (int j = 3; j < 6; j++) {
      int node = tri6[6 * t + SLOT_OF_LOCAL[j]];
      PF_CHECK(node >= 0 && node < n2, PF_ERR_IO, "io_h5: %s:%s: node %d out of range", h5path, tdset, node);
      u[d[j]] = val[node];
    }
  }
done:
  if (f >= 0) H5Fclose(f);
  free(val);
  free(tri6);
  quiet_end(q);
  return st;
}

/* ---- other datasets (e.g. the solver state in a checkpoint file) ---- */

/* Whether the HDF5 path p is a step group or lies inside one (p relative to the root). */
static int in_step_group(const char *p)
{
  while (p[0] == '/' || (p[0] == '.' && p[1] == '/')) p += p[0] == '/' ? 1 : 2;
  if (strncmp(p, "step_", 5) != 0) return 0;
  for (int i = 5; i < 11; i++)
    if (p[i] < '0' || p[i] > '9') return 0;
  return p[11] == '\0' || p[11] == '/';
}

/* Whether the object at path p exists in f: each component in turn, since H5Lexists fails
 * when an intermediate group is missing.  Returns 1, 0, or < 0 on an HDF5 error. */
static htri_t path_exists(hid_t f, const char *p)
{
  char buf[1024];
  htri_t e = 1;
  snprintf(buf, sizeof buf, "%s", p);
  for (char *c = buf + 1; e > 0 && *c; c++) {
    if (*c != '/' || c[-1] == '/') continue;
    *c = '\0';
    e = H5Lexists(f, buf, H5P_DEFAULT);
    *c = '/';
  }
  return e > 0 ? H5Lexists(f, buf, H5P_DEFAULT) : e;
}

int io_h5_has_field(const char *h5path, int step, const char *name, int *has)
{
  int st = PF_OK;
  char dset[128];
  hid_t f = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(h5path && name && has && step >= 0 && step < IO_H5_MAXSTEP, PF_ERR_ARG, "io_h5_has_field: bad argument");
  PF_CHECK(valid_name(name), PF_ERR_ARG, "io_h5_has_field: bad field name \"%s\"", name);
  snprintf(dset, sizeof dset, "/step_%06d/%s", step, name);
  PF_TRY(open_ro(h5path, &f));
  htri_t e = path_exists(f, dset);
  PF_CHECK(e >= 0, PF_ERR_IO, "io_h5: cannot look up %s:%s", h5path, dset);
  *has = e > 0;
done:
  if (f >= 0) H5Fclose(f);
  quiet_end(q);
  return st;
}

int io_h5_write_array(const char *h5path, const char *dset, int rows, int cols, const double *data)
{
  int st = PF_OK;
  htri_t e = 0;
  hsize_t dims[2] = {(hsize_t)rows, (hsize_t)cols};
  hid_t f = H5_NONE, o = H5_NONE, lcpl = H5_NONE, s = H5_NONE, d = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(h5path && dset && data, PF_ERR_ARG, "io_h5_write_array: NULL argument");
  PF_CHECK(dset[0] && dset[strlen(dset) - 1] != '/' && strlen(dset) < 1024, PF_ERR_ARG,
           "io_h5_write_array: %s: bad dataset name \"%.40s\"", h5path, dset);
  PF_CHECK(rows >= 1 && cols >= 1 && rows <= INT_MAX / cols, PF_ERR_ARG,
           "io_h5_write_array: %s:%s: bad shape %d x %d", h5path, dset, rows, cols);
  PF_CHECK(!in_step_group(dset), PF_ERR_ARG,
           "io_h5_write_array: %s:%s lies in a step group, which only io_h5_write_step writes", h5path, dset);
  H5_TRY(f = H5Fopen(h5path, H5F_ACC_RDWR, H5P_DEFAULT), "io_h5: cannot open %s for writing", h5path);
  H5_TRY(e = path_exists(f, dset), "io_h5: cannot look up %s:%s", h5path, dset);
  if (e) { /* replace a dataset (its file space is not reclaimed), never a group */
    H5_TRY(o = H5Oopen(f, dset, H5P_DEFAULT), "io_h5: cannot open %s:%s", h5path, dset);
    PF_CHECK(H5Iget_type(o) == H5I_DATASET, PF_ERR_ARG, "io_h5_write_array: %s:%s exists and is not a dataset",
             h5path, dset);
    H5Oclose(o);
    o = H5_NONE;
    H5_TRY(H5Ldelete(f, dset, H5P_DEFAULT), "io_h5: cannot delete %s:%s", h5path, dset);
  }
  /* low-level, not H5LTmake_dataset: the missing groups on the path come from the lcpl */
  H5_TRY(lcpl = H5Pcreate(H5P_LINK_CREATE), "io_h5: cannot create a link property list for %s", h5path);
  H5_TRY(H5Pset_create_intermediate_group(lcpl, 1), "io_h5: cannot set up %s", h5path);
  H5_TRY(s = H5Screate_simple(cols == 1 ? 1 : 2, dims, NULL), "io_h5: cannot create dataspace for %s:%s", h5path,
         dset);
  H5_TRY(d = H5Dcreate2(f, dset, H5T_IEEE_F64LE, s, lcpl, H5P_DEFAULT, H5P_DEFAULT),
         "io_h5: cannot create dataset %s:%s", h5path, dset);
  H5_TRY(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "io_h5: cannot write dataset %s:%s",
         h5path, dset);
done:
  if (d >= 0) H5Dclose(d);
  if (s >= 0) H5Sclose(s);
  if (lcpl >= 0) H5Pclose(lcpl);
  if (o >= 0) H5Oclose(o);
  if (f >= 0 && H5Fclose(f) < 0 && st == PF_OK) st = h5_error(__FILE__, __LINE__, "io_h5: cannot close %s", h5path);
  quiet_end(q);
  return st;
}

int io_h5_read_array(const char *h5path, const char *dset, int *rows, int *cols, double **out)
{
  int st = PF_OK;
  hid_t f = H5_NONE;
  h5_quiet q = quiet_begin();
  PF_CHECK(h5path && dset && rows && cols && out, PF_ERR_ARG, "io_h5_read_array: NULL argument");
  *out = NULL;
  PF_TRY(open_ro(h5path, &f));
  PF_TRY(read_doubles(f, h5path, dset, rows, cols, out));
done:
  if (f >= 0) H5Fclose(f);
  quiet_end(q);
  return st;
}
