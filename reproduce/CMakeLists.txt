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

# Fig. 2: two seeds of data/scenes/fig2.ini (about 2 hours per case on 2 cores; --resume continues
# from the checkpoints)
add_executable(fig2 fig2.c)
target_link_libraries(fig2 PRIVATE pfcell_core)
add_custom_target(reproduce-fig2
  COMMAND fig2 --resume --out ${FIG_DIR}/fig2
  COMMAND ${GNUPLOT} -e "dir='${FIG_DIR}/fig2'" ${CMAKE_CURRENT_SOURCE_DIR}/fig2.gp
  DEPENDS fig2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Fig. 2 on the coarse rung (eps 0.04, h_int 0.02, dt 0.02; data/scenes/fig2-coarse.ini): a cheap
# preview of the figure, about 35 minutes per case
add_custom_target(reproduce-fig2-coarse
  COMMAND fig2 --scene data/scenes/fig2-coarse.ini --resume --out ${FIG_DIR}/fig2-coarse
  COMMAND ${GNUPLOT} -e "dir='${FIG_DIR}/fig2-coarse'" ${CMAKE_CURRENT_SOURCE_DIR}/fig2.gp
  DEPENDS fig2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# The fluid column of the Fig. 2 channel runs (reproduce/fig2_column.c; used by fig2_ladder.sh)
add_executable(fig2_column fig2_column.c)
target_link_libraries(fig2_column PRIVATE pfcell_core)

# Fig. 2 with noise of correlation length 0.5 (fig2.ini otherwise; the paper does not give the
# noise's correlation length): more 1-mode content, an earlier onset; about 2 hours per case
add_custom_target(reproduce-fig2-noise0.5
  COMMAND fig2 --resume --out ${FIG_DIR}/fig2-noise0.5 init.noise_length=0.5
  COMMAND ${GNUPLOT} -e "dir='${FIG_DIR}/fig2-noise0.5'" ${CMAKE_CURRENT_SOURCE_DIR}/fig2.gp
  DEPENDS fig2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)

# Fig. 2 speed against accuracy: the resolution ladder from a polarised start to t = 2, and the
# default rung with other channel ends and lengths (about 5 core-hours; LADDER_START=noise in the
# environment: from noise to t = 15 with the channel-length check on the coarse rung, about 25
# core-hours); resumable: every run keeps its checkpoint under
# reports/fig2/ladder_polar/ (or ladder/)
add_custom_target(reproduce-fig2-ladder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fig2_ladder.sh $<TARGET_FILE:pfcell> ${FIG_DIR}/fig2 ${GNUPLOT}
          $<TARGET_FILE:fig2_column>
  DEPENDS pfcell fig2_column WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} VERBATIM)
