# Tests of index/store: the Store of the public API.
voxstore_test(store_test store_test.cc voxstore_index)
voxstore_test(store_replace_test store_replace_test.cc voxstore_index)
