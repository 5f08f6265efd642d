# voxstore_render (DESIGN.md): may link only voxstore_index voxstore_storage.
voxstore_library(voxstore_render
  block_cache.cc
  block_discrimination.cc
  block_lists.cc
  block_source.cc
  brick_block_source.cc
  camera.cc
  dvr_renderer.cc
  dvr_tracer.cc
  dvr_group_tracer.cc
  frame_driver.cc
  exr_io.cc
  gradient.cc
  iso_renderer.cc
  iso_tracer.cc
  paged_volume.cc
  png_encoder.cc
  renderer.cc
  frame_stats_json.cc
  transfer_function_handle.cc
  image_files.cc
  ray_cell_intersection.cc
  tile_schedule.cc
  transfer_function.cc
  transfer_function_json.cc
  transfer_function_preintegration.cc
  transfer_function_presets.cc
  transfer_function_step_table.cc
)
target_link_libraries(voxstore_render PUBLIC voxstore_index voxstore_storage
  PRIVATE PNG::PNG OpenEXR::OpenEXR $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)  # header-only: not a dependency of an install
add_subdirectory(raster)
add_subdirectory(composite)
