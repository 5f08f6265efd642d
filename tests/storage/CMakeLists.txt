# Tests of storage/. Each sub-folder mirrors storage/<sub>.
voxstore_test(communicator_test base/communicator_test.cc voxstore_storage)
voxstore_test(file_system_test file_system_test.cc voxstore_storage)
voxstore_test(testing_file_system_test testing_file_system_test.cc voxstore_storage)
add_subdirectory(sources)
add_subdirectory(procedural)
add_subdirectory(metacell)
add_subdirectory(store)
add_subdirectory(blocks)
