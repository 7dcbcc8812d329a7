# Verification layer.  Labels: unit (Check tests), fast (quick studies in `make test`),
# verify (the studies writing reports/verify/*.dat), full (fine studies, `make verify-full`).
add_library(pfverify STATIC taylor.c vcommon.c)
target_include_directories(pfverify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pfverify PUBLIC pfcell_core)

foreach(prog stokes_mms stokes_poiseuille)
  add_executable(${prog} ${prog}.c)
  target_link_libraries(${prog} PRIVATE pfverify)
endforeach()

set(REPORT_DIR ${CMAKE_SOURCE_DIR}/reports/verify)
add_test(NAME stokes_mms_fast COMMAND stokes_mms --levels 5 --out ${CMAKE_BINARY_DIR}/verify-fast)
add_test(NAME stokes_surface_mms_fast COMMAND stokes_mms --surface --thick --levels 5 --out ${CMAKE_BINARY_DIR}/verify-fast)
add_test(NAME stokes_poiseuille COMMAND stokes_poiseuille --out ${CMAKE_BINARY_DIR}/verify-fast)
set_tests_properties(stokes_mms_fast stokes_surface_mms_fast stokes_poiseuille PROPERTIES LABELS "fast")
add_test(NAME stokes_mms COMMAND stokes_mms --levels 6 --out ${REPORT_DIR})
add_test(NAME stokes_surface_mms COMMAND stokes_mms --surface --levels 6 --out ${REPORT_DIR})
add_test(NAME stokes_poiseuille_report COMMAND stokes_poiseuille --out ${REPORT_DIR})
set_tests_properties(stokes_mms stokes_surface_mms stokes_poiseuille_report PROPERTIES LABELS "verify")

if(CHECK_FOUND)
  file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.c)
  add_executable(unit_tests ${UNIT_SOURCES})
  target_link_libraries(unit_tests PRIVATE pfverify PkgConfig::CHECK)
  add_test(NAME unit_tests COMMAND unit_tests)
  set_tests_properties(unit_tests PROPERTIES LABELS "unit;fast")
endif()
