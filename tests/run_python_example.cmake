# Runs examples/python/fig_5_2_2.py and checks that it wrote a PNG holding a real plot: the PNG
# signature, and more than 40 kB (empty axes of the same size are about 11 kB; the plot about 120 kB).
# -DPYTHON= -DPYTHONPATH= -DSCRIPT= -DPNG=
get_filename_component(dir "${PNG}" DIRECTORY)
file(REMOVE "${PNG}")
file(MAKE_DIRECTORY "${dir}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${PYTHONPATH}" ${PYTHON} ${SCRIPT} ${PNG}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SCRIPT} failed (${rc})")
endif()
if(NOT EXISTS "${PNG}")
  message(FATAL_ERROR "${PNG} was not written")
endif()
file(SIZE "${PNG}" size)
file(READ "${PNG}" signature LIMIT 8 HEX)
if(NOT signature STREQUAL "89504e470d0a1a0a")
  message(FATAL_ERROR "${PNG} is not a PNG (starts ${signature})")
endif()
if(size LESS 40000)
  message(FATAL_ERROR "${PNG} is only ${size} bytes: no plot drawn")
endif()
message("${PNG}: ${size} bytes")
