# Tests of index/. One voxstore_test() per unit: voxstore_test(name file.cc libs...).
add_subdirectory(spatial)
