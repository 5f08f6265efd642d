# voxstore_index (DESIGN.md): span-space structures; may link only voxstore_storage.
voxstore_library(voxstore_index
  compact_interval_tree.cc
  compact_interval_tree_format.cc
  span_space_partition.cc
  standard_interval_tree_model.cc
)
target_link_libraries(voxstore_index PUBLIC voxstore_storage)
add_subdirectory(spatial)
add_subdirectory(step)
add_subdirectory(partition)
add_subdirectory(store)
