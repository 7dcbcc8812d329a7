/* Allocation failures (CSparse-style coverage): make the k-th pf_malloc/pf_calloc fail for
 * k = 1, 2, ... until the call succeeds.  Every failing call returns PF_ERR_MEM with an "out of
 * memory" message and *out == NULL, leaks nothing (ASan build), and the object built once the
 * allocations go through is valid.  Destroy functions accept NULL and clear the pointer. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <stdio.h>
#include <unistd.h>

#include "adapt.h"
#include "asm.h"
#include "cahn_hilliard.h"
#include "concentration.h"
#include "coupled.h"
#include "extension.h"
#include "fields.h"
#include "io_h5.h"
#include "lin.h"
#include "locate.h"
#include "sim.h"
#include "stokes.h"
#include "timing.h"
#include "unit.h"

static char sentinel;
#define SENTINEL ((void *)&sentinel)

typedef int (*make_fn)(const void *ctx, void **out);
typedef void (*free_fn)(void *obj); /* checks the object built, then destroys it */

/* Returns the number of allocations that were made to fail. */
static int fail_each(make_fn make, free_fn destroy, const void *ctx, const char *what)
{
  int k;
  for (k = 1; k < 100000; k++) {
    void *out = SENTINEL;
    pf_error_clear();
    pf_alloc_fail_after(k);
    int st = make(ctx, &out);
    pf_alloc_fail_after(0);
    if (st == PF_OK) {
      ck_assert_msg(out && out != SENTINEL, "%s: success without an object", what);
      destroy(out);
      break;
    }
    ck_assert_msg(st == PF_ERR_MEM, "%s: allocation %d failing gives status %d (%s)", what, k, st, pf_error_message());
    ck_assert_msg(out == NULL, "%s: allocation %d failing leaves *out = %p", what, k, out);
    ck_assert_msg(strstr(pf_error_message(), "out of memory"), "%s: message \"%s\"", what, pf_error_message());
  }
  ck_assert_msg(k > 1, "%s: no allocation goes through pf_malloc/pf_calloc", what);
  return k - 1;
}

static const mesh_channel geo = {0, 1, 0.5, 2.0};

static int mk_channel(const void *ctx, void **out)
{
  (void)ctx;
  mesh *m = SENTINEL;
  int st = mesh_create_channel(&geo, 3, 2, &m);
  *out = m;
  return st;
}
static int mk_mesh(const void *ctx, void **out)
{
  (void)ctx;
  static const double x[8] = {0, 0, 1, 0, 1, 0.5, 0, 0.5};
  static const int tv[6] = {0, 1, 3, 2, 3, 1};
  mesh *m = SENTINEL;
  int st = mesh_create(4, x, 2, tv, &geo, &m);
  *out = m;
  return st;
}
static void rm_mesh(void *p)
{
  mesh *m = p;
  ck_assert_int_eq(mesh_check(m), PF_OK);
  mesh_destroy(&m);
}

static int mk_sp(const void *ctx, void **out)
{
  (void)ctx;
  sp_mat *A = SENTINEL;
  int st = sp_create(7, 12, &A);
  *out = A;
  return st;
}
static void rm_sp(void *p)
{
  sp_mat *A = p;
  sp_destroy(&A);
}

static int mk_asm(const void *ctx, void **out)
{
  static const fe_order order[3] = {FE_P2, FE_P2, FE_P1};
  static const int couple[9] = {1, 1, 1, 1, 1, 1, 1, 1, 0};
  const mesh *m = *(mesh *const *)ctx;
  asm_system *s = SENTINEL;
  int st = asm_create(m, 3, order, couple, &s);
  *out = s;
  return st;
}
static void rm_asm(void *p)
{
  asm_system *s = p;
  ck_assert_int_eq(s->n, 2 * fe_ndof(s->m, FE_P2) + fe_ndof(s->m, FE_P1));
  ck_assert_int_eq(s->A->Ap[s->n], s->A->nnz);
  ck_assert_int_gt(s->A->nnz, 0);
  asm_destroy(&s);
}

static int mk_stokes(const void *ctx, void **out)
{
  stokes *S = SENTINEL;
  int st = stokes_create(*(mesh *const *)ctx, LIN_ORDER_DEFAULT, &S);
  *out = S;
  return st;
}
static void rm_stokes(void *p)
{
  stokes *S = p;
  stokes_destroy(&S);
}

