# GoogleTest suites, one file per unit under test, mirroring the source tree.
include(GoogleTest)

# voxstore_test(NAME SOURCE LIBS...): one test binary, discovered by ctest.
# Tests that read ../shared/data find it through SharedDataDir() and skip when it is absent.
set(VOXSTORE_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real volumes used by tests")
function(voxstore_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} voxstore_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_library(voxstore_test_support STATIC support/test_support.cc support/memory_volume_source.cc)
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
