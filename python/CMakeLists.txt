# python/: the Python package `simcar` (docs/python.md): a pybind11 extension (_simcar) and a small
# pure-Python layer (simcar/__init__.py), laid out in the build tree as an importable package:
#   PYTHONPATH=build/python python3 -c "import simcar; print(simcar.version())"
# Optional: built when pybind11 and Python's development files are found, skipped otherwise.
if(SIMCAR_SANITIZE OR SIMCAR_BUILD_FUZZERS)
  message(STATUS "simcar Python module: not built with sanitizers or fuzzers (python3 is not instrumented)")
  return()
endif()
# Debian's python3 by default: the NumPy, pytest, matplotlib and h5py the tests use are its
# packages (python3-numpy ...); another interpreter with -DPython3_EXECUTABLE=/path/to/python3
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "simcar Python module: pybind11 or python3-dev not found, not built (Debian: pybind11-dev python3-dev)")
  return()
endif()

set(SIMCAR_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/simcar")
pybind11_add_module(simcar_python MODULE src/module.cpp)
set_target_properties(simcar_python PROPERTIES OUTPUT_NAME _simcar LIBRARY_OUTPUT_DIRECTORY "${SIMCAR_PYTHON_PACKAGE_DIR}")
target_link_libraries(simcar_python PRIVATE simcar::simcar)
simcar_set_warnings(simcar_python)
configure_file(simcar/__init__.py "${SIMCAR_PYTHON_PACKAGE_DIR}/__init__.py" COPYONLY)

# what tests/ needs to run the package (directory-scoped variables do not reach it)
set(SIMCAR_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "python3 the module is built for")
set(SIMCAR_PYTHON_PATH "${CMAKE_CURRENT_BINARY_DIR}" CACHE INTERNAL "the folder holding the built package")

# installed as <prefix>/${SIMCAR_PYTHON_INSTALL_DIR}/simcar/ (Debian's python3 reads
# /usr/local/lib/python3/dist-packages; elsewhere set PYTHONPATH or this variable)
set(SIMCAR_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "where the Python package is installed, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS simcar_python LIBRARY DESTINATION "${SIMCAR_PYTHON_INSTALL_DIR}/simcar")
install(FILES simcar/__init__.py DESTINATION "${SIMCAR_PYTHON_INSTALL_DIR}/simcar")
message(STATUS "simcar Python module: built (python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")
