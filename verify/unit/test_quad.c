/* Quadrature (fe.h): exactness degree by degree, and that each claimed degree is tight.
 * On the reference triangle  int x^a y^b dx dy = a! b! / (a + b + 2)!;  on [0, 1]
 * int s^k ds = 1 / (k + 1). */
#include <math.h>

#include "fe.h"
#include "unit.h"

static double factorial(int k)
{
  double f = 1;
  for (int i = 2; i <= k; i++) f *= i; /* exact up to 18! */
  return f;
}

static double exact_monomial(int a, int b) { return factorial(a) * factorial(b) / factorial(a + b + 2); }

static double ipow(double x, int k)
{
  double p = 1;
  for (int i = 0; i < k; i++) p *= x;
  return p;
}

static double rule_monomial(const fe_quad *q, int a, int b)
{
  double s = 0;
  for (int i = 0; i < q->n; i++) s += q->w[i] * ipow(q->xi[i], a) * ipow(q->eta[i], b);
  return s;
}

/* Largest relative error over the monomials of total degree d. */
static double worst_of_degree(const fe_quad *q, int d)
{
  double worst = 0;
  for (int a = 0; a <= d; a++) worst = fmax(worst, unit_relerr(rule_monomial(q, a, d - a), exact_monomial(a, d - a)));
  return worst;
}

/* Rule m (loop index): exact to degree 2m - 2 within 1e-14, not exact at 2m - 1 (the smallest
 * error there, m = 8, is about 1e-9 relative; 1e-11 separates it from round-off); points interior. */
START_TEST(test_collapsed_exact_and_tight)
{
  int m = _i;
  const fe_quad *q = fe_quad_collapsed(m);
  ck_assert_ptr_nonnull(q);
  ck_assert_int_eq(q->degree, 2 * m - 2);
  ck_assert_msg(q->n >= 1 && q->n <= FE_MAXQ, "m = %d: %d points", m, q->n);
  for (int i = 0; i < q->n; i++)
    ck_assert_msg(q->xi[i] > 0 && q->eta[i] > 0 && q->xi[i] + q->eta[i] < 1 && q->w[i] > 0,
                  "m = %d: point %d (%g, %g) weight %g not interior/positive", m, i, q->xi[i], q->eta[i], q->w[i]);
  for (int a = 0; a <= 2 * m - 2; a++)
    for (int b = 0; a + b <= 2 * m - 2; b++) {
      double r = unit_relerr(rule_monomial(q, a, b), exact_monomial(a, b));
      ck_assert_msg(r <= 1e-14, "m = %d: x^%d y^%d has relative error %.2e", m, a, b, r);
    }
  double w = worst_of_degree(q, 2 * m - 1);
  ck_assert_msg(w > 1e-11, "m = %d: degree %d is integrated exactly (worst %.2e): claimed degree not tight", m,
                2 * m - 1, w);
}
END_TEST

/* fe_quad_degree(d) is exact to degree d and is the smallest collapsed rule that is. */
START_TEST(test_degree_rule)
{
  int d = _i;
  const fe_quad *q = fe_quad_degree(d);
  ck_assert_ptr_nonnull(q);
  ck_assert_msg(q->degree >= d && q->degree <= d + 1, "fe_quad_degree(%d) has degree %d", d, q->degree);
  for (int k = 0; k <= d; k++) {
    double r = worst_of_degree(q, k);
    ck_assert_msg(r <= 1e-14, "fe_quad_degree(%d): degree %d has relative error %.2e", d, k, r);
  }
}
END_TEST

START_TEST(test_degree8)
{
  const fe_quad *q = fe_quad_degree(8);
  ck_assert_int_ge(q->degree, 8);
  ck_assert_double_le(worst_of_degree(q, 8), 1e-14);
}
END_TEST

/* Gauss-Legendre on [0, 1] with m points: exact to 2m - 1, not to 2m (the error of s^2m is
 * (m!)^4 / ((2m + 1) ((2m)!)^2), 6e-9 relative for m = 8). */
START_TEST(test_gauss_line)
{
  int m = _i;
  double s[8], w[8];
  fe_gauss_line(m, s, w);
  for (int i = 0; i < m; i++) ck_assert_msg(s[i] > 0 && s[i] < 1 && w[i] > 0, "m = %d: node %d = %g", m, i, s[i]);
  for (int k = 0; k <= 2 * m; k++) {
    double v = 0;
    for (int i = 0; i < m; i++) v += w[i] * ipow(s[i], k);
    double r = unit_relerr(v, 1.0 / (k + 1));
    if (k < 2 * m)
      ck_assert_msg(r <= 1e-14, "m = %d: s^%d has relative error %.2e", m, k, r);
    else
      ck_assert_msg(r > 1e-11, "m = %d: s^%d integrated exactly: degree not tight", m, k);
  }
}
END_TEST

Suite *suite_quad(void)
{
  Suite *s = suite_create("quad");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_loop_test(tc, test_collapsed_exact_and_tight, 1, 9);
  tcase_add_loop_test(tc, test_degree_rule, 0, 15);
  tcase_add_test(tc, test_degree8);
  tcase_add_loop_test(tc, test_gauss_line, 1, 9);
  suite_add_tcase(s, tc);
  return s;
}
