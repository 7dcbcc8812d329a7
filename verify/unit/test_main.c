/* Unit tests (Check): one suite per module, collected here.  Silent unless a check fails
 * (set CK_VERBOSITY=normal or verbose for Check's own report). */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>

#include "pf_util.h"
#include "unit.h"

/* Under AddressSanitizer, let SIGFPE kill the forked test (the Debug trap test expects the
 * signal) instead of ASan turning it into a report and exit status 1; read only by ASan. */
const char *__asan_default_options(void);
const char *__asan_default_options(void) { return "handle_sigfpe=0"; }

int main(void)
{
  Suite *(*const suites[])(void) = {suite_util, suite_quad, suite_fe, suite_mesh, suite_sp,
                                    suite_io,
                                    suite_scene,
                                    suite_adapt, suite_sim, suite_ch,
                                    suite_asm, suite_lin, suite_stokes, suite_alloc,
                                    suite_guard, suite_cells, suite_docs, suite_krylov};
  pf_debug_init(); /* Debug: trap FE_DIVBYZERO, FE_INVALID, FE_OVERFLOW (inherited by the forked tests) */
  SRunner *sr = srunner_create(NULL);
  for (size_t k = 0; k < sizeof suites / sizeof suites[0]; k++) srunner_add_suite(sr, suites[k]());
  srunner_run_all(sr, getenv("CK_VERBOSITY") ? CK_ENV : CK_SILENT);
  int failed = srunner_ntests_failed(sr), run = srunner_ntests_run(sr);
  if (failed && !getenv("CK_VERBOSITY")) {
    TestResult **tr = srunner_failures(sr);
    for (int k = 0; k < failed; k++)
      fprintf(stderr, "%s:%d: %s: %s: %s\n", tr_lfile(tr[k]), tr_lno(tr[k]), tr_tcname(tr[k]),
              tr_rtype(tr[k]) == CK_ERROR ? "error" : "failure", tr_msg(tr[k]));
    free(tr);
    fprintf(stderr, "unit_tests: %d of %d tests failed\n", failed, run);
  }
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
