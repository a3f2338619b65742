# Runs a tiny envelope (simcar envelope), checks its files, then loads envelope.html in headless
# Chromium (Debian's chromium) and checks what the page's script reports (it ran without
# errors, its plot has data and was drawn by Chart.js, zoom and CSV work), its console and a
# screenshot.
file(REMOVE_RECURSE "${OUT_DIR}")
execute_process(COMMAND "${SIMCAR}" envelope --speeds 12:16:4 --curves 0,10 --vars gauge --tol 0.25
                        --set track.perturbed_rail_lengths=3 --jobs 2 --out "${OUT_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simcar envelope exited with ${rc}")
endif()
foreach(f envelope.json envelope.csv envelope.html)
  if(NOT EXISTS "${OUT_DIR}/${f}")
    message(FATAL_ERROR "missing ${OUT_DIR}/${f}")
  endif()
endforeach()
file(STRINGS "${OUT_DIR}/envelope.csv" rows)
list(LENGTH rows n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "envelope.csv has ${n} lines, expected a header and 2 rows")
endif()
# --resume reads every search back: no run is made
execute_process(COMMAND "${SIMCAR}" envelope --speeds 12:16:4 --curves 0,10 --vars gauge --tol 0.25
                        --set track.perturbed_rail_lengths=3 --jobs 2 --resume --out "${OUT_DIR}"
                OUTPUT_VARIABLE resumed RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT resumed MATCHES " 0 runs, 4 searches read back, 0 failed")
  message(FATAL_ERROR "simcar envelope --resume exited with ${rc} or reran searches:\n${resumed}")
endif()
# the page in headless Chromium (check_page_in_chromium.cmake): the DOM after the script, the
# console, a screenshot; one plot (one variable)
include("${CMAKE_CURRENT_LIST_DIR}/check_page_in_chromium.cmake")
simcar_check_page("${OUT_DIR}/envelope.html" envelope 1)
if(NOT page_body MATCHES "data-plots=\"1\"")
  message(FATAL_ERROR "the envelope page has not one plot: ${page_body}")
endif()