static int mk_lu(const void *ctx, void **out)
{
  (void)ctx;
  lin_lu *lu = SENTINEL;
  int st = lin_lu_create(LIN_ORDER_AMD, &lu);
  *out = lu;
  return st;
}
static void rm_lu(void *p)
{
  lin_lu *lu = p;
  lin_lu_destroy(&lu);
}

static int mk_chol(const void *ctx, void **out)
{
  (void)ctx;
  lin_chol *ch = SENTINEL;
  int st = lin_chol_create(&ch);
  *out = ch;
  return st;
}
static void rm_chol(void *p)
{
  lin_chol *ch = p;
  lin_chol_destroy(&ch);
}


/* ---- the solver objects of the time step, on a small channel ---- */

typedef struct {
  mesh *m, *m2;   /* the channel, and a finer one (a remesh target) */
  locator *L;     /* on m */
  char dir[64];   /* temporary directory for files */
} octx;

static void octx_init(octx *o)
{
  o->m = unit_channel(-1, 1, 1, 0, 24, 12);
  o->m2 = unit_channel(-1, 1, 1, 0, 30, 15);
  ck_assert_int_eq(locate_create(o->m, &o->L), PF_OK);
  snprintf(o->dir, sizeof o->dir, "/tmp/pfcell_alloc_XXXXXX");
  ck_assert_ptr_nonnull(mkdtemp(o->dir));
}

static void octx_free(octx *o)
{
  char path[128];
  const char *files[] = {"t.h5", "t.xdmf", "timing.dat"};
  for (int k = 0; k < 3; k++) snprintf(path, sizeof path, "%s/%s", o->dir, files[k]), remove(path);
  rmdir(o->dir);
  locate_destroy(&o->L);
  mesh_destroy(&o->m);
  mesh_destroy(&o->m2);
}

#define MAKER(name, type, call, destroy_call)          \
  static int mk_##name(const void *ctx, void **out)    \
  {                                                    \
    const octx *o = ctx;                               \
    type *x = SENTINEL;                                \
    int st = call;                                     \
    (void)o;                                           \
    *out = x;                                          \
    return st;                                         \
  }                                                    \
  static void rm_##name(void *p)                       \
  {                                                    \
    type *x = p;                                       \
    destroy_call;                                      \
  }

MAKER(ch, ch, ch_create(o->m, LIN_ORDER_DEFAULT, &x), ch_destroy(&x))
MAKER(conc, conc, conc_create(o->m, LIN_ORDER_DEFAULT, &x), conc_destroy(&x))
MAKER(ext, ext, ext_create(o->m, &x), ext_destroy(&x))
MAKER(coupled, coupled, coupled_create(o->m, LIN_ORDER_DEFAULT, &x), coupled_destroy(&x))
MAKER(locate, locator, locate_create(o->m, &x), locate_destroy(&x))
MAKER(locate_map, locate_map, locate_map_create(o->L, o->m2, &x), locate_map_destroy(&x))

static const fe_order ORDER3[3] = {FE_P2, FE_P2, FE_P1};
MAKER(asm_lu, asm_lu, asm_lu_create(o->m, 3, ORDER3, LIN_ORDER_DEFAULT, 0, &x), asm_lu_destroy(&x))

/* fields_create owns its mesh on success: each try builds a copy first */
static int mk_fields(const void *ctx, void **out)
{
  const octx *o = ctx;
  mesh *m = NULL;
  fields *F = SENTINEL;
  int st = mesh_create(o->m->nv, o->m->x, o->m->nt, o->m->tv, &o->m->geo, &m);
  if (st == PF_OK) st = fields_create(m, &F);
  if (st != PF_OK) {
    mesh_destroy(&m);
    F = NULL;
  }
  *out = F;
  return st;
}
static void rm_fields(void *p)
{
  fields *F = p;
  ck_assert_int_eq(F->m->nv, 25 * 13);
  fields_destroy(&F);
}

