# A generated doc is what its command prints now: runs `simcar ARGS` and compares the output
# with the file in docs/ (regenerate it with the same command when this fails).
execute_process(COMMAND ${SIMCAR} ${ARGS} OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simcar ${ARGS} failed (exit ${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${DOC} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "${DOC} is not what `simcar ${ARGS}` prints: regenerate it (simcar ${ARGS} > ${DOC})")
endif()
