add_executable(bench_pmb bench_pmb.cpp)
target_link_libraries(bench_pmb PRIVATE peridot_core benchmark::benchmark)
add_executable(bench_lps bench_lps.cpp)
target_link_libraries(bench_lps PRIVATE peridot_core benchmark::benchmark)
