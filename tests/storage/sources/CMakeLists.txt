# Tests of storage/sources: voxstore_test(name file.cc voxstore_storage).
