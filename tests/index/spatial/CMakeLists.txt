# Tests of index/spatial.
voxstore_test(bono_tree_test bono_tree_test.cc voxstore_index)
voxstore_test(block_octree_test block_octree_test.cc voxstore_index)
