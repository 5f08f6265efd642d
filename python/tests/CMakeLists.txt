# The Python module's tests: pytest from Debian (python3-pytest), one ctest test per file, run by
# Python3_EXECUTABLE with the module of this build tree, the voxstore binary (for comparisons with
# the CLI) and the module's build folder (test_install.py installs it) named in the environment.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_missing
                OUTPUT_QUIET ERROR_QUIET)
if(pytest_missing)
  message(STATUS "python/tests: no pytest for ${Python3_EXECUTABLE}; the module's tests are skipped "
                 "(apt-get install python3-pytest)")
  return()
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file IN LISTS python_tests)
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python_${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:voxstore_python>;VOXSTORE_BINARY=$<TARGET_FILE:voxstore>;VOXSTORE_SHARED_DATA=${VOXSTORE_SHARED_DATA};VOXSTORE_PYTHON_BUILD_DIR=${PROJECT_BINARY_DIR}/python;CMAKE_COMMAND=${CMAKE_COMMAND}")
endforeach()
