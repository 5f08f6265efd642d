# Tests of storage/store: voxstore_test(name file.cc voxstore_storage).
voxstore_test(blob_file_test blob_file_test.cc voxstore_storage)
voxstore_test(brick_file_test brick_file_test.cc voxstore_storage)
voxstore_test(brick_file_corruption_test brick_file_corruption_test.cc voxstore_storage)
voxstore_test(catalog_test catalog_test.cc voxstore_storage)
voxstore_test(catalog_crash_test catalog_crash_test.cc voxstore_storage)
