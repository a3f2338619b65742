# apps/: thin command-line drivers over the library. apps/simcar/ is the `simcar` command:
# main.cpp (the subcommands) and report.cpp (a study's report.html, layout only: the
# comparison with the report's stated results is run/expected.hpp's).
# the report page's script, embedded as a string (simcar/report.cpp)
file(READ simcar/report_page.js REPORT_PAGE_JS)
configure_file(simcar/report_page_js.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/report_page_js.hpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS simcar/report_page.js)

add_executable(simcar_cli simcar/main.cpp simcar/report.cpp simcar/envelope_page.cpp)
set_target_properties(simcar_cli PROPERTIES OUTPUT_NAME simcar)
target_include_directories(simcar_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
find_package(nlohmann_json 3.2 REQUIRED)
target_link_libraries(simcar_cli PRIVATE simcar::simcar nlohmann_json::nlohmann_json)
simcar_set_warnings(simcar_cli)
install(TARGETS simcar_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
