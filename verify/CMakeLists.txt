# Verification layer.  Labels: unit (Check tests), fast (quick studies in `make test`),
# verify (the studies behind reports/verify/*.dat, `make verify`), full (fine studies, `make verify-full`).
add_library(pfverify STATIC taylor.c vcommon.c)
target_include_directories(pfverify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pfverify PUBLIC pfcell_core)

foreach(prog ends stokes_mms stokes_poiseuille friction mesh_tanh ch_mms laplace restart mass extension extension_probe surface_diffusion droplet marangoni coupling threshold)
  add_executable(${prog} ${prog}.c)
  target_link_libraries(${prog} PRIVATE pfverify)
endforeach()

# Every study writes its tables to the build tree and a following test <name>_ref compares them
# with the committed references (refcmp, tolerances in reports/verify/tolerances.ini): the fast
# studies (make test) with reports/verify/fast/, the others with reports/verify/.  Nothing
# rewrites a reference except make verify-bless / test-bless / verify-full-bless (REFCMP_BLESS=1).
add_executable(refcmp refcmp.c)
target_link_libraries(refcmp PRIVATE PkgConfig::INIH)
set(REF_DIR ${CMAKE_SOURCE_DIR}/reports/verify)
set(TOLERANCES ${REF_DIR}/tolerances.ini)
set(OUT_FAST ${CMAKE_BINARY_DIR}/verify-fast)
set(OUT_VERIFY ${CMAKE_BINARY_DIR}/verify-tables)

# pf_study(NAME LABEL OUT REF [TABLES t...] COMMAND ...): the study, run with --out OUT unless
# NOOUT, and, when it names TABLES, NAME_ref comparing OUT/t with REF/t after it.
function(pf_study)
  cmake_parse_arguments(S "NOOUT" "NAME;LABEL;OUT;REF" "TABLES;COMMAND" ${ARGN})
  if(S_NOOUT)
    add_test(NAME ${S_NAME} COMMAND ${S_COMMAND})
  else()
    add_test(NAME ${S_NAME} COMMAND ${S_COMMAND} --out ${S_OUT})
  endif()
  set_tests_properties(${S_NAME} PROPERTIES LABELS "${S_LABEL}")
  if(S_TABLES)
    set_tests_properties(${S_NAME} PROPERTIES FIXTURES_SETUP ${S_NAME}.tables)
    add_test(NAME ${S_NAME}_ref COMMAND refcmp ${TOLERANCES} ${S_REF} ${S_OUT} ${S_TABLES})
    set_tests_properties(${S_NAME}_ref PROPERTIES LABELS "${S_LABEL}" FIXTURES_REQUIRED ${S_NAME}.tables)
  endif()
endfunction()

# fast: make test
set(F LABEL fast OUT ${OUT_FAST} REF ${REF_DIR}/fast)
pf_study(NAME stokes_mms_fast ${F} TABLES stokes_mms.dat COMMAND stokes_mms --levels 5)
pf_study(NAME stokes_surface_mms_fast ${F} TABLES stokes_surface_mms_sphere.dat stokes_surface_mms.dat
  COMMAND stokes_mms --surface --thick --levels 5)
