# Time steps of a store: the ingest pipeline (write side) and OpenTimeStep (read side).
target_sources(voxstore_index PRIVATE
  gradient_ranges.cc
  partitioned_ingest.cc
  partitioned_reader.cc
  record_chunk_cache.cc
  step_box_source.cc
  step_histogram.cc
  step_metacells.cc
  time_step_ingest.cc
  time_step_reader.cc
  voxel_box.cc
)
