# bench/: Google Benchmark suites. Run them all with:  cmake --build build --target bench
find_package(benchmark REQUIRED)
add_executable(bench_components bench_components.cpp)
target_link_libraries(bench_components PRIVATE simcar::simcar benchmark::benchmark)
simcar_set_warnings(bench_components)
target_compile_definitions(bench_components PRIVATE SIMCAR_PROFILE_DIR="${PROJECT_SOURCE_DIR}/examples/profiles")
add_executable(bench_vehicle bench_vehicle.cpp)
target_link_libraries(bench_vehicle PRIVATE simcar::simcar benchmark::benchmark)
simcar_set_warnings(bench_vehicle)
# The optional peer (issue #10): SUNDIALS CVODE on the same full model, beside simcar's own
# integrators (bench_cvode.cpp). Built only when SUNDIALS is found (Debian: libsundials-dev).
find_package(SUNDIALS CONFIG QUIET)
set(simcar_bench_targets bench_components bench_vehicle)
set(simcar_bench_cvode_command)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvode_shared AND TARGET SUNDIALS::nvecserial_shared
   AND TARGET SUNDIALS::sunlinsoldense_shared AND TARGET SUNDIALS::sunmatrixdense_shared)
  message(STATUS "SUNDIALS ${SUNDIALS_VERSION} found: building bench_cvode (the CVODE peer)")
  add_executable(bench_cvode bench_cvode.cpp)
  target_link_libraries(bench_cvode PRIVATE simcar::simcar benchmark::benchmark SUNDIALS::cvode_shared
                                            SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
                                            SUNDIALS::sunmatrixdense_shared)
  simcar_set_warnings(bench_cvode)
  target_compile_definitions(bench_cvode PRIVATE SIMCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND simcar_bench_targets bench_cvode)
  set(simcar_bench_cvode_command COMMAND bench_cvode --benchmark_counters_tabular=true)
else()
  message(STATUS "SUNDIALS (CVODE) not found: bench_cvode, the CVODE peer of the benchmark, is not built "
                 "(install libsundials-dev to build it)")
endif()
add_custom_target(bench
  COMMAND bench_components --benchmark_counters_tabular=true
  COMMAND bench_vehicle --benchmark_counters_tabular=true
  ${simcar_bench_cvode_command}
  DEPENDS ${simcar_bench_targets} USES_TERMINAL COMMENT "Running the simcar benchmarks")
