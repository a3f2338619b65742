# Runs a tiny envelope (simcar envelope), checks its files, then loads envelope.html in headless
# Chromium (Debian's chromium) and checks what the page's script reports: it ran without
# errors and every plot has data.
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
execute_process(COMMAND "${CHROMIUM}" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
                        --disable-background-networking --disable-component-update --disable-sync
                        "--user-data-dir=${OUT_DIR}/chromium-profile" --dump-dom "file://${OUT_DIR}/envelope.html"
                OUTPUT_VARIABLE dom ERROR_QUIET RESULT_VARIABLE rc TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "chromium exited with ${rc}")
endif()
string(REGEX MATCH "<body[^>]*>" body "${dom}")
message(STATUS "envelope page: ${body}")
if(NOT body MATCHES "data-status=\"ok\"" OR NOT body MATCHES "data-errors=\"0\"" OR NOT body MATCHES "data-empty-plots=\"0\""
   OR NOT body MATCHES "data-plots=\"1\"")
  message(FATAL_ERROR "the envelope page did not load cleanly: ${body}")
endif()
