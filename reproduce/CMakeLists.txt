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

# Fig. 2: two seeds of data/scenes/fig2.ini (tens of minutes; --resume continues from the checkpoints)
add_executable(fig2 fig2.c)
target_link_libraries(fig2 PRIVATE pfcell_core)
add_custom_target(reproduce-fig2
  COMMAND fig2 --resume --out ${FIG_DIR}/fig2
  COMMAND ${GNUPLOT} -e "dir='${FIG_DIR}/fig2'" ${CMAKE_CURRENT_SOURCE_DIR}/fig2.gp
  DEPENDS fig2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Fig. 2 protocol above this solver's threshold (Pe 60, eps 0.04; data/scenes/fig2-pe60.ini):
# a documented deviation from the paper's Pe 25, about 30 minutes on two cores
add_custom_target(reproduce-fig2-pe60
  COMMAND fig2 --scene data/scenes/fig2-pe60.ini --resume --out ${FIG_DIR}/fig2-pe60
  COMMAND ${GNUPLOT} -e "dir='${FIG_DIR}/fig2-pe60'" ${CMAKE_CURRENT_SOURCE_DIR}/fig2.gp
  DEPENDS fig2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Fig. 2 speed against accuracy: the resolution ladder and the channel-length check (hours;
# resumable: every run keeps its checkpoint under reports/fig2/ladder/)
add_custom_target(reproduce-fig2-ladder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fig2_ladder.sh $<TARGET_FILE:pfcell> ${FIG_DIR}/fig2 ${GNUPLOT}
  DEPENDS pfcell WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
