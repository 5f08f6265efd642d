# Tests of render/. One voxstore_test() per unit: voxstore_test(name file.cc libs...).
voxstore_test(camera_test camera_test.cc voxstore_render)
voxstore_test(image_io_test image_io_test.cc voxstore_render)
voxstore_test(ray_cell_intersection_test ray_cell_intersection_test.cc voxstore_render)
voxstore_test(tile_schedule_test tile_schedule_test.cc voxstore_render)
voxstore_test(block_cache_test block_cache_test.cc voxstore_render)
voxstore_test(iso_renderer_test iso_renderer_test.cc voxstore_render)
voxstore_test(render_command_test render_command_test.cc voxstore_tools voxstore_render)
