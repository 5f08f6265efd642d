# Block files: the renderer's paged blocks (docs/block_format.md).
target_sources(voxstore_storage PRIVATE
  block_file_reader.cc
  block_file_writer.cc
  block_format.cc
  block_grid.cc
)
