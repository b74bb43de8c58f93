# The Python module `handplan` (tools/python/, docs/PYTHON.md), built with
# Debian's pybind11 for Debian's /usr/bin/python3 into build/python/, and
# installed with the library. On by default when pybind11 is found; off in
# cross builds (no target Python) and the sanitizer build (an instrumented
# module needs the sanitizer runtime preloaded into the interpreter).
set(_hp_python_default ON)
if(CMAKE_CROSSCOMPILING OR HANDPLAN_SANITIZE)
  set(_hp_python_default OFF)
endif()
option(HANDPLAN_BUILD_PYTHON "Build the Python module when pybind11 is found" ${_hp_python_default})
if(NOT HANDPLAN_BUILD_PYTHON)
  return()
endif()
set(HANDPLAN_PYTHON "/usr/bin/python3" CACHE FILEPATH "The Python interpreter the module is built for and tested with")
set(HANDPLAN_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where the module is installed, relative to the prefix (Debian's dist-packages)")
# pybind11's classic Python search (Debian's pybind11 2.10) reads PYTHON_EXECUTABLE:
# without it, a python3 earlier on PATH (a pyenv one) would be chosen.
set(PYTHON_EXECUTABLE "${HANDPLAN_PYTHON}" CACHE FILEPATH "" FORCE)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "handplan Python module: pybind11 not found (Debian pybind11-dev), not built")
  return()
endif()
message(STATUS "handplan Python module: pybind11 ${pybind11_VERSION} for ${HANDPLAN_PYTHON}")
pybind11_add_module(handplan_python MODULE handplan_python.cpp)
set_target_properties(handplan_python PROPERTIES OUTPUT_NAME handplan
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(handplan_python PRIVATE handplan_io handplan_planning handplan_view)
handplan_strict_warnings(handplan_python)
install(TARGETS handplan_python LIBRARY DESTINATION ${HANDPLAN_PYTHON_INSTALL_DIR})
