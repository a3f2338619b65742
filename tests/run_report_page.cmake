# Runs a small study, then loads its report.html in headless Chromium (Debian's chromium) and
# checks what the page's script reports: it ran without errors and every plot has data.
file(REMOVE_RECURSE "${OUT_DIR}")
execute_process(COMMAND "${SIMCAR}" study "${STUDY}" --out "${OUT_DIR}" --jobs 2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simcar study exited with ${rc}")
endif()
foreach(f results.csv results.json report.html)
  if(NOT EXISTS "${OUT_DIR}/${f}")
    message(FATAL_ERROR "missing ${OUT_DIR}/${f}")
  endif()
endforeach()
execute_process(COMMAND "${CHROMIUM}" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
                        --disable-background-networking --disable-component-update --disable-sync
                        "--user-data-dir=${OUT_DIR}/chromium-profile" --dump-dom "file://${OUT_DIR}/report.html"
                OUTPUT_VARIABLE dom ERROR_QUIET RESULT_VARIABLE rc TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "chromium exited with ${rc}")
endif()
string(REGEX MATCH "<body[^>]*>" body "${dom}")
message(STATUS "report page: ${body}")
if(NOT body MATCHES "data-status=\"ok\"" OR NOT body MATCHES "data-errors=\"0\"" OR NOT body MATCHES "data-empty-plots=\"0\"")
  message(FATAL_ERROR "the report page did not load cleanly: ${body}")
endif()
