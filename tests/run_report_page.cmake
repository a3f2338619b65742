# Runs a small study, then loads its report.html in headless Chromium (Debian's chromium) and
# checks what the page's script reports (it ran without errors, every plot has data and was
# drawn by Chart.js, zoom and CSV work, a run is overlaid), its console and a screenshot; then
# the sample run's trace in the page against its timeseries.csv (peaks, joints).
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
# the page in headless Chromium (check_page_in_chromium.cmake): the DOM after the script, the
# console, a screenshot. Opened with the sample run's histories and one run overlaid on them.
include("${CMAKE_CURRENT_LIST_DIR}/check_page_in_chromium.cmake")
simcar_check_page("${OUT_DIR}/report.html" report 10 "run=sample&overlay=x-6")
if(NOT page_body MATCHES "data-overlaid=\"1\"")
  message(FATAL_ERROR "the report page did not overlay run x-6 on the sample run: ${page_body}")
endif()
# the trace of the sample run in the page (check_report_trace.py): its rows against its
# timeseries.csv, every channel's peaks kept, and the joints at the rail length and stagger of
# its track (39 ft, staggered, right-hand curve: left rail at k 39 ft, right rail at 19.5 + k 39 ft)
if(PYTHON)
  execute_process(COMMAND "${PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/check_report_trace.py" "${OUT_DIR}/report.html"
                          "${OUT_DIR}/runs/sample" sample "0,39,78,117,156" "19.5,58.5,97.5,136.5,175.5"
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the sample run's trace in report.html: ${err}")
  endif()
else()
  message(STATUS "no python3: the traces of report.html were not checked against timeseries.csv")
endif()
