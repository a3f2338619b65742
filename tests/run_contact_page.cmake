# Runs simcar contact-table on the shipped AAR-1B wheel and 132RE rail, checks contact.csv, then
# loads contact.html in headless Chromium (check_page_in_chromium.cmake): the page's script ran
# without errors, its four plots have data and were drawn, zoom and CSV work, and a screenshot
# is not blank.
file(REMOVE_RECURSE "${OUT_DIR}")
execute_process(COMMAND "${SIMCAR}" contact-table --wheel "${PROFILES}/wheel-aar1b-new.csv"
                        --rail "${PROFILES}/rail-132re.csv" --out "${OUT_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simcar contact-table exited with ${rc}")
endif()
foreach(f contact.csv contact.html)
  if(NOT EXISTS "${OUT_DIR}/${f}")
    message(FATAL_ERROR "missing ${OUT_DIR}/${f}")
  endif()
endforeach()
include("${CMAKE_CURRENT_LIST_DIR}/check_page_in_chromium.cmake")
simcar_check_page("${OUT_DIR}/contact.html" contact 4)
if(NOT page_body MATCHES "data-plots=\"4\"")
  message(FATAL_ERROR "the contact page has not four plots: ${page_body}")
endif()
