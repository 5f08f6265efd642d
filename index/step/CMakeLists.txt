# Time steps of a store: the ingest pipeline (write side) and OpenTimeStep (read side).
target_sources(voxstore_index PRIVATE
  time_step_ingest.cc
  time_step_reader.cc
)
