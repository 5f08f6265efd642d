# Tests of index/spatial.
voxstore_test(bono_tree_test bono_tree_test.cc voxstore_index)
voxstore_test(block_octree_test block_octree_test.cc voxstore_index)
voxstore_test(spatial_index_file_test spatial_index_file_test.cc voxstore_index)
voxstore_test(metacell_map_test metacell_map_test.cc voxstore_index)
