cmake_minimum_required(VERSION 3.18)
project(pfcell VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(PFCELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra)
# Debug builds trap floating-point exceptions and fill new arrays with NaN (solver/base/pf_util.c).
set(CMAKE_C_FLAGS_DEBUG "-O0 -g -DPF_DEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")
if(PFCELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian packages; see scripts/install-deps.sh) ----
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CHECK IMPORTED_TARGET check)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
# The high-level H5LT calls (solver/io/io_h5.c): Debian's serial build names it hdf5_serial_hl.
find_library(HDF5_HL_LIB NAMES hdf5_hl hdf5_serial_hl HINTS ${HDF5_LIBRARY_DIRS} REQUIRED)

# SuiteSparse 5.x ships no .pc files on Debian 12: look the libraries up directly.
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib umfpack cholmod amd suitesparseconfig)
  find_library(SS_${lib}_LIB NAMES ${lib} REQUIRED)
endforeach()
add_library(suitesparse INTERFACE)
target_include_directories(suitesparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(suitesparse INTERFACE ${SS_umfpack_LIB} ${SS_cholmod_LIB} ${SS_amd_LIB} ${SS_suitesparseconfig_LIB})

# ---- solver core (solver/CMakeLists.txt: the layers) ----
enable_testing()
add_subdirectory(solver)

# ---- verification, benchmarks ----
add_subdirectory(verify)
add_subdirectory(bench)
add_subdirectory(reproduce)
