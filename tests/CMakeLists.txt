find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(peridot_tests
  unit/test_placeholder.cpp
)
target_link_libraries(peridot_tests PRIVATE peridot_core GTest::gtest_main)
target_compile_definitions(peridot_tests PRIVATE
  PERIDOT_BINARY="$<TARGET_FILE:peridot>"
  PERIDOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(peridot_tests peridot)
gtest_discover_tests(peridot_tests DISCOVERY_TIMEOUT 60)
