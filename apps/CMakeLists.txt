# apps/: thin command-line drivers over the library. apps/simcar/ is the `simcar` command:
# main.cpp (the command line, read with CLI11), commands/*.cpp (one subcommand each), cli.cpp
# (what they share), report.cpp, envelope_page.cpp and contact_page.cpp (a study's report.html,
# an envelope's envelope.html and a contact table's contact.html, layout only: the comparison
# with the report's stated results is run/expected.hpp's).

# --- the HTML pages' scripts (report.html, envelope.html, contact.html) ------------------------------------
# Chart.js 3 from Debian's libjs-chart.js, the shared plotting (simcar/plot.js) and each page's
# own script are embedded at configure time into generated/page_scripts.hpp, so that each page
# stays one file that works offline. Nothing is downloaded.
find_file(SIMCAR_CHARTJS NAMES chart.min.js PATHS /usr/share/javascript/chart.js NO_DEFAULT_PATH
          DOC "Chart.js 3 UMD build (chart.min.js), from Debian's libjs-chart.js")
if(NOT SIMCAR_CHARTJS OR NOT EXISTS "${SIMCAR_CHARTJS}")
  message(FATAL_ERROR "Chart.js not found (/usr/share/javascript/chart.js/chart.min.js): the report and envelope "
                      "pages embed it. Install Debian's libjs-chart.js (apt-get install libjs-chart.js, or "
                      "bash .ci/setup.sh), or set -DSIMCAR_CHARTJS=/path/to/chart.min.js (Chart.js 3, UMD build).")
endif()
include(simcar/embed_scripts.cmake)
simcar_embed_scripts("${CMAKE_CURRENT_BINARY_DIR}/generated/page_scripts.hpp"
                     ChartJs "${SIMCAR_CHARTJS}"
                     PlotJs "${CMAKE_CURRENT_SOURCE_DIR}/simcar/plot.js"
                     ReportPageJs "${CMAKE_CURRENT_SOURCE_DIR}/simcar/report_page.js"
                     EnvelopePageJs "${CMAKE_CURRENT_SOURCE_DIR}/simcar/envelope_page.js"
                     ContactPageJs "${CMAKE_CURRENT_SOURCE_DIR}/simcar/contact_page.js")
# --- end of the pages' scripts -----------------------------------------------------------------

add_executable(simcar_cli
  simcar/main.cpp
  simcar/cli.cpp
  simcar/commands/run.cpp
  simcar/commands/study.cpp
  simcar/commands/limit.cpp
  simcar/commands/envelope.cpp
  simcar/commands/curve.cpp
  simcar/commands/modes.cpp
  simcar/commands/track_check.cpp
  simcar/commands/contact_table.cpp
  simcar/commands/verdicts.cpp
  simcar/commands/info.cpp
  simcar/report.cpp
  simcar/envelope_page.cpp
  simcar/contact_page.cpp)
set_target_properties(simcar_cli PROPERTIES OUTPUT_NAME simcar)
target_include_directories(simcar_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
find_package(nlohmann_json 3.2 REQUIRED)
# the command line (Debian 12: libcli11-dev, header-only; CONFIG file in /usr/share/cmake/CLI11)
find_package(CLI11 2.1 CONFIG REQUIRED)
target_link_libraries(simcar_cli PRIVATE simcar::simcar nlohmann_json::nlohmann_json CLI11::CLI11)
simcar_set_warnings(simcar_cli)
install(TARGETS simcar_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
