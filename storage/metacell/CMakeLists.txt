# Metacell grid, encoding of metacell records from a VolumeSource.
target_sources(voxstore_storage PRIVATE
  metacell_encoder.cc
  metacell_grid.cc
)