# the same run as stokes_poiseuille_report: one reference
pf_study(NAME stokes_poiseuille LABEL fast OUT ${OUT_FAST} REF ${REF_DIR} TABLES poiseuille.dat COMMAND stokes_poiseuille)
# wall friction: force of a known velocity, the old sampling's layer fraction, tube flow with k = 10, 1e3, 1e5
pf_study(NAME friction_fast ${F} TABLES friction.dat friction_force.dat friction_layer.dat COMMAND friction --quick)
pf_study(NAME mesh_tanh_fast ${F} TABLES mesh_tanh.dat COMMAND mesh_tanh --quick)
pf_study(NAME ch_mms_fast ${F} TABLES ch_mms.dat ch_mms_time.dat ch_mms_time_bdf2.dat COMMAND ch_mms --levels 4)
pf_study(NAME laplace_fast ${F} TABLES laplace.dat COMMAND laplace --quick)
pf_study(NAME marangoni_fast ${F} TABLES marangoni.dat COMMAND marangoni --quick)
pf_study(NAME restart ${F} COMMAND restart)
pf_study(NAME mass_fast ${F} TABLES mass.dat COMMAND mass --quick)
pf_study(NAME extension_fast ${F} TABLES extension.dat extension_wall.dat COMMAND extension --quick)
pf_study(NAME surface_diffusion_fast ${F} TABLES surface_diffusion.dat COMMAND surface_diffusion --quick)
# the l = 1 decay rate on a sphere R = 1, floors 1e-6 and 0.1, eps 0.08 and 0.04 (dt 0.02)
pf_study(NAME surface_diffusion_decay_fast ${F} TABLES surface_diffusion_decay.dat COMMAND surface_diffusion --decay --quick)
pf_study(NAME coupling_fast ${F} TABLES coupling.dat COMMAND coupling --quick)
pf_study(NAME droplet_fast ${F} TABLES droplet_quick.dat COMMAND droplet --quick)
# the ends, the viscosity gradient and the sloped wall through scene files and run_scene
set(ENDS_TABLES ends_flux.dat ends_pressure.dat ends_drop.dat ends_slope.dat ends_viscosity.dat ends_wall.dat)
pf_study(NAME ends_fast ${F} TABLES ${ENDS_TABLES} COMMAND ends)
pf_study(NAME signal_restart ${F} NOOUT
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_restart.sh $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${OUT_FAST})
# two threads (Cahn-Hilliard beside the Stokes matrix) give bitwise the one-thread result
pf_study(NAME threads ${F} NOOUT
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/threads.sh $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${OUT_FAST})
# deliberate breaks of every committed table: an error changed by 1% or an order by 0.05 is caught
pf_study(NAME refcmp_breaks ${F} NOOUT
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/refcmp_breaks.sh $<TARGET_FILE:refcmp> ${TOLERANCES} ${REF_DIR} ${REF_DIR}/fast)
# the film-mobility checks on the committed table (the runs are make verify-full)
pf_study(NAME film_mobility_table ${F} NOOUT
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/film_mobility.sh --check ${CMAKE_SOURCE_DIR} ${REF_DIR})

# verify: make verify
set(V LABEL verify OUT ${OUT_VERIFY} REF ${REF_DIR})
pf_study(NAME stokes_mms ${V} TABLES stokes_mms.dat COMMAND stokes_mms --levels 6)
pf_study(NAME stokes_surface_mms ${V} TABLES stokes_surface_mms_sphere.dat stokes_surface_mms.dat
  COMMAND stokes_mms --surface --levels 6)
