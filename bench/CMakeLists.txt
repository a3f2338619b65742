# bench/: Google Benchmark suites. Run them all with:  cmake --build build --target bench
find_package(benchmark REQUIRED)
add_executable(bench_components bench_components.cpp)
target_link_libraries(bench_components PRIVATE simcar::simcar benchmark::benchmark)
simcar_set_warnings(bench_components)
add_custom_target(bench COMMAND bench_components --benchmark_counters_tabular=true
  DEPENDS bench_components USES_TERMINAL COMMENT "Running the simcar benchmarks")
