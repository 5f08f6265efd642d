# Tests of storage/procedural: voxstore_test(name file.cc voxstore_storage).
