add_executable(bench_pmb bench_pmb.cpp)
target_link_libraries(bench_pmb PRIVATE peridot_core benchmark::benchmark)
