# simcar_set_warnings(<target>): the project's warning set, and -Werror when
# SIMCAR_WARNINGS_AS_ERRORS is on. Applied to simcar's own targets only, never exported.
function(simcar_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
      -Woverloaded-virtual -Wdouble-promotion -Wformat=2
      -Wimplicit-fallthrough -Wmisleading-indentation)
    if(SIMCAR_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()
