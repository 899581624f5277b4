# The libFuzzer harnesses (PERIDOT_FUZZ, clang under the sanitizers). Each links the library,
# whose input-reading sources carry the fuzzer's coverage instrumentation (src/CMakeLists.txt),
# and runs entry.hpp's entry point on each input. Every harness also runs once over its seed
# corpus as a test (Fuzz.Seeds.NAME); .ci/run fuzzes each for a minute.
foreach(harness deck node_file expression frames)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp entry.cpp)
  target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${harness} PRIVATE peridot_core)
  add_test(NAME Fuzz.Seeds.${harness}
           COMMAND fuzz_${harness} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/${harness}/seeds)
endforeach()
