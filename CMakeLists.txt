cmake_minimum_required(VERSION 3.25)
project(peridot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PERIDOT_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
option(PERIDOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PERIDOT_BUILD_TESTS "Build the test suite" ON)
option(PERIDOT_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
# The Python module (python/): when pybind11 is found; not in sanitizer builds (the interpreter
# would need the sanitizers' runtime preloaded).
option(PERIDOT_PYTHON "Build the peridot Python module (needs pybind11-dev, python3-dev)" ON)
# The libFuzzer harnesses of tests/fuzz (clang, under the sanitizers): the same build then
# serves the sanitized test suite and the fuzzers.
option(PERIDOT_FUZZ "Build the libFuzzer harnesses (clang; needs PERIDOT_SANITIZE)" OFF)
if(PERIDOT_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PERIDOT_FUZZ needs clang's libFuzzer: configure with CXX=clang++")
endif()
if(PERIDOT_FUZZ AND NOT PERIDOT_SANITIZE)
  message(FATAL_ERROR "PERIDOT_FUZZ runs the harnesses under ASan + UBSan: add -DPERIDOT_SANITIZE=ON")
endif()

find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(EXPAT REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# HDF5 (checkpoints): Debian's serial library, found through its pkg-config file (FindHDF5
# would need the C language enabled).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
# MPI: on by default when an MPI library is found; a build without it runs on one process.
find_package(MPI COMPONENTS CXX QUIET)
option(PERIDOT_MPI "Build with MPI (distributed runs: mpirun -np P peridot run deck.yaml)" ${MPI_CXX_FOUND})
if(PERIDOT_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "PERIDOT_MPI is ON but no MPI was found (Debian: libopenmpi-dev)")
endif()
message(STATUS "Peridot MPI: ${PERIDOT_MPI}")
# An optional library found by its header and library: NAME_INCLUDE_DIR and NAME_LIBRARY
# (cache), and the option PERIDOT_NAME, on by default when both are found; ON without them is a
# configure error naming the Debian package.
function(peridot_optional_library name header library doc package)
  find_path(${name}_INCLUDE_DIR ${header})
  find_library(${name}_LIBRARY ${library})
  if(${name}_INCLUDE_DIR AND ${name}_LIBRARY)
    set(found ON)
  else()
    set(found OFF)
  endif()
  option(PERIDOT_${name} "${doc}" ${found})
  if(PERIDOT_${name} AND NOT found)
    message(FATAL_ERROR "PERIDOT_${name} is ON but ${header} or lib${library} was not found (Debian: ${package})")
  endif()
  message(STATUS "Peridot ${name}: ${PERIDOT_${name}}")
endfunction()
# Gmsh (Debian: libgmsh-dev): reads .msh meshes (geometry/mesh.hpp).
peridot_optional_library(GMSH gmsh.h gmsh "Read Gmsh .msh meshes with the Gmsh library"
                         libgmsh-dev)
# Exodus II (Debian: libexodusii-dev, the SEACAS Exodus C library over netCDF): Exodus output
# (output/exodus.hpp) and meshes (geometry/exodus_mesh.hpp).
peridot_optional_library(EXODUS exodusII.h exoIIv2c
                         "Write and read Exodus II files with libexodusii" libexodusii-dev)

# PETSc (Debian: libpetsc-real-dev, over OpenMPI): the quasi-static method newton_krylov
# (solver/newton_krylov.cpp). Found through its pkg-config file; only its include directories
# (as system headers) and libraries are taken, not its Cflags (-D_FORTIFY_SOURCE=2 warns in
# unoptimised builds, which -Werror would fail). It needs the MPI build.
pkg_check_modules(PETSC QUIET petsc)
if(PETSC_FOUND AND PERIDOT_MPI)
  set(petsc_default ON)
else()
  set(petsc_default OFF)
endif()
option(PERIDOT_PETSC "Quasi-static method newton_krylov on PETSc (needs PERIDOT_MPI)" ${petsc_default})
if(PERIDOT_PETSC AND NOT PETSC_FOUND)
  message(FATAL_ERROR "PERIDOT_PETSC is ON but petsc.pc was not found (Debian: libpetsc-real-dev)")
endif()
if(PERIDOT_PETSC AND NOT PERIDOT_MPI)
  message(FATAL_ERROR "PERIDOT_PETSC needs PERIDOT_MPI (PETSc runs over MPI)")
endif()
message(STATUS "Peridot PETSC: ${PERIDOT_PETSC}")

add_compile_options(-Wall -Wextra -Wpedantic -Werror)
# Nothing reads errno after a math call; without this, sqrt is a call that blocks vectorisation.
add_compile_options(-fno-math-errno)
if(PERIDOT_NATIVE AND NOT PERIDOT_SANITIZE)
  add_compile_options(-march=native)
endif()
if(PERIDOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Clang reports an `omp simd` loop it cannot vectorise as a failed transformation, which the
  # sanitizers' checks on loads and stores cause in a few kernels (lps.cpp, explicit.cpp, ...);
  # the builds without the sanitizers are unaffected.
  # Line tables are what a sanitizer's report needs (file:line of each frame); full debug
  # information made the test files' sanitizer build some 25% slower (test_trust.cpp: 30 s
  # against 24 s of CPU).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-Wno-pass-failed -gline-tables-only)
  endif()
endif()

add_subdirectory(src)
add_subdirectory(apps/peridot)
if(PERIDOT_PYTHON AND NOT PERIDOT_SANITIZE)
  add_subdirectory(python)
endif()

if(PERIDOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PERIDOT_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks not built")
  endif()
endif()
