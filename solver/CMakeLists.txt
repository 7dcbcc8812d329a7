# The solver core, pfcell_core, and the pfcell program, in layers from the bottom up.  A file
# includes headers of its own layer and of the layers before it in PFCELL_LAYERS, never of a
# later one (test solver_layers, verify/layers.sh).  Headers keep flat names ("mesh.h"): every
# layer's folder is on the include path, and a header name is unique across the layers.
set(PFCELL_LAYERS
  base       # errors, allocation, atomic files
  linalg     # sparse matrices, factorisations (UMFPACK, CHOLMOD), Krylov solvers
  mesh       # the triangle mesh and its refinement
  fem        # P2/P1 elements, quadrature with the axisymmetric weight, assembly, point location
  interface  # the phase field's geometry: the phi = 1/2 contour, cells, the adapted mesh
  io         # scene files (keys and parser) and HDF5/XDMF fields and checkpoints
  physics    # one file per equation: Stokes, Cahn-Hilliard, extension, concentration, forces
  step       # the time step, its field set, observables, guards and timings
  run        # the run loop with its outputs, and the pfcell program
)

add_library(pfcell_core STATIC)
# OpenMP (libgomp, part of gcc): the split step runs Cahn-Hilliard beside the Stokes matrix on
# two threads (step/step.c); OMP_NUM_THREADS=1 (the ensemble runner's setting) runs it serially
find_package(OpenMP REQUIRED COMPONENTS C)
target_link_libraries(pfcell_core PUBLIC OpenMP::OpenMP_C)
target_compile_definitions(pfcell_core PUBLIC PFCELL_VERSION="${PROJECT_VERSION}" _POSIX_C_SOURCE=200809L)
target_link_libraries(pfcell_core PUBLIC suitesparse PkgConfig::GSL ${HDF5_HL_LIB} PkgConfig::HDF5 PkgConfig::INIH m)
foreach(layer IN LISTS PFCELL_LAYERS)
  add_subdirectory(${layer})
  target_include_directories(pfcell_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${layer})
endforeach()

# the include rule, checked on the sources (make test)
add_test(NAME solver_layers COMMAND bash ${CMAKE_SOURCE_DIR}/verify/layers.sh ${CMAKE_CURRENT_SOURCE_DIR} ${PFCELL_LAYERS})
set_tests_properties(solver_layers PROPERTIES LABELS "fast;unit")
