cmake_minimum_required(VERSION 3.16)
project(simcar VERSION 0.1.0 DESCRIPTION "Freight-car response to track geometry and derailment measures (SIMCAR, 1983)" LANGUAGES CXX)

# Build options. Tests, apps, examples and benchmarks default on only when simcar is the
# top-level project, so that add_subdirectory(simcar) in a user's tree builds just the library.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SIMCAR_TOP_LEVEL ON)
else()
  set(SIMCAR_TOP_LEVEL OFF)
endif()
option(SIMCAR_BUILD_TESTS "Build the unit tests" ${SIMCAR_TOP_LEVEL})
option(SIMCAR_BUILD_APPS "Build the simcar command-line tool" ${SIMCAR_TOP_LEVEL})
option(SIMCAR_BUILD_EXAMPLES "Build the example programs" ${SIMCAR_TOP_LEVEL})
option(SIMCAR_BUILD_BENCHMARKS "Build the Google Benchmark suites" ${SIMCAR_TOP_LEVEL})
option(SIMCAR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(SimcarWarnings)

add_subdirectory(libsimcar)

if(SIMCAR_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SIMCAR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SIMCAR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SIMCAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