static int mk_io_h5(const void *ctx, void **out)
{
  const octx *o = ctx;
  char h5[128], xd[128];
  snprintf(h5, sizeof h5, "%s/t.h5", o->dir);
  snprintf(xd, sizeof xd, "%s/t.xdmf", o->dir);
  io_h5 *w = SENTINEL;
  int st = io_h5_create(h5, xd, &w);
  *out = w;
  return st;
}
static void rm_io_h5(void *p)
{
  io_h5 *w = p;
  ck_assert_int_eq(io_h5_close(&w), PF_OK);
}

/* every triangle marked: the bisection's output buffer is sized by its proven bound */
static int mk_bisect(const void *ctx, void **out)
{
  const octx *o = ctx;
  char *mark = malloc((size_t)o->m->nt);
  mesh *b = SENTINEL;
  memset(mark, 1, (size_t)o->m->nt);
  int st = adapt_bisect(o->m, mark, &b);
  free(mark);
  *out = b;
  return st;
}
static void rm_bisect(void *p)
{
  mesh *b = p;
  ck_assert_int_eq(mesh_check(b), PF_OK);
  mesh_destroy(&b);
}

/* timing_open keeping 200 earlier rows (its buffer starts at one byte and grows) */
static int mk_timing(const void *ctx, void **out)
{
  const octx *o = ctx;
  char path[128];
  snprintf(path, sizeof path, "%s/timing.dat", o->dir);
  timing_table *T = calloc(1, sizeof *T);
  int st = timing_open(T, path, 1000, 0);
  if (st != PF_OK) {
    ck_assert_ptr_null(T->kept);
    free(T);
    T = NULL;
  }
  *out = T;
  return st;
}
static void rm_timing(void *p)
{
  timing_table *T = p;
  int rows = 0;
  for (const char *s = T->kept; *s; s++) rows += *s == '\n';
  ck_assert_int_eq(rows, 200);
  timing_close(T);
  free(T);
}

static void write_timing_rows(const octx *o)
{
  char path[128];
  snprintf(path, sizeof path, "%s/timing.dat", o->dir);
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  fprintf(f, "# header\n");
  for (int k = 0; k < 200; k++) fprintf(f, "%d %d 5 100 1 1 1 1 1 1 1 1 1\n", 5 * k, 5 * k + 5);
  fclose(f);
}

/* A coarse scene: the default cell, eps 0.16 and h_int 0.08, in a channel of length 4. */
static int mk_sim(const void *ctx, void **out)
{
  (void)ctx;
  scene sc;
  sim *S = SENTINEL;
  int st = scene_defaults(&sc);
  ck_assert_int_eq(st, PF_OK);
  sc.model.eps = 0.16;
  sc.numerics.h_int = 0.08;
  sc.domain.length = 4;
  st = sim_create(&sc, &S);
  *out = S;
  return st;
}
static void rm_sim(void *p)
{
  sim *S = p;
  ck_assert_ptr_nonnull(S->F);
  ck_assert_ptr_nonnull(S->st);
  sim_destroy(&S);
}

START_TEST(test_alloc_step_objects)
{
  octx o;
  octx_init(&o);
  fail_each(mk_ch, rm_ch, &o, "ch_create");
  fail_each(mk_conc, rm_conc, &o, "conc_create");
  fail_each(mk_ext, rm_ext, &o, "ext_create");
  fail_each(mk_coupled, rm_coupled, &o, "coupled_create");
  fail_each(mk_asm_lu, rm_asm_lu, &o, "asm_lu_create");
  fail_each(mk_locate, rm_locate, &o, "locate_create");
  fail_each(mk_locate_map, rm_locate_map, &o, "locate_map_create");
  fail_each(mk_fields, rm_fields, &o, "fields_create");
  fail_each(mk_bisect, rm_bisect, &o, "adapt_bisect");
  fail_each(mk_io_h5, rm_io_h5, &o, "io_h5_create");
  write_timing_rows(&o);
  ck_assert_int_gt(fail_each(mk_timing, rm_timing, &o, "timing_open"), 8); /* the buffer grew several times */
  octx_free(&o);
}
END_TEST

START_TEST(test_alloc_sim) { fail_each(mk_sim, rm_sim, NULL, "sim_create"); }
END_TEST

START_TEST(test_alloc_mesh)
{
  fail_each(mk_channel, rm_mesh, NULL, "mesh_create_channel");
  fail_each(mk_mesh, rm_mesh, NULL, "mesh_create");
}
END_TEST

