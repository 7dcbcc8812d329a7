/* sp: CSC storage, y = A x, entry lookup and the dense copy, against a dense reference. */
#include <stdlib.h>
#include <string.h>

#include "sp.h"
#include "unit.h"

enum { N = 9 };

/* Dense test matrix: about 40 % random nonzeros, column 4 empty, entries in row 0 and row N-1. */
static void dense_matrix(double *D)
{
  unsigned long long seed = 7;
  for (int i = 0; i < N * N; i++) {
    double r = unit_rand(&seed), v = unit_rand(&seed);
    D[i] = r < -0.2 ? v + (v >= 0 ? 0.5 : -0.5) : 0.0;
  }
  for (int i = 0; i < N; i++) D[i * N + 4] = 0;
  D[0 * N + 2] = 1.25;
  D[(N - 1) * N + 7] = -2.5;
}

START_TEST(test_sp_create)
{
  sp_mat *A = NULL;
  ck_assert_int_eq(sp_create(5, 7, &A), PF_OK);
  ck_assert_ptr_nonnull(A);
  ck_assert(A->n == 5 && A->nnz == 7 && A->Ap && A->Ai && A->Ax);
  sp_destroy(&A);
  ck_assert_ptr_null(A);
  sp_mat dummy;
  A = &dummy;
  ck_assert_int_eq(sp_create(-1, 3, &A), PF_ERR_ARG);
  ck_assert_ptr_null(A);
  A = &dummy;
  ck_assert_int_eq(sp_create(3, -1, &A), PF_ERR_ARG);
  ck_assert_ptr_null(A);
}
END_TEST

START_TEST(test_sp_dense_matvec_find)
{
  double D[N * N], E[N * N], x[N], y[N], yd[N];
  unsigned long long seed = 99;
  dense_matrix(D);
  sp_mat *A = unit_csc_from_dense(N, D);
  ck_assert_ptr_nonnull(A);
  sp_to_dense(A, E);
  ck_assert(memcmp(D, E, sizeof D) == 0);
  for (int i = 0; i < N; i++) x[i] = unit_rand(&seed);
  sp_matvec(A, x, y);
  unit_dense_matvec(N, D, x, yd);
  ck_assert_msg(unit_maxdiff(N, y, yd) < 1e-14, "matvec differs by %g", unit_maxdiff(N, y, yd));
  for (int j = 0; j < N; j++)
    for (int i = 0; i < N; i++) {
      int p = sp_find(A, i, j);
      if (D[i * N + j] != 0)
        ck_assert_msg(p >= A->Ap[j] && p < A->Ap[j + 1] && A->Ai[p] == i && A->Ax[p] == D[i * N + j],
                      "sp_find(%d, %d) = %d", i, j, p);
      else
        ck_assert_msg(p == -1, "sp_find(%d, %d) = %d for an entry outside the pattern", i, j, p);
    }
  sp_destroy(&A);
}
END_TEST

/* y = A x overwrites y (does not accumulate into it). */
START_TEST(test_sp_matvec_overwrites)
{
  double D[N * N], x[N], y[N], y2[N];
  dense_matrix(D);
  sp_mat *A = unit_csc_from_dense(N, D);
  ck_assert_ptr_nonnull(A);
  for (int i = 0; i < N; i++) x[i] = 1.0 + i, y2[i] = 1e3;
  sp_matvec(A, x, y);
  sp_matvec(A, x, y2);
  ck_assert(memcmp(y, y2, sizeof y) == 0);
  sp_destroy(&A);
}
END_TEST

Suite *suite_sp(void)
{
  Suite *s = suite_create("sp");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_sp_create);
  tcase_add_test(tc, test_sp_dense_matvec_find);
  tcase_add_test(tc, test_sp_matvec_overwrites);
  suite_add_tcase(s, tc);
  return s;
}