pf_study(NAME stokes_poiseuille_report ${V} TABLES poiseuille.dat COMMAND stokes_poiseuille)
pf_study(NAME friction ${V} TABLES friction.dat friction_force.dat friction_layer.dat COMMAND friction)
pf_study(NAME mesh_tanh ${V} TABLES mesh_tanh.dat COMMAND mesh_tanh)
pf_study(NAME ch_mms ${V} TABLES ch_mms.dat ch_mms_time.dat ch_mms_time_bdf2.dat COMMAND ch_mms --levels 5)
pf_study(NAME ch_mms_axi ${V} TABLES ch_mms_axi.dat ch_mms_time_axi.dat ch_mms_time_bdf2_axi.dat COMMAND ch_mms --axisymmetric --levels 5)
pf_study(NAME laplace ${V} TABLES laplace.dat COMMAND laplace)
pf_study(NAME marangoni ${V} TABLES marangoni.dat COMMAND marangoni)
# eps = 0.08 (quick); the full run: W_eff against eps and the diffuse threshold at eps = 0.02
pf_study(NAME threshold ${V} TABLES threshold_quick.dat COMMAND threshold --quick)
# the free drop (model B): Pe_c against (5a + 2)/a^2; quick eps = 0.04, full eps = 0.04 and 0.02
pf_study(NAME threshold_free ${V} TABLES threshold_free_quick.dat COMMAND threshold --free --quick)
pf_study(NAME mass ${V} TABLES mass.dat COMMAND mass)
pf_study(NAME extension ${V} TABLES extension.dat extension_wall.dat COMMAND extension)
pf_study(NAME surface_diffusion ${V} TABLES surface_diffusion.dat COMMAND surface_diffusion)
# eps 0.04, 0.02, 0.01 (dt 0.01): the rate against 2 and the paper's floor's leak against the model
pf_study(NAME surface_diffusion_decay ${V} TABLES surface_diffusion_decay.dat COMMAND surface_diffusion --decay)
pf_study(NAME coupling ${V} TABLES coupling.dat coupling_stability.dat COMMAND coupling)
pf_study(NAME ends ${V} TABLES ${ENDS_TABLES} COMMAND ends --full)

# full: make verify-full (the long runs)
set(L LABEL full OUT ${OUT_VERIFY} REF ${REF_DIR})
pf_study(NAME threshold_full ${L} TABLES threshold.dat COMMAND threshold)
pf_study(NAME threshold_free_full ${L} TABLES threshold_free.dat COMMAND threshold --free)
# droplet: the three levels h_int 0.02, 0.014, 0.01 (about 110 minutes of one core);
# droplet_coarse: h_int 0.02 only (its rows are droplet.dat's first and last)
pf_study(NAME droplet ${L} TABLES droplet.dat COMMAND droplet)
pf_study(NAME droplet_coarse ${L} TABLES droplet_coarse.dat COMMAND droplet --coarse)
# the side's Marangoni mobility against the wall film at eps 0.04, 0.02, 0.01 (30 one-step runs)
pf_study(NAME film_mobility ${L} NOOUT TABLES film_mobility.dat
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/film_mobility.sh $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${OUT_VERIFY}
  ${CMAKE_BINARY_DIR}/film_mobility_runs)

if(CHECK_FOUND)
  file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.c)
  add_executable(unit_tests ${UNIT_SOURCES})
  target_compile_definitions(unit_tests PRIVATE PFCELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(unit_tests PRIVATE pfverify PkgConfig::CHECK)
  add_test(NAME unit_tests COMMAND unit_tests)
  set_tests_properties(unit_tests PROPERTIES LABELS "unit;fast")
endif()

# Hostile input (issue 20): 10,000 mutated scene files through scene_load/scene_validate/scene_write,
# the path of `pfcell check`; under ASan + UBSan in make sanitize (label unit), in Release in make test
add_executable(fuzz_scene fuzz_scene.c)
target_link_libraries(fuzz_scene PRIVATE pfverify)
add_test(NAME fuzz_scene COMMAND fuzz_scene --source ${CMAKE_SOURCE_DIR} --out ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(fuzz_scene PROPERTIES LABELS "unit;fast")
# a run that goes wrong stops by itself (guards), and hostile files around a run: corrupt and
# truncated checkpoints given to --restart, a full disk (/dev/full); under ASan in make sanitize
add_test(NAME guard_stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/guard_stop.sh $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-fast)
add_test(NAME hostile_io COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_io.sh $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(guard_stop hostile_io PROPERTIES LABELS "unit;fast")
# per-cell outputs (cells.dat): two cells far apart report what lone cells there report; a merge
# is an event, and restarts across it write the same table
foreach(mode apart merge)
  add_test(NAME cells_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cells.sh ${mode} $<TARGET_FILE:pfcell> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/verify-fast)
  set_tests_properties(cells_${mode} PROPERTIES LABELS fast)
endforeach()
