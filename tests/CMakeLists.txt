# tests/: one test file per component header, the packaging test, and smoke runs of the
# programs. All run through CTest:  ctest --test-dir build --output-on-failure
find_package(Catch2 2.13 REQUIRED)
include(Catch)
include(GNUInstallDirs)  # where the package installs its docs and examples (the packaging test)

add_executable(simcar_tests
  test_main.cpp
  test_params.cpp
  test_wheelrail.cpp
  test_suspension.cpp
  test_track.cpp
  test_track_measured.cpp
  test_track_curve.cpp
  test_track_random.cpp
  test_track_part213.cpp
  test_vehicle.cpp
  test_modes.cpp
  test_report_verdicts.cpp
  test_integrate.cpp
  test_ndf.cpp
  test_report_parameters.cpp
  test_output.cpp
  test_io.cpp
  test_run_summary.cpp
  test_scenario_fields.cpp
  test_criteria.cpp
  test_envelope.cpp
  test_vehicle_file.cpp
  test_contact.cpp
  test_profile_law_vehicle.cpp
  test_study_shards.cpp
)
find_package(nlohmann_json 3.2 REQUIRED)
target_link_libraries(simcar_tests PRIVATE simcar::simcar Catch2::Catch2 nlohmann_json::nlohmann_json)
# the example files the tests read (examples/vehicles)
target_compile_definitions(simcar_tests PRIVATE SIMCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
simcar_set_warnings(simcar_tests)
# the shipped wheel and rail profiles the contact tests load
target_compile_definitions(simcar_tests PRIVATE SIMCAR_PROFILE_DIR="${PROJECT_SOURCE_DIR}/examples/profiles")
catch_discover_tests(simcar_tests)

# smoke runs of the programs a user starts first
if(TARGET simcar_cli)
  add_test(NAME app.check COMMAND simcar_cli check)
  add_test(NAME docs.parameters_generated COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DARGS=parameters
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/parameters.md -DDOC=${PROJECT_SOURCE_DIR}/docs/parameters.md
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_generated_doc.cmake)
  add_test(NAME docs.channels_generated COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DARGS=channels
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/channels.md -DDOC=${PROJECT_SOURCE_DIR}/docs/channels.md
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_generated_doc.cmake)
  add_test(NAME app.version COMMAND simcar_cli --version)
  # the command line (CLI11): every command's --help, `simcar version`, --out=DIR; the usage
  # errors (misspelt options with a suggestion, extra arguments) are cases of tests/bad_inputs
  foreach(case help version out_equals failed_run)
    add_test(NAME app.cli_${case} COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DCASE=${case}
             -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  endforeach()
  # `simcar run --precision 3`: 3 significant digits in timeseries.csv
  add_test(NAME app.cli_precision COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DCASE=precision
           -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-precision -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  add_test(NAME app.unknown_command COMMAND simcar_cli frobnicate)
  set_tests_properties(app.unknown_command PROPERTIES WILL_FAIL TRUE)
  add_test(NAME app.run_sample COMMAND simcar_cli run --out ${CMAKE_CURRENT_BINARY_DIR}/run_sample)
  add_test(NAME app.run_bad_set COMMAND simcar_cli run --set track.nope=1 --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad)
  set_tests_properties(app.run_bad_set PROPERTIES WILL_FAIL TRUE)
  # a study and its report page, loaded in headless Chromium (the test command installs it)
  find_program(CHROMIUM NAMES chromium chromium-browser)
  find_program(SIMCAR_PAGE_PYTHON NAMES python3)  # the pages' screenshot and trace checks (standard library)
  if(CHROMIUM)
    add_test(NAME report.page_in_chromium
      COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DCHROMIUM=${CHROMIUM} -DPYTHON=${SIMCAR_PAGE_PYTHON}
              -DSTUDY=${CMAKE_CURRENT_SOURCE_DIR}/data/quick-study.json
              -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/quick-study -P ${CMAKE_CURRENT_SOURCE_DIR}/run_report_page.cmake)
    set_tests_properties(report.page_in_chromium PROPERTIES TIMEOUT 600)
    # a tiny envelope (2 speeds x 2 curves x 1 variable, coarse tolerance) and its page
    add_test(NAME report.envelope_page_in_chromium
      COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DCHROMIUM=${CHROMIUM} -DPYTHON=${SIMCAR_PAGE_PYTHON}
              -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/envelope-page -P ${CMAKE_CURRENT_SOURCE_DIR}/run_envelope_page.cmake)
    set_tests_properties(report.envelope_page_in_chromium PROPERTIES TIMEOUT 300)
    # simcar contact-table's page (the shipped AAR-1B wheel on 132RE rail)
    add_test(NAME report.contact_page_in_chromium
      COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DCHROMIUM=${CHROMIUM} -DPYTHON=${SIMCAR_PAGE_PYTHON}
              -DPROFILES=${PROJECT_SOURCE_DIR}/examples/profiles
              -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/contact-page -P ${CMAKE_CURRENT_SOURCE_DIR}/run_contact_page.cmake)
    set_tests_properties(report.contact_page_in_chromium PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "chromium not found: the report page test is not built (bash .ci/test.sh installs it)")
  endif()
  # a study killed halfway and resumed
  add_test(NAME study.killed_and_resumed
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_study_kill.sh $<TARGET_FILE:simcar_cli>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/quick-study.json ${CMAKE_CURRENT_BINARY_DIR}/study-kill)
  set_tests_properties(study.killed_and_resumed PROPERTIES TIMEOUT 600)
  # a study as 3 parts and their merge against one process (docs/study.md "Sharding")
  add_test(NAME study.shards_merge
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_study_shards.sh $<TARGET_FILE:simcar_cli>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/shard-study.json ${CMAKE_CURRENT_BINARY_DIR}/study-shards
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(study.shards_merge PROPERTIES TIMEOUT 600)
  # the same study as a Slurm job array and a merge job on a single-node Slurm the test starts
  # (skipped unless root with slurm-wlm and munge installed); not in the sanitizer build, which
  # checks memory, not the scheduler
  if(NOT SIMCAR_SANITIZE)
    add_test(NAME study.slurm_array
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_slurm.sh $<TARGET_FILE:simcar_cli>
              ${CMAKE_CURRENT_SOURCE_DIR}/data/shard-study.json ${CMAKE_CURRENT_BINARY_DIR}/study-slurm
              ${PROJECT_SOURCE_DIR})
    set_tests_properties(study.slurm_array PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
  endif()
  # every example scenario runs
  file(GLOB example_scenarios ${PROJECT_SOURCE_DIR}/examples/scenarios/*.json)
  foreach(scenario ${example_scenarios})
    get_filename_component(stem ${scenario} NAME_WE)
    add_test(NAME example.scenario.${stem}
      COMMAND simcar_cli run ${scenario} --out ${CMAKE_CURRENT_BINARY_DIR}/scenarios/${stem})
  endforeach()
endif()
if(TARGET wheelset_characteristics)
  add_test(NAME example.wheelset_characteristics
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:wheelset_characteristics>
            -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/characteristics
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_characteristics.cmake)
endif()
if(TARGET run_scenario)
  # the README's library example: built, run, two finite peaks printed, the same text as README.md's
  add_test(NAME example.run_scenario
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:run_scenario> -DREADME=${PROJECT_SOURCE_DIR}/README.md
            -DSOURCE=${PROJECT_SOURCE_DIR}/examples/run_scenario.cpp
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_scenario_example.cmake)
endif()

if(TARGET doc)
  # the API reference (`cmake --build build --target doc`) builds, with its main pages
  add_test(NAME doc.doxygen
    COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${PROJECT_BINARY_DIR}/doc/Doxyfile
            -DDOC_DIR=${PROJECT_BINARY_DIR}/doc -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake)
  set_tests_properties(doc.doxygen PROPERTIES TIMEOUT 120)
endif()

# a program compiled for AVX2 without the Eigen alignment simcar::simcar passes on (Eigen would
# align its fixed-size objects to 32 bytes) is refused by the headers' #error, naming the macro:
# compiled only, so any x86-64 machine runs it
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # found for libsimcar; its target is that folder's
  get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(mismatch_includes "")
  foreach(dir ${PROJECT_SOURCE_DIR}/libsimcar/include ${PROJECT_BINARY_DIR}/libsimcar/include ${eigen_includes})
    list(APPEND mismatch_includes "-I${dir}")
  endforeach()
  add_test(NAME packaging.alignment_mismatch_refused
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -mavx2 -fsyntax-only ${mismatch_includes}
            ${CMAKE_CURRENT_SOURCE_DIR}/packaging/mismatch/uses_state.cpp)
  set_tests_properties(packaging.alignment_mismatch_refused PROPERTIES
    PASS_REGULAR_EXPRESSION "simcar: define EIGEN_MAX_STATIC_ALIGN_BYTES")
endif()

# the packaging test: install into a temporary prefix and build an outside project against it,
# with the installed copy of examples/run_scenario.cpp run on an installed example scenario
add_test(NAME packaging.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging/consumer
    -DBUILD_TYPE=$<CONFIG>
    -DDOCDIR=${CMAKE_INSTALL_DOCDIR} -DDATADIR=${CMAKE_INSTALL_DATADIR}
    -DCHECK_EXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/run_scenario_example.cmake
    -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run.cmake)
set_tests_properties(packaging.find_package PROPERTIES TIMEOUT 600)

# simcar envelope: bad options exit 2 naming the option, the value and what is allowed (the
# page test above runs a real envelope)
if(TARGET simcar_cli)
  add_test(NAME app.envelope_bad_options
    COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/envelope-bad
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_envelope_bad.cmake)
endif()

# simcar modes writes modes.json
if(TARGET simcar_cli)
  add_test(NAME app.modes COMMAND simcar_cli modes --speed-range 14:18:2 --out ${CMAKE_CURRENT_BINARY_DIR}/modes)
endif()

# the report study's stated results: every verdict as examples/studies/report.expected.json
# records it (a changed verdict fails until that file changes, with the reason, in the same commit)
if(TARGET simcar_cli)
  add_test(NAME report.study_verdicts
    COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli>
            -DSTUDY=${PROJECT_SOURCE_DIR}/examples/studies/report.json
            -DEXPECTED=${PROJECT_SOURCE_DIR}/examples/studies/report.expected.json
            -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/report-study -P ${CMAKE_CURRENT_SOURCE_DIR}/run_report_verdicts.cmake)
  set_tests_properties(report.study_verdicts PROPERTIES TIMEOUT 1800)
endif()

# simcar track-check on the constructed investigation curve (exit 0 with exceptions)
if(TARGET simcar_cli)
  add_test(NAME app.track_check
    COMMAND simcar_cli track-check ${PROJECT_SOURCE_DIR}/examples/investigation/investigation.json --class 3
            --out ${CMAKE_CURRENT_BINARY_DIR}/track-check)
endif()

# the bad-input corpus: every case's exit code and message words (tests/bad_inputs/cases.txt)
if(TARGET simcar_cli)
  add_test(NAME app.bad_inputs
    COMMAND ${CMAKE_COMMAND} -DSIMCAR=$<TARGET_FILE:simcar_cli> -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bad-inputs -P ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_inputs.cmake)
endif()
if(TARGET simcar_cli)
  add_test(NAME app.full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_full_disk.sh $<TARGET_FILE:simcar_cli>)
  add_test(NAME app.read_only_output COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_read_only.sh $<TARGET_FILE:simcar_cli>)
endif()
# simcar contact-table on the shipped profiles (docs/contact.md)
if(TARGET simcar_cli)
  add_test(NAME app.contact_table
    COMMAND simcar_cli contact-table --wheel ${PROJECT_SOURCE_DIR}/examples/profiles/wheel-aar1b-new.csv
            --rail ${PROJECT_SOURCE_DIR}/examples/profiles/rail-136re.csv --cant 1:40 --out ${CMAKE_CURRENT_BINARY_DIR}/contact-table)
  # the sample with the profile-based wheel/rail law (wheel_rail.law, docs/contact.md), at the
  # default integrator (auto: full-implicit under this law)
  add_test(NAME app.run_profile_law
    COMMAND simcar_cli run --set wheel_rail.law=profile --set dt_s=0 --set track.perturbed_rail_lengths=2
            --out ${CMAKE_CURRENT_BINARY_DIR}/run_profile_law)
endif()

# the Python package (python/, docs/python.md): its pytest suite, and the example that plots
# Fig. 5.2-2 to a PNG (checked to exist and hold a real plot)
if(TARGET simcar_python)
  execute_process(COMMAND ${SIMCAR_PYTHON_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest EQUAL 0)
    add_test(NAME python.pytest COMMAND ${SIMCAR_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                        ${PROJECT_SOURCE_DIR}/python/tests)
    set(python_env "PYTHONPATH=${SIMCAR_PYTHON_PATH}")
    if(TARGET simcar_cli)  # the `simcar run --format hdf5` test
      list(APPEND python_env "SIMCAR_CLI=$<TARGET_FILE:simcar_cli>")
    endif()
    set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
  else()
    message(STATUS "pytest or numpy not found for ${SIMCAR_PYTHON_EXECUTABLE}: the Python tests are not built "
                   "(Debian: python3-pytest python3-numpy)")
  endif()
  execute_process(COMMAND ${SIMCAR_PYTHON_EXECUTABLE} -c "import matplotlib, numpy" RESULT_VARIABLE no_mpl
                  OUTPUT_QUIET ERROR_QUIET)
  if(no_mpl EQUAL 0)
    add_test(NAME example.python_fig_5_2_2
      COMMAND ${CMAKE_COMMAND} -DPYTHON=${SIMCAR_PYTHON_EXECUTABLE} -DPYTHONPATH=${SIMCAR_PYTHON_PATH}
              -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/python/fig_5_2_2.py
              -DPNG=${CMAKE_CURRENT_BINARY_DIR}/python-example/fig_5_2_2.png
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python_example.cmake)
    set_tests_properties(example.python_fig_5_2_2 PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "matplotlib not found for ${SIMCAR_PYTHON_EXECUTABLE}: the Python example test is not built "
                   "(Debian: python3-matplotlib)")
  endif()
endif()
