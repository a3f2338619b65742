# simcar_check_page(<html> <name> <plots> [<hash>]): sets page_body (the page's <body> tag).
# Loads one of simcar's HTML pages in headless Chromium (Debian's chromium, ${CHROMIUM}) and
# checks it (included by run_report_page.cmake and run_envelope_page.cmake):
# - the DOM after the page's script ran (--dump-dom, the page opened as <html>#check&<hash>, which
#   runs plot.js's self-check): <body> says data-status="ok", no script error, no empty plot, at
#   least <plots> plots, every plot drawn by Chart.js (a canvas with data-simcar-drawn per plot),
#   and the self-check passed (the CSV of the first plot holds its points; a drag across it
#   zooms it and its group; a double-click resets it);
# - the console (--enable-logging=stderr --v=0) holds no "Uncaught" error;
# - a screenshot (--screenshot, same window size) is not blank where the canvases are
#   (check_page_png.py, with ${PYTHON}; skipped with a message when no python3 was found).
set(SIMCAR_PAGE_CHECK_DIR "${CMAKE_CURRENT_LIST_DIR}")
function(simcar_check_page html name plots)
  set(hash "check")
  if(ARGC GREATER 3)
    set(hash "check&${ARGV3}")
  endif()
  get_filename_component(dir "${html}" DIRECTORY)
  set(flags --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
            --disable-component-update --disable-sync --hide-scrollbars --force-device-scale-factor=1
            --window-size=1280,2400 --enable-logging=stderr --v=0)
  execute_process(COMMAND "${CHROMIUM}" ${flags} "--user-data-dir=${dir}/chromium-profile" --dump-dom
                          "file://${html}#${hash}"
                  OUTPUT_VARIABLE dom ERROR_VARIABLE log RESULT_VARIABLE rc TIMEOUT 180)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "chromium exited with ${rc}:\n${log}")
  endif()
  if(log MATCHES "Uncaught")
    message(FATAL_ERROR "the ${name} page has script errors:\n${log}")
  endif()
  string(REGEX MATCH "<body[^>]*>" body "${dom}")
  message(STATUS "${name} page: ${body}")
  set(page_body "${body}" PARENT_SCOPE)
  if(NOT body MATCHES "data-status=\"ok\"" OR NOT body MATCHES "data-errors=\"0\"" OR NOT body MATCHES "data-empty-plots=\"0\""
     OR NOT body MATCHES "data-self-check=\"ok\"")
    message(FATAL_ERROR "the ${name} page did not load cleanly: ${body}")
  endif()
  string(REGEX MATCH "data-plots=\"([0-9]+)\"" _ "${body}")
  set(n "${CMAKE_MATCH_1}")
  string(REGEX MATCH "data-drawn-plots=\"([0-9]+)\"" _ "${body}")
  set(drawn "${CMAKE_MATCH_1}")
  # (the drawn mark is an attribute of the canvases only; the match holds no ';', so counts as a list)
  string(REGEX MATCHALL "data-simcar-drawn=\"[1-9][0-9]*\"" canvases "${dom}")
  list(LENGTH canvases ncanvas)
  if(n LESS plots OR NOT drawn EQUAL n OR NOT ncanvas EQUAL n)
    message(FATAL_ERROR "the ${name} page has ${n} plots (at least ${plots} wanted), ${drawn} drawn, ${ncanvas} "
                        "canvases marked drawn with points")
  endif()
  string(REGEX MATCH "data-canvas-rects=\"([0-9,;-]*)\"" _ "${body}")
  string(REPLACE ";" "/" rects "${CMAKE_MATCH_1}")
  file(REMOVE "${dir}/${name}-page.png")
  execute_process(COMMAND "${CHROMIUM}" ${flags} "--user-data-dir=${dir}/chromium-profile"
                          "--screenshot=${dir}/${name}-page.png" "file://${html}"
                  OUTPUT_QUIET ERROR_VARIABLE log RESULT_VARIABLE rc TIMEOUT 180)
  if(NOT rc EQUAL 0 OR NOT EXISTS "${dir}/${name}-page.png")
    message(FATAL_ERROR "chromium --screenshot exited with ${rc} or wrote no ${dir}/${name}-page.png:\n${log}")
  endif()
  if(log MATCHES "Uncaught")
    message(FATAL_ERROR "the ${name} page has script errors (screenshot run):\n${log}")
  endif()
  if(NOT PYTHON)
    message(STATUS "no python3: the screenshot ${dir}/${name}-page.png was not checked for blank plots")
    return()
  endif()
  execute_process(COMMAND "${PYTHON}" "${SIMCAR_PAGE_CHECK_DIR}/check_page_png.py" "${dir}/${name}-page.png"
                          "${rects}" 1
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 120)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the screenshot of the ${name} page: ${err}")
  endif()
endfunction()
