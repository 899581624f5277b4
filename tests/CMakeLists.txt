find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(peridot_tests
  regression/test_deck_errors.cpp
  unit/test_neighbor.cpp
  unit/test_geometry.cpp
  physics/test_pmb.cpp
  physics/test_waves.cpp
  physics/test_energy.cpp
  regression/test_threads.cpp
)
target_link_libraries(peridot_tests PRIVATE peridot_core GTest::gtest_main)
target_compile_definitions(peridot_tests PRIVATE
  PERIDOT_BINARY="$<TARGET_FILE:peridot>"
  PERIDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(peridot_tests peridot)
gtest_discover_tests(peridot_tests DISCOVERY_TIMEOUT 60)
