# run: the run loop with its tables, profiles, fields, checkpoints and signals (run), and the pfcell program (main)
target_sources(pfcell_core PRIVATE run.c)

add_executable(pfcell main.c)
set_target_properties(pfcell PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(pfcell PRIVATE pfcell_core)
