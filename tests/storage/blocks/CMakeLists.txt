# Tests of storage/blocks.
voxstore_test(block_file_test block_file_test.cc voxstore_storage)
