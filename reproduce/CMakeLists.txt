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

# The figure driver (reproduce/figure.c, figure.h): every figure is a description in
# reproduce/figures/ (its scene, runs, snapshot and profile times, summary columns, gnuplot file)
# and `figure all` writes its manifest, runs it on every core (resumable: finished runs are
# skipped, interrupted ones continue from their checkpoints), writes the summary and the runs by
# case (summary.dat, directions.dat), the runner's summary (runs.dat) and the PNGs.  Paths stay relative to the source tree, so
# the manifest names no machine path.
add_executable(figure figure.c figure_lib.c)
target_compile_definitions(figure PRIVATE _DEFAULT_SOURCE)
target_link_libraries(figure PRIVATE pfensemble PkgConfig::INIH)
# figure_reproduce(TARGET DESCRIPTION [--dir DIR] [--scene FILE] [section.key=value ...])
function(figure_reproduce target description)
  add_custom_target(${target}
    COMMAND figure all ${description} --gnuplot ${GNUPLOT} ${ARGN}
    DEPENDS figure ensemble pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
endfunction()

# the driver on a synthetic figure: description errors, manifest, summary, Table II (make test)
add_test(NAME figure_driver COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_figure.sh $<TARGET_FILE:figure>
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(figure_driver PROPERTIES LABELS fast)

# Table II from whichever figures' summaries exist (reproduce/table2.ini): reports/table2.dat, .md
add_custom_target(reproduce-table2 COMMAND figure table2 reproduce/table2.ini --out reports
  DEPENDS figure WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Fig. 2: two seeds of data/scenes/fig2.ini (about 21 minutes per case, the two side by side)
figure_reproduce(reproduce-fig2 reproduce/figures/fig2.ini)
# Figs. 4 and 5: rheotaxis and barotaxis, topotaxis (issue 33), at eps 0.02 on h_int = eps with
# the figures' method (decisions 24); then make reproduce-table2 for their rows of Table II
figure_reproduce(reproduce-fig4 reproduce/figures/fig4.ini)
figure_reproduce(reproduce-fig5 reproduce/figures/fig5.ini)
# Fig. 3: frictiotaxis and viscotaxis (issue 35) at the Pe of decisions 27, on m011 with the wall
# layer kept out of |grad phi|* (gc05, decisions 31): the ensembles above our threshold to t = 30
# (about 45 minutes per run beside another), at the paper's Pe to t = 20, some 70 core-hours, and
# the paper's cut on r02 beside them (seeds 1 and 2); then the rung checks (rung_check.sh: seed 1,
# gradient right, r02 against m011, e02 and the paper's mesh at fixed Pe; seed 2 on r02 and m011,
# with the paper's cut and with gc05; seed 1 of both gradients with gc05; the uniform friction
# case, seed 1, with the paper's cut); then each member's early asymmetry at t = 1.65
# (fig3_early.sh: early_asymmetry.dat)
set(FIG3_RUNS reports/fig3/runs)
set(FIG3_T 2,6,10,14,18,20,22,24,25,26,27,28,28.5,29,29.5,30)
set(FIG3_T2 2,4,6,8,8.5,9,9.1,9.2,9.3,9.4,9.5,10,12,14,16,18,20,22,24,26,28,30)
add_custom_target(reproduce-fig3
  COMMAND figure all reproduce/figures/fig3.ini --gnuplot ${GNUPLOT}
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_friction.dat ${FIG3_T}
    ${FIG3_RUNS}/friction_fright_pe28p4_s1_r02 ${FIG3_RUNS}/friction_fright_pe28p4_s1_m011
    ${FIG3_RUNS}/friction_fright_pe28p4_s1_e02 ${FIG3_RUNS}/friction_fright_pe28p4_s1_p02
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_viscosity.dat ${FIG3_T}
    ${FIG3_RUNS}/viscosity_vright_pe18p6_s1_r02 ${FIG3_RUNS}/viscosity_vright_pe18p6_s1_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_friction_s2.dat ${FIG3_T2}
    ${FIG3_RUNS}/friction_fright_pe28p4_s2_r02 ${FIG3_RUNS}/friction_fright_pe28p4_s2_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_friction_s2_gc05.dat ${FIG3_T2}
    ${FIG3_RUNS}/friction_fright_pe28p4_s2_r02_gc05 ${FIG3_RUNS}/friction_fright_pe28p4_s2_m011_gc05
    ${FIG3_RUNS}/friction_fright_pe28p4_s2_m011_gc05_direct
    ${FIG3_RUNS}/friction_fright_pe28p4_s2_r02 ${FIG3_RUNS}/friction_fright_pe28p4_s2_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_friction_uniform.dat ${FIG3_T2}
    ${FIG3_RUNS}/friction_funiform_pe28p4_s1_r02 ${FIG3_RUNS}/friction_funiform_pe28p4_s1_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_friction_s1_gc05.dat ${FIG3_T2}
    ${FIG3_RUNS}/friction_fright_pe28p4_s1_r02_gc05 ${FIG3_RUNS}/friction_fright_pe28p4_s1_m011_gc05
    ${FIG3_RUNS}/friction_fright_pe28p4_s1_m011_gc05_direct
    ${FIG3_RUNS}/friction_fright_pe28p4_s1_r02 ${FIG3_RUNS}/friction_fright_pe28p4_s1_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh reports/fig3/rung_check_viscosity_s1_gc05.dat ${FIG3_T2}
    ${FIG3_RUNS}/viscosity_vright_pe18p6_s1_r02_gc05 ${FIG3_RUNS}/viscosity_vright_pe18p6_s1_m011_gc05
    ${FIG3_RUNS}/viscosity_vright_pe18p6_s1_r02 ${FIG3_RUNS}/viscosity_vright_pe18p6_s1_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fig3_early.sh reports/fig3/early_asymmetry.dat 1.65 ${FIG3_RUNS} _m011_gc05
  DEPENDS figure ensemble pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
# the early asymmetry of the ensembles' members against the caption (fig3_early.sh), and its test
add_test(NAME fig3_early COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_fig3_early.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/fig3_early.sh ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(fig3_early PROPERTIES LABELS fast)
# Fig. 6: two cells (issue 35), four seeds at two Pe and a single cell, at r02 to t = 30: 3,000
# steps of 7.7 s in the pilots (290,000 unknowns, beside other work, before numerics.memory =
# retain, which makes a step of that size about 1.7 times cheaper), about 6.4 hours per run then;
# 4.4 s per step for the finished pair (241,000 unknowns beside another run); then the
# pair's rung check (rung_check.sh --cell: each cell of pair_pe20_s1 at e02 and m011 against r02)
# and each pair against a lone cell of the same Pe and rung (fig6_pairs: pair_speed.dat)
set(FIG6_RUNS reports/fig6/runs)
set(FIG6_T 0.9,2,5,10,15,20,25,30)
add_custom_target(reproduce-fig6
  COMMAND figure all reproduce/figures/fig6.ini --gnuplot ${GNUPLOT}
  COMMAND fig6_pairs reports/fig6/summary.dat reports/fig6/pair_speed.dat
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh --cell 0 reports/fig6/rung_check_pair_cell0.dat ${FIG6_T}
    ${FIG6_RUNS}/pair_pe20_s1_r02 ${FIG6_RUNS}/pair_pe20_s1_e02 ${FIG6_RUNS}/pair_pe20_s1_m011
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_check.sh --cell 1 reports/fig6/rung_check_pair_cell1.dat ${FIG6_T}
    ${FIG6_RUNS}/pair_pe20_s1_r02 ${FIG6_RUNS}/pair_pe20_s1_e02 ${FIG6_RUNS}/pair_pe20_s1_m011
  DEPENDS figure ensemble pfcell fig6_pairs WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
# Fig. 2 on the coarse rung (eps 0.04, h_int 0.02, dt 0.02; data/scenes/fig2-coarse.ini): a cheap
# preview of the figure, about 35 minutes per case
figure_reproduce(reproduce-fig2-coarse reproduce/figures/fig2.ini --dir reports/fig2-coarse
  --scene data/scenes/fig2-coarse.ini)
# Fig. 2 with noise of correlation length 0.5 (fig2.ini otherwise; the paper does not give the
# noise's correlation length): more 1-mode content, an earlier onset; about 2 hours per case
figure_reproduce(reproduce-fig2-noise0.5 reproduce/figures/fig2.ini --dir reports/fig2-noise0.5
  init.noise_length=0.5)
# Fig. 8: the critical Peclet number (reproduce/figures/fig8.ini): the runs and their summary,
# then the threshold per channel and rung (pe_threshold: threshold.dat) and the panels
# summary_tool(NAME): a post-processing program of a figure's summary (NAME.c, libm only) and its
# test on synthetic data, reproduce/test_NAME.sh (label fast)
function(summary_tool name)
  add_executable(${name} ${name}.c)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${name} PRIVATE m)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.sh $<TARGET_FILE:${name}>
    ${CMAKE_BINARY_DIR}/verify-fast)
  set_tests_properties(${name} PROPERTIES LABELS fast)
endfunction()
summary_tool(pe_threshold)
summary_tool(fig6_pairs)
add_custom_target(reproduce-fig8
  COMMAND figure all reproduce/figures/fig8.ini
  COMMAND pe_threshold reports/fig8/summary.dat reports/fig8/threshold.dat --suspects reports/fig8/suspects.dat
    floor closed long wallv0 alpha0 axi relaxed sampled=friction
  COMMAND ${GNUPLOT} -e "dir='reports/fig8'" ${CMAKE_CURRENT_SOURCE_DIR}/fig8.gp
  DEPENDS figure ensemble pfcell pe_threshold WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Fig. 7: the interface width (reproduce/figures/fig7.ini): the runs and their summary, the
# film's power law and the speed's order in eps (eps_fit: eps_fit.dat), the panels (fig7.gp)
summary_tool(eps_fit)
add_custom_target(reproduce-fig7
  COMMAND figure all reproduce/figures/fig7.ini
  COMMAND eps_fit reports/fig7/summary.dat reports/fig7/eps_fit.dat
  COMMAND ${GNUPLOT} -e "dir='reports/fig7'" ${CMAKE_CURRENT_SOURCE_DIR}/fig7.gp
  DEPENDS figure ensemble pfcell eps_fit WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
# the largest stable dt of the figures' method at eps 0.01 (bench/stability.sh, its figures' column
# alone; about an hour): reports/fig7/stability.dat
add_custom_target(reproduce-fig7-stability
  COMMAND ${CMAKE_COMMAND} -E env STAB_FIG_ONLY=0.01:0.01 STAB_RUNS=${CMAKE_BINARY_DIR}/fig7-stability
    BENCH_OUT=${CMAKE_SOURCE_DIR}/reports/fig7 bash ${CMAKE_SOURCE_DIR}/bench/stability.sh $<TARGET_FILE:pfcell>
  DEPENDS pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# The fluid column of the Fig. 2 channel runs (reproduce/fig2_column.c; used by fig2_ladder.sh)
add_executable(fig2_column fig2_column.c)
target_link_libraries(fig2_column PRIVATE pfcell_core)
# Where the surface measure |grad phi|* sits in a checkpoint, by distance from the contour and cut
# (reproduce/surface_support.c; decisions 31)
add_executable(surface_support surface_support.c)
target_link_libraries(surface_support PRIVATE pfcell_core)
add_test(NAME surface_support COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_surface_support.sh
  $<TARGET_FILE:surface_support> $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(surface_support PROPERTIES LABELS fast)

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
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nightly_fig2.sh $<TARGET_FILE:figure> $<TARGET_FILE:ensemble>
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/nightly/fig2)
set_tests_properties(nightly_fig2 PROPERTIES PROCESSORS 2)
set_tests_properties(nightly_fig2_ref PROPERTIES ENVIRONMENT REFCMP_ALL=1)
# Fig. 8: two runs of fig8.ini at eps 0.04 (Pe 15 and 25) to t = 1, the growth rate over [0.5, 1]
# and pe_threshold's bracket; Fig. 7: fig7.ini at eps 0.04, open and closed ends, to t = 0.3, the
# mean speed over [0.1, 0.3], the film at t = 0.3 and eps_fit's table
set(SHORT bash ${CMAKE_CURRENT_SOURCE_DIR}/nightly_short.sh $<TARGET_FILE:figure> $<TARGET_FILE:ensemble>
  ${CMAKE_SOURCE_DIR})
pf_study(NAME nightly_fig8 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig8
  TABLES fig8_short_summary.dat fig8_short_threshold.dat
  COMMAND ${SHORT} ${CMAKE_BINARY_DIR}/nightly/fig8 fig8_short reproduce/figures/fig8.ini plain_e04_pe15,plain_e04_pe25
  0.5,1 numerics.t_end=1 -- $<TARGET_FILE:pe_threshold> summary.dat fig8_short_threshold.dat)
pf_study(NAME nightly_fig7 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig7
  TABLES fig7_short_summary.dat fig7_short_eps_fit.dat
  COMMAND ${SHORT} ${CMAKE_BINARY_DIR}/nightly/fig7 fig7_short reproduce/figures/fig7.ini open_e04,closed_e04
  0.1,0.3 numerics.t_end=0.3 -- $<TARGET_FILE:eps_fit> summary.dat fig7_short_eps_fit.dat)
# Figs. 4 and 5: an active and a passive or mirrored run of each description to t = 0.2
pf_study(NAME nightly_fig4 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig4 TABLES fig4_short_summary.dat
  COMMAND ${SHORT} ${CMAKE_BINARY_DIR}/nightly/fig4 fig4_short reproduce/figures/fig4.ini
  inflow_active_u01_s1,pressure_passive_p5 0.1,0.2 numerics.t_end=0.2)
pf_study(NAME nightly_fig5 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig5 TABLES fig5_short_summary.dat
  COMMAND ${SHORT} ${CMAKE_BINARY_DIR}/nightly/fig5 fig5_short reproduce/figures/fig5.ini
  slant_active_s1,slant_mirror_s1 0.1,0.2 numerics.t_end=0.2)
# Fig. 3: the rung check's two runs (eps 0.02 on h_int = eps, both gradients) and an ensemble
# member (m011, the cut 0.5, the solves reusing factors: decisions 31 and 32) to t = 0.2; Fig. 6:
# a pair and the single cell on h_int 0.02 instead of the figure's 0.01, and the pair of the
# ensembles' method (the solves reusing factors, decisions 33) on h_int 0.02 as well, to t = 0.2
pf_study(NAME nightly_fig3 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig3 TABLES fig3_short_summary.dat
  COMMAND ${SHORT} ${CMAKE_BINARY_DIR}/nightly/fig3 fig3_short reproduce/figures/fig3.ini
  friction_fright_pe30_s1_e02_dt005,viscosity_vright_pe19p7_s1_e02,friction_fright_pe28p4_s1_m011_gc05 0.1,0.2
  numerics.t_end=0.2)
pf_study(NAME nightly_fig6 ${NIGHTLY} OUT ${CMAKE_BINARY_DIR}/nightly/fig6 TABLES fig6_short_summary.dat
  COMMAND ${SHORT} ${CMAKE_BINARY_DIR}/nightly/fig6 fig6_short reproduce/figures/fig6.ini
  pair_pe20_s1_r02,single_pe20_s1_r02,pair_pe20_s1_m011 0.1,0.2 numerics.t_end=0.2 numerics.h_int=0.02)
foreach(n fig8 fig7 fig4 fig5 fig3 fig6)
  set_tests_properties(nightly_${n} PROPERTIES PROCESSORS 2)
  set_tests_properties(nightly_${n}_ref PROPERTIES ENVIRONMENT REFCMP_ALL=1)
endforeach()

# The 1-mode content of the initial noise (reproduce/noise_modes.c; issue 32): Fig. 2's lattice
# noise of spacing 0.02 and 0.5, and noise per node on the paper's initial mesh, ten seeds each
add_executable(noise_modes noise_modes.c)
target_link_libraries(noise_modes PRIVATE pfcell_core)
add_custom_target(noise-modes
  COMMAND noise_modes --out reports/fig8/noise_modes.dat --seeds 10
    --name lattice0.02 data/scenes/fig2.ini --
    --name lattice0.5 data/scenes/fig2.ini init.noise_length=0.5 --
    --name node_fig2mesh data/scenes/fig2.ini init.noise_length=0 --
    --name node_papermesh data/scenes/fig2-paper.ini init.noise_length=0 --
  DEPENDS noise_modes WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
