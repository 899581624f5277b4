find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(peridot_tests
  regression/test_deck_errors.cpp
  regression/test_output_folder.cpp
  regression/test_trust.cpp
  regression/test_restart.cpp
  regression/test_fuzz_found.cpp
  fuzz/entry.cpp
  unit/neighbor/test_families.cpp
  unit/geometry/test_shape.cpp
  unit/material/test_pmb.cpp
  unit/material/test_pmb_silling_askari.cpp
  unit/material/test_pmb_statistical_strength.cpp
  unit/geometry/test_shape_2d.cpp
  unit/post/test_frames.cpp
  unit/post/test_compare.cpp
  unit/post/test_cracks.cpp
  unit/damage/test_fragments.cpp
  unit/config/test_reader.cpp
  unit/post/test_run_record.cpp
  unit/material/test_elastic.cpp
  unit/material/test_material_docs.cpp
  unit/material/test_material_interface.cpp
  physics/test_pmb.cpp
  physics/test_waves.cpp
  physics/test_energy.cpp
  physics/test_lps.cpp
  physics/test_elastic_plastic.cpp
  physics/test_correspondence.cpp
  physics/test_drucker_prager.cpp
  physics/test_jh2.cpp
  physics/test_sphere_drop.cpp
  physics/test_viscoelastic.cpp
  physics/test_pmb_inelastic.cpp
  physics/test_pmb_options.cpp
  physics/test_thermal.cpp
  physics/test_fracture.cpp
  physics/test_fracture_examples.cpp
  physics/test_contact.cpp
  physics/test_rigid.cpp
  physics/test_pressure.cpp
  physics/test_periodic.cpp
  physics/test_impact.cpp
  physics/test_sphere_fragmentation.cpp
  physics/test_blast_panel.cpp
  physics/test_perforation.cpp
  unit/post/test_impact.cpp
  unit/post/test_fragments.cpp
  unit/apps/test_post_plot.cpp
  unit/post/test_jintegral.cpp
  physics/test_quasi_static.cpp
  physics/test_senb.cpp
  physics/test_pmma_mixed_mode.cpp
  physics/test_jintegral.cpp
  regression/test_threads.cpp
  regression/test_import_peridigm.cpp
)
# The kernel test's reference must perform exactly the floating-point operations it spells out.
set_source_files_properties(unit/material/test_pmb.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                                                                  SKIP_PRECOMPILE_HEADERS ON)
# The headers every test file parses, precompiled once for clang (CI's sanitizer build): at -O0
# the parse is most of a test file's compile, and test_energy.cpp took 0.9 s of CPU with them
# against 3.2 s without (six files: 14.8 against 26.6 s). With GCC -O1 (the Release build) they
# saved 13%, and GCC 12 then reported false -Warray-bounds and -Wstringop-overflow inside
# std::string's operator+ in some files, so GCC builds compile without them. ccache cannot cache
# a compilation that reads a precompiled header without extra settings, so a build that names a
# compiler launcher compiles without them unless it asks for them.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(pch_default ON)
else()
  set(pch_default OFF)
endif()
option(PERIDOT_TEST_PCH "Precompile the test files' common headers" ${pch_default})
if(PERIDOT_TEST_PCH)
  target_precompile_headers(peridot_tests PRIVATE
    <gtest/gtest.h> <fmt/format.h> <nlohmann/json.hpp>
    <algorithm> <array> <cmath> <cstdio> <filesystem> <fstream> <map> <memory> <numbers>
    <random> <regex> <sstream> <string> <vector>
    support.hpp)
endif()
target_link_libraries(peridot_tests PRIVATE peridot_core GTest::gtest_main)
# The mesh and Exodus tests make their meshes with the Gmsh API (without Gmsh those parts
# skip), so they are a binary of their own: libgmsh brings some 90 shared libraries, whose
# symbol binding cost every other test's process about 0.15 s at start (ctest starts one
# process per test, some 600 of them).
add_executable(peridot_mesh_tests unit/geometry/test_mesh.cpp unit/output/test_exodus.cpp)
target_link_libraries(peridot_mesh_tests PRIVATE peridot_core GTest::gtest_main)
if(PERIDOT_GMSH)
  target_include_directories(peridot_mesh_tests PRIVATE ${GMSH_INCLUDE_DIR})
  target_link_libraries(peridot_mesh_tests PRIVATE ${GMSH_LIBRARY})