START_TEST(test_alloc_sp) { fail_each(mk_sp, rm_sp, NULL, "sp_create"); }
END_TEST

START_TEST(test_alloc_asm)
{
  mesh *m = unit_channel(0, 1, 0.5, 0, 2, 2);
  fail_each(mk_asm, rm_asm, &m, "asm_create");
  mesh_destroy(&m);
}
END_TEST

START_TEST(test_alloc_stokes)
{
  mesh *m = unit_channel(0, 1, 0.5, 0, 2, 1);
  fail_each(mk_stokes, rm_stokes, &m, "stokes_create");
  mesh_destroy(&m);
}
END_TEST

START_TEST(test_alloc_lin_create)
{
  fail_each(mk_lu, rm_lu, NULL, "lin_lu_create");
  fail_each(mk_chol, rm_chol, NULL, "lin_chol_create");
}
END_TEST

START_TEST(test_alloc_mesh_check)
{
  mesh *m = unit_channel(0, 1, 0.5, 0, 2, 2);
  pf_alloc_fail_after(1);
  int st = mesh_check(m);
  pf_alloc_fail_after(0);
  ck_assert_int_eq(st, PF_ERR_MEM);
  ck_assert_int_eq(mesh_check(m), PF_OK);
  mesh_destroy(&m);
}
END_TEST

/* stokes_assemble's work arrays: each failure is PF_ERR_MEM; the system assembled once they go
 * through gives the same solution as one assembled without failures. */
START_TEST(test_alloc_stokes_assemble)
{
  mesh *m = unit_channel(0, 1, 0.5, 0, 2, 1);
  stokes *S = NULL, *R = NULL;
  stokes_params P;
  stokes_params_default(&P);
  P.bc[MESH_LEFT] = (stokes_bc){STOKES_BC_PARALLEL, 1.0, NULL, NULL};
  P.bc[MESH_RIGHT] = (stokes_bc){STOKES_BC_PARALLEL, 0.0, NULL, NULL};
  ck_assert_int_eq(stokes_create(m, LIN_ORDER_DEFAULT, &S), PF_OK);
  ck_assert_int_eq(stokes_create(m, LIN_ORDER_DEFAULT, &R), PF_OK);
  int k, st, n2 = fe_ndof(m, FE_P2), n = stokes_ndof(S);
  for (k = 1; k < 1000; k++) {
    pf_alloc_fail_after(k);
    st = stokes_assemble(S, &P, NULL);
    pf_alloc_fail_after(0);
    if (st == PF_OK) break;
    ck_assert_msg(st == PF_ERR_MEM, "allocation %d failing gives status %d", k, st);
  }
  ck_assert_int_gt(k, 1);
  ck_assert_int_eq(stokes_assemble(R, &P, NULL), PF_OK);
  ck_assert(memcmp(stokes_rhs(S), stokes_rhs(R), sizeof(double) * n) == 0);
  ck_assert(memcmp(stokes_system(S)->A->Ax, stokes_system(R)->A->Ax, sizeof(double) * stokes_system(S)->A->nnz) == 0);
  double *u = malloc(sizeof(double) * (4 * n2 + 2 * m->nv));
  ck_assert_ptr_nonnull(u);
  ck_assert_int_eq(stokes_solve(S, u, u + n2, u + 2 * n2), PF_OK);
  ck_assert_int_eq(stokes_solve(R, u + 2 * n2 + m->nv, u + 3 * n2 + m->nv, u + 4 * n2 + m->nv), PF_OK);
  ck_assert(memcmp(u, u + 2 * n2 + m->nv, sizeof(double) * (2 * n2 + m->nv)) == 0);
  free(u);
  stokes_destroy(&S);
  stokes_destroy(&R);
  mesh_destroy(&m);
}
END_TEST

/* lin_lu_factor keeps a copy of the pattern (pf_malloc): when that copy fails, PF_ERR_MEM, and a
 * retry with the same solver object must succeed and solve correctly. */
