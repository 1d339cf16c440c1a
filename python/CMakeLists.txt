# The Python module `gyronoise` (README.md, "Python module"): the extension
# gyronoise._gyronoise (python/src/bind_*.cpp, one file per area) and the package's
# pure-Python files, laid out in <build>/python/gyronoise/ so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import gyronoise"
# works from the build tree. It depends on the libraries; nothing depends on it.

# Debian's interpreter first: it has NumPy; a pyenv python3 earlier on PATH may not.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "gyronoise: Python module skipped (python3-dev or pybind11-dev not found; "
                 "-DGYRONOISE_BUILD_PYTHON=OFF silences this)")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE _numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(_numpy_missing)
  message(STATUS "gyronoise: Python module skipped (${Python3_EXECUTABLE} has no numpy)")
  return()
endif()
message(STATUS "gyronoise: Python module for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(GYRONOISE_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/gyronoise)

file(GLOB _py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(gyronoise_python MODULE ${_py_sources})
set_target_properties(gyronoise_python PROPERTIES
  OUTPUT_NAME _gyronoise
  LIBRARY_OUTPUT_DIRECTORY ${GYRONOISE_PYTHON_PACKAGE_DIR})
target_link_libraries(gyronoise_python PRIVATE gyronoise::io gyronoise::validation gyronoise::analysis
                                               gyronoise::simulator gyronoise::core)
gyronoise_warnings(gyronoise_python)
target_compile_definitions(gyronoise_python PRIVATE GYRONOISE_VERSION_STRING="${PROJECT_VERSION}")

# The pure-Python files and the stubs, copied next to the extension at build time.
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gyronoise/*.py
                                      ${CMAKE_CURRENT_SOURCE_DIR}/gyronoise/*.pyi
                                      ${CMAKE_CURRENT_SOURCE_DIR}/gyronoise/py.typed)
set(_py_copies "")
foreach(_f ${_py_files})
  get_filename_component(_name ${_f} NAME)
  add_custom_command(OUTPUT ${GYRONOISE_PYTHON_PACKAGE_DIR}/${_name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_f} ${GYRONOISE_PYTHON_PACKAGE_DIR}/${_name}
                     DEPENDS ${_f} VERBATIM)
  list(APPEND _py_copies ${GYRONOISE_PYTHON_PACKAGE_DIR}/${_name})
endforeach()
add_custom_target(gyronoise_python_files ALL DEPENDS ${_py_copies})
add_dependencies(gyronoise_python gyronoise_python_files)

# Install: into the interpreter's platform site-packages, relative to the install
# prefix (sysconfig's platlib with the prefix as its base; Debian's default scheme
# adds "local/" for /usr, which a prefix given to cmake --install already says).
# Prefix /usr/local on Debian: /usr/local/lib/python3.11/dist-packages/gyronoise.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sysconfig; s = sysconfig.get_default_scheme(); s = 'posix_prefix' if s == 'posix_local' else s; p = sysconfig.get_path('platlib', s, vars={'platbase': '/P', 'base': '/P'}); leaf = os.path.basename(sysconfig.get_path('platlib')); print(os.path.join(os.path.dirname(os.path.relpath(p, '/P')), leaf))"
  OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(GYRONOISE_PYTHON_INSTALL_DIR "${_platlib}" CACHE STRING
    "Directory, relative to CMAKE_INSTALL_PREFIX, the gyronoise Python package is installed in")
# Component "python": `cmake --install build --component python` installs the package alone.
install(TARGETS gyronoise_python LIBRARY DESTINATION ${GYRONOISE_PYTHON_INSTALL_DIR}/gyronoise COMPONENT python)
install(FILES ${_py_files} DESTINATION ${GYRONOISE_PYTHON_INSTALL_DIR}/gyronoise COMPONENT python)

# The pytest suite, one ctest test (scripts/test runs it in the Release and the
# sanitizer pass). Under ASan the interpreter is not instrumented: the runtimes are
# preloaded and leak detection (of Python itself) is off.
if(GYRONOISE_BUILD_TESTS)
  set(_py_test_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
                   "GYRONOISE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "MPLBACKEND=Agg"
                   "PYTHONDONTWRITEBYTECODE=1")  # no __pycache__ in the source tree
  if(TARGET gyronoise)  # the CLI, against which simulate's output is compared
    list(APPEND _py_test_env "GYRONOISE_EXECUTABLE=$<TARGET_FILE:gyronoise>")
  endif()
  if(GYRONOISE_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE _libubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _py_test_env "LD_PRELOAD=${_libasan}:${_libubsan}"
                             "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/tests -q -p no:cacheprovider
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${_py_test_env}" LABELS python TIMEOUT 900)
endif()
