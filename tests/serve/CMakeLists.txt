# Tests of `voxstore serve` (tools/serve/): a Beast client on loopback against servers started
# in-process on ephemeral ports, over small stores the tests ingest; and the RenderPool's fairness.
voxstore_test(serve_test serve_test.cc voxstore_tools nlohmann_json::nlohmann_json)
voxstore_test(render_pool_test render_pool_test.cc voxstore_tools)
# As in tools/serve/CMakeLists.txt: the test's Asio client under GCC's ThreadSanitizer.
if(VOXSTORE_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(serve_test PRIVATE -Wno-tsan)
endif()
# The page in headless Chromium (selenium); ~20 s; exit code 77 (no chromium, chromedriver or
# selenium) is a skip.
add_test(NAME serve_browser_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py $<TARGET_FILE:voxstore>
                 ${CMAKE_CURRENT_BINARY_DIR}/browser_test.work)
set_tests_properties(serve_browser_test PROPERTIES LABELS "serve;slow" SKIP_RETURN_CODE 77)