START_TEST(test_alloc_lu_factor_retry)
{
  static const double D[9] = {4, 1, 0, 1, 5, 2, 0, 2, 6};
  const double b[3] = {1, 2, 3};
  double x[3], r[3];
  sp_mat *A = unit_csc_from_dense(3, D);
  lin_lu *lu = NULL;
  ck_assert_ptr_nonnull(A);
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  int k, st;
  for (k = 1; k < 100; k++) {
    pf_alloc_fail_after(k);
    st = lin_lu_factor(lu, A);
    pf_alloc_fail_after(0);
    if (st == PF_OK) break;
    ck_assert_msg(st == PF_ERR_MEM, "allocation %d failing gives status %d (%s)", k, st, pf_error_message());
  }
  ck_assert_int_gt(k, 1);
  ck_assert_int_eq(lin_lu_solve(lu, A, b, x), PF_OK);
  sp_matvec(A, x, r);
  ck_assert(unit_maxdiff(3, r, b) < 1e-13);
  lin_lu_destroy(&lu);
  sp_destroy(&A);
}
END_TEST

/* Destroy(&p) tolerates NULL (both the handle and the pointer) and clears p. */
START_TEST(test_destroy_null)
{
  mesh *m = NULL;
  sp_mat *A = NULL;
  asm_system *s = NULL;
  lin_lu *lu = NULL;
  lin_chol *ch = NULL;
  stokes *S = NULL;
  mesh_destroy(NULL), mesh_destroy(&m);
  sp_destroy(NULL), sp_destroy(&A);
  asm_destroy(NULL), asm_destroy(&s);
  lin_lu_destroy(NULL), lin_lu_destroy(&lu);
  lin_chol_destroy(NULL), lin_chol_destroy(&ch);
  stokes_destroy(NULL), stokes_destroy(&S);
  fields *F = NULL;
  sim *Sim = NULL;
  struct ch *chs = NULL;
  conc *cc = NULL;
  ext *ex = NULL;
  coupled *cp = NULL;
  fields_destroy(NULL), fields_destroy(&F);
  sim_destroy(NULL), sim_destroy(&Sim);
  ch_destroy(NULL), ch_destroy(&chs);
  conc_destroy(NULL), conc_destroy(&cc);
  ext_destroy(NULL), ext_destroy(&ex);
  coupled_destroy(NULL), coupled_destroy(&cp);
  ck_assert(!F && !Sim && !chs && !cc && !ex && !cp);

  static const fe_order order[2] = {FE_P2, FE_P1};
  m = unit_channel(0, 1, 0.5, 0, 1, 1);
  ck_assert_int_eq(sp_create(3, 3, &A), PF_OK);
  ck_assert_int_eq(asm_create(m, 2, order, NULL, &s), PF_OK);
  ck_assert_int_eq(lin_lu_create(LIN_ORDER_DEFAULT, &lu), PF_OK);
  ck_assert_int_eq(lin_chol_create(&ch), PF_OK);
  ck_assert_int_eq(stokes_create(m, LIN_ORDER_DEFAULT, &S), PF_OK);
  stokes_destroy(&S);
  lin_chol_destroy(&ch);
  lin_lu_destroy(&lu);
  asm_destroy(&s);
  sp_destroy(&A);
  mesh_destroy(&m);
  ck_assert(!m && !A && !s && !lu && !ch && !S);
}
END_TEST

Suite *suite_alloc(void)
{
  Suite *s = suite_create("alloc");
  TCase *tc = tcase_create("fail_each"), *td = tcase_create("destroy"), *ts = tcase_create("sim");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_set_timeout(td, UNIT_TIMEOUT);
  tcase_set_timeout(ts, 5 * UNIT_TIMEOUT); /* a whole sim_create per failing allocation */
  tcase_add_test(ts, test_alloc_sim);
  tcase_add_test(tc, test_alloc_mesh);
  tcase_add_test(tc, test_alloc_sp);
  tcase_add_test(tc, test_alloc_asm);
  tcase_add_test(tc, test_alloc_stokes);
  tcase_add_test(tc, test_alloc_lin_create);
  tcase_add_test(tc, test_alloc_mesh_check);
  tcase_add_test(tc, test_alloc_stokes_assemble);
  tcase_add_test(tc, test_alloc_lu_factor_retry);
  tcase_add_test(tc, test_alloc_step_objects);
  tcase_add_test(td, test_destroy_null);
  suite_add_tcase(s, tc);
  suite_add_tcase(s, td);
  suite_add_tcase(s, ts);
  return s;
}
