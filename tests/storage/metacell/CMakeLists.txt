# Tests of storage/metacell: voxstore_test(name file.cc voxstore_storage).
voxstore_test(metacell_encoder_test metacell_encoder_test.cc voxstore_storage)
