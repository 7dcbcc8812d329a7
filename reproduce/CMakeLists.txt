# Figure drivers: `make reproduce-figN` runs the driver, then its gnuplot script, writing
# reports/figN/.
find_program(GNUPLOT gnuplot)
set(FIG_DIR ${CMAKE_SOURCE_DIR}/reports)

add_executable(fig1 fig1.c)
target_link_libraries(fig1 PRIVATE pfcell_core)
add_custom_target(reproduce-fig1
  COMMAND fig1 --out ${FIG_DIR}/fig1
  COMMAND ${GNUPLOT} -e "dir='${FIG_DIR}/fig1'" ${CMAKE_CURRENT_SOURCE_DIR}/fig1.gp
  DEPENDS fig1 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Ensembles (reproduce/ensemble.h): manifests, the runner (local -j N, Slurm job arrays), summaries
add_library(pfensemble STATIC ensemble_lib.c)
target_include_directories(pfensemble PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pfensemble PUBLIC pfcell_core)
add_executable(ensemble ensemble.c)
target_compile_definitions(ensemble PRIVATE _DEFAULT_SOURCE)
target_link_libraries(ensemble PRIVATE pfensemble)
# manifest errors, -j 2, SIGINT and resume against an uninterrupted run, scene identity, failed
# runs, --task, --done, --summary (runs of a few seconds; make test)
add_test(NAME ensemble COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ensemble.sh $<TARGET_FILE:ensemble>
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(ensemble PROPERTIES LABELS fast)
# the Slurm job array for real: slurmctld + slurmd + munged on localhost in a temporary directory,
# three short runs against the local runner's (make verify-full; skipped, saying why, without
# slurm-wlm: bash scripts/install-deps.sh --slurm)
add_test(NAME ensemble_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:ensemble>
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-tables)
set_tests_properties(ensemble_slurm PROPERTIES LABELS full SKIP_RETURN_CODE 77 TIMEOUT 900)

# fig2_reproduce(TARGET DIR ARGS...): the driver writes DIR/manifest.txt, the runner runs it on
# every core (resumable: finished cases are skipped, interrupted ones continue from their
# checkpoints), the driver writes DIR/summary.dat, the runner's summary DIR/runs.dat (speeds at
# the snapshot times) and DIR/directions.dat, gnuplot draws the PNGs.  Paths stay relative to
# the source tree, so the manifest names no machine path.
function(fig2_reproduce target dir)
  add_custom_target(${target}
    COMMAND fig2 --manifest ${dir}/manifest.txt --out ${dir} ${ARGN}
    COMMAND ensemble ${dir}/manifest.txt
    COMMAND fig2 --summary --out ${dir} ${ARGN}
    COMMAND ensemble --summary ${dir}/manifest.txt --times 1.36,15 --out ${dir}/runs.dat --stats ${dir}/directions.dat
    COMMAND ${GNUPLOT} -e "dir='${dir}'" ${CMAKE_CURRENT_SOURCE_DIR}/fig2.gp
    DEPENDS fig2 ensemble pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
endfunction()

# Fig. 2: two seeds of data/scenes/fig2.ini (about a quarter of an hour per case, the two side by side)
add_executable(fig2 fig2.c)
target_link_libraries(fig2 PRIVATE pfensemble)
fig2_reproduce(reproduce-fig2 reports/fig2)

# Fig. 2 on the coarse rung (eps 0.04, h_int 0.02, dt 0.02; data/scenes/fig2-coarse.ini): a cheap
# preview of the figure, about 35 minutes per case
fig2_reproduce(reproduce-fig2-coarse reports/fig2-coarse --scene data/scenes/fig2-coarse.ini)

# The fluid column of the Fig. 2 channel runs (reproduce/fig2_column.c; used by fig2_ladder.sh)
add_executable(fig2_column fig2_column.c)
target_link_libraries(fig2_column PRIVATE pfcell_core)

# Fig. 2 with noise of correlation length 0.5 (fig2.ini otherwise; the paper does not give the
# noise's correlation length): more 1-mode content, an earlier onset; about 2 hours per case
fig2_reproduce(reproduce-fig2-noise0.5 reports/fig2-noise0.5 init.noise_length=0.5)

# Fig. 2 speed against accuracy: the resolution ladder from a polarised start to t = 2, and the
# figure's rung with other channel ends and lengths, with the figures' method (docs/decisions.md
# 23; about 1.5 core-hours, runs under reports/fig2/ladder_polar_d23/); LADDER_METHOD=old in the
# environment: the step of the committed ladder_polar/ (about 5 core-hours); LADDER_START=noise:
# from noise to t = 15 (old: with the channel-length check on the coarse rung, about 25
# core-hours; figures: the figure's case I).  Resumable: every run keeps its checkpoint
add_custom_target(reproduce-fig2-ladder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fig2_ladder.sh $<TARGET_FILE:pfcell> ${FIG_DIR}/fig2 ${GNUPLOT}
          $<TARGET_FILE:fig2_column>
  DEPENDS pfcell fig2_column WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# make pilots (reproduce/pilots.sh): every guidance mode of Figs. 3 to 6 and its mirror from a
# uniform start to t = 3 (friction, viscosity, slant to 12 at eps 0.02) at eps 0.02 (h_int eps/2,
# eps, and eps with the figures' method), 0.03, 0.04, plus passive droplets (55 runs, 20.7 core-
# hours as their timing tables recorded them; resumable), tabulated in reports/pilots/pilots.dat,
# rungs.dat and mirrors.dat and drawn in pilots.png
add_custom_target(pilots
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pilots.sh $<TARGET_FILE:ensemble> ${FIG_DIR}/pilots ${GNUPLOT}
  DEPENDS ensemble pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# make nightly (reproduce/nightly.sh): a short, cheap case of every figure (label nightly), each
# compared entry by entry with data/reference/ (tolerances: data/reference/tolerances.ini), one
# line per entry (REFCMP_ALL); make nightly-bless rewrites the references.  Add a figure's quick
# case here as each figure lands.
set(TOLERANCES ${CMAKE_SOURCE_DIR}/data/reference/tolerances.ini)
set(NIGHTLY LABEL nightly REF ${CMAKE_SOURCE_DIR}/data/reference NOOUT)
# Fig. 2: both seeds of fig2-coarse.ini to t = 0.2 (10 steps) through manifest and runner (-j 2)
pf_study(NAME nightly_fig2 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig2
  TABLES fig2_coarse_short.dat fig2_coarse_short_caseI.dat fig2_coarse_short_caseII.dat
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nightly_fig2.sh $<TARGET_FILE:fig2> $<TARGET_FILE:ensemble>
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/nightly/fig2)
set_tests_properties(nightly_fig2 PROPERTIES PROCESSORS 2)
set_tests_properties(nightly_fig2_ref PROPERTIES ENVIRONMENT REFCMP_ALL=1)
