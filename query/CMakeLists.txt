# voxstore_query (DESIGN.md): may link only voxstore_index voxstore_storage.
voxstore_library(voxstore_query
  distributed_query.cc
  glb_writer.cc
  isosurface.cc
  isosurface_query.cc
  query_budget.cc
  marching_cubes.cc
  mesh_merger.cc
  mesh_sink.cc
  world_units_mesh_sink.cc
  mesh_writer.cc
  metacell_triangulator.cc
  obj_writer.cc
  ply_reader.cc
  ply_writer.cc
  spooled_mesh_writer.cc
  stl_writer.cc
  store_query.cc
)
target_link_libraries(voxstore_query PUBLIC voxstore_index voxstore_storage)
