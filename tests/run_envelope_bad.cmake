# simcar envelope on bad options: exit code 2 and a message naming the option, the value and
# what is allowed; nothing is written.
file(REMOVE_RECURSE "${OUT_DIR}")
set(cases
  "--speeds|10:90|--speeds.*10:90.*1 <= A <= B <= 80"
  "--speeds|25:10|--speeds.*25:10"
  "--curves|0,x|--curves.*'x'.*0 to 30 deg"
  "--curves|5,5|--curves.*named twice"
  "--vars|gage|--vars.*gage.*allowed: gauge, crosslevel, alignment, sinusoid"
  "--vars|sinusoid:0|--vars.*1 to 1000"
  "--criteria|nadal|--criteria.*nadal.*wheel_l_over_v"
  "--tol|0|--tol.*> 0"
  "--jobs|0|--jobs.*1-1024")
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 option)
  list(GET parts 1 value)
  list(GET parts 2 expect)
  execute_process(COMMAND "${SIMCAR}" envelope ${option} ${value} --out "${OUT_DIR}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "simcar envelope ${option} ${value}: exit ${rc}, expected 2\n${err}")
  endif()
  if(NOT err MATCHES "${expect}")
    message(FATAL_ERROR "simcar envelope ${option} ${value}: the message does not match '${expect}':\n${err}")
  endif()
endforeach()
if(EXISTS "${OUT_DIR}/envelope.json")
  message(FATAL_ERROR "a bad option left ${OUT_DIR}/envelope.json")
endif()
