# The Python module `trailswarm` (pybind11). Built when Python 3 (with NumPy and its headers) and
# pybind11 are found, skipped with a message otherwise. Debian's /usr/bin/python3 is the default
# because a python3 first on PATH (pyenv, venv) may lack NumPy.
#
# A cross build (cmake/aarch64-linux-gnu.cmake) is for the sysroot's Python, which must be the
# build machine's minor version (both Debian 12's): FindPython takes the headers and the extension
# suffix from the sysroot's <triplet>-python3.X-config (a shell script), and NumPy's headers
# where the build machine's NumPy has them, found again under the sysroot. pybind11 would ask the
# build machine's interpreter for the extension suffix (and FindPython leaves Python3_SOABI empty
# when cross-compiling), so it is given the target's, from that script.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the bindings are built for")
endif()
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSROOT)
  set(Python3_ROOT_DIR ${CMAKE_SYSROOT}/usr)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
# tools/fit needs only the interpreter and NumPy.
if(TRAILSWARM_BUILD_TESTS AND Python3_NumPy_FOUND AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME fit_presence_weights
    COMMAND ${Python3_EXECUTABLE} -m unittest discover -v -s ${PROJECT_SOURCE_DIR}/tools/fit)
endif()
if(Python3_FOUND)
  if(CMAKE_CROSSCOMPILING)
    find_program(TRAILSWARM_PYTHON_CONFIG
      NAMES ${CMAKE_LIBRARY_ARCHITECTURE}-python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}-config
      PATHS ${Python3_ROOT_DIR}/bin NO_DEFAULT_PATH REQUIRED)
    execute_process(COMMAND ${TRAILSWARM_PYTHON_CONFIG} --extension-suffix COMMAND_ERROR_IS_FATAL ANY
      OUTPUT_VARIABLE PYTHON_MODULE_EXTENSION OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python bindings skipped: need python3-dev, python3-numpy and pybind11-dev")
  return()
endif()

pybind11_add_module(trailswarm_python NO_EXTRAS trailswarm_module.cpp)  # no LTO: links faster
set_target_properties(trailswarm_python PROPERTIES OUTPUT_NAME trailswarm)
target_link_libraries(trailswarm_python PRIVATE trailswarm_tools)
set(TRAILSWARM_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS trailswarm_python LIBRARY DESTINATION ${TRAILSWARM_PYTHON_INSTALL_DIR})
# What the module needs at run time, for the Debian package's dependencies.
set(TRAILSWARM_PYTHON_VERSION ${Python3_VERSION_MAJOR} ${Python3_VERSION_MINOR} PARENT_SCOPE)
set(TRAILSWARM_NUMPY_HEADER ${Python3_NumPy_INCLUDE_DIRS}/numpy/arrayobject.h PARENT_SCOPE)

# Not in a cross build: the tests start the command line tool, which an emulated Python cannot
# (.ci/package.sh imports the arm64 package's module under qemu-user instead).
if(TRAILSWARM_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME python_bindings
    COMMAND ${Python3_EXECUTABLE} -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_bindings PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:trailswarm_python>;TRAILSWARM_CLI=$<TARGET_FILE:trailswarm_cli>")
endif()
