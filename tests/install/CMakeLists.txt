# The installed package, seen by a user: headers alone, then examples/ built against the install.
# Not under sanitizers: the installed libraries would need the sanitizer runtime in the examples too.
if(NOT VOXSTORE_SANITIZE)
  add_test(NAME install_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CXX_COMPILER})
  set_tests_properties(install_test PROPERTIES LABELS "install;slow")
endif()
