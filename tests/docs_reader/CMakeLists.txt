# The store read by a Python reader written from docs/store_format.md alone, against a brute-force
# scan of the raw volume and the engine's query counts (~15 s: slow). Exit code 77 (no numpy) is a skip.
add_test(NAME docs_reader_test
         COMMAND ${VOXSTORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs_reader_test.py $<TARGET_FILE:voxstore>
                 ${CMAKE_CURRENT_BINARY_DIR}/docs_reader_test.work)
set_tests_properties(docs_reader_test PROPERTIES LABELS "docs_reader;slow" SKIP_RETURN_CODE 77)
