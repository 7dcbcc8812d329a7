#include "unit.h"
START_TEST(test_mesh_placeholder) { ck_assert_int_eq(1, 1); }
END_TEST
Suite *suite_mesh(void)
{
  Suite *s = suite_create("mesh");
  TCase *tc = tcase_create("core");
  tcase_add_test(tc, test_mesh_placeholder);
  suite_add_tcase(s, tc);
  return s;
}
