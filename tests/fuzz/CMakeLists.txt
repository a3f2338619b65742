# libFuzzer targets (clang only):
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DSIMCAR_BUILD_FUZZERS=ON -DSIMCAR_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target fuzz_scenario
#   ./build-fuzz/tests/fuzz/fuzz_scenario -max_total_time=60 CORPUS_DIR examples/scenarios examples/scenarios/report
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SIMCAR_BUILD_FUZZERS needs clang (CXX=clang++)")
endif()
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE simcar::simcar)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
