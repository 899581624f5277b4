configure_file(peridot/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/peridot/version.hpp @ONLY)

add_library(peridot_core
  peridot/core/error.cpp
  peridot/core/timer.cpp
  peridot/parallel/comm.cpp
  peridot/parallel/decomposition.cpp
  peridot/geometry/shape.cpp
  peridot/geometry/lattice.cpp
  peridot/geometry/mesh.cpp
  peridot/geometry/exodus_mesh.cpp
  peridot/geometry/inp_reader.cpp
  peridot/neighbor/families.cpp
  peridot/neighbor/periodic.cpp
  peridot/model/model.cpp
  peridot/model/state.cpp
  peridot/model/energy.cpp
  peridot/material/pmb.cpp
  peridot/material/pmb_general.cpp
  peridot/material/pmb_avx2.cpp
  peridot/material/pmb_inelastic.cpp
  peridot/material/lps.cpp
  peridot/material/lps_simd.cpp
  peridot/material/elastic_plastic.cpp
  peridot/material/viscoelastic.cpp
  peridot/material/correspondence.cpp
  peridot/material/correspondence_setup.cpp
  peridot/material/classical.cpp
  peridot/material/drucker_prager.cpp
  peridot/material/jh2.cpp
  peridot/material/elastic.cpp
  peridot/material/influence.cpp
  peridot/material/registry.cpp
  peridot/material/parameters.cpp
  peridot/damage/precrack.cpp
  peridot/damage/fragments.cpp
  peridot/loading/expression.cpp
  peridot/loading/loads.cpp
  peridot/loading/surface.cpp
  peridot/config/reader.cpp
  peridot/config/deck.cpp
  peridot/config/exodus_keys.cpp
  peridot/config/deck_blocks.cpp
  peridot/config/deck_contact.cpp
  peridot/config/deck_discretization.cpp
  peridot/config/deck_loads.cpp
  peridot/config/deck_output.cpp
  peridot/config/deck_shapes.cpp
  peridot/config/deck_solver.cpp
  peridot/config/material_reader.cpp
  peridot/config/yaml_text.cpp
  peridot/import/param_xml.cpp
  peridot/import/param_yaml.cpp
  peridot/import/peridigm.cpp
  peridot/import/peridigm_conditions.cpp
  peridot/contact/contact.cpp
  peridot/contact/node_contact.cpp
  peridot/contact/surfaces.cpp
  peridot/rigid/rigid.cpp
  peridot/problem/periodic.cpp
  peridot/problem/problem.cpp
  peridot/problem/bonds.cpp
  peridot/problem/conditions.cpp
  peridot/problem/evaluate.cpp
  peridot/problem/time_step.cpp
  peridot/problem/distribute.cpp
  peridot/problem/region.cpp
  peridot/problem/limits.cpp
  peridot/problem/mesh_sets.cpp
  peridot/solver/explicit.cpp
  peridot/solver/quasi_static.cpp
  peridot/solver/quasi_static_linear.cpp
  peridot/solver/tangent.cpp
  peridot/output/file.cpp
  peridot/output/vtu.cpp
  peridot/output/history.cpp
  peridot/output/record.cpp
  peridot/output/hdf5.cpp
  peridot/post/frames.cpp
  peridot/post/cracks.cpp
  peridot/post/cracks_csv.cpp
  peridot/post/cracks_events.cpp
  peridot/post/cracks_grid.cpp
  peridot/post/cracks_input.cpp
  peridot/post/cracks_paths.cpp
  peridot/post/cracks_tips.cpp
  peridot/post/impact.cpp
  peridot/post/jintegral.cpp
  peridot/post/compare.cpp
  peridot/post/csv.cpp
  peridot/post/fragments.cpp
  peridot/post/run_record.cpp
  peridot/run/checkpoint.cpp
  peridot/run/continuation.cpp
  peridot/run/divergence.cpp
  peridot/run/simulation.cpp
  peridot/run/explicit_run.cpp
  peridot/run/quasi_static_run.cpp
)
# The PMB kernel spells out its floating-point operations (fma where it wants one) so that its
# vector and scalar paths agree bit for bit: no contraction by the compiler. It reads no errno,
# so sqrt need not set it (which lets sqrt stay inline).
# lps.cpp and lps_simd.cpp likewise (the failure test must agree between the vector and scalar
# code), and
# pmb_general.cpp (its madds are where GCC contracted the earlier scalar kernel).
# The state-based models beyond LPS (material/ordinary_state.hpp) advance both ends' copies of a
# bond's history by the same expressions, which must give the same bits wherever they are written.
# The correspondence model's stretch test shares their bond geometry (and drucker_prager.cpp its
# plastic stretch).
set_source_files_properties(peridot/material/pmb.cpp peridot/material/lps.cpp
  peridot/material/lps_simd.cpp
  peridot/material/pmb_general.cpp peridot/material/pmb_avx2.cpp
  peridot/material/pmb_inelastic.cpp
  peridot/material/elastic_plastic.cpp
  peridot/material/viscoelastic.cpp peridot/material/correspondence.cpp
  peridot/material/drucker_prager.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")

target_include_directories(peridot_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(peridot_core PUBLIC
  EXPAT::EXPAT
  OpenMP::OpenMP_CXX Eigen3::Eigen fmt::fmt yaml-cpp muparser::muparser nlohmann_json::nlohmann_json)
# Checkpoints: Debian's serial HDF5 (rank 0 writes; every rank reads).
target_link_libraries(peridot_core PRIVATE PkgConfig::HDF5)
# Gmsh meshes (geometry/mesh.cpp): Debian's libgmsh-dev, when found. Without it, a deck that
# names a .msh mesh is refused; Abaqus .inp meshes are read without it. The Gmsh reader is a
# module of its own (geometry/gmsh_reader.cpp), which mesh.cpp opens when it reads a .msh, so
# that Gmsh and its libraries (OpenCASCADE, FLTK: about 40 MB a process) load only then. It is
# looked for where `cmake --install` puts it, then in the build tree.
if(PERIDOT_GMSH)
  include(GNUInstallDirs)
  add_library(peridot_gmsh MODULE peridot/geometry/gmsh_reader.cpp)
  target_include_directories(peridot_gmsh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${GMSH_INCLUDE_DIR})
  target_link_libraries(peridot_gmsh PRIVATE ${GMSH_LIBRARY} OpenMP::OpenMP_CXX)
  install(TARGETS peridot_gmsh LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/peridot)
  add_dependencies(peridot_core peridot_gmsh)
  target_link_libraries(peridot_core PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(peridot_core PUBLIC PERIDOT_HAVE_GMSH=1)
  set_property(SOURCE peridot/geometry/mesh.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    "PERIDOT_GMSH_PLUGIN_BUILT=\"$<TARGET_FILE:peridot_gmsh>\""
    "PERIDOT_GMSH_PLUGIN_INSTALLED=\"${CMAKE_INSTALL_FULL_LIBDIR}/peridot/$<TARGET_FILE_NAME:peridot_gmsh>\"")
endif()
# Exodus II output and meshes (output/exodus.cpp, geometry/exodus_mesh.cpp): Debian's
# libexodusii-dev, when found. Without it, the decks that ask for Exodus are refused. Linked in
# (not a dlopen module as Gmsh is): it adds 9 libraries to the 52 peridot loads (netCDF, the
# MPI build of HDF5, curl, xml2, ICU), about 2 MB of memory and 3% of the dynamic loader's
# time (LD_DEBUG=statistics: 10.2 against 9.9 million cycles).
if(PERIDOT_EXODUS)
  target_sources(peridot_core PRIVATE peridot/output/exodus.cpp)
  target_include_directories(peridot_core PRIVATE ${EXODUS_INCLUDE_DIR})
  target_link_libraries(peridot_core PRIVATE ${EXODUS_LIBRARY})
  # Public: run/frame.hpp's FrameWriter holds the writer only in a build with Exodus, so every
  # file that may include it must see the same definition.
  target_compile_definitions(peridot_core PUBLIC PERIDOT_HAVE_EXODUS=1)
endif()
if(PERIDOT_MPI)
  target_link_libraries(peridot_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(peridot_core PUBLIC PERIDOT_HAVE_MPI=1)
endif()
# Newton-Krylov on PETSc (solver/newton_krylov.cpp), when PERIDOT_PETSC. Without it the
# method is refused at the deck (config/deck_solver.cpp reads PERIDOT_HAVE_PETSC too).
if(PERIDOT_PETSC)
  target_sources(peridot_core PRIVATE peridot/solver/newton_krylov.cpp)
  target_include_directories(peridot_core SYSTEM PRIVATE ${PETSC_INCLUDE_DIRS})
  target_link_libraries(peridot_core PRIVATE ${PETSC_LINK_LIBRARIES})
  target_compile_definitions(peridot_core PUBLIC PERIDOT_HAVE_PETSC=1)
endif()
# GCC 12 reports a false -Wmaybe-uninitialized inside its AVX-512 intrinsics as Eigen's sparse
# solvers use them (avx512fintrin.h, _mm512_undefined_pd). (Clang has no such option.)
set_source_files_properties(peridot/solver/quasi_static.cpp peridot/solver/quasi_static_linear.cpp
  peridot/solver/tangent.cpp peridot/solver/newton_krylov.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
# PERIDOT_FUZZ: the code that reads input (decks, node files, expressions, frames) and the
# checks that refuse a deck before its lattice is built carry libFuzzer's coverage
# instrumentation; the physics kernels do not (its callbacks on every comparison would slow
# the sanitized test suite that shares this build). The harnesses are tests/fuzz.
if(PERIDOT_FUZZ)
  set_property(SOURCE
    peridot/config/reader.cpp peridot/config/deck.cpp peridot/config/deck_blocks.cpp
    peridot/config/deck_contact.cpp peridot/config/deck_discretization.cpp
    peridot/config/deck_loads.cpp peridot/config/deck_output.cpp peridot/config/deck_shapes.cpp
    peridot/config/deck_solver.cpp peridot/config/material_reader.cpp
    peridot/config/yaml_text.cpp peridot/loading/expression.cpp peridot/geometry/shape.cpp
    peridot/geometry/lattice.cpp peridot/geometry/mesh.cpp peridot/geometry/inp_reader.cpp
    peridot/problem/limits.cpp peridot/problem/time_step.cpp peridot/material/parameters.cpp
    peridot/material/registry.cpp peridot/damage/precrack.cpp peridot/post/frames.cpp
    APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
