# Spatial structures: the BONO tree over blocks and the per-block min/max octrees (§5.2.1).
target_sources(voxstore_index PRIVATE
  block_octree.cc
  bono_tree.cc
  metacell_map.cc
  spatial_index_file.cc
)
