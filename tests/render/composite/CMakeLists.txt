# Tests of render/composite/.
voxstore_test(binary_swap_test binary_swap_test.cc voxstore_render)
