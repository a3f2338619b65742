# The `doc` target: the API reference of the public headers (libsimcar/include), made by
# Debian's doxygen when it is found (skipped with a message otherwise). Configuration:
# docs/Doxyfile.in; output build/doc/html/index.html; warnings listed in build/doc/warnings.txt,
# never fatal.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(SIMCAR_DOC_DIR "${PROJECT_BINARY_DIR}/doc")
  configure_file("${PROJECT_SOURCE_DIR}/docs/Doxyfile.in" "${SIMCAR_DOC_DIR}/Doxyfile" @ONLY)
  add_custom_target(doc
    COMMAND Doxygen::doxygen "${SIMCAR_DOC_DIR}/Doxyfile"
    COMMAND ${CMAKE_COMMAND} -E echo "API reference: ${SIMCAR_DOC_DIR}/html/index.html (warnings: ${SIMCAR_DOC_DIR}/warnings.txt)"
    WORKING_DIRECTORY "${SIMCAR_DOC_DIR}"
    COMMENT "doxygen: the API reference of libsimcar/include"
    VERBATIM)
  message(STATUS "simcar API reference: doxygen ${DOXYGEN_VERSION} found, target doc")
else()
  message(STATUS "simcar API reference: doxygen not found, no target doc (Debian: doxygen)")
endif()
