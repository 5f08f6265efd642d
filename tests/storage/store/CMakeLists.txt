# Tests of storage/store: voxstore_test(name file.cc voxstore_storage).
