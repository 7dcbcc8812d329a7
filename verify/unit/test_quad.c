#include "unit.h"
START_TEST(test_quad_placeholder) { ck_assert_int_eq(1, 1); }
END_TEST
Suite *suite_quad(void)
{
  Suite *s = suite_create("quad");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, test_quad_placeholder);
  suite_add_tcase(s, tc);
  return s;
}
