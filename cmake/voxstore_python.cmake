# VOXSTORE_PYTHON_MODULE: VOXSTORE_BUILD_PYTHON asked for and Debian's Python 3 (Python3_EXECUTABLE,
# /usr/bin/python3 by default, not whichever python3 comes first on PATH) has its headers, numpy
# and pybind11. The module (python/) is a shared object: python/CMakeLists.txt makes the static
# libraries it links position-independent.
# Not under VOXSTORE_SANITIZE: a sanitized module cannot load into an uninstrumented python3 (the
# sanitizer's runtime must come first), so those builds test the libraries without it.
set(VOXSTORE_PYTHON_MODULE OFF)
if(VOXSTORE_BUILD_PYTHON AND VOXSTORE_SANITIZE)
  message(STATUS "VOXSTORE_BUILD_PYTHON: skipped under VOXSTORE_SANITIZE=${VOXSTORE_SANITIZE}")
elseif(VOXSTORE_BUILD_PYTHON)
  set(Python3_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "The Python 3 the voxstore module is built for")
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(VOXSTORE_PYTHON_MODULE ON)
  else()
    message(STATUS "VOXSTORE_BUILD_PYTHON: no Python 3 headers, numpy or pybind11 for ${Python3_EXECUTABLE}; "
                   "the Python module is skipped (apt-get install pybind11-dev python3-dev python3-numpy)")
  endif()
endif()
