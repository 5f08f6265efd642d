# GoogleTest suites, one file per unit under test, mirroring the source tree.
include(GoogleTest)

# voxstore_test(NAME SOURCE LIBS... [LABELS LABEL...]): one test binary, discovered by ctest.
# Tests that read ../shared/data find it through SharedDataDir() and skip when it is absent.
# Every test is labelled with its folder under tests/ (storage, index, query, render, tools), so
# `ctest -L tools` runs one folder; LABELS adds more to every test of the binary:
#   shared_data  reads ../shared/data (the real volumes)
#   slow         takes more than ~10 s of one core in a Release build
# (.ci/run leaves both out of its Debug stage).
set(VOXSTORE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real volumes used by tests")
# Runs the Python tests (independent readers of our files); Debian's, where python3-numpy lives.
set(VOXSTORE_PYTHON "/usr/bin/python3" CACHE STRING "Python 3 with numpy for the Python tests")
function(voxstore_test name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "LABELS")
  file(RELATIVE_PATH folder "${PROJECT_SOURCE_DIR}/tests" "${CMAKE_CURRENT_SOURCE_DIR}")
  string(REGEX REPLACE "/.*" "" folder "${folder}")
  set(labels ${folder} ${arg_LABELS})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} voxstore_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests(PROPERTIES) keeps only the first item of a list value, so the labels are
  # set by a file ctest includes after the discovered tests (which define ${name}_TESTS).
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_file}"
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()

add_library(voxstore_test_support STATIC support/test_support.cc support/memory_volume_source.cc
  support/child_process.cc)
target_include_directories(voxstore_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(voxstore_test_support PUBLIC voxstore_storage GTest::gtest)
# Defaults for SharedDataDir() and VoxstoreBinary(); the environment variables override them.
target_compile_definitions(voxstore_test_support PRIVATE
  VOXSTORE_DEFAULT_SHARED_DATA="${VOXSTORE_SHARED_DATA}"
  VOXSTORE_DEFAULT_BINARY="$<TARGET_FILE:voxstore>")

add_subdirectory(storage)
add_subdirectory(index)
add_subdirectory(query)
add_subdirectory(render)
add_subdirectory(tools)
add_subdirectory(serve)
add_subdirectory(docs_reader)
add_subdirectory(install)