endif()
# The malformed-input corpus runs the `peridot` binary on each entry and calls no Peridot code:
# a binary of its own without the library. Under the sanitizers peridot_tests (every test file,
# 118 shared libraries) took 0.25 s to start, for each of the corpus's some 290 tests.
add_executable(peridot_corpus_tests regression/test_malformed_corpus.cpp)
target_link_libraries(peridot_corpus_tests PRIVATE GTest::gtest_main)
target_compile_definitions(peridot_corpus_tests PRIVATE
  $<$<BOOL:${PERIDOT_GMSH}>:PERIDOT_HAVE_GMSH=1> $<$<BOOL:${PERIDOT_EXODUS}>:PERIDOT_HAVE_EXODUS=1>)
# The Exodus tests (and the importer's) write their meshes with the Exodus API, and run a deck
# on three ranks.
foreach(tests peridot_tests peridot_mesh_tests peridot_corpus_tests)
  target_compile_definitions(${tests} PRIVATE
    PERIDOT_BINARY="$<TARGET_FILE:peridot>"
    PERIDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${tests} peridot)
  if(PERIDOT_EXODUS AND NOT tests STREQUAL "peridot_corpus_tests")
    target_include_directories(${tests} PRIVATE ${EXODUS_INCLUDE_DIR})
    target_link_libraries(${tests} PRIVATE ${EXODUS_LIBRARY})
  endif()
  if(PERIDOT_MPI AND NOT tests STREQUAL "peridot_corpus_tests")
    target_compile_definitions(${tests} PRIVATE PERIDOT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  # The tests' own code is set-up and checks: the library they call is built at the build's
  # optimisation, and -O1 here compiles the test files in about 60% of -O3's time. Under the
  # sanitizers they compile at -O0, in about a third of -O1's time there (clang instruments
  # every inlined gtest, fmt and json template at -O1), and that build has no -march=native:
  # no FMA contraction makes an inline function's -O0 copy differ from the library's.
  if(PERIDOT_SANITIZE)
    target_compile_options(${tests} PRIVATE -O0)
  else()
    target_compile_options(${tests} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
  endif()
endforeach()
# The malformed-input corpus: one test per entry, listed when the binary is built. A new or
# changed entry rebuilds the corpus test (and so lists the tests again) at the next build.
file(GLOB corpus_entries CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/malformed/*.yaml)
set_property(SOURCE regression/test_malformed_corpus.cpp APPEND PROPERTY OBJECT_DEPENDS
             ${corpus_entries})
# One OpenMP thread a test unless the test asks for more: ctest runs one test per core, and two
# threads a test on a busy core wait at every barrier (a relaxation of a few hundred nodes ran
# 14 times slower so). scripts/test.sh and CI also make waiting threads sleep rather than spin
# (OMP_WAIT_POLICY=passive), for the tests that do run on two.
if(PERIDOT_SANITIZE)
  # LeakSanitizer ignores what Gmsh itself leaks (tests/lsan-gmsh.supp). gtest_discover_tests
  # splits a list into separate properties, so its environment is one variable here.
  foreach(tests peridot_tests peridot_mesh_tests peridot_corpus_tests)
    gtest_discover_tests(${tests} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                         "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-gmsh.supp")
  endforeach()
else()
  foreach(tests peridot_tests peridot_mesh_tests peridot_corpus_tests)
    gtest_discover_tests(${tests} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
endif()
# GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s std::regex (std::function
# members of its NFA states) when optimising with the sanitizers on; the test uses std::regex.
# (Clang has no such option.)
set_source_files_properties(regression/test_deck_errors.cpp regression/test_malformed_corpus.cpp
  regression/test_trust.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")

# Distributed runs (tests/mpi): the in-process checks on 1 to 4 ranks, and decks whose outputs
# must be bitwise identical on 1 to 4 ranks (more ranks than this machine's cores: mpirun
# oversubscribes). Under the sanitizers LeakSanitizer is off for them: Open MPI keeps its
# allocations to the end of the process.
if(PERIDOT_MPI)
  add_executable(peridot_mpi_tests mpi/test_mpi.cpp)
  target_link_libraries(peridot_mpi_tests PRIVATE peridot_core GTest::gtest)
  set(mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;ASAN_OPTIONS=detect_leaks=0")
  foreach(np 1 2 3 4)
    add_test(NAME Mpi.InProcess.ranks${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np}
                     $<TARGET_FILE:peridot_mpi_tests>)
    set_tests_properties(Mpi.InProcess.ranks${np} PROPERTIES ENVIRONMENT "${mpi_env}"
                         TIMEOUT 300 PROCESSORS 2)
  endforeach()
  foreach(deck pmb_precrack lps_thermal quasi_static surfaces_rigid contact silling_askari materials
          correspondence fragments weibull weibull_plastic friction pressure periodic)
    add_test(NAME Mpi.SameAnswers.${deck}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/compare_ranks.sh $<TARGET_FILE:peridot>
                     ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/${deck}.yaml
                     ${CMAKE_CURRENT_BINARY_DIR}/mpi_out/${deck} 4)
    set_tests_properties(Mpi.SameAnswers.${deck} PROPERTIES ENVIRONMENT "${mpi_env}"
                         TIMEOUT 600 PROCESSORS 2)
  endforeach()
  # A checkpoint continued on another number of ranks (1 -> 3, 2 -> 1): the same outputs.
  foreach(case "materials 5" "surfaces_rigid 30" "silling_askari 4" "contact 6" "quasi_static 1"
               "fragments 8" "weibull 10" "weibull_plastic 10" "friction 6" "periodic 10")
    string(REPLACE " " ";" args "${case}")
    list(GET args 0 deck)
    list(GET args 1 every)
    add_test(NAME Mpi.Restart.${deck}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/restart_ranks.sh $<TARGET_FILE:peridot>
                     ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/${deck}.yaml
                     ${CMAKE_CURRENT_BINARY_DIR}/mpi_out/restart_${deck} ${every})
    set_tests_properties(Mpi.Restart.${deck} PROPERTIES ENVIRONMENT "${mpi_env}" TIMEOUT 600
                         PROCESSORS 2)
  endforeach()
  # An error met on one rank only: every rank ends with one message and exit status, no hang.
  add_test(NAME Mpi.OneRankFails
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/one_rank_fails.sh $<TARGET_FILE:peridot>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/one_rank.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_out/one_rank)
  set_tests_properties(Mpi.OneRankFails PROPERTIES ENVIRONMENT "${mpi_env}" TIMEOUT 400
                       PROCESSORS 2)
  # Lattice blocks on 3 ranks: no rank's setup holds every node (problem/region.hpp).
  add_test(NAME Mpi.RegionSetup.pmb_precrack
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/region_held.sh $<TARGET_FILE:peridot>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/pmb_precrack.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_out/region_pmb_precrack 3 0.7)
  set_tests_properties(Mpi.RegionSetup.pmb_precrack PROPERTIES ENVIRONMENT "${mpi_env}"
                       TIMEOUT 300 PROCESSORS 2)
  # A node file on 3 ranks: each reads its part of the lines, none holds every node.
  add_test(NAME Mpi.RegionSetup.node_file
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/node_file_held.sh $<TARGET_FILE:peridot>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi_out/region_node_file 3 0.7)
  set_tests_properties(Mpi.RegionSetup.node_file PROPERTIES ENVIRONMENT "${mpi_env}"
                       TIMEOUT 300 PROCESSORS 2)
  # Three nodes on five ranks: ranks that own nothing take part and finish (on 4 and 5 ranks, so
  # not capped by the sanitizer stage's PERIDOT_TEST_MAX_RANKS).
  add_test(NAME Mpi.SameAnswers.empty_ranks
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/compare_ranks.sh $<TARGET_FILE:peridot>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/tiny.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_out/tiny 5)
  set_tests_properties(Mpi.SameAnswers.empty_ranks PROPERTIES
                       ENVIRONMENT "${mpi_env};PERIDOT_TEST_MAX_RANKS=" TIMEOUT 300 PROCESSORS 2)
endif()

# Newton-Krylov on PETSc (solver/newton_krylov.hpp): a binary of its own, whose main
# initialises and finalises MPI as `peridot` does (PETSc runs over MPI), so that the other test
# binaries do not load PETSc's libraries. Under the sanitizers LeakSanitizer is off for it, as
# for the MPI tests: Open MPI keeps its allocations to the end of the process (PETSc itself is
# finalised, before MPI). Its main sets that and the MPI environment itself: gtest_discover_tests
# would pass only the first variable of ${mpi_env} on.
if(PERIDOT_PETSC)
  add_executable(peridot_petsc_tests physics/test_newton_krylov.cpp)
  target_link_libraries(peridot_petsc_tests PRIVATE peridot_core GTest::gtest)
  target_compile_definitions(peridot_petsc_tests PRIVATE
    PERIDOT_BINARY="$<TARGET_FILE:peridot>"
    PERIDOT_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    PERIDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PERIDOT_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/petsc_out")
  add_dependencies(peridot_petsc_tests peridot)
  # One core a test (its main sets one OpenMP thread), but the ones that run mpirun on 3 ranks.
  # The tests are listed from the source (gtest_add_tests), so that the one can take its own
  # properties.
  gtest_add_tests(TARGET peridot_petsc_tests SOURCES physics/test_newton_krylov.cpp
                  TEST_LIST petsc_tests)
  set_tests_properties(${petsc_tests} PROPERTIES TIMEOUT 600)
  set_tests_properties(NewtonKrylov.SameAnswersOnOneTwoAndThreeRanks
                       NewtonKrylov.CappedBreakingInNewtonOnOneTwoAndThreeRanks
                       PROPERTIES PROCESSORS 2)
endif()

if(PERIDOT_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python module (python/), when the build has it: the package from the build tree, against
# the command-line program.
if(PERIDOT_PYTHON_EXECUTABLE)
  add_test(NAME Python.Module
           COMMAND ${PERIDOT_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_python.py -v)
  set_tests_properties(Python.Module PROPERTIES TIMEOUT 600 ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PERIDOT_BINARY=$<TARGET_FILE:peridot>;OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")
endif()

# ParaView opens the outputs (tests/paraview/check_outputs.sh): when Debian's paraview,
# python3-paraview and xvfb are installed (CI installs them and sets PERIDOT_PARAVIEW_CHECK=ON,
# which makes their absence an error rather than a skipped check).
option(PERIDOT_PARAVIEW_CHECK "Require pvpython and xvfb-run for the ParaView check" OFF)
find_program(PERIDOT_PVPYTHON pvpython)
find_program(PERIDOT_XVFB_RUN xvfb-run)
if(PERIDOT_PVPYTHON AND PERIDOT_XVFB_RUN AND PERIDOT_PYTHON_EXECUTABLE AND PERIDOT_MPI)
  add_test(NAME ParaView.OpensTheOutputs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview/check_outputs.sh
                   $<TARGET_FILE:peridot> ${MPIEXEC_EXECUTABLE} ${PERIDOT_PVPYTHON}
                   ${PERIDOT_XVFB_RUN} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paraview_out)
  set_tests_properties(ParaView.OpensTheOutputs PROPERTIES TIMEOUT 600 PROCESSORS 2 ENVIRONMENT
                       "${mpi_env};PYTHONPATH=${PROJECT_BINARY_DIR}/python")
elseif(PERIDOT_PARAVIEW_CHECK)
  message(FATAL_ERROR "PERIDOT_PARAVIEW_CHECK: the ParaView check needs pvpython (paraview, "
                      "python3-paraview), xvfb-run (xvfb), the Python module and MPI")
else()
  message(STATUS "ParaView check: off (Debian: paraview python3-paraview xvfb xauth)")
endif()

# The layers: no folder of src/peridot/ includes a folder that cmake/layers.txt does not allow it
# (a lower layer never includes a higher one). A CMake script: it needs no build and no tool
# beyond CMake, and runs the same in every build (sanitizers, fuzzing).
add_test(NAME Layers.IncludesFollowTheTable
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P
                 ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

# No file in src/ over 600 lines (cmake/check_file_sizes.cmake). The check is also run on a
# fixture whose one file has 601 lines, where it must fail naming that file (so that it can).
add_test(NAME FileSizes.NoSourceFileOver600Lines
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P
                 ${PROJECT_SOURCE_DIR}/cmake/check_file_sizes.cmake)
set(file_sizes_fixture ${CMAKE_CURRENT_BINARY_DIR}/file_sizes_fixture)
string(REPEAT "// a line\n" 601 file_sizes_text)
file(WRITE ${file_sizes_fixture}/src/too_long.cpp "${file_sizes_text}")
add_test(NAME FileSizes.FailsOnAFileOf601Lines
         COMMAND ${CMAKE_COMMAND} -DROOT=${file_sizes_fixture} -P
                 ${PROJECT_SOURCE_DIR}/cmake/check_file_sizes.cmake)
set_tests_properties(FileSizes.FailsOnAFileOf601Lines PROPERTIES PASS_REGULAR_EXPRESSION
                     "over 600 lines.*src/too_long.cpp: 601 lines")
