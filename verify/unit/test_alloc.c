/* Allocation failures (CSparse-style coverage): make the k-th pf_malloc/pf_calloc fail for
 * k = 1, 2, ... until the call succeeds.  Every failing call returns PF_ERR_MEM with an "out of
 * memory" message and *out == NULL, leaks nothing (ASan build), and the object built once the
 * allocations go through is valid.  Destroy functions accept NULL and clear the pointer. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "asm.h"
#include "lin.h"
#include "stokes.h"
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
  TCase *tc = tcase_create("fail_each"), *td = tcase_create("destroy");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_set_timeout(td, UNIT_TIMEOUT);
  tcase_add_test(tc, test_alloc_mesh);
  tcase_add_test(tc, test_alloc_sp);
  tcase_add_test(tc, test_alloc_asm);
  tcase_add_test(tc, test_alloc_stokes);
  tcase_add_test(tc, test_alloc_lin_create);
  tcase_add_test(tc, test_alloc_mesh_check);
  tcase_add_test(tc, test_alloc_stokes_assemble);
  tcase_add_test(tc, test_alloc_lu_factor_retry);
  tcase_add_test(td, test_destroy_null);
  suite_add_tcase(s, tc);
  suite_add_tcase(s, td);
  return s;
}
