# Benchmarks.  `cmake --build BUILD --target bench` builds them and runs run_bench.sh, which
# writes reports/bench/ (tables, summary, plots).  Add new benchmark executables to
# BENCH_PROGRAMS and a bench_NAME function to run_bench.sh.
set(BENCH_PROGRAMS bench_stokes bench_adapt bench_stokes_schur)

foreach(prog ${BENCH_PROGRAMS})
  add_executable(${prog} ${prog}.c)
  target_link_libraries(${prog} PRIVATE pfcell_core)
endforeach()

add_custom_target(bench
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.sh ${CMAKE_BINARY_DIR}
  DEPENDS ${BENCH_PROGRAMS}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Running benchmarks into reports/bench/")

# make bench-step (quick, t = 0.5) and bench-step-full (t = 2): bench/step.sh alone
add_custom_target(bench-step
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/step.sh $<TARGET_FILE:pfcell> quick
  DEPENDS pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
  COMMENT "Fig. 2 step benchmark into reports/bench/step.dat")
add_custom_target(bench-step-full
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/step.sh $<TARGET_FILE:pfcell> full
  DEPENDS pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
  COMMENT "Fig. 2 step benchmark (to t = 2) into reports/bench/step_full.dat")
# make bench-slow: the time step in the slow phase of a Fig. 3 run (bench/slow_phase.sh,
# reports/bench/slow_phase.dat; about an hour on one core)
add_custom_target(bench-slow
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slow_phase.sh $<TARGET_FILE:pfcell>
  DEPENDS pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
  COMMENT "Slow-phase time-step benchmark into reports/bench/slow_phase.dat")
# make bench-stability: the stability map, dt against h_int for both time schemes (bench/stability.sh)
add_custom_target(bench-stability
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability.sh $<TARGET_FILE:pfcell>
  DEPENDS pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
  COMMENT "Stability map of the Fig. 2 step into reports/bench/stability.dat")
# make bench-stokes-solvers: the Stokes system by UMFPACK against the block-preconditioned FGMRES
# (bench/stokes_solvers.sh, reports/bench/stokes_solvers.dat)
add_custom_target(bench-stokes-solvers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stokes_solvers.sh $<TARGET_FILE:bench_stokes_schur>
  DEPENDS bench_stokes_schur WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
  COMMENT "Stokes solvers on real steps into reports/bench/stokes_solvers.dat")
