# A project outside simcar's tree: what a user writes to use the installed package.
cmake_minimum_required(VERSION 3.16)
project(simcar_consumer LANGUAGES CXX)
find_package(simcar 0.1 CONFIG REQUIRED)
add_executable(simcar_consumer main.cpp)
target_link_libraries(simcar_consumer PRIVATE simcar::simcar)
# the same program for AVX2 and FMA, against the library as it was built (the packaging test
# asks for it where the machine runs AVX2): the two sides must agree on every struct's layout
if(CONSUMER_AVX2)
  add_executable(simcar_consumer_avx2 main.cpp)
  target_compile_options(simcar_consumer_avx2 PRIVATE -mavx2 -mfma)
  target_link_libraries(simcar_consumer_avx2 PRIVATE simcar::simcar)
endif()
# the README's library example, from the installed copy (PREFIX/share/doc/simcar/examples)
if(EXAMPLE_SOURCE)
  add_executable(run_scenario "${EXAMPLE_SOURCE}")
  target_link_libraries(run_scenario PRIVATE simcar::simcar)
endif()
