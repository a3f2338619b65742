# apps/: thin command-line drivers over the library. apps/simcar/ is the `simcar` command:
# main.cpp (the command line, read with CLI11), commands/*.cpp (one subcommand each), cli.cpp
# (what they share) and report.cpp (a study's report.html, layout only: the comparison with the
# report's stated results is run/expected.hpp's).
# the report page's script, embedded as a string (simcar/report.cpp)
file(READ simcar/report_page.js REPORT_PAGE_JS)
configure_file(simcar/report_page_js.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/report_page_js.hpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS simcar/report_page.js)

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
  simcar/envelope_page.cpp)
set_target_properties(simcar_cli PROPERTIES OUTPUT_NAME simcar)
target_include_directories(simcar_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
find_package(nlohmann_json 3.2 REQUIRED)
# the command line (Debian 12: libcli11-dev, header-only; CONFIG file in /usr/share/cmake/CLI11)
find_package(CLI11 2.1 CONFIG REQUIRED)
target_link_libraries(simcar_cli PRIVATE simcar::simcar nlohmann_json::nlohmann_json CLI11::CLI11)
simcar_set_warnings(simcar_cli)
install(TARGETS simcar_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
