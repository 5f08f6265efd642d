# Tests of render/raster/.
voxstore_test(rasterizer_test rasterizer_test.cc voxstore_render)
