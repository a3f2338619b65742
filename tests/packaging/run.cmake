# Packaging test: install the build tree into a temporary prefix; check that the docs, the
# scenario schema and the example inputs are installed and that the package names no Boost;
# then configure, build and run an outside project that uses find_package(simcar CONFIG
# REQUIRED) and simcar::simcar, with the installed copy of examples/run_scenario.cpp run on an
# installed example scenario (whose vehicle file is found relative to it). The outside program
# is built a second time for AVX2 where the machine runs it (a user's -march=native).
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${WORK_DIR}")

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGV}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}" --config ${BUILD_TYPE})
set(docs "${prefix}/${DOCDIR}")
set(data "${prefix}/${DATADIR}/simcar/examples")
foreach(f "${docs}/README.md" "${docs}/scenario.md" "${docs}/study.md" "${docs}/channels.md" "${docs}/scenario.schema.json"
          "${docs}/examples/run_scenario.cpp" "${data}/scenarios/sample.json" "${data}/scenarios/empty-car.json"
          "${data}/scenarios/report/sample.json" "${data}/vehicles/hopper-100t-empty.json"
          "${data}/profiles/rail-136re.csv")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(READ "${docs}/scenario.schema.json" schema)
if(NOT schema MATCHES "\"\\$schema\"")
  message(FATAL_ERROR "${docs}/scenario.schema.json is not the JSON schema")
endif()
file(GLOB package_files "${prefix}/lib*/cmake/simcar/*.cmake" "${prefix}/lib/*/cmake/simcar/*.cmake")
if(NOT package_files)
  message(FATAL_ERROR "no CMake package files under ${prefix}/lib*/cmake/simcar")
endif()
foreach(f ${package_files})
  file(READ "${f}" text)
  if(text MATCHES "Boost")
    message(FATAL_ERROR "${f} names Boost, which no installed header needs")
  endif()
endforeach()
# a consumer built for AVX2 too where this machine runs it (Eigen would align its fixed-size
# objects to 32 bytes there, and the library's structs would change layout, unless the package
# pins the alignment: libsimcar/CMakeLists.txt)
set(avx2 OFF)
if(EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo cpuinfo)
  if(cpuinfo MATCHES "flags[^\n]* avx2[ \n]" AND cpuinfo MATCHES "flags[^\n]* fma[ \n]")
    set(avx2 ON)
  endif()
endif()
run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${consumer_build}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    "-DEXAMPLE_SOURCE=${docs}/examples/run_scenario.cpp" -DCONSUMER_AVX2=${avx2})
run(${CMAKE_COMMAND} --build "${consumer_build}" --config ${BUILD_TYPE})
run("${consumer_build}/simcar_consumer")
if(avx2)
  run("${consumer_build}/simcar_consumer_avx2")
else()
  message(STATUS "this machine does not run AVX2: the AVX2 consumer was not built")
endif()
run(${CMAKE_COMMAND} "-DPROGRAM=${consumer_build}/run_scenario" "-DSCENARIO=${data}/scenarios/empty-car.json"
    -P "${CHECK_EXAMPLE}")
