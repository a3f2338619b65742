# The API reference builds (the `doc` target's doxygen run): html/index.html and the pages of
# the library's main entry points exist; the warnings are counted (listed in warnings.txt, not
# fatal). Usage: cmake -DDOXYGEN=... -DDOXYFILE=... -DDOC_DIR=... -P run_doxygen.cmake
file(REMOVE_RECURSE "${DOC_DIR}/html")
execute_process(COMMAND "${DOXYGEN}" "${DOXYFILE}" WORKING_DIRECTORY "${DOC_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "doxygen exited with ${rc}")
endif()
foreach(page index.html structsimcar_1_1RunOptions.html structsimcar_1_1RunSummary.html
             structsimcar_1_1Scenario.html)
  if(NOT EXISTS "${DOC_DIR}/html/${page}")
    message(FATAL_ERROR "the API reference has no ${page}")
  endif()
endforeach()
file(READ "${DOC_DIR}/html/structsimcar_1_1RunOptions.html" options)
if(NOT options MATCHES "Significant digits")
  message(FATAL_ERROR "RunOptions' page lacks its members' documentation")
endif()
set(warnings 0)
if(EXISTS "${DOC_DIR}/warnings.txt")
  file(STRINGS "${DOC_DIR}/warnings.txt" lines REGEX "warning:")
  list(LENGTH lines warnings)
endif()
message(STATUS "API reference: ${DOC_DIR}/html/index.html, ${warnings} doxygen warnings (${DOC_DIR}/warnings.txt)")
