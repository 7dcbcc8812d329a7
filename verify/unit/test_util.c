/* pf_util: recorded messages with file:line and call frames, PF_CHECK / PF_TRY propagation,
 * status names, the allocation hooks, the Debug NaN fill and floating-point traps. */
#define _GNU_SOURCE /* fegetexcept */
#include <fenv.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "unit.h"

static int inner(int n)
{
  int st = PF_OK;
  PF_CHECK(n > 0, PF_ERR_ARG, "n = %d must be positive", n);
done:
  return st;
}

static int outer(int n, int *reached)
{
  int st = PF_OK;
  *reached = 0;
  PF_TRY(inner(n));
  *reached = 1;
done:
  return st;
}

START_TEST(test_error_message)
{
  int reached;
  pf_error_clear();
  ck_assert_str_eq(pf_error_message(), "");
  ck_assert_int_eq(outer(3, &reached), PF_OK);
  ck_assert_int_eq(reached, 1);
  ck_assert_str_eq(pf_error_message(), "");
  ck_assert_int_eq(outer(-2, &reached), PF_ERR_ARG);
  ck_assert_int_eq(reached, 0);
  const char *msg = pf_error_message();
  ck_assert_msg(strstr(msg, "test_util.c:") == msg, "message \"%s\" does not start with the file", msg);
  ck_assert_msg(strstr(msg, "n = -2 must be positive"), "message \"%s\"", msg);
  ck_assert_msg(strstr(msg, "called from test_util.c:"), "no call frame in \"%s\"", msg);
  ck_assert_int_eq(pf_error(PF_ERR_IO, "/a/b/file.c", 42, "x%d", 7), PF_ERR_IO);
  ck_assert_str_eq(pf_error_message(), "file.c:42: x7");
}
END_TEST

START_TEST(test_status_names)
{
  for (int s = PF_OK; s <= PF_ERR_NUMERIC; s++) {
    ck_assert_str_ne(pf_status_name(s), "unknown error");
    for (int t = PF_OK; t < s; t++) ck_assert_str_ne(pf_status_name(s), pf_status_name(t));
  }
  ck_assert_str_eq(pf_status_name(PF_ERR_NUMERIC + 1), "unknown error");
  ck_assert_str_eq(pf_status_name(-1), "unknown error");
}
END_TEST

START_TEST(test_alloc_hook)
{
  pf_alloc_fail_after(3);
  void *a = pf_malloc(8), *b = pf_calloc(2, 8), *c = pf_malloc(8), *d = pf_malloc(8);
  pf_alloc_fail_after(0);
  ck_assert(a && b && !c && d);
  free(a), free(b), free(d);
  pf_alloc_fail_after(0);
  a = pf_malloc(8);
  ck_assert_ptr_nonnull(a);
  free(a);
}
END_TEST

/* Debug builds fill pf_malloc'd memory with NaN; pf_calloc zeroes. */
START_TEST(test_nan_fill)
{
  double *p = pf_malloc(4 * sizeof(double)), *q = pf_calloc(4, sizeof(double));
  ck_assert(p && q);
  for (int i = 0; i < 4; i++) {
#ifdef PF_DEBUG
    ck_assert_msg(isnan(p[i]), "pf_malloc'd double %d is not NaN in a Debug build", i);
#endif
    ck_assert(q[i] == 0.0);
  }
  free(p), free(q);
  double t0 = pf_time(), t1 = pf_time();
  ck_assert(t1 >= t0 && t0 > 0);
}
END_TEST

/* The dense reference solver: a system that needs a row exchange (zero leading entry) is solved
 * to round-off; a singular one returns -1 and leaves b. */
START_TEST(test_dense_solve)
{
  const double A[9] = {0, 2, 1, 1, 1, 0, 3, 0, 2}, x[3] = {1, -2, 0.5};
  const double S[4] = {1, 2, 2, 4};
  double b[3], c[2] = {1, 1};
  for (int i = 0; i < 3; i++) b[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
  ck_assert_int_eq(unit_dense_solve(3, A, b), 0);
  ck_assert_msg(unit_maxdiff(3, b, x) < 1e-15, "dense solve error %g", unit_maxdiff(3, b, x));
  ck_assert_int_eq(unit_dense_solve(2, S, c), -1);
  ck_assert(c[0] == 1 && c[1] == 1);
}
END_TEST

/* pf_debug_init (called by main before the tests) traps FE_DIVBYZERO, FE_INVALID and
 * FE_OVERFLOW in Debug builds and is a no-op otherwise.  Both halves are asserted: in Debug 1/0
 * must raise SIGFPE (the test is registered to expect it; Check forks each test, so only this
 * child dies; with CK_FORK=no it would end the run); in Release no trap is armed, a second call
 * arms none, and 1/0 gives inf with the FE_DIVBYZERO flag. */
START_TEST(test_fp_trap)
{
  volatile double zero = 0.0, one = 1.0, r;
#ifdef PF_DEBUG
  int armed = fegetexcept();
  ck_assert_msg((armed & FE_DIVBYZERO) && (armed & FE_INVALID) && (armed & FE_OVERFLOW), "traps 0x%x", armed);
  r = one / zero;
  ck_abort_msg("1/0 = %g did not trap in a Debug build", r);
#else
  ck_assert_msg(fegetexcept() == 0, "traps 0x%x armed in a Release build", fegetexcept());
  pf_debug_init();
  ck_assert_msg(fegetexcept() == 0, "pf_debug_init armed traps 0x%x in a Release build", fegetexcept());
  feclearexcept(FE_ALL_EXCEPT);
  r = one / zero;
  ck_assert(isinf(r) && r > 0);
  ck_assert(fetestexcept(FE_DIVBYZERO));
  feclearexcept(FE_ALL_EXCEPT);
#endif
}
END_TEST

Suite *suite_util(void)
{
  Suite *s = suite_create("util");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_error_message);
  tcase_add_test(tc, test_status_names);
  tcase_add_test(tc, test_alloc_hook);
  tcase_add_test(tc, test_nan_fill);
  tcase_add_test(tc, test_dense_solve);
#ifdef PF_DEBUG
  tcase_add_test_raise_signal(tc, test_fp_trap, SIGFPE);
#else
  tcase_add_test(tc, test_fp_trap);
#endif
  suite_add_tcase(s, tc);
  return s;
}
