#include "unit.h"
START_TEST(test_asm_placeholder) { ck_assert_int_eq(1, 1); }
END_TEST
Suite *suite_asm(void)
{
  Suite *s = suite_create("asm");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, test_asm_placeholder);
  suite_add_tcase(s, tc);
  return s;
}
