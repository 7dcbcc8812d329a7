# Benchmarks.  `cmake --build BUILD --target bench` builds them and runs run_bench.sh, which
# writes reports/bench/ (tables, summary, plots).  Add new benchmark executables to
# BENCH_PROGRAMS and a bench_NAME function to run_bench.sh.
set(BENCH_PROGRAMS bench_stokes)

add_executable(bench_stokes bench_stokes.c)
target_link_libraries(bench_stokes PRIVATE pfcell_core)

add_custom_target(bench
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.sh ${CMAKE_BINARY_DIR}
  DEPENDS ${BENCH_PROGRAMS}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Running benchmarks into reports/bench/")
