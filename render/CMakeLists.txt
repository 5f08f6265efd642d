# voxstore_render (DESIGN.md): may link only voxstore_index voxstore_storage.
voxstore_library(voxstore_render
  block_cache.cc
  block_lists.cc
  block_source.cc
  camera.cc
  exr_io.cc
  iso_renderer.cc
  iso_tracer.cc
  paged_volume.cc
  png_writer.cc
  ray_cell_intersection.cc
  tile_schedule.cc
)
target_link_libraries(voxstore_render PUBLIC voxstore_index voxstore_storage
  PRIVATE PNG::PNG OpenEXR::OpenEXR nlohmann_json::nlohmann_json)
