/* Unit tests (Check): one suite per module, collected here. */
#include <check.h>
#include <stdlib.h>

#include "pf_util.h"
#include "unit.h"

int main(void)
{
  pf_debug_init();
  SRunner *sr = srunner_create(suite_quad());
  srunner_add_suite(sr, suite_mesh());
  srunner_add_suite(sr, suite_asm());
  srunner_add_suite(sr, suite_lin());
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
