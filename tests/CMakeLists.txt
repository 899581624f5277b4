find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(peridot_tests
  regression/test_deck_errors.cpp
  unit/test_neighbor.cpp
  unit/test_geometry.cpp
  unit/test_pmb_kernel.cpp
  unit/test_silling_askari.cpp
  unit/test_geometry_2d.cpp
  unit/test_frames.cpp
  unit/test_compare.cpp
  unit/test_cracks.cpp
  physics/test_pmb.cpp
  physics/test_waves.cpp
  physics/test_energy.cpp
  physics/test_lps.cpp
  physics/test_pmb_options.cpp
  physics/test_thermal.cpp
  physics/test_fracture.cpp
  physics/test_fracture_examples.cpp
  physics/test_contact.cpp
  physics/test_rigid.cpp
  physics/test_impact.cpp
  unit/test_post_impact.cpp
  physics/test_quasi_static.cpp
  physics/test_senb.cpp
  regression/test_threads.cpp
)
# The kernel test's reference must perform exactly the floating-point operations it spells out.
set_source_files_properties(unit/test_pmb_kernel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(peridot_tests PRIVATE peridot_core GTest::gtest_main)
target_compile_definitions(peridot_tests PRIVATE
  PERIDOT_BINARY="$<TARGET_FILE:peridot>"
  PERIDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(peridot_tests peridot)
gtest_discover_tests(peridot_tests DISCOVERY_TIMEOUT 60)
# GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s std::regex (std::function
# members of its NFA states) when optimising with the sanitizers on; the test uses std::regex.
set_source_files_properties(regression/test_deck_errors.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-maybe-uninitialized")
