#include "fields.h"

#include <stdlib.h>

#include "contour.h"
#include "fe.h"
#include "io_h5.h"
#include "locate.h"
#include "pf_util.h"

static const char *NAMES[FIELD_NP2] = {"phi", "mu", "u_z", "u_rho", "v_z", "v_rho", "c",
                                       "phi_prev", "c_prev", "v_z_prev", "v_rho_prev"};
const char *fields_name(int k) { return k >= 0 && k < FIELD_NP2 ? NAMES[k] : "p"; }

/* The arrays of F, without the mesh. */
static void free_arrays(fields *F)
{
  for (int k = 0; k < FIELD_NP2; k++) free(F->f[k]), F->f[k] = NULL;
  free(F->p);
  F->p = NULL;
}

void fields_destroy(fields **F)
{
  if (!F || !*F) return;
  free_arrays(*F);
  mesh_destroy(&(*F)->m);
  free(*F);
  *F = NULL;
}

/* Zero arrays for mesh m in G (G->m not set). */
static int alloc_arrays(const mesh *m, fields *G)
{
  int st = PF_OK, n2 = fe_ndof(m, FE_P2);
  for (int k = 0; k < FIELD_NP2; k++) PF_CALLOC(G->f[k], n2);
  PF_CALLOC(G->p, m->nv);
done:
  return st;
}

int fields_create(mesh *m, fields **out)
{
  int st = PF_OK;
  fields *F = NULL;
  *out = NULL;
  PF_CALLOC(F, 1);
  PF_TRY(alloc_arrays(m, F));
  F->m = m;
  *out = F;
  F = NULL;
done:
  if (F) free_arrays(F);
  free(F);
  return st;
}

/* Sharp volume and surface mass of F (for the remesh report). */
static void measure(const fields *F, double grad_cut, double *V, double *mass, double *mass_prev)
{
  *V = contour_volume(F->m, F->f[FIELD_PHI], 0.5);
  *mass = fe_surface_mass(F->m, F->f[FIELD_PHI], F->f[FIELD_C], grad_cut);
  *mass_prev = F->hist ? fe_surface_mass(F->m, F->f[FIELD_PHI_PREV], F->f[FIELD_C_PREV], grad_cut) : 0;
}

int fields_transfer(fields *F, const mesh *macro, const adapt_params *p, double grad_cut, fields_report *rep)
{
  int st = PF_OK;
  locator *L = NULL;
  locate_map *map = NULL;
  fields G = {0};
  double t0 = pf_time();
  rep->nt_old = F->m->nt;
  measure(F, grad_cut, &rep->V_old, &rep->m_old, &rep->mp_old);
  PF_TRY(adapt_rebuild(macro, F->m, F->f[FIELD_PHI], p, &G.m));
  double t1 = pf_time();
  PF_TRY(locate_create(F->m, &L));
  PF_TRY(locate_map_create(L, G.m, &map));
  PF_TRY(alloc_arrays(G.m, &G));
  for (int k = 0; k < FIELD_NP2; k++) locate_map_apply(map, F->m, FE_P2, F->f[k], G.f[k]);
  locate_map_apply(map, F->m, FE_P1, F->p, G.p);
  G.hist = F->hist;
  /* G becomes F; the old mesh and arrays go with G */
  fields old = *F;
  *F = G;
  G = old;
  rep->t_build = t1 - t0;
  rep->t_transfer = pf_time() - t1;
  rep->nt_new = F->m->nt;
  measure(F, grad_cut, &rep->V_new, &rep->m_new, &rep->mp_new);
done:
  free_arrays(&G);
  mesh_destroy(&G.m);
  locate_destroy(&L);
  locate_map_destroy(&map);
  return st;
}

/* The first n P2 fields and p as the next step of w. */
static int append_fields(const fields *F, int n, double t, io_h5 *w)
{
  const char *names[FIELD_NP2 + 1];
  fe_order orders[FIELD_NP2 + 1];
  const double *data[FIELD_NP2 + 1];
  for (int k = 0; k < n; k++) names[k] = fields_name(k), orders[k] = FE_P2, data[k] = F->f[k];
  names[n] = fields_name(FIELD_NP2), orders[n] = FE_P1, data[n] = F->p;
  return io_h5_write_step(w, t, F->m, n + 1, names, orders, data);
}

int fields_append(const fields *F, double t, io_h5 *w) { return append_fields(F, FIELD_NOUT, t, w); }

int fields_write(const fields *F, double t, const char *h5path, const char *xdmfpath)
{
  int st = PF_OK;
  io_h5 *w = NULL;
  PF_TRY(io_h5_create(h5path, xdmfpath, &w));
  PF_TRY(append_fields(F, FIELD_NOUT + 2 * F->hist, t, w));
  PF_TRY(io_h5_close(&w));
done:
  io_h5_close(&w);
  return st;
}

int fields_read(const char *h5path, double *t, fields **out)
{
  int st = PF_OK;
  mesh *m = NULL;
  fields *F = NULL;
  *out = NULL;
  PF_TRY(io_h5_read_mesh(h5path, 0, t, &m));
  PF_TRY(fields_create(m, &F));
  m = NULL;
  for (int k = 0; k < FIELD_NOUT; k++) PF_TRY(io_h5_read_field(h5path, 0, fields_name(k), F->m, FE_P2, F->f[k]));
  PF_TRY(io_h5_read_field(h5path, 0, "p", F->m, FE_P1, F->p));
  for (int k = FIELD_NOUT; k < FIELD_NP2; k += 2) {
    int has = 0;
    PF_TRY(io_h5_has_field(h5path, 0, fields_name(k), &has));
    if (!has) break;
    PF_TRY(io_h5_read_field(h5path, 0, fields_name(k), F->m, FE_P2, F->f[k]));
    PF_TRY(io_h5_read_field(h5path, 0, fields_name(k + 1), F->m, FE_P2, F->f[k + 1]));
    F->hist++;
  }
  *out = F;
  F = NULL;
done:
  mesh_destroy(&m);
  fields_destroy(&F);
  return st;
}
