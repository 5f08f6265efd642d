# Tests of storage/metacell: voxstore_test(name file.cc voxstore_storage).
