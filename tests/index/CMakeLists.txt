# Tests of index/. One voxstore_test() per unit: voxstore_test(name file.cc libs...).
voxstore_test(compact_interval_tree_test compact_interval_tree_test.cc voxstore_index)
voxstore_test(span_space_partition_test span_space_partition_test.cc voxstore_index)
voxstore_test(standard_interval_tree_model_test standard_interval_tree_model_test.cc voxstore_index)
add_subdirectory(spatial)
add_subdirectory(step)
add_subdirectory(partition)
add_subdirectory(store)
